"""Assembled rotor: the reference pump, gyroscopic splitting, mesh convergence, invariants."""

import numpy as np
import pytest
import scipy.linalg as sl
from hypothesis import given, settings
from hypothesis import strategies as st

from rotormj.analysis.modal import modal_analysis
from rotormj.case.loader import loads_case
from rotormj.rotor.assembly import rotor_system
from rotormj.rotor.mesh import DEFAULT_ELEMENTS_PER_SHAFT, mesh_case
from tests.conftest import centre_disk_case, uniform_case_text


def test_reference_pump_first_natural_frequency(reference_case):
    # Seed paper section 4.1: 99.2 Hz at rest on the bearings with grounded outer ends.
    # The shaft geometry was tuned (README) to this value; the issue bound is 0.1 %.
    r = modal_analysis(rotor_system(reference_case), 0.0, n_modes=2)
    assert r.frequency_hz[0] == pytest.approx(99.2, rel=1e-3)


def test_default_mesh_converged(reference_case):
    # Issue: default mesh fine enough for < 0.1 % error in the first 4 modes (each of the
    # y/z pairs once); the reference is a mesh 8x finer.
    def first4(n):
        s = rotor_system(reference_case, elements_per_shaft=n)
        return np.sqrt(sl.eigh(s.K, s.M, eigvals_only=True)[:8:2]) / (2 * np.pi)

    np.testing.assert_allclose(first4(DEFAULT_ELEMENTS_PER_SHAFT), first4(8 * DEFAULT_ELEMENTS_PER_SHAFT), rtol=1e-3)


def test_mesher_places_nodes_at_named_positions(reference_case):
    m = mesh_case(reference_case)
    for name, x in reference_case.named_positions().items():
        assert m.node_x_m[m.station_node[name]] == pytest.approx(x, abs=1e-12)
    for s in reference_case.shaft:
        assert np.min(np.abs(m.node_x_m - s.end_m)) < 1e-12


def test_disk_on_massless_shaft_gyroscopic_splitting():
    # Closed form: a disk at mid-span of a simply supported massless shaft on bearings of
    # stiffness k.  Tilt and translation decouple by symmetry.  Tilt stiffness:
    #   1/k_t = L / (12 EI) + 2 / (L^2 k)  (bending + bearing reactions M/L),
    # forward / backward whirl: Id w^2 -/+ Ip Omega w - k_t = 0 ->
    #   w = (+/- Ip Omega + sqrt((Ip Omega)^2 + 4 Id k_t)) / (2 Id).
    # Translation: 1/k_y = L^3 / (48 EI) + 1 / (2 k), w = sqrt(k_y / m), unaffected by spin.
    L, d, E, k = 0.8, 0.04, 2.0e11, 5.0e7
    m, ip, idd = 20.0, 0.40, 0.22
    case, kt, ky = centre_disk_case(L, d, E, k, m, ip, idd)
    s = rotor_system(case, shear=False)
    for omega in (0.0, 300.0, 1000.0):
        r = modal_analysis(s, omega, n_modes=4)  # the 4 lowest; the end nodes' tiny masses give far higher ones
        fwd = (ip * omega + np.sqrt((ip * omega) ** 2 + 4 * idd * kt)) / (2 * idd)
        bwd = (-ip * omega + np.sqrt((ip * omega) ** 2 + 4 * idd * kt)) / (2 * idd)
        got = np.sort(2 * np.pi * r.frequency_hz)
        # "massless" shaft: density 1 kg/m^3 on two elements, shaft mass 1e-3 kg = 5e-5 of the
        # disk's, which shifts the frequencies by ~1e-5; bound 1e-4.  (A lighter shaft makes M
        # too ill-conditioned for a meaningful eigenvalue.)
        np.testing.assert_allclose(got, np.sort([np.sqrt(ky / m)] * 2 + [fwd, bwd]), rtol=1e-4)
        if omega > 0:
            i_f = int(np.argmin(np.abs(2 * np.pi * r.frequency_hz - fwd)))
            i_b = int(np.argmin(np.abs(2 * np.pi * r.frequency_hz - bwd)))
            assert r.whirl[i_f] == "forward" and r.whirl[i_b] == "backward"


@settings(max_examples=15, deadline=None)
@given(n_sec=st.integers(1, 4), seed=st.integers(0, 10_000))
def test_matrices_symmetric_random_shafts(n_sec, seed):
    rng = np.random.default_rng(seed)
    text = "[case]\nname='r'\n[materials.s]\ndensity_kg_m3=7800.0\nyoungs_modulus_pa=2e11\npoisson_ratio=0.3\n"
    x = 0.0
    for _ in range(n_sec):
        length, od = rng.uniform(0.05, 0.5), rng.uniform(0.02, 0.2)
        text += f"[[shaft]]\nlength_m={length!r}\nouter_diameter_m={od!r}\ninner_diameter_m={od * rng.uniform(0, 0.8)!r}\nmaterial='s'\n"
        x += length
    text += f"[[bearing]]\nname='a'\nposition_m={0.1 * x!r}\nk_yy_n_per_m=1e8\nk_zz_n_per_m=2e8\n"
    text += f"[[bearing]]\nname='b'\nposition_m={0.9 * x!r}\nk_yy_n_per_m=3e8\nk_zz_n_per_m=1e8\n"
    text += f"[[disk]]\nname='d'\nposition_m={0.5 * x!r}\nmass_kg=10.0\npolar_inertia_kg_m2=0.2\ndiametral_inertia_kg_m2=0.1\n"
    s = rotor_system(loads_case(text))
    np.testing.assert_allclose(s.M, s.M.T, atol=1e-13 * np.abs(s.M).max())
    np.testing.assert_allclose(s.K, s.K.T, atol=1e-13 * np.abs(s.K).max())
    np.testing.assert_allclose(s.G, -s.G.T, atol=1e-13 * np.abs(s.G).max())
    assert np.all(np.linalg.eigvalsh(s.M) > 0)
    assert np.all(np.linalg.eigvalsh(s.K) > 0)  # grounded by the bearings


def test_free_free_rotor_has_four_rigid_modes(reference_case):
    s = rotor_system(reference_case, bearings=False)
    w2 = sl.eigh(s.K, s.M, eigvals_only=True)
    assert np.sum(np.abs(w2) < 1e-6 * w2.max()) == 4


def test_disk_on_massless_timoshenko_shaft_shear_compliance():
    # Same disk with shear deformation.  A centre load F adds F L / (4 kappa G A) (uniform
    # shear force F/2); a centre moment M gives a uniform shear force M/L whose shear strain
    # must be balanced by a uniform section rotation, adding M / (L kappa G A) to the tilt.
    from rotormj.rotor.elements import shear_coefficient

    L, d, E, nu, k = 0.3, 0.06, 2.0e11, 0.3, 5.0e8  # short shaft: shear is ~2 % of bending
    m, ip, idd = 20.0, 0.10, 0.22
    case = loads_case(uniform_case_text(L, d, density=1.0, e=E, nu=nu, elements=2,
                                        bearings=[("a", 0.0, k), ("b", L, k)], disks=[("disk", L / 2, m, ip, idd)]))
    EI, A = E * np.pi * d**4 / 64, np.pi * d**2 / 4
    kGA = shear_coefficient(nu) * E / (2 * (1 + nu)) * A
    kt = 1 / (L / (12 * EI) + 1 / (L * kGA) + 2 / (L**2 * k))
    ky = 1 / (L**3 / (48 * EI) + L / (4 * kGA) + 1 / (2 * k))
    r = modal_analysis(rotor_system(case), 0.0, n_modes=4)
    # shaft mass ratio ~1e-4 as above: bound 1e-4
    np.testing.assert_allclose(np.sort(2 * np.pi * r.frequency_hz), np.sort([np.sqrt(ky / m)] * 2 + [np.sqrt(kt / idd)] * 2),
                               rtol=1e-4)


def test_section_element_count_with_named_positions():
    # elements = 4 over 1 m puts grid nodes at 0.25 m steps; a disk 1e-9 m off the middle one
    # replaces it (no sliver element) and a station at 0.6 m adds a node.
    from rotormj.rotor.mesh import mesh_case

    text = uniform_case_text(1.0, 0.05, elements=4, disks=[("d", 0.5 + 1e-9, 1.0, 0.0, 0.0)],
                             extra="[[station]]\nname = 's'\nposition_m = 0.6\n")
    m = mesh_case(loads_case(text))
    np.testing.assert_allclose(m.node_x_m, [0.0, 0.25, 0.5 + 1e-9, 0.6, 0.75, 1.0], atol=1e-15)
    assert np.min(np.diff(m.node_x_m)) > 0.05
