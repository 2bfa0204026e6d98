"""Tests of pole-residue identification and of fit_chain on Table 4 data (README.md, SI)."""

import numpy as np
import pytest

from rotormj.errors import FitError
from rotormj.supports.chains import (
    Chain, chain_frf, chain_matrices, chain_modes, fit_chain, modal_damping_matrix,
    receptance_from_matrices,
)
from rotormj.supports.polefit import fit_poles_residues
from tests.supports.test_chains import TABLE4_Y, TABLE4_Z

F = np.linspace(0.4, 800.0, 2000)  # brief: 2000 lines to 800 Hz


def modal_frf(chain, zeta, f=F):
    """Receptance of the chain with exact modal damping C = M Phi diag(2 zeta w) Phi^T M."""
    M, _, K = chain_matrices(chain)
    return receptance_from_matrices(M, modal_damping_matrix(chain, zeta), K, f)


def noisy(h, level=0.01, seed=0):
    """Proportional complex noise, RMS |dh|/|h| = level."""
    rng = np.random.default_rng(seed)
    return h * (1 + level * (rng.standard_normal(h.size) + 1j * rng.standard_normal(h.size)) / np.sqrt(2))


@pytest.mark.parametrize("chain", [TABLE4_Y, TABLE4_Z], ids=["y", "z"])
@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_noise_free_returns_table4(chain, zeta):
    h = modal_frf(chain, zeta)
    res = fit_chain((F, h))
    # Noise-free: the model is exact; measured <= 3e-13 (undamped), 1e-14 (damped).
    np.testing.assert_allclose(res.chain.mass_kg, chain.mass_kg, rtol=1e-8)
    np.testing.assert_allclose(res.chain.stiffness_n_per_m, chain.stiffness_n_per_m, rtol=1e-8)
    np.testing.assert_allclose(res.poles.damping_ratio, zeta, atol=1e-8)
    # With modal damping the regenerated FRF is the data. Undamped, lines sit as close as
    # 0.05 Hz to a pole, where a 1e-13 relative frequency error is amplified ~1e8 times:
    # measured 9e-6, allow 1e-4; damped the amplification is bounded by 1/(2 zeta).
    np.testing.assert_allclose(res.frf_modal.h[:, 0, 0], h, rtol=1e-4 if zeta == 0 else 1e-7)


@pytest.mark.parametrize("chain", [TABLE4_Y, TABLE4_Z], ids=["y", "z"])
def test_noisy_damped_returns_table4(chain):
    h0 = modal_frf(chain, 0.02)
    res = fit_chain((F, noisy(h0)), drop_unrealizable=False)
    # Brief: within 0.5 % of Table 4 (measured y 0.24 %, z 0.08 %), all 6 modes, including
    # y mode 4 (334.0 Hz, residue 3.2e-5 1/kg), found at 287 standard errors.
    assert res.chain.n_dof == 6
    np.testing.assert_allclose(res.chain.mass_kg, chain.mass_kg, rtol=5e-3)
    np.testing.assert_allclose(res.chain.stiffness_n_per_m, chain.stiffness_n_per_m, rtol=5e-3)
    hm = res.frf_modal.h[:, 0, 0]
    # Brief: fitted FRF within 1 % relative L2 of the noise-free FRF.
    assert np.linalg.norm(hm - h0) / np.linalg.norm(h0) < 0.01
    np.testing.assert_allclose(res.poles.noise_level, 0.01, rtol=0.1)  # noise estimate


def test_negative_residue_raises_or_drops():
    fn, r = chain_modes(TABLE4_Z)
    r = r.copy()
    r[2] = -r[2]  # an anti-phase mode at 333.9 Hz
    w, wn = 2 * np.pi * F, 2 * np.pi * fn
    h = np.sum(r / (wn**2 - w[:, None] ** 2 + 2j * 0.02 * wn * w[:, None]), axis=1)
    with pytest.raises(FitError, match=r"mode 3 at 333\.\d+ Hz .*negative residue"):
        fit_chain((F, h))
    res = fit_chain((F, h), drop_unrealizable=True)
    assert res.chain.n_dof == 5 and len(res.dropped_modes) == 1
    assert abs(res.dropped_modes[0]["frequency_hz"] - fn[2]) < 1e-6 * fn[2]
    assert np.all(res.chain.mass_kg > 0) and np.all(res.chain.stiffness_n_per_m > 0)


def test_fit_poles_residues_reports_residuals():
    h = modal_frf(TABLE4_Y, 0.02)
    pr = fit_poles_residues(F, h)
    fn, r = chain_modes(TABLE4_Y)
    # Noise-free: exact to float64 model error (measured 4e-15 / 2e-15).
    np.testing.assert_allclose(pr.natural_freq_hz, fn, rtol=1e-10)
    np.testing.assert_allclose(pr.residues_per_kg, r, rtol=1e-9)
    assert abs(pr.residual_compliance_m_per_n) < 1e-18  # all modes in band: R_c ~ 0
    assert pr.rms_relative_error < 1e-10


def test_chain_frf_input():
    frf = chain_frf(TABLE4_Z, F, label="ib.z")
    res = fit_chain(frf)
    assert res.label == "ib.z" and res.frf.outputs == ("ib.z",)
    np.testing.assert_allclose(res.chain.mass_kg, TABLE4_Z.mass_kg, rtol=1e-8)
