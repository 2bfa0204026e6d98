"""Chains from support FRF data only (``[support] source = "frf"``), pedestal support.

The pedestal model (rotormj.supports.pedestal) has classical 2 % modal damping, so its
combined FRF (eq. 12, m = 1) is exactly sum_j r_j / (w_j^2 - w^2 + 2 i zeta w_j w) with
r_j = phi_b,j (phi_b,j + phi_o,j): the identification can be checked mode by mode against
structure_modes.  In 1-800 Hz: y 101.7, 173.4 (anti-phase yaw: r < 0 at ob.y), 179.6 Hz
(3.6 % from the yaw mode, less than its 4 % half-power bandwidth); z 126.5 (tiny), 212.0,
340.6 Hz (r < 0 at ob.z); just above the band 825.4 Hz (y) and 956.6 Hz (z).
"""

import numpy as np
import pytest

from rotormj.analysis.frf import receptance
from rotormj.case.loader import loads_case, reference_rotor_case_text
from rotormj.coupling.improved import full_system, improved_system
from rotormj.coupling.paths import coupled_receptance, resonance_peaks
from rotormj.frf.io import write_csv
from rotormj.supports.chains import fit_chain
from rotormj.supports.sources import combined_frf, support_frf, support_structure
from rotormj.supports.structure import structure_modes

F = np.linspace(1.0, 800.0, 2000)  # the brief's data: 1-800 Hz, 2000 lines
LABELS = ("ib.y", "ob.y", "ib.z", "ob.z")
ZETA = 0.02
OUT = ["impeller.y", "impeller.z"]


@pytest.fixture(scope="module")
def data(pedestal_case):
    return support_frf(pedestal_case, F)


@pytest.fixture(scope="module")
def exact(pedestal_case):
    """label -> (natural frequencies Hz, combined residues 1/kg) of the model's modes."""
    st = support_structure(pedestal_case)
    fr, phi = structure_modes(st)
    out = {}
    for lab in LABELS:
        b, d = lab.split(".")
        o = "ob" if b == "ib" else "ib"
        pb, po = phi[st.index([lab])[0]], phi[st.index([f"{o}.{d}"])[0]]
        out[lab] = (fr, pb * (pb + po))
    return out


@pytest.fixture(scope="module")
def fits(data):
    return {lab: fit_chain((F, combined_frf(data, ["ib", "ob"], lab[-1])[lab]), drop_unrealizable=True)
            for lab in LABELS}


def _peak_share(fr, r, j):
    """Mode j's own peak |r_j| / (2 zeta w_j^2) over |H| at w_j (all modes, 2 % damping)."""
    w = 2 * np.pi * fr
    h = np.sum(r / (w**2 - w[j] ** 2 + 2j * ZETA * w * w[j]))
    return abs(r[j]) / (2 * ZETA * w[j] ** 2) / abs(h)


def test_in_band_modes_identified(fits, exact):
    # Every in-band mode whose peak is >= 5 % of |H| there, within 0.2 % in frequency and 2 %
    # in residue (the brief).  Noise-free data of an exact modal model: measured <= 2e-7 in
    # frequency and 4e-5 in residue (the out-of-band skirts cost the rest), so the bounds
    # hold with a margin of 1e3; the close pair 173.4 / 179.6 Hz included.
    for lab, r in fits.items():
        fr, res = exact[lab]
        pr = r.poles
        for j in np.flatnonzero(fr < F[-1]):
            if _peak_share(fr, res, j) < 0.05:
                continue
            k = int(np.argmin(np.abs(pr.natural_freq_hz - fr[j])))
            assert abs(pr.natural_freq_hz[k] / fr[j] - 1) < 2e-3, (lab, fr[j])
            assert abs(pr.residues_per_kg[k] / res[j] - 1) < 0.02, (lab, fr[j], pr.residues_per_kg[k], res[j])
            np.testing.assert_allclose(pr.damping_ratio[k], ZETA, rtol=0.02)
        # no spurious in-band mode: each identified one is a model mode
        for fk in pr.natural_freq_hz[pr.natural_freq_hz <= F[-1]]:
            assert np.min(np.abs(fr / fk - 1)) < 2e-3, (lab, fk)


def test_negative_residues_dropped_and_named(fits):
    dropped = {lab: [round(m["frequency_hz"], 1) for m in r.dropped_modes] for lab, r in fits.items()}
    assert 173.4 in dropped["ob.y"] and 340.6 in dropped["ob.z"]   # the anti-phase modes
    assert 173.4 not in dropped["ib.y"]                             # positive there: kept
    for lab, r in fits.items():
        for m in r.dropped_modes:
            assert m["residue_per_kg"] < 0 and "negative residue" in m["reason"], (lab, m)
        ch = r.chain
        assert np.all(ch.mass_kg > 0) and np.all(ch.stiffness_n_per_m > 0) and np.all(ch.damping_n_s_per_m >= 0)
        assert r.extra_dof  # the modes above 800 Hz: one residual DOF


def test_chain_frf_within_1db_to_300hz(fits, data):
    # As for the exact path (test_fitting.py): over 0-300 Hz away from the data's
    # anti-resonances (+/- 2 zeta), the chain with its dropped modes' terms added back is
    # within 1 dB (measured 0.98 dB at ib.y: c_i >= 0 dampers cannot give every mode its
    # 2 %; with the identified modal damping 0.02 dB).
    w = 2 * np.pi * F
    for lab, r in fits.items():
        h = combined_frf(data, ["ib", "ob"], lab[-1])[lab]
        mag = np.abs(h)
        sel = F <= 300.0
        for i in np.flatnonzero((mag[1:-1] < mag[:-2]) & (mag[1:-1] < mag[2:])) + 1:
            sel &= np.abs(F / F[i] - 1) > 2 * ZETA
        back = r.frf.h[:, 0, 0].copy()
        for m in r.dropped_modes:
            wj = 2 * np.pi * m["frequency_hz"]
            back += m["residue_per_kg"] / (wj**2 - w**2 + 2j * ZETA * wj * w)
        e = np.abs(20 * np.log10(np.abs(back[sel]) / mag[sel]))
        assert e.max() < 1.0, (lab, e.max())
        em = np.abs(20 * np.log10(np.abs(r.frf_modal.h[sel, 0, 0]) / mag[sel]))
        if not r.dropped_modes:
            assert em.max() < 0.1, (lab, em.max())


@pytest.fixture(scope="module")
def file_case(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("frf") / "pedestal.csv"
    write_csv(data, path)
    text = reference_rotor_case_text() + f'\n[support]\nsource = "frf"\nfile = "{path.as_posix()}"\ndrop_unrealizable = true\n'
    return loads_case(text)


def test_file_round_trip_coupled_equals_full(file_case, pedestal_case):
    # Impedance coupling with the file's FRF on its own lines is the full system (the CSV
    # floats are exact; interpolation is the identity on the lines): 1e-6 relative.
    f = F[F <= 300.0][::8]
    hc = coupled_receptance(file_case, f, OUT, OUT).h
    hf = receptance(full_system(pedestal_case), f, OUT, OUT, method="direct").h
    for k in range(len(OUT)):
        np.testing.assert_allclose(hc[:, k, k], hf[:, k, k], rtol=1e-6, atol=0)


def test_improved_from_file_matches_full(file_case, pedestal_case):
    # The chains fitted to the file (FRF data only) in the improved model, against the full
    # system at the impeller over 0-300 Hz: within 2 dB, every resonance within 0.5 % (the
    # exact modal path measures 0.28 / 0.91 dB and 0.05 %).
    f = np.linspace(0.5, 300.0, 600)
    hi = receptance(improved_system(file_case), f, OUT, OUT).h
    hf = receptance(full_system(pedestal_case), f, OUT, OUT, method="direct").h
    for k, dof in enumerate(OUT):
        e = np.abs(20 * np.log10(np.abs(hi[:, k, k]) / np.abs(hf[:, k, k])))
        assert e.max() < 2.0, (dof, e.max())
        peaks_f = resonance_peaks(f, hf[:, k, k])
        peaks_i = resonance_peaks(f, hi[:, k, k])
        assert peaks_f, dof
        for p in peaks_f:
            q = min(peaks_i, key=lambda q: abs(q["frequency_hz"] - p["frequency_hz"]))
            assert abs(q["frequency_hz"] / p["frequency_hz"] - 1) < 5e-3, (dof, p, q)
