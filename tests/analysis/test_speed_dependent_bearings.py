"""Bearings with cross-coupled, speed-dependent coefficients in every linear analysis.

References: (1) the same case with constant bearings whose coefficients are interpolated by
hand (``np.interp`` on the table as written) at the speed in question, assembled by the
constant-bearing path; (2) a rigid rotor on cross-coupled bearings in closed form; (3) the
impedance-coupling path against the improved model (exact for chains)."""

import numpy as np
import pytest
from scipy.optimize import brentq

from rotormj.analysis.campbell import campbell, synchronous_roots
from rotormj.analysis.frf import receptance
from rotormj.analysis.modal import modal_analysis
from rotormj.analysis.stability import stability
from rotormj.analysis.unbalance import unbalance_response
from rotormj.case.loader import loads_case, reference_rotor_case_text
from rotormj.coupling.improved import improved_system
from rotormj.coupling.paths import coupled_receptance
from rotormj.errors import CaseError, RotormjError
from rotormj.rotor.assembly import rotor_system
from tests.conftest import TABLE4_Y, TABLE4_Z, rigid_rotor_text, table_bearing_lines

RPM = np.pi / 30
SPEEDS_RPM = [0.0, 1500.0, 3000.0, 6000.0]
# Plausible fluid-film-like tables: stiffening direct terms, cross-coupling growing with speed
TABLES = {
    "ib": dict(k_yy=[2.76e8, 2.9e8, 3.1e8, 3.6e8], k_yz=[0.0, 2e7, 4.5e7, 9e7], k_zy=[0.0, -1.5e7, -4e7, -8e7],
               k_zz=[2.76e8, 2.8e8, 3.0e8, 3.3e8], c_yy=[3e4, 2.8e4, 2.5e4, 2e4], c_yz=[0.0, 1e3, 2e3, 3e3],
               c_zy=[0.0, 1.2e3, 2.1e3, 2.5e3], c_zz=[3.2e4, 3e4, 2.6e4, 2.2e4]),
    "ob": dict(k_yy=[5.03e8, 5.2e8, 5.5e8, 6e8], k_yz=[0.0, 3e7, 6e7, 1.1e8], k_zy=[0.0, -3e7, -5e7, -1e8],
               k_zz=[5.03e8, 5.1e8, 5.3e8, 5.8e8], c_yy=[4e4, 3.8e4, 3.5e4, 3e4], c_zz=4.1e4),
}
POS = {"ib": 0.25, "ob": 1.45}


def _with_bearings(lines: dict, extra: str = "") -> str:
    t = reference_rotor_case_text()
    i = t.index("[[bearing]]")
    j = t.index("\n[[", t.index("[[bearing]]", i + 1) + 5) if "\n[[" in t[t.index("[[bearing]]", i + 1) + 5:] else len(t)
    return t[:i] + "".join(lines.values()) + "\n" + t[j + 1:] + extra


def table_text(extra: str = "") -> str:
    return _with_bearings({b: table_bearing_lines(b, POS[b], SPEEDS_RPM, **TABLES[b]) for b in TABLES}, extra)


def constant_text_at(speed_rpm: float, extra: str = "") -> str:
    """The hand reference: each coefficient interpolated with np.interp at ``speed_rpm``."""
    lines = {}
    for b, tab in TABLES.items():
        s = f'[[bearing]]\nname = "{b}"\nposition_m = {POS[b]!r}\n'
        for key, v in tab.items():
            val = float(np.interp(speed_rpm, SPEEDS_RPM, v)) if isinstance(v, list) else float(v)
            s += f"{key}_{'n_per_m' if key[0] == 'k' else 'n_s_per_m'} = {val!r}\n"
        lines[b] = s
    return _with_bearings(lines, extra)


@pytest.fixture(scope="module")
def table_system():
    return rotor_system(loads_case(table_text()))


def test_text_builders_keep_the_rest_of_the_case():
    c, r = loads_case(table_text()), loads_case(reference_rotor_case_text())
    assert c.shaft == r.shaft and c.disks == r.disks and c.unbalances == r.unbalances
    assert [b.name for b in c.bearings] == ["ib", "ob"] and all(b.speed_dependent and b.cross_coupled for b in c.bearings)


@pytest.mark.parametrize("speed_rpm", [0.0, 1000.0, 2250.0, 6000.0])
def test_at_speed_is_direct_assembly_of_the_interpolated_bearings(table_system, speed_rpm):
    ref = rotor_system(loads_case(constant_text_at(speed_rpm)))
    got = table_system.at_speed(speed_rpm * RPM)
    assert not got.speed_dependent and not ref.speed_dependent
    np.testing.assert_allclose(got.K, ref.K, rtol=0, atol=1e-12 * np.max(np.abs(ref.K)))
    np.testing.assert_allclose(got.C, ref.C, rtol=0, atol=1e-12 * np.max(np.abs(ref.C)))
    np.testing.assert_array_equal(got.M, ref.M)
    np.testing.assert_array_equal(got.G, ref.G)


@pytest.mark.parametrize("speed_rpm", [700.0, 4200.0])
def test_modal_and_fixed_speed_frf_use_the_coefficients_at_the_spin_speed(table_system, speed_rpm):
    ref = rotor_system(loads_case(constant_text_at(speed_rpm)))
    w = speed_rpm * RPM
    a, b = modal_analysis(table_system, w, n_modes=8), modal_analysis(ref, w, n_modes=8)
    np.testing.assert_allclose(a.eigenvalues, b.eigenvalues, rtol=1e-9)
    f = np.linspace(20.0, 300.0, 57)
    dofs = ["impeller.y", "impeller.z", "ib.y"]
    np.testing.assert_allclose(receptance(table_system, f, dofs, dofs, speed_rad_s=w).h,
                               receptance(ref, f, dofs, dofs, speed_rad_s=w).h, rtol=1e-7)
    # the cross-coupled bearings make the rotor non-reciprocal even at rest
    h = receptance(table_system, f, ["ib.y", "ib.z"], ["ib.y", "ib.z"], speed_rad_s=w).h
    assert np.max(np.abs(h[:, 0, 1] - h[:, 1, 0])) > 1e-3 * np.max(np.abs(h[:, 0, 1]))


def test_unbalance_response_follows_the_spin_speed(table_system):
    case = loads_case(table_text())
    speeds = np.array([500.0, 1800.0, 3300.0, 5900.0])
    got = unbalance_response(table_system, case.unbalances, speeds * RPM, ["impeller", "ob"])
    for k, s in enumerate(speeds):
        ref = unbalance_response(rotor_system(loads_case(constant_text_at(s))), case.unbalances, [s * RPM], ["impeller", "ob"])
        np.testing.assert_allclose(got.Y[k], ref.Y[0], rtol=1e-8)
        np.testing.assert_allclose(got.Z[k], ref.Z[0], rtol=1e-8)


def _chains_extra() -> str:
    s = '\n[support]\nsource = "chains"\n'
    for b in ("ib", "ob"):
        for d, t in (("y", TABLE4_Y), ("z", TABLE4_Z)):
            c = [1e-5 * k for k in t["stiffness_n_per_m"]]
            s += f'\n[support.chains."{b}.{d}"]\nmass_kg = {t["mass_kg"]}\nstiffness_n_per_m = {t["stiffness_n_per_m"]}\ndamping_n_s_per_m = {c}\n'
    return s


def test_coupling_and_improved_model_agree_with_speed_dependent_bearings():
    # The improved model is exact for a chain support, so impedance coupling (rotor FRF with
    # the bearings' table coefficients at each line + support FRF) must equal it.
    case = loads_case(table_text(_chains_extra()))
    imp = improved_system(case)
    assert imp.speed_dependent
    f = np.linspace(30.0, 95.0, 41)  # synchronous: up to 5700 rpm, inside the tables
    dofs = ["impeller.y", "impeller.z", "ib.housing.y"]
    for kw in ({"synchronous": True}, {"speed_rad_s": 2500 * RPM}):
        hc = coupled_receptance(case, f, dofs, dofs, **kw).h
        hi = receptance(imp, f, dofs, dofs, **kw).h
        np.testing.assert_allclose(hc, hi, rtol=1e-6, atol=1e-6 * np.max(np.abs(hi)))
    # and the improved model at a fixed speed is the hand-interpolated constant case's
    ref = improved_system(loads_case(constant_text_at(2500.0, _chains_extra())))
    np.testing.assert_allclose(receptance(imp, f, dofs, dofs, speed_rad_s=2500 * RPM).h,
                               receptance(ref, f, dofs, dofs, speed_rad_s=2500 * RPM).h, rtol=1e-7)


def test_outside_the_table_refuses_naming_bearing_and_speed(table_system):
    with pytest.raises(CaseError, match=r"bearing 'ib'.*7000 rpm.*outside its coefficient table \(0 to 6000 rpm\)"):
        modal_analysis(table_system, 7000 * RPM)
    with pytest.raises(CaseError, match=r"bearing 'ib'.*outside"):
        unbalance_response(table_system, loads_case(table_text()).unbalances, np.array([5000.0, 6500.0]) * RPM, ["impeller"])
    with pytest.raises(RotormjError, match="depend on speed"):
        receptance(table_system, [10.0], ["ib.y"], ["ib.y"], synchronous=True, method="modal")
    hold = rotor_system(loads_case(table_text().replace("c_yy_n_s_per_m = [30000.0", 'outside_table = "hold"\nc_yy_n_s_per_m = [30000.0')))
    # 'ob' still refuses; 'ib' holds: the message names 'ob'
    with pytest.raises(CaseError, match=r"bearing 'ob'"):
        modal_analysis(hold, 7000 * RPM)


# ----------------------------------------------------------------------------- rigid rotor, closed form
def _shaft_mass(length_m=1.0, diameter_m=0.1, density=7800.0):
    return density * np.pi / 4 * diameter_m**2 * length_m


def test_critical_speed_with_speed_dependent_stiffness_closed_form():
    # Cylindrical mode of the rigid rotor: m w^2 = 2 (k0 + k1 w) at the critical speed w
    # -> w = (k1 + sqrt(k1^2 + 2 m k0)) / m.  The stiffening moves it well away from the
    # constant-k0 value sqrt(2 k0 / m), so ignoring the speed dependence would fail.
    k0, k1 = 1e5, 800.0
    m = _shaft_mass()
    w_ref = (k1 + np.sqrt(k1**2 + 2 * m * k0)) / m
    assert w_ref / np.sqrt(2 * k0 / m) > 1.2
    s = rotor_system(loads_case(rigid_rotor_text(k0=k0, k1=k1, top_rpm=12000.0)))
    roots = synchronous_roots(s, 12000 * RPM)
    # shaft flexibility: 48 EI / L^3 = 2.4e9 N/m against 2 k(w) = 3.1e5 N/m: relative shift
    # ~ (2 k / k_shaft) / 4 = 3e-5 (measured 1.7e-4 with 2 k = 2e6)
    assert np.min(np.abs(roots / w_ref - 1)) < 1e-4
    cb = campbell(s, np.linspace(0, 12000 * RPM, 25), n_modes=4)
    got = [c.speed_rad_s for c in cb.critical_speeds]
    assert np.min(np.abs(np.array(got) / w_ref - 1)) < 1e-4
    # each refined critical is a synchronous root of the constant system at its own speed
    for w in got:
        r = synchronous_roots(s.at_speed(w), 2 * w)
        assert np.min(np.abs(r / w - 1)) < 1e-9


def test_onset_of_instability_closed_form():
    # Forward cylindrical mode r = e^{lambda t}: m lambda^2 + C lambda + K - j Q = 0 with
    # K = 2 (k0 + k1 W), C = 2 c, Q = 2 q1 W.  lambda = j w is a root iff w^2 = K / m and
    # C w = Q: the onset W solves q1 W = c sqrt(2 (k0 + k1 W) / m).
    k0, k1, q1, c = 1e5, 5.0, 20.0, 100.0
    m = _shaft_mass()
    w_on = brentq(lambda W: q1 * W - c * np.sqrt(2 * (k0 + k1 * W) / m), 1.0, 2000.0)
    s = rotor_system(loads_case(rigid_rotor_text(k0=k0, k1=k1, q1=q1, c=c, top_rpm=6000.0)))
    r = stability(s, np.linspace(0, 6000 * RPM, 13), n_modes=6)
    assert not r.unstable_at_start and r.onset_whirl == "forward"
    # rigid-body approximation ~2e-5 (shaft flexibility, as above)
    np.testing.assert_allclose(r.onset_speed_rad_s, w_on, rtol=1e-4)
    np.testing.assert_allclose(r.onset_frequency_hz, np.sqrt(2 * (k0 + k1 * w_on) / m) / (2 * np.pi), rtol=1e-4)
    assert r.min_damping_ratio[0] > 0 and r.min_damping_ratio[-1] < 0
    # the Campbell diagram reports the same onset from its tracked branches
    cb = campbell(s, np.linspace(0, 6000 * RPM, 13), n_modes=4)
    np.testing.assert_allclose(cb.onset_speed_rad_s, w_on, rtol=1e-4)
    assert cb.to_dict()["onset_of_instability_rpm"] == pytest.approx(w_on / RPM, rel=1e-4)
