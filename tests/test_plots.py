"""rotormj.plots: properties a reader relies on, checked on the figure objects (no image
comparison): phase without wrap lines, log axes that follow the data, Campbell whirl labels by
branch run, one critical-speed-map line per value of the other parameter, spectrogram bins."""
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.signal import spectrogram as sp_spec

from rotormj.plots import (WHIRL_STYLE, campbell_figure, critical_speed_map_figure, frf_figure, log_floor, phase_deg,
                           unbalance_figure, whirl_segments)
from rotormj.review.spectrum import segment_samples

RPM = np.pi / 30


def sdof_unbalance(rpm, wn_rpm=3000.0, zeta=0.02, m=50.0, u=1e-4):
    """Steady 1x response of a single-DOF rotor: U w^2 / (k - m w^2 + j c w), m."""
    w, wn = rpm * RPM, wn_rpm * RPM
    k = m * wn**2
    return u * w**2 / (k - m * w**2 + 2j * zeta * np.sqrt(k * m) * w)


def test_phase_has_no_vertical_wrap_lines():
    f = np.linspace(1, 300, 600)
    h = np.exp(-1j * 2 * np.pi * f / 100)   # a delay: the phase wraps every 100 Hz
    d = phase_deg(h)
    fin = np.isfinite(d)
    assert np.sum(~fin) == 3   # one gap per wrap (at 50, 150, 250 Hz)
    jumps = np.abs(np.diff(d))[fin[1:] & fin[:-1]]
    assert jumps.max() < 5.0
    fig = frf_figure([("delay", f, h)])
    assert len(fig.axes) == 2 and fig.axes[1].get_ylim() == (-195.0, 195.0)


def test_unbalance_axis_follows_the_data_not_zero_speed():
    """The response at 0 rpm is 0 (1e-9 um at 6 rpm): the log axis must start near the
    smallest amplitude a reader looks at (above half the rated speed), not there."""
    rpm = np.linspace(0, 6000, 1001)
    x = sdof_unbalance(rpm)
    rated = 1800.0
    fig = unbalance_figure([("disk.y", rpm, x)], rated_speed_rpm=rated)
    a1 = fig.axes[0]
    lo, hi = a1.get_ylim()
    amp = np.abs(x) * 1e6
    above = amp[rpm >= rated / 2]
    assert lo <= above.min() and lo >= 0.1 * above.min(), (lo, above.min())
    assert hi >= amp.max()
    assert lo > 1e-6 * amp.max()
    # the legend names the peak: speed within one speed line of the damped peak
    label = a1.get_legend().get_texts()[0].get_text()
    k = int(np.argmax(amp))
    assert f"{rpm[k]:.0f} rpm" in label
    # with a rated speed absent: 20 % of the top speed
    assert log_floor([(rpm, amp)]) == pytest.approx(0.5 * amp[rpm >= 1200].min())


def test_campbell_legend_labels_whirl_by_branch_run():
    rpm = np.linspace(0, 6000, 7)
    whirl = [("planar", "forward"), ("backward", "forward"), ("backward", "forward"), ("forward", "forward"),
             ("forward", "backward"), ("forward", "backward"), ("forward", "backward")]
    res = SimpleNamespace(speeds_rpm=rpm, frequency_hz=np.column_stack([np.full(7, 50.0), np.full(7, 120.0)]),
                          whirl=whirl, critical_speeds=[SimpleNamespace(speed_rpm=3000.0, frequency_hz=50.0,
                                                                       whirl="forward")])
    assert whirl_segments([w[0] for w in whirl], rpm) == [("planar", 0.0, 0, 1), ("backward", 1000.0, 1, 3),
                                                         ("forward", 3000.0, 3, 7)]
    fig = campbell_figure(res)
    ax = fig.axes[0]
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[0] == "mode 0 (planar > bwd from 1000 rpm > fwd from 3000 rpm)"
    assert texts[1] == "mode 1 (fwd > bwd from 4000 rpm)"
    # each run drawn in its whirl's style, over its own speeds
    runs = [ln for ln in ax.get_lines() if ln.get_xdata().size > 0 and ln.get_color() == "C0" and ln.get_marker() in ("None", "")]
    styles = {ln.get_linestyle() for ln in runs}
    assert {"-", "--", ":"} <= styles
    back = [ln for ln in runs if ln.get_linestyle() == "--"][0]
    np.testing.assert_allclose(back.get_xdata(), [1000, 2000, 3000])   # run + one overlap point
    assert WHIRL_STYLE["backward"] == "--"
    assert any("3000 rpm (fwd)" in t.get_text() for t in ax.texts)


def test_critical_speed_map_one_line_per_value_of_the_second_parameter():
    """A 4 x 3 grid (stiffness x disk mass factor): per critical, three lines (one per mass
    factor), each of four points in increasing stiffness with one mass factor only."""
    ks = [1e7, 1e8, 1e9, 1e10]
    masses = [0.8, 1.0, 1.25]
    rows = []
    for k in ks:
        for m in masses:   # grid order: the second parameter varies fastest (the zigzag)
            rows.append({"status": "ok", "k": k, "mass": m, "crit1_rpm": 3000 * (k / 1e7) ** 0.1 / m,
                         "crit2_rpm": 6000 * (k / 1e7) ** 0.05 / m})
    fig = critical_speed_map_figure(rows, {"name": "k", "mode": "values", "paths": ["bearing[*].k_yy_n_per_m"]},
                                    "k", "bearing stiffness (N/m)", ["mass"], 1800.0)
    ax = fig.axes[0]
    data = [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) == len(ks)]
    assert len(data) == 2 * len(masses)
    for ln in data:
        x, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
        assert np.all(np.diff(x) > 0)
        # every point of a line has one mass factor: y * m is the same function of k
        m = [r["mass"] for r in rows if r["k"] == x[0] and (np.isclose(r["crit1_rpm"], y[0]) or np.isclose(r["crit2_rpm"], y[0]))]
        assert len(m) == 1
        for xi, yi in zip(x, y):
            r = next(r for r in rows if r["k"] == xi and r["mass"] == m[0])
            assert np.isclose(yi, r["crit1_rpm"]) or np.isclose(yi, r["crit2_rpm"])
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"


@pytest.mark.parametrize("rate_hz_per_s", [2.0, 50.0])
def test_spectrogram_segment_gives_the_narrowest_1x_line(rate_hz_per_s):
    """The 1x line of a linear chirp (fs 4 kHz, 20 -> 120 Hz) is narrowest (-6 dB width) at the
    chosen segment length: not wider than at half or twice it; the bin width is sqrt(a/2)
    within the power-of-two rounding (the old choice, 1/80 of the record, gave ~50 Hz bins on
    a 1.6 s quick-demo run)."""
    fs = 4000.0
    dur = 100.0 / rate_hz_per_s
    t = np.arange(int(dur * fs)) / fs
    f_inst = 20.0 + rate_hz_per_s * t
    y = np.cos(2 * np.pi * (20.0 * t + rate_hz_per_s * t**2 / 2))
    n = segment_samples(f_inst * 60, t, fs, t.size)
    df = fs / n
    assert np.sqrt(rate_hz_per_s / 2) / 1.5 <= df <= np.sqrt(rate_hz_per_s / 2) * 1.5

    def width(nseg):
        f, tt, s = sp_spec(y, fs=fs, window="hann", nperseg=nseg, noverlap=nseg // 2, scaling="spectrum")
        col = np.sqrt(s[:, s.shape[1] // 2])
        return np.sum(col >= col.max() / 2) * (f[1] - f[0])

    assert width(n) <= 1.01 * min(width(n // 2), width(2 * n))
