"""Line selection for fits of long FRFs: every resonance kept at full resolution."""

import time

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rotormj.frf.decimate import MAX_FIT_LINES, fit_lines
from rotormj.supports.chains import Chain, chain_matrices, chain_receptance, fit_chain


def chain_freqs_hz(ch):
    """Undamped natural frequencies of the chain (generalised eigenproblem, independent of the fit)."""
    from scipy.linalg import eigh

    M, _, K = chain_matrices(ch)
    return np.sqrt(eigh(K, M, eigvals_only=True)) / (2 * np.pi)


@settings(max_examples=15, deadline=None)
@given(n=st.integers(10, 300_000), f0=st.floats(5, 500), zeta=st.floats(1e-4, 0.05), seed=st.integers(0, 99))
def test_selection_bounds_and_peaks(n, f0, zeta, seed):
    f = np.linspace(1.0, 1000.0, n)
    h = 1 / (1 - (f / f0) ** 2 + 2j * zeta * f / f0)
    h *= 1 + 0.01 * np.random.default_rng(seed).normal(size=n)
    idx = fit_lines(f, h)
    assert np.all(np.diff(idx) > 0) and idx[0] == 0 and idx[-1] == n - 1
    assert min(n, MAX_FIT_LINES) <= idx.size <= max(n if n <= MAX_FIT_LINES else 0, int(1.3 * MAX_FIT_LINES))
    if n > MAX_FIT_LINES and 1.0 < f0 < 1000.0 and zeta < 0.02:
        # the resonance's maximum line is kept, and its half-power band is resolved
        i = int(np.argmax(np.abs(h)))
        assert i in set(idx.tolist())
        band = np.abs(h[idx]) > np.abs(h[i]) / np.sqrt(2)
        assert band.sum() >= min(3, int((np.abs(h) > np.abs(h[i]) / np.sqrt(2)).sum()))


def test_fit_of_200k_lines_recovers_the_chain():
    """A 3-mass chain measured on 200,001 lines with 0.5 % noise: the decimated fit finds its
    natural frequencies (reference: the chain's eigenvalues) within 0.1 % (noise 0.5 % over
    ~30 lines per half-power band)."""
    ch = Chain(np.array([40.0, 300.0, 900.0]), np.array([6e8, 6e8, 2e9]), 2e-5 * np.array([6e8, 6e8, 2e9]))
    f = np.linspace(0.5, 800.0, 200_001)
    h = chain_receptance(ch, f)
    rng = np.random.default_rng(1)
    h = h * (1 + 0.005 * (rng.normal(size=f.size) + 1j * rng.normal(size=f.size)))
    idx = fit_lines(f, h)
    assert idx.size < 1.3 * MAX_FIT_LINES
    r = fit_chain((f[idx], h[idx]), drop_unrealizable=True)
    ref = chain_freqs_hz(ch)
    got = np.sort(r.poles.natural_freq_hz)
    inband = ref[ref < 800]
    np.testing.assert_allclose(got[: inband.size], inband, rtol=1e-3)
