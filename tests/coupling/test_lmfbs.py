"""Impedance coupling against direct assembly, and its limiting cases."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotormj.analysis.frf import receptance
from rotormj.coupling.improved import full_system, improved_system
from rotormj.coupling.lmfbs import couple
from rotormj.coupling.paths import coupled_receptance, interface
from rotormj.coupling.rotor_frf import housing_labels, rotor_housing_frf
from rotormj.errors import DOFError
from rotormj.frf.core import FRF
from rotormj.rotor.assembly import rotor_system

F = np.linspace(1.0, 300.0, 240)
OUT = ["impeller.y", "impeller.z", "ob.y"]
RPM = np.pi / 30


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("rpm", [0.0, 1800.0, 3600.0])
def test_coupling_equals_full_system_pedestal(pedestal_case, rpm):
    # Issue bound 1e-8: both sides are exact; the measured difference is ~5e-11 (round-off
    # through the 4x4 interface inverse at lightly damped support resonances).
    fs = full_system(pedestal_case)
    hc = coupled_receptance(pedestal_case, F, OUT, OUT, speed_rad_s=rpm * RPM)
    hd = receptance(fs, F, OUT, OUT, speed_rad_s=rpm * RPM, method="direct")
    assert _rel(hc.h, hd.h) < 1e-8


@pytest.mark.parametrize("rpm", [0.0, 1800.0, 3600.0])
def test_three_paths_agree_on_table4_chains(table4_case, rpm):
    # With the Table 4 chains as the support the chains are exact: coupling (support FRF of
    # the chains), the improved model and the full system (= the same assembly) agree.
    imp = improved_system(table4_case)
    hc = coupled_receptance(table4_case, F, OUT, OUT, speed_rad_s=rpm * RPM)
    hi = receptance(imp, F, OUT, OUT, speed_rad_s=rpm * RPM, method="direct")
    hm = receptance(imp, F, OUT, OUT, speed_rad_s=rpm * RPM, method="modal")
    hf = receptance(full_system(table4_case), F, OUT, OUT, speed_rad_s=rpm * RPM, method="direct")
    assert _rel(hc.h, hi.h) < 1e-8
    assert _rel(hm.h, hi.h) < 1e-8
    assert _rel(hf.h, hi.h) < 1e-12


def test_transpose_form_wrong_at_speed(table4_case):
    # Eq. 24 as printed (right factor = left factor transposed) is exact only for reciprocal
    # substructures: right at rest, wrong by O(1) for the gyroscopic rotor at speed.
    hl = housing_labels(table4_case)
    from rotormj.supports.sources import support_frf

    h2 = support_frf(table4_case, F)
    dofs = OUT + hl
    for rpm, expect_ok in ((0.0, True), (3600.0, False)):
        h1 = rotor_housing_frf(table4_case, F, dofs, dofs, speed_rad_s=rpm * RPM)
        ref = receptance(improved_system(table4_case), F, OUT, OUT, speed_rad_s=rpm * RPM, method="direct").h
        t = couple(h1, h2, interface(table4_case), OUT, OUT, transpose_form=True).h
        g = couple(h1, h2, interface(table4_case), OUT, OUT).h
        assert _rel(g, ref) < 1e-8
        # At rest the transpose form differs only by round-off: the free-free rotor's FRF near
        # 1 Hz is ~1e4 times the coupled one, and its tiny asymmetry from the solve survives the
        # cancellation (measured 4.7e-7).  At speed the error is O(1) (measured 0.3).
        if expect_ok:
            assert _rel(t, ref) < 1e-5
        else:
            assert _rel(t, ref) > 1e-2


def test_synchronous_coupling(table4_case):
    hc = coupled_receptance(table4_case, F, OUT, OUT, synchronous=True)
    hi = receptance(improved_system(table4_case), F, OUT, OUT, synchronous=True, method="direct")
    assert _rel(hc.h, hi.h) < 1e-8


def test_infinitely_stiff_support_gives_grounded_rotor(reference_case, table4_case):
    # A support with zero receptance clamps the housings: the rotor on grounded bearings.
    ports = [f"{b}.{d}" for d in "yz" for b in ("ib", "ob")]
    rigid = FRF(F, np.zeros((F.size, 4, 4)), ports, ports)
    hc = coupled_receptance(table4_case, F, OUT, OUT, speed_rad_s=1800 * RPM, support=rigid)
    hd = receptance(rotor_system(reference_case), F, OUT, OUT, speed_rad_s=1800 * RPM, method="direct")
    assert _rel(hc.h, hd.h) < 1e-9


@settings(max_examples=20, deadline=None)
@given(n1=st.integers(1, 4), n2=st.integers(1, 4), seed=st.integers(0, 2**31 - 1))
def test_empty_interface_is_block_diagonal(n1, n2, seed):
    rng = np.random.default_rng(seed)
    f = np.linspace(1, 10, 5)
    a = FRF(f, rng.normal(size=(5, n1, n1)) + 1j * rng.normal(size=(5, n1, n1)), [f"a{i}" for i in range(n1)], [f"a{i}" for i in range(n1)])
    b = FRF(f, rng.normal(size=(5, n2, n2)) + 1j * rng.normal(size=(5, n2, n2)), [f"b{i}" for i in range(n2)], [f"b{i}" for i in range(n2)])
    labels = list(a.outputs) + list(b.outputs)
    h = couple(a, b, {}, labels, labels).h
    np.testing.assert_array_equal(h[:, :n1, :n1], a.h)
    np.testing.assert_array_equal(h[:, n1:, n1:], b.h)
    assert not np.any(h[:, :n1, n1:]) and not np.any(h[:, n1:, :n1])


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), nc=st.integers(1, 3))
def test_coupling_random_spring_mass_systems(seed, nc):
    # Two random damped mass-spring systems joined at nc DOFs: LM-FBS equals assembling them.
    rng = np.random.default_rng(seed)
    f = np.linspace(0.5, 5.0, 7)
    w = 2 * np.pi * f

    def sys(n):
        A = rng.normal(size=(n, n))
        K = A @ A.T + n * np.eye(n)
        M = np.diag(rng.uniform(0.5, 2, n))
        C = 0.05 * K
        return M, C, K

    n1, n2 = nc + 2, nc + 1
    (M1, C1, K1), (M2, C2, K2) = sys(n1), sys(n2)
    # assembled: the last nc DOFs of 1 are the first nc of 2
    n = n1 + n2 - nc
    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for big, a, b in ((M, M1, M2), (C, C1, C2), (K, K1, K2)):
        big[:n1, :n1] += a
        big[n1 - nc:, n1 - nc:] += b
    H = np.linalg.inv(K[None] - w[:, None, None] ** 2 * M[None] + 1j * w[:, None, None] * C[None])

    def frf(Mx, Cx, Kx, labels):
        h = np.linalg.inv(Kx[None] - w[:, None, None] ** 2 * Mx[None] + 1j * w[:, None, None] * Cx[None])
        return FRF(f, h, labels, labels)

    l1 = [f"r{i}" for i in range(n1 - nc)] + [f"c{i}" for i in range(nc)]
    l2 = [f"s{i}" for i in range(nc)] + [f"q{i}" for i in range(n2 - nc)]
    out = l1 + l2[nc:]
    hc = couple(frf(M1, C1, K1, l1), frf(M2, C2, K2, l2), {f"c{i}": f"s{i}" for i in range(nc)}, out, out).h
    np.testing.assert_allclose(hc, H, rtol=1e-9, atol=1e-12 * np.abs(H).max())


def test_errors_name_the_dof(table4_case):
    a = FRF(F[:3], np.ones((3, 1, 1)), ["x"], ["x"])
    with pytest.raises(DOFError, match="'nope' is in neither"):
        couple(a, a, {}, ["nope"], ["x"])
    with pytest.raises(DOFError, match=r"h1 rows \(interface\): DOF 'c' missing"):
        couple(a, FRF(F[:3], np.ones((3, 1, 1)), ["s"], ["s"]), {"c": "s"}, ["x"], ["x"])
