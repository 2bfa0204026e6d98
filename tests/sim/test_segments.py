"""The automatic segment count (rotormj.sim.segments): the orbit tolerance on the natural
frequencies, and the choice it makes."""

import numpy as np
import pytest

from rotormj.sim.cases import table4_case, table4_cross_coupled_case
from rotormj.sim.segments import (CHOICE_TOL, ORBIT_AMPLITUDE, ORBIT_DETUNING, ORBIT_PHASE_RAD, choose_segments,
                                  orbit_tolerance)


def _one_mode(r, zeta, e=0.0):
    """Single-mode receptance k H at speed ratio r = Omega / omega_0, the natural frequency
    made (1 + e) omega_0 by the mass (stiffness and dashpot unchanged)."""
    return 1.0 / (1 - r * r / (1 + e) ** 2 + 2j * zeta * r)


@pytest.mark.parametrize("zeta", [0.001, 0.016, 0.05])
def test_orbit_tolerance_is_the_single_mode_sensitivity(zeta):
    """A natural frequency off by the tolerance (through the mass) moves the 1x of a single
    mode by at most ORBIT_AMPLITUDE in amplitude and ORBIT_PHASE_RAD in phase at every speed up
    to 3 % below its critical, and one of them reaches its bound: checked by evaluating the
    response at the shifted frequency directly."""
    f_hz, top_rpm = 100.0, 60 * 200.0  # the mode well inside the speed range
    e = float(orbit_tolerance([f_hz], [zeta], top_rpm, tol=1.0)[0])
    r = 1 - ORBIT_DETUNING
    # over every speed of the run up to 3 % below the critical, the larger of the two changes
    # (relative to its bound) reaches 1: the tolerance is neither loose nor needlessly tight
    worst = 0.0
    for rr in np.linspace(0.0, r, 400)[1:]:
        g0, g1 = _one_mode(rr, zeta), _one_mode(rr, zeta, e)
        worst = max(worst, abs(abs(g1) / abs(g0) - 1) / ORBIT_AMPLITUDE, abs(np.angle(g1 / g0)) / ORBIT_PHASE_RAD)
    assert worst == pytest.approx(1.0, abs=0.02)


def test_orbit_tolerance_relaxes_off_the_speed_range_and_is_capped():
    top_rpm = 6000.0  # 100 Hz
    tol = orbit_tolerance([50.0, 100.0, 150.0, 400.0], [0.01] * 4, top_rpm)
    assert tol[0] == pytest.approx(tol[1])        # both inside the range: 3 % detuning
    assert tol[2] > 5 * tol[1]                     # 1.5x the top speed: 33 % detuning
    assert tol[3] == CHOICE_TOL                    # far above: the frequency bar itself
    assert np.all(np.diff(orbit_tolerance([100.0] * 3, [0.005, 0.02, 0.05], top_rpm)) > 0)  # damping relaxes it


def test_choice_is_finer_for_lightly_damped_modes_in_the_speed_range():
    """The Table 4 case with bearing dashpots 3e5 N s/m (the orbit tests' case: a 1.6 %-damped
    vertical mode at 98.8 Hz inside the speed range): the orbit tolerance asks for more segments
    than the 0.2 % frequency bar alone, and the count meets it."""
    case = table4_case(3e-4, bearing_c_n_s_per_m=3e5)
    n_freq, w_freq = choose_segments(case, orbit=False)
    n, worst = choose_segments(case)
    assert worst <= 1.0 and w_freq <= 1.0
    assert n > n_freq
    print(f"frequency bar only: {n_freq} segments; with the orbit tolerance: {n} ({worst:.2f}x)")


def test_heavily_damped_roots_do_not_shift_the_pairing():
    """The cross-coupled Table 4 case has an 11.6 Hz root with damping ratio 0.989 at 6000 rpm;
    paired in order it shifted every comparison by one mode, so no N passed (best effort 6
    segments at 434x the tolerance).  Heavily damped roots are left out on both sides now."""
    n, worst = choose_segments(table4_cross_coupled_case())
    assert worst <= 1.0
