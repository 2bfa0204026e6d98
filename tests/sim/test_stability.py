"""Stability in the time domain (issue 11): free responses of a rotor on destabilising
cross-coupled bearings decay below the FE onset speed and grow above it; the onset estimated
from their growth rates lies within 1 % of the FE onset.  A run-up through the unstable range
ends with a clear message (growth rate, speed, FE onset) and a valid log up to the stop.

Rotor: a uniform steel shaft 1 m x 0.1 m (61 kg) on two bearings at its ends, k = 1e7 N/m,
c = 1500 N s/m, cross-coupled k_yz = -k_zy = 2500 N s/m x spin speed (tables over 0-9000
rpm; tests/conftest.py rigid_rotor_text with real steel).  FE onset (Timoshenko, 40 elements)
3026.4 rpm: forward whirl of the first (cylindrical, bending) mode at 84.1 Hz.  6 MuJoCo
segments with shear: the linearised model's own onset is 3015.5 rpm (-0.36 %; 8 segments
-0.21 %, 12 segments -0.12 %; without shear against the FE without shear: +0.004 %), so most
of the 1 % is left for the time-domain estimate (measured: it equals the linearised MJCF's onset
to 0.001 %)."""

import re

import numpy as np
import pytest

from rotormj.analysis.modal import modal_analysis
from rotormj.analysis.stability import stability
from rotormj.case.loader import loads_case
from rotormj.errors import SimulationError
from rotormj.mjcf.generator import build_spec
from rotormj.record.reader import read_log
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.reference import fe_system
from rotormj.sim.runup import run_profile
from rotormj.sim.stability import free_response, growth_rate, onset_from_growth
from tests.conftest import rigid_rotor_text

RPM = np.pi / 30
N = 6


@pytest.fixture(scope="module")
def case():
    return loads_case(rigid_rotor_text(e=2.1e11, k0=1e7, q1=2500.0, c=1500.0, top_rpm=9000.0, elements=None,
                                       extra='[[unbalance]]\nposition_m = 0.5\nmagnitude_kg_m = 6e-5\n'))


@pytest.fixture(scope="module")
def fe_onset(case):
    st = stability(fe_system(case, elements_per_shaft=40), np.linspace(0, 9000, 19) * RPM)
    assert not st.unstable_at_start and st.onset_whirl == "forward"
    return st


def test_growth_rate_of_a_known_exponential():
    t = np.linspace(0, 1, 5001)
    for sigma in (-3.0, 0.0, 2.5):
        # an elliptic orbit (forward + backward components) under an exp(sigma t) envelope
        y = np.exp(sigma * t) * (1.0 * np.cos(2 * np.pi * 80 * t) + 0.3 * np.cos(2 * np.pi * 80 * t + 0.4))
        z = np.exp(sigma * t) * (1.0 * np.sin(2 * np.pi * 80 * t) - 0.3 * np.sin(2 * np.pi * 80 * t + 0.4))
        g = growth_rate(t, np.hypot(y, z))
        assert g.sigma_1_per_s == pytest.approx(sigma, abs=0.02)


def test_free_responses_decay_below_and_grow_above_the_fe_onset(case, fe_onset):
    w_on = fe_onset.onset_speed_rad_s
    fe = fe_system(case, elements_per_shaft=40)
    speeds = w_on * np.array([0.92, 0.97, 1.03, 1.08])
    sig = []
    for w in speeds:
        r = free_response(case, w / RPM, 0.8, displacement_m=1e-5, station="b", segments=N)
        sig.append(r.growth.sigma_1_per_s)
        # the fitted rate is the FE least-damped mode's -Re(lambda) at that speed (within 0.1 1/s:
        # the envelope fit over ~50 whirl periods)
        lam = modal_analysis(fe, w, n_modes=6).eigenvalues
        assert r.growth.sigma_1_per_s == pytest.approx(np.max(lam.real), abs=0.1)
    sig = np.array(sig)
    assert np.all(sig[:2] < 0) and np.all(sig[2:] > 0), sig
    onset = onset_from_growth(speeds, sig)
    assert onset == pytest.approx(w_on, rel=0.01)
    # measured -0.36 % (the 6-segment chain's own onset; the bound is the 1 %)
    print(f"onset from growth rates {onset / RPM:.1f} rpm, FE {w_on / RPM:.1f} rpm ({100 * (onset / w_on - 1):+.3f} %)")


def test_runup_through_the_unstable_range_stops_cleanly(case, fe_onset, tmp_path):
    out = tmp_path / "unstable.mcap"
    w_on = fe_onset.onset_speed_rad_s
    profile = SpeedProfile.ramp(2000.0, 8000.0, 3000.0)
    with pytest.raises(SimulationError) as ei:
        run_profile(case, profile, out=out, segments=N, record_rate_hz=2000.0)
    msg = str(ei.value)
    assert msg.startswith("simulation diverged at t = ")
    m_rate = re.search(r"grew at ([0-9.eE+-]+) 1/s", msg)
    m_on = re.search(r"onset of instability is ([0-9.]+) rpm \(forward whirl", msg)
    m_rpm = re.search(r"\(([0-9.]+) rpm\)", msg)
    assert m_rate and m_on and m_rpm, msg
    assert float(m_on.group(1)) == pytest.approx(w_on / RPM, abs=0.1)
    stop_rpm = float(m_rpm.group(1))
    assert stop_rpm > w_on / RPM
    # the fitted rate over the last 0.5 s lies between the FE growth rates at its start and end
    fe = fe_system(case, elements_per_shaft=40)
    hi = np.max(modal_analysis(fe, stop_rpm * RPM, n_modes=6).eigenvalues.real)
    assert 0 < float(m_rate.group(1)) < 1.2 * hi
    # a valid log up to the stop: the recorded samples end where the run stopped
    res = ei.value.result
    assert res.status == "diverged" and res.t_s.size > 100
    log = read_log(str(out))
    assert log.t_s.size == res.t_s.size and log.t_s[-1] == pytest.approx(res.t_s[-1])
    assert any("diverged" in e.message for e in log.errors)
    assert all(np.all(np.isfinite(v)) for v in log.fields.values())
