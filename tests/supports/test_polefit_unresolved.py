"""Poles narrower than a frequency line (rotormj.supports.polefit.drop_unresolved).

Issue 16: the built-in compressor support fitted with chains showed a 101.7 Hz pole at
nde.y (0.085 % damping, a 0.17 Hz half-power band between lines 0.67 Hz apart) that no mode of
the skid model has: the vector-fit start put it there to absorb the rounding of the UFF file's
6 significant digits, largest where H_driving + H_transfer nearly cancel.  The reference is
the skid model of scripts/make_compressor_support.py (its modes by an eigen-solution here)."""

import numpy as np
import scipy.linalg

from rotormj.case.loader import load_case
from rotormj.supports.polefit import fit_poles_residues
from rotormj.supports.sources import support_data

# the skid model of scripts/make_compressor_support.py: pedestal masses, springs, coupling spring
SKID = {"y": ((400.0, 380.0), (1.45e8, 1.3e8), 2.6e8), "z": ((420.0, 360.0), (6.0e8, 4.8e8), 4.0e8)}


def skid_modes_hz(d):
    (m1, m2), (k1, k2), kc = SKID[d]
    lam = scipy.linalg.eigh(np.array([[k1 + kc, -kc], [-kc, k2 + kc]]), np.diag([m1, m2]), eigvals_only=True)
    return np.sqrt(lam) / (2 * np.pi)


def test_compressor_combined_frfs_have_only_the_skid_modes():
    data = support_data(load_case("compressor")).frf
    for b, other in (("de", "nde"), ("nde", "de")):
        for d in ("y", "z"):
            i, j = data.outputs.index(f"{b}.{d}"), data.outputs.index(f"{other}.{d}")
            fit = fit_poles_residues(data.freq_hz, data.h[:, i, i] + data.h[:, i, j])
            # both skid modes, to the file's rounding, and nothing else (the 101.7 Hz pole is gone)
            np.testing.assert_allclose(fit.natural_freq_hz, skid_modes_hz(d), rtol=1e-6, err_msg=f"{b}.{d}")
            np.testing.assert_allclose(fit.damping_ratio, 0.02, rtol=1e-4)


def test_a_real_sharp_mode_between_lines_stays():
    # a mode with 0.01 % damping (half-power band 0.02 Hz) between lines 0.5 Hz apart, beside a
    # 2 % mode, rounded to 6 significant digits like a UFF file: its peak at the nearest line
    # changes H by far more than the rounding, so it is a mode, not an artefact
    f = np.arange(1, 1201) * 0.5
    w = 2 * np.pi * f
    modes = ((150.0, 0.02, 1e-2), (260.25, 1e-4, 1e-3))
    h = sum(r / ((2 * np.pi * fn) ** 2 - w**2 + 2j * z * 2 * np.pi * fn * w) for fn, z, r in modes)
    rounded = np.array([complex(float(f"{x.real:.5e}"), float(f"{x.imag:.5e}")) for x in h])
    fit = fit_poles_residues(f, rounded)
    np.testing.assert_allclose(fit.natural_freq_hz, [150.0, 260.25], rtol=1e-5)
