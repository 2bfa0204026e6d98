"""Timoshenko element against closed-form beam results."""

import numpy as np
import pytest
import scipy.linalg as sl
from hypothesis import given, settings
from hypothesis import strategies as st

from rotormj.rotor.elements import disk_matrices, shaft_element, shear_coefficient


def _uniform_beam(n_el, L, d, rho, E, G, nu, shear, rotary):
    n = 4 * (n_el + 1)
    M, Gy, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_el):
        me, ge, ke = shaft_element(L / n_el, d, 0.0, rho, E, G, nu, shear=shear, rotary_inertia=rotary)
        idx = np.arange(4 * e, 4 * e + 8)
        M[np.ix_(idx, idx)] += me
        Gy[np.ix_(idx, idx)] += ge
        K[np.ix_(idx, idx)] += ke
    return M, Gy, K


def _simply_supported(M, K):
    n = M.shape[0]
    fixed = [0, 1, n - 4, n - 3]  # y, z at both ends
    free = np.setdiff1d(np.arange(n), fixed)
    w2 = sl.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)
    return np.sqrt(w2) / (2 * np.pi)


def test_simply_supported_euler_bernoulli_first_four():
    # Reference: omega_n = (n pi / L)^2 sqrt(EI / rho A) (Euler-Bernoulli, simply supported).
    L, d, rho, E = 1.0, 0.05, 7800.0, 2.1e11
    A, I = np.pi * d**2 / 4, np.pi * d**4 / 64
    M, _, K = _uniform_beam(20, L, d, rho, E, E / 2.6, 0.3, shear=False, rotary=False)
    f = _simply_supported(M, K)[::2][:4]  # y and z planes are identical: every value twice
    ref = (np.arange(1, 5) * np.pi / L) ** 2 * np.sqrt(E * I / (rho * A)) / (2 * np.pi)
    # The issue asks 0.1 %; 20 cubic elements are far inside that (4th mode error ~ 1e-5).
    np.testing.assert_allclose(f, ref, rtol=1e-3)


@pytest.mark.parametrize("nu", [0.3, 0.0])
def test_short_thick_timoshenko_beam_frequency_equation(nu):
    # Simply supported Timoshenko beam, mode n with a = n pi / L, w = sin(a x), psi = cos(a x):
    #   rho^2 I / (kappa G) w^4 - (rho A + rho I a^2 + E I rho a^2 / (kappa G)) w^2 + E I a^4 = 0
    # (Timoshenko 1921; e.g. Han, Benaroya, Wei, J. Sound Vib. 225 (1999) 935, eq. for SS ends).
    L, d, rho, E = 0.4, 0.1, 7800.0, 2.1e11  # L/d = 4: shear matters (~10 % on mode 1)
    G = E / (2 * (1 + nu))
    A, I = np.pi * d**2 / 4, np.pi * d**4 / 64
    kappa = shear_coefficient(nu)
    # With shear the element's Phi = 12 EI / (kappa G A l^2) grows as l shrinks and the
    # interpolation tends to linear, so frequencies converge as h^2 (measured: errors 7.8,
    # 1.9, 0.48 Hz on mode 3 for 40, 80, 160 elements).  Richardson extrapolation of 80 and
    # 160 elements removes the h^2 term.
    fs = []
    for n_el in (80, 160):
        M, _, K = _uniform_beam(n_el, L, d, rho, E, G, nu, shear=True, rotary=True)
        fs.append(_simply_supported(M, K)[::2][:3])
    f160 = fs[1]
    f = (4 * fs[1] - fs[0]) / 3
    ref = []
    for n in (1, 2, 3):
        a = n * np.pi / L
        c2 = rho**2 * I / (kappa * G)
        c1 = -(rho * A + rho * I * a**2 + E * I * rho * a**2 / (kappa * G))
        c0 = E * I * a**4
        ref.append(np.sqrt(np.min(np.roots([c2, c1, c0]).real)) / (2 * np.pi))
    # 160 elements alone: error < 1e-4 (6e-5 measured on mode 3); extrapolated: < 1e-5.
    np.testing.assert_allclose(f160, ref, rtol=1e-4)
    np.testing.assert_allclose(f, ref, rtol=1e-5)
    assert np.all(f160 >= np.array(ref) * (1 - 1e-12))  # Rayleigh-Ritz: FE frequencies are upper bounds
    eb = (np.arange(1, 4) * np.pi / L) ** 2 * np.sqrt(E * I / (rho * A)) / (2 * np.pi)
    assert np.all(f < 0.95 * eb)  # shear and rotary inertia lower the frequencies markedly


def test_cowper_shear_coefficient():
    # Cowper (1966): solid circle 6(1+nu)/(7+6nu) = 0.8864 at nu = 0.3; thin tube -> 2(1+nu)/(4+3nu).
    assert shear_coefficient(0.3) == pytest.approx(6 * 1.3 / 8.8)
    assert shear_coefficient(0.3, 0.999, 1.0) == pytest.approx(2 * 1.3 / (4 + 0.9), rel=1e-3)


@settings(max_examples=30, deadline=None)
@given(L=st.floats(0.01, 2.0), d=st.floats(0.01, 0.5), frac=st.floats(0.0, 0.9), shear=st.booleans())
def test_element_symmetry_and_skew(L, d, frac, shear):
    M, G, K = shaft_element(L, d, frac * d, 7800.0, 2e11, 8e10, 0.25, shear=shear)
    np.testing.assert_allclose(M, M.T, atol=1e-14 * np.abs(M).max())
    np.testing.assert_allclose(K, K.T, atol=1e-14 * np.abs(K).max())
    np.testing.assert_allclose(G, -G.T, atol=1e-14 * np.abs(G).max())
    assert np.all(np.linalg.eigvalsh(M) > 0)
    # K has exactly 4 rigid-body modes (2 translations, 2 rotations) per element
    ev = np.linalg.eigvalsh(K)
    assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 4


def test_element_mass_and_polar_inertia_totals():
    # Translational mass of the element = rho A L; gyroscopic coupling of the whole element
    # for a rigid tilt equals the polar inertia rho * 2I * L (sum of the tilt-tilt G block).
    L, d, rho = 0.3, 0.08, 7860.0
    A, I = np.pi * d**2 / 4, np.pi * d**4 / 64
    M, G, _ = shaft_element(L, d, 0.0, rho, 2e11, 8e10, 0.3)
    ty = np.zeros(8)
    ty[[0, 4]] = 1.0
    assert ty @ M @ ty == pytest.approx(rho * A * L)
    # rigid tilt about z (rz = 1 everywhere, y = x - L/2)
    rz = np.array([-L / 2, 0, 0, 1, L / 2, 0, 0, 1])
    ry = np.array([0, L / 2, 1, 0, 0, -L / 2, 1, 0])  # ry = -dz/dx: z = -(x - L/2)
    assert ry @ G @ rz == pytest.approx(2 * rho * I * L, rel=1e-12)
    Id = rho * I * L + rho * A * L**3 / 12
    assert rz @ M @ rz == pytest.approx(Id, rel=1e-12)


def test_disk_gyroscopic_sign():
    # Id ry'' + Ip Omega rz' = My: the ry row carries +Ip on rz.
    M, G = disk_matrices(10.0, 0.2, 0.1)
    assert G[2, 3] == 0.2 and G[3, 2] == -0.2
    np.testing.assert_allclose(np.diag(M), [10, 10, 0.1, 0.1])
