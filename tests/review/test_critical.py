"""API 684 formulas and peak picking on closed-form curves."""

import numpy as np
import pytest

from rotormj.review.critical import (
    VERDICT_MET, VERDICT_NO_AF, VERDICT_NO_MARGIN, VERDICT_NO_RATED, VERDICT_NOT_MET, find_criticals,
    parabolic_peak, required_margin_pct,
)


def sdof(r, zeta):
    """Unbalance response of a single-DOF system per unit U/m against r = Omega / w_n."""
    return r**2 / (1 - r**2 + 2j * zeta * r)


def exact_af(zeta):
    """Half-power AF of |sdof|: peak at r_p = 1/sqrt(1 - 2 zeta^2); the half-power points
    solve (1 - 8 z^2 (1 - z^2)) u^2 + (4 z^2 - 2) u + 1 = 0, u = r^2."""
    a, b = 1 - 8 * zeta**2 * (1 - zeta**2), 4 * zeta**2 - 2
    u1, u2 = sorted(np.roots([a, b, 1.0]).real)
    return 1 / np.sqrt(1 - 2 * zeta**2) / (np.sqrt(u2) - np.sqrt(u1))


def test_required_margin_api684():
    # API 684 / API 617: 0 below AF 2.5; 17 (1 - 1/(AF - 1.5)) below (<= 16), 10 + that above (<= 26)
    assert required_margin_pct(2.49, True) == 0.0 and required_margin_pct(2.49, False) == 0.0
    assert required_margin_pct(3.5, True) == pytest.approx(8.5)
    assert required_margin_pct(3.5, False) == pytest.approx(18.5)
    assert required_margin_pct(2.5, True) == pytest.approx(0.0)
    assert required_margin_pct(100.0, True) == 16.0
    assert required_margin_pct(100.0, False) == 26.0
    assert required_margin_pct(float("nan"), True) == 0.0


def test_parabolic_peak_is_exact_on_a_parabola_and_not_snapped():
    x = np.linspace(0, 10, 11)
    y = 5 - (x - 4.3) ** 2
    xv, yv = parabolic_peak(x, y, int(np.argmax(y)), fraction=0.0)
    assert xv == pytest.approx(4.3, abs=1e-12) and yv == pytest.approx(5.0, abs=1e-12)


@pytest.mark.parametrize("zeta", [0.02, 0.05, 0.1])
def test_sdof_peak_and_af_from_a_sampled_curve(zeta):
    wn_rpm = 3000.0
    rpm = np.linspace(1000, 5000, 801)  # 5 rpm steps; half-power band 2 zeta wn = 120-600 rpm
    x = 1e-5 * sdof(rpm / wn_rpm, zeta)
    (c,) = find_criticals(rpm, x, "rotor", "y", rated_speed_rpm=3600.0)
    # vertex of a parabola over the top 3 % of an asymmetric curve: biased by its cubic term,
    # 0.06 % at zeta = 0.1 (measured), less for sharper peaks
    assert c.speed_rpm == pytest.approx(wn_rpm / np.sqrt(1 - 2 * zeta**2), rel=1e-3 if zeta > 0.05 else 2e-4)
    assert c.amplitude_m == pytest.approx(1e-5 / (2 * zeta * np.sqrt(1 - zeta**2)), rel=2e-3)
    # linear interpolation of the half-power points on 5 rpm steps: < 0.5 % in N_2 - N_1
    assert c.amplification_factor == pytest.approx(exact_af(zeta), rel=5e-3)
    assert c.amplification_factor == pytest.approx(1 / (2 * zeta), rel=1.5 * zeta)  # AF ~ 1/(2 zeta) + O(zeta)
    assert c.position == "below"
    assert c.separation_margin_pct == pytest.approx(100 * (3600 - c.speed_rpm) / 3600)
    req = min(16.0, 17 * (1 - 1 / (c.amplification_factor - 1.5)))
    assert c.required_margin_pct == pytest.approx(req)
    assert c.verdict == (VERDICT_MET if c.separation_margin_pct >= req else VERDICT_NOT_MET)


def test_verdicts():
    rpm = np.linspace(1000, 5000, 801)
    (c,) = find_criticals(rpm, sdof(rpm / 3000, 0.25), "r", "y", 3600.0)  # AF ~ 2.1
    assert c.amplification_factor < 2.5 and c.verdict == VERDICT_NO_MARGIN
    (c,) = find_criticals(rpm, sdof(rpm / 3000, 0.02), "r", "y", 3100.0)
    assert c.verdict == VERDICT_NOT_MET and c.position == "below"
    (c,) = find_criticals(rpm, sdof(rpm / 3000, 0.02), "r", "y", 2000.0)
    assert c.verdict == VERDICT_MET and c.position == "above" and c.required_margin_pct == pytest.approx(
        min(26, 10 + 17 * (1 - 1 / (c.amplification_factor - 1.5))))
    (c,) = find_criticals(rpm, sdof(rpm / 3000, 0.02), "r", "y", None)
    assert c.verdict == VERDICT_NO_RATED
    cut = rpm < 3040  # the peak is in the run (down to 84 % after it) but N_2 is not
    (c,) = find_criticals(rpm[cut], sdof(rpm[cut] / 3000, 0.02), "r", "y", 3600.0)
    assert c.verdict == VERDICT_NO_AF and np.isnan(c.amplification_factor)
    # a monotonic curve has no critical
    assert find_criticals(rpm, 1e-6 * rpm, "r", "y", 3600.0) == []
