"""Spectrogram of a run (the waterfall) and orbits at chosen speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotormj.analysis.modal import whirl_label, whirl_ratio
from rotormj.analysis.unbalance import orbit_ellipse
from rotormj.review.orders import OrderTrack
from rotormj.review.signals import ReviewError, RunSignals
from rotormj.arrays import readonly_float as _ro


@dataclass(frozen=True)
class Spectrogram:
    """Amplitude spectrum (0-peak, m) of ``field`` over the run.

    ``amplitude_m[i, j]`` at ``freq_hz[i]`` and segment ``j`` (mean time ``t_s[j]``, mean speed
    ``speed_rpm[j]``).  ``by_speed``: the speed is monotonic, so the plot's x axis is rpm.
    """

    field: str
    freq_hz: np.ndarray
    t_s: np.ndarray
    speed_rpm: np.ndarray
    amplitude_m: np.ndarray
    nperseg: int
    by_speed: bool

    def __post_init__(self):
        for k in ("freq_hz", "t_s", "speed_rpm", "amplitude_m"):
            object.__setattr__(self, k, _ro(getattr(self, k)))

    def to_dict(self) -> dict:
        return {"field": self.field, "nperseg": self.nperseg, "by_speed": self.by_speed,
                "freq_hz": self.freq_hz.tolist(), "t_s": self.t_s.tolist(), "speed_rpm": self.speed_rpm.tolist(),
                "amplitude_m": self.amplitude_m.tolist()}


def segment_samples(speed_rpm: np.ndarray, t_s: np.ndarray, fs: float, n: int) -> int:
    """Segment length (samples, a power of two) that makes the 1x line of a run-up narrowest.

    In a segment of T seconds the 1x frequency sweeps a*T Hz (a: the sweep rate, Hz/s) and
    the Hann window's main lobe is about 2/T Hz wide; their sum is smallest at T = sqrt(2/a),
    a bin width 1/T = sqrt(a/2) (0.7 Hz at 1 Hz/s, 5 Hz at 50 Hz/s).  At a constant speed
    (a = 0) the segments are an eighth of the record.  Between 256 samples and a quarter of the
    record (at least four segments).
    """
    hz = np.asarray(speed_rpm, float) / 60.0
    t = np.asarray(t_s, float)
    rate = 0.0
    if hz.size > 2 and t[-1] > t[0]:
        g = np.abs(np.gradient(hz, t))
        rate = float(np.median(g[np.isfinite(g)])) if np.any(np.isfinite(g)) else 0.0
    n_opt = fs * np.sqrt(2.0 / rate) if rate > 0 else n / 8.0
    lo, hi = 256, max(16, n // 4)
    nseg = int(2 ** np.round(np.log2(min(max(n_opt, lo), hi))))
    return int(min(max(nseg, 16), 2 ** int(np.floor(np.log2(max(n, 16))))))


def spectrogram(sig: RunSignals, station: str, direction: str = "y", *, max_segments: int = 160,
                max_order: float = 4.0) -> Spectrogram:
    """Hann-windowed spectrogram (scipy.signal.spectrogram) of one displacement.

    The segment length is :func:`segment_samples` (the narrowest 1x line for the run's sweep
    rate, so the bins are as fine as the run allows, not a fixed fraction of its length);
    ``max_segments`` overlapping segments (more, without overlap, on a record longer than
    ``max_segments`` segments); frequencies up to ``max_order`` times the top spin frequency are kept.
    Amplitudes are 0-peak: sqrt(2 x power spectrum).
    """
    from scipy.signal import spectrogram as sp_spec

    y = (sig.y_m if direction == "y" else sig.z_m)[station]
    fs = sig.record_rate_hz
    n = y.size
    if n < 32:
        raise ReviewError("spectrogram: too few samples")
    nperseg = segment_samples(sig.speed_rpm, sig.t_s, fs, n)
    hop = min(max(1, -(-(n - nperseg) // max(1, max_segments - 1))), nperseg)
    f, tt, sxx = sp_spec(y - np.mean(y), fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg - hop,
                         scaling="spectrum", mode="psd", detrend="constant")
    amp = np.sqrt(2.0 * sxx)
    fmax = max(max_order * np.nanmax(sig.speed_rpm) / 60.0, 10 * fs / nperseg)
    keep = f <= min(fmax, fs / 2)
    # segment times are relative to the first sample
    t_abs = sig.t_s[0] + tt
    sp = np.interp(t_abs, sig.t_s, sig.speed_rpm)
    d = np.diff(sp)
    by_speed = bool(sp.size > 1 and (np.all(d > 0) or np.all(d < 0)))
    return Spectrogram(f"{station}.{direction}", f[keep], t_abs, sp, amp[keep], nperseg, by_speed)


@dataclass(frozen=True)
class Orbit:
    """The orbit of one station around one speed: the 1x ellipse and the raw trace.

    ``y_phasor_m``/``z_phasor_m``: the fitted 1x phasors of the window nearest the requested
    speed; ``filtered_y_m``/``filtered_z_m``: Re(Y e^{j theta}) over one revolution (64 points,
    theta from 0, the keyphasor mark at index 0); ``raw_*``: the recorded samples over
    ``revs`` revolutions centred on that window, with their mean (``raw_mean_*``) removed.
    """

    station: str
    requested_rpm: float
    speed_rpm: float
    t_s: float
    y_phasor_m: complex
    z_phasor_m: complex
    semi_major_m: float
    semi_minor_m: float
    inclination_deg: float
    whirl: str
    filtered_y_m: np.ndarray
    filtered_z_m: np.ndarray
    raw_t_s: np.ndarray
    raw_y_m: np.ndarray
    raw_z_m: np.ndarray
    raw_mean_y_m: float
    raw_mean_z_m: float

    def __post_init__(self):
        for k in ("filtered_y_m", "filtered_z_m", "raw_t_s", "raw_y_m", "raw_z_m"):
            object.__setattr__(self, k, _ro(getattr(self, k)))

    def to_dict(self) -> dict:
        return {"station": self.station, "requested_rpm": self.requested_rpm, "speed_rpm": self.speed_rpm,
                "t_s": self.t_s,
                "filtered": {"y_amplitude_m": abs(self.y_phasor_m), "y_phase_deg": float(np.degrees(np.angle(self.y_phasor_m))),
                             "z_amplitude_m": abs(self.z_phasor_m), "z_phase_deg": float(np.degrees(np.angle(self.z_phasor_m))),
                             "semi_major_m": self.semi_major_m, "semi_minor_m": self.semi_minor_m,
                             "inclination_deg": self.inclination_deg, "whirl": self.whirl,
                             "y_m": self.filtered_y_m.tolist(), "z_m": self.filtered_z_m.tolist()},
                "raw": {"t_s": self.raw_t_s.tolist(), "y_m": self.raw_y_m.tolist(), "z_m": self.raw_z_m.tolist(),
                        "mean_y_m": self.raw_mean_y_m, "mean_z_m": self.raw_mean_z_m}}


def orbits_at(sig: RunSignals, track: OrderTrack, rpm: float, stations=None, revs: int = 3) -> list[Orbit]:
    """Orbits of ``stations`` (default all) at the window whose speed is nearest ``rpm``.

    Raises
    ------
    ReviewError
        If ``rpm`` is outside the tracked speed range by more than 2 %.
    """
    sp = track.speed_rpm
    lo, hi = float(np.nanmin(sp)), float(np.nanmax(sp))
    if not (lo * 0.98 <= rpm <= hi * 1.02):
        raise ReviewError(f"--orbit-rpm {rpm:g}: outside the run's tracked speeds {lo:.0f}-{hi:.0f} rpm")
    i = int(np.nanargmin(np.abs(sp - rpm)))
    t0 = float(track.t_s[i])
    j = int(np.clip(np.searchsorted(sig.t_s, t0), 0, sig.t_s.size - 1))
    a0 = sig.angle_rad[j]
    sel = np.flatnonzero(np.abs(sig.angle_rad - a0) <= np.pi * revs)
    th = np.linspace(0, 2 * np.pi, 65)
    out = []
    for s in stations or track.stations:
        Y, Z = track.get(s, "y")[i], track.get(s, "z")[i]
        e = orbit_ellipse(np.array([Y]), np.array([Z]))
        ry, rz = sig.y_m[s][sel], sig.z_m[s][sel]
        out.append(Orbit(s, float(rpm), float(sp[i]), t0, complex(Y), complex(Z), float(e.semi_major_m[0]),
                         float(e.semi_minor_m[0]), float(np.degrees(e.inclination_rad[0])),
                         whirl_label(float(whirl_ratio(Y, Z))),
                         (Y * np.exp(1j * th)).real, (Z * np.exp(1j * th)).real, sig.t_s[sel],
                         ry - ry.mean(), rz - rz.mean(), float(ry.mean()), float(rz.mean())))
    return out
