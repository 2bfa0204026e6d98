"""Tests of rotormj.supports.chains: the forward chain model and exact synthesis.

Reference values: Table 4 of the seed paper in SI units (/work/shared/reference/README.md,
masses read as tonnes and stiffness as N/mm). Tolerances are stated where they are used.
"""

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rotormj.errors import FitError
from rotormj.frf.core import FRF
from rotormj.supports.chains import (
    Chain, ChainError, chain_antiresonances_hz, chain_frf, chain_matrices, chain_modes,
    chain_natural_frequencies_hz, chain_receptance, synthesize_chain,
)

# Table 4 (P), SI (README.md of the reference data).
TABLE4_Y = Chain([36, 311, 793, 868, 3650, 16760],
                 [6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10])
TABLE4_Z = Chain([125, 1067, 4834, 19060, 205500, 6264000],
                 [1.40e9, 7.21e9, 1.79e10, 7.98e10, 9.90e11, 1.55e13])
# Natural frequencies printed (rounded to 0.1 Hz) in README.md.
TABLE4_Y_HZ = [101.7, 212.4, 245.8, 334.0, 400.3, 704.3]
TABLE4_Z_HZ = [212.3, 245.5, 333.9, 400.8, 459.8, 599.3]


def graded_chain(n, rng):
    """Light and stiff at the driving point: masses rise, springs fall, 3 decades each.

    findings.md: such chains (like real supports) show every mode at the driving point;
    measured smallest relative residue r_j m_1 ~ 1e-4 at n = 40, so float64 eigh is exact
    enough (residues to ~5e-12 relative).
    """
    m = np.sort(10 ** rng.uniform(0, 3, n))          # 1 .. 1000 kg
    k = np.sort(10 ** rng.uniform(6, 9, n))[::-1]    # 1e9 .. 1e6 N/m
    return Chain(m, k)


def mp_modes(chain, dps):
    """Natural frequencies (Hz) and residues (1/kg) in extended precision (mpmath)."""
    with mp.workdps(dps):
        m = [mp.mpf(float(x)) for x in chain.mass_kg]
        k = [mp.mpf(float(x)) for x in chain.stiffness_n_per_m]
        n = len(m)
        A = mp.zeros(n, n)
        for i in range(n):
            A[i, i] = (k[i] + (k[i - 1] if i else 0)) / m[i]
            if i < n - 1:
                A[i, i + 1] = A[i + 1, i] = -k[i] / mp.sqrt(m[i] * m[i + 1])
        E, Q = mp.eigsy(A)
        f = np.array([float(mp.sqrt(E[j]) / (2 * mp.pi)) for j in range(n)])
        r = np.array([float(Q[0, j] ** 2 / m[0]) for j in range(n)])
    o = np.argsort(f)
    return f[o], r[o]


def rel_err(a, b):
    return np.max(np.abs(np.asarray(a) / np.asarray(b) - 1))


# ------------------------------------------------------------------------------ validation
def test_chain_validation_names_index():
    with pytest.raises(ChainError, match=r"mass_kg\[3\]: must be > 0, got -2"):
        Chain([1, 2, 3, -2], [1, 1, 1, 1])
    with pytest.raises(ChainError, match=r"stiffness_n_per_m\[1\]: must be > 0, got 0"):
        Chain([1, 2], [1, 0])
    with pytest.raises(ChainError, match=r"stiffness_n_per_m\[0\]: must be finite"):
        Chain([1, 2], [np.inf, 1])
    with pytest.raises(ChainError, match=r"damping_n_s_per_m\[1\]: must be >= 0"):
        Chain([1, 2], [1, 1], [0, -1])
    with pytest.raises(ChainError, match="expected 2 values"):
        Chain([1, 2], [1, 1, 1])


def test_chain_arrays_read_only_and_frozen():
    c = Chain([1.0, 2.0], [3.0, 4.0])
    assert c.damping_n_s_per_m.tolist() == [0.0, 0.0]
    with pytest.raises(ValueError):
        c.mass_kg[0] = 5.0
    with pytest.raises(AttributeError):
        c.mass_kg = np.ones(2)


# --------------------------------------------------------------------------- forward model
def test_chain_matrices_eq25():
    c = Chain([1.0, 2.0, 3.0], [10.0, 20.0, 30.0], [0.1, 0.2, 0.3])
    M, C, K = chain_matrices(c)
    np.testing.assert_array_equal(M, np.diag([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(K, [[10, -10, 0], [-10, 30, -20], [0, -20, 50]])
    np.testing.assert_allclose(C, [[0.1, -0.1, 0], [-0.1, 0.3, -0.2], [0, -0.2, 0.5]], rtol=1e-15)


@pytest.mark.parametrize("chain, ref_hz", [(TABLE4_Y, TABLE4_Y_HZ), (TABLE4_Z, TABLE4_Z_HZ)])
def test_table4_natural_frequencies(chain, ref_hz):
    # The reference values are printed to 0.1 Hz: half a unit of the last digit.
    np.testing.assert_allclose(chain_natural_frequencies_hz(chain), ref_hz, atol=0.05)


def test_receptance_matches_modal_sum_and_frf_shape():
    f = np.linspace(1.0, 800.0, 997)
    fn, r = chain_modes(TABLE4_Y)
    w, wn = 2 * np.pi * f, 2 * np.pi * fn
    modal = np.sum(r[None] / (wn[None] ** 2 - w[:, None] ** 2), axis=1)
    h = chain_receptance(TABLE4_Y, f)
    # Two float64 evaluations of the same rational function; lines sit >= 0.1 Hz from
    # poles, where the condition number is < 1e5: 1e-9 relative is ample.
    np.testing.assert_allclose(h.real, modal, rtol=1e-9)
    np.testing.assert_allclose(h.imag, 0.0, atol=1e-25)
    frf = chain_frf(TABLE4_Y, f, label="ib.z")
    assert isinstance(frf, FRF) and frf.h.shape == (f.size, 1, 1) and frf.outputs == ("ib.z",)
    # Static compliance: the springs in series.
    np.testing.assert_allclose(chain_receptance(TABLE4_Y, [0.0]).real,
                               np.sum(1 / TABLE4_Y.stiffness_n_per_m), rtol=1e-12)


def test_antiresonances_are_zeros():
    za = chain_antiresonances_hz(TABLE4_Y)
    h = chain_receptance(TABLE4_Y, za)
    scale = np.abs(chain_receptance(TABLE4_Y, za * 1.01))
    # Zeros of H11: relative to the level 1 % away, below 1e-6 (float64 eigenvalues).
    assert np.all(np.abs(h) / scale < 1e-6)


def test_damped_receptance_single_dof():
    m, k, c = 2.0, 8.0e4, 12.0
    f = np.array([0.0, 10.0, 31.83, 100.0])
    w = 2 * np.pi * f
    np.testing.assert_allclose(chain_receptance(Chain([m], [k], [c]), f),
                               1 / (k + 1j * w * c - w**2 * m), rtol=1e-13)


# ------------------------------------------------------------------------------- synthesis
@pytest.mark.parametrize("chain", [TABLE4_Y, TABLE4_Z], ids=["y", "z"])
def test_synthesis_table4_round_trip(chain):
    f, r = chain_modes(chain)
    s = synthesize_chain(f, r)
    # Brief: 1e-9 relative; measured ~4e-15 (all residues >= 3e-5 1/kg, well resolved).
    np.testing.assert_allclose(s.mass_kg, chain.mass_kg, rtol=1e-9)
    np.testing.assert_allclose(s.stiffness_n_per_m, chain.stiffness_n_per_m, rtol=1e-9)


@pytest.mark.parametrize("n", [5, 10, 20, 40])
def test_synthesis_graded_random_chains(n):
    rng = np.random.default_rng(1000 + n)
    worst = 0.0
    for _ in range(5):
        c = graded_chain(n, rng)
        f, r = chain_modes(c)
        s = synthesize_chain(f, r)
        worst = max(worst, rel_err(s.mass_kg, c.mass_kg), rel_err(s.stiffness_n_per_m, c.stiffness_n_per_m))
    # Brief: 1e-8 relative. Measured worst 2e-11 at n = 40 (float64 residues, Lanczos).
    assert worst < 1e-8, worst


@pytest.mark.parametrize("n", [20, 30])
def test_synthesis_needs_extended_precision_residues(n):
    """Chains heavy AND stiff away from the driving point have residues r_j m_1 down to 1e-28.

    float64 eigh loses them (1e-4 relative error at n = 40); residues computed with mpmath
    restore the round trip. (findings.md: test on extended-precision residues.)
    """
    rng = np.random.default_rng(7 + n)
    m = np.sort(10 ** rng.uniform(0, 3, n))
    k = np.sort(10 ** rng.uniform(6, 9, n))
    c = Chain(m, k)
    f, r = mp_modes(c, dps=30 + 2 * n)
    assert np.min(r) * m[0] < 1e-12  # a genuinely hard case: far below float64 eigh accuracy
    s = synthesize_chain(f, r)
    # Measured 1e-14..3e-14; the brief's 1e-8.
    np.testing.assert_allclose(s.mass_kg, m, rtol=1e-8)
    np.testing.assert_allclose(s.stiffness_n_per_m, k, rtol=1e-8)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 8), seed=st.integers(0, 2**32 - 1))
def test_synthesis_round_trip_property(n, seed):
    c = graded_chain(n, np.random.default_rng(seed))
    f, r = chain_modes(c)
    s = synthesize_chain(f, r)
    # Graded chains up to n = 8: measured < 1e-12; allow 1e-9.
    np.testing.assert_allclose(s.mass_kg, c.mass_kg, rtol=1e-9)
    np.testing.assert_allclose(s.stiffness_n_per_m, c.stiffness_n_per_m, rtol=1e-9)
    # The synthesised chain reproduces the modal data.
    f2, r2 = chain_modes(s)
    np.testing.assert_allclose(f2, f, rtol=1e-9)


def test_synthesis_rejects_unrealizable():
    with pytest.raises(FitError, match=r"mode 2 at 20 Hz has residue -0\.001"):
        synthesize_chain([10.0, 20.0, 30.0], [1e-3, -1e-3, 1e-3])
    with pytest.raises(FitError, match="share the frequency"):
        synthesize_chain([10.0, 10.0], [1e-3, 1e-3])
    with pytest.raises(FitError, match="mode 1 natural frequency"):
        synthesize_chain([0.0, 10.0], [1e-3, 1e-3])


def test_more_dofs_than_modes_says_so():
    """Issue 16, item 9: --dof 3 on a one-mode FRF used to say only "residue lost in noise";
    the message says how many DOFs were asked for and how many resonances the data show."""
    from rotormj.errors import FitError
    from rotormj.supports.chains import Chain, chain_receptance, fit_chain

    f = np.linspace(0.5, 300.0, 600)
    h = chain_receptance(Chain([100.0], [1.6e7], [50.0]), f)   # one mode at 63.7 Hz
    with pytest.raises(FitError, match=r"n_dof = 3 asks for 2 in-band modes .* data show 1 resonance \(63\.\d Hz\); "
                                       r"use n_dof <= 2"):
        fit_chain((f, h), n_dof=3)


def test_band_limited_data_keep_the_content_below_the_first_line():
    """Issue 13: data starting above 0 Hz (a mode below the first line). The modes below the
    band act on it as -T1 / w^2 - T2 / w^4 (a residual inertance and its slope); one low chain
    DOF carries them, as one high DOF carries the modes above. Reference: the chain's own FRF
    (modal damping, direct solve), lines from 2.5 x its first mode."""
    import rotormj.supports.chains as chains_mod
    from rotormj.supports.chains import fit_chain, modal_damping_matrix, receptance_from_matrices

    ch = Chain([20.0, 150.0, 900.0], [5e8, 2e8, 2e7])
    fn, _ = chain_modes(ch)                              # 21.7, 187.9, 849.6 Hz
    f = np.linspace(2.5 * fn[0], 1.2 * fn[-1], 1500)
    M, _, K = chain_matrices(ch)
    h = receptance_from_matrices(M, modal_damping_matrix(ch, 0.02), K, f)
    res = fit_chain((f, h), drop_unrealizable=True)
    assert res.low_dof and res.chain.n_dof == 3
    # the band's FRF (measured 0.66 dB away from anti-resonances; the 21.7 Hz mode is seen only
    # through its skirt, so the pole fit is not exact) and the masses the band determines
    # (measured 0.01 %, 0.13 %)
    assert res.fit_error_db["max"] < 1.0
    np.testing.assert_allclose(res.chain.mass_kg[:2], ch.mass_kg[:2], rtol=1e-2)
    # without the low DOF (the previous path) the chain misses the band's low end by > 10 dB
    # (measured 23 dB)
    old = chains_mod.LOW_BAND
    try:
        chains_mod.LOW_BAND = False
        prev = fit_chain((f, h), drop_unrealizable=True)
    finally:
        chains_mod.LOW_BAND = old
    e = 20 * np.log10(np.abs(chain_receptance(prev.chain, f) / h))
    assert np.max(np.abs(e)) > 10.0
