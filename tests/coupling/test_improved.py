"""The improved rotor model (rotor + equivalent chains) against the full system, pedestal support."""

import numpy as np
import pytest

from rotormj.coupling.compare import compare_paths
from rotormj.coupling.improved import improved_system
from rotormj.supports.fitting import fit_case_support


@pytest.fixture(scope="module")
def comparison(pedestal_case):
    return compare_paths(pedestal_case, lines=600)


def test_improved_matches_full_at_impeller(comparison):
    # The chains carry the in-phase support dynamics exactly (modal synthesis) and lose the
    # anti-phase modes (eq. 12, m = 1) and the exact modal damping (c_i >= 0 dampers).
    # Measured at the impeller over 0-300 Hz: 0.28 dB (y), 0.91 dB (z) at most, resonance
    # shifts <= 0.05 %.  Bounds: 2 dB (twice the chains' own worst 1 dB fit error at ob.z)
    # and 0.5 % on every resonance.
    assert comparison["reference"] == "full"
    for dof, d in comparison["frf"].items():
        imp = d["paths"]["improved"]
        assert imp["max_abs_error_db"] < 2.0, dof
        assert imp["resonance_shifts"], dof
        for s in imp["resonance_shifts"]:
            assert abs(s["shift_pct"]) < 0.5, (dof, s)
        assert d["paths"]["coupled"]["max_rel_error"] < 1e-8  # the exact path


def test_driving_point_chains_are_worse(pedestal_case, comparison):
    # eq. 12 with m = 0 (driving point only) ignores the support's coupling between the
    # bearings; on this support (static transfer 18 % of the driving point in y) that must
    # move the first horizontal resonance more than the m = 1 chains do.
    fit0 = fit_case_support(pedestal_case, combine="driving", drop_unrealizable=True)
    r0 = compare_paths(pedestal_case, lines=600, chains=fit0.chains)
    s1 = abs(comparison["frf"]["impeller.y"]["paths"]["improved"]["resonance_shifts"][0]["shift_pct"])
    s0 = abs(r0["frf"]["impeller.y"]["paths"]["improved"]["resonance_shifts"][0]["shift_pct"])
    assert s0 > 5 * s1


def test_every_analysis_runs_on_the_improved_model(pedestal_case):
    from rotormj.analysis.campbell import campbell
    from rotormj.analysis.modal import modal_analysis
    from rotormj.analysis.unbalance import unbalance_response

    s = improved_system(pedestal_case)
    m = modal_analysis(s, 1800 * np.pi / 30, n_modes=4)
    assert m.frequency_hz[0] == pytest.approx(85.5, rel=5e-3)
    cb = campbell(s, np.linspace(0, 7000, 15) * np.pi / 30, n_modes=6)
    assert cb.critical_speeds
    u = unbalance_response(s, pedestal_case.unbalances, np.linspace(100, 700, 50), ["impeller"])
    e = u.ellipse("impeller")
    assert np.all(e.semi_minor_m <= e.semi_major_m)
    assert np.min(e.semi_minor_m / e.semi_major_m) < 0.9  # asymmetric support: elliptical orbits
