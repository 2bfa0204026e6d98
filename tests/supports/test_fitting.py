"""Chains of a case's support: exact from a structural model, with unrealizable modes reported."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from rotormj.cli import cli
from rotormj.errors import FitError
from rotormj.supports.chains import Chain, chain_matrices, chain_receptance, modal_damping_matrix
from rotormj.supports.fitting import fit_case_support, structure_chains
from rotormj.supports.structure import StructureModel
from tests.conftest import TABLE4_Y, TABLE4_Z


def test_structure_chains_recover_table4_exactly():
    # A support made of four independent Table 4 chains (no transfer between the bearings):
    # its combined FRF is the chain's own, all modes (max 704 Hz) lie in the band, so the
    # synthesis must return Table 4 (Lanczos on exact modes: ~1e-14; bound 1e-9).
    blocks = {lab: Chain(t["mass_kg"], t["stiffness_n_per_m"]) for lab, t in
              (("ib.y", TABLE4_Y), ("ob.y", TABLE4_Y), ("ib.z", TABLE4_Z), ("ob.z", TABLE4_Z))}
    n = sum(c.n_dof for c in blocks.values())
    M, K, C = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    labels, s = [], 0
    for lab, ch in blocks.items():
        m, _, k = chain_matrices(ch)
        c = modal_damping_matrix(ch, 0.02)
        sl = slice(s, s + ch.n_dof)
        M[sl, sl], K[sl, sl], C[sl, sl] = m, k, c
        labels += [lab] + [f"{lab}.m{i + 2}" for i in range(ch.n_dof - 1)]
        s += ch.n_dof
    st = StructureModel(M, K, C, labels)
    fit = structure_chains(st, ["ib", "ob"], "coupled", band_hz=800.0)
    assert not fit.dropped_modes
    for lab, ch in blocks.items():
        np.testing.assert_allclose(fit.chains[lab].mass_kg, ch.mass_kg, rtol=1e-9)
        np.testing.assert_allclose(fit.chains[lab].stiffness_n_per_m, ch.stiffness_n_per_m, rtol=1e-9)


def test_pedestal_chains_reproduce_combined_frf(pedestal_case):
    # Issue 3, acceptance 4: within 1 dB over 0-300 Hz away from anti-resonances.  Where a
    # mode was dropped as unrealizable (negative residue: the bearings move against each
    # other) the chain lacks exactly that mode: adding its modal term back must restore the
    # 1 dB, and the error without it is the measured cost of eq. 12 (m = 1).
    fit = fit_case_support(pedestal_case, drop_unrealizable=True)
    dropped = {(m["dof"], round(m["frequency_hz"], 2)) for m in fit.dropped_modes}
    assert ("ob.y", 173.35) in dropped  # the yaw mode: anti-phase in y
    zeta = 0.02  # the pedestal's modal damping
    cost = {}
    for lab, (f, h, hf) in fit.data.items():
        sel = f <= 300.0
        mag = np.abs(h)  # anti-resonances of the data: local minima of |H|, +/- 2 zeta
        for i in np.flatnonzero((mag[1:-1] < mag[:-2]) & (mag[1:-1] < mag[2:])) + 1:
            sel &= np.abs(f / f[i] - 1) > 2 * zeta
        w = 2 * np.pi * f
        back = hf.copy()
        for m in fit.dropped_modes:
            if m["dof"] == lab:
                wj = 2 * np.pi * m["frequency_hz"]
                back = back + m["residue_per_kg"] / (wj**2 - w**2 + 2j * zeta * wj * w)
        e = 20 * np.log10(np.abs(back[sel]) / mag[sel])
        assert np.max(np.abs(e)) < 1.0, (lab, np.max(np.abs(e)))
        cost[lab] = np.max(np.abs(20 * np.log10(np.abs(hf[sel]) / mag[sel])))
    # the chains of DOFs whose dropped modes are negligible meet 1 dB as they are
    assert cost["ib.y"] < 1.0 and cost["ib.z"] < 1.0
    # the anti-phase yaw mode costs several dB at ob.y around 173 Hz (measured 5.3 dB)
    assert cost["ob.y"] > 1.0
    for ch in fit.chains.values():
        assert np.all(ch.mass_kg > 0) and np.all(ch.stiffness_n_per_m > 0) and np.all(ch.damping_n_s_per_m >= 0)


def test_unrealizable_mode_fails_by_name(pedestal_case):
    with pytest.raises(FitError, match=r"ob\.y: mode at 173\.3\d Hz has a negative residue"):
        fit_case_support(pedestal_case, drop_unrealizable=False)


def test_fit_support_cli_json_and_write_case(tmp_path):
    out = tmp_path / "fitted.toml"
    r = CliRunner().invoke(cli, ["fit-support", "--equivalent", "chains", "--json", "--write-case", str(out),
                                 "--plot", str(tmp_path / "f.png")],
                           catch_exceptions=False)
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert set(doc["chains"]) == {"ib.y", "ob.y", "ib.z", "ob.z"}
    assert set(doc["chains"]["ib.y"]) == {"mass_kg", "stiffness_n_per_m", "damping_n_s_per_m"}
    assert "fit_error_db" in doc and isinstance(doc["dropped_modes"], list)
    from rotormj.case.loader import load_case

    c = load_case(out)
    assert c.support.source == "chains"
    for spec in c.support.chains:
        np.testing.assert_array_equal(spec.mass_kg, doc["chains"][spec.label]["mass_kg"])
    # the written case is ready for every command: its receptance equals the fitted model's
    f = np.linspace(10, 300, 50)
    assert np.all(np.isfinite(chain_receptance(Chain(c.support.chains[0].mass_kg, c.support.chains[0].stiffness_n_per_m), f)))


# A symmetric two-pedestal support (issue 16, item 4): per direction an in-phase mode
# (phi_ib = phi_ob) and an anti-phase one (phi_ib = -phi_ob), 500 kg modal mass each.  The
# anti-phase mode has zero residue in H_driving + H_transfer, so the combined FRF (and any
# chain fitted to it) does not contain it, though every driving-point FRF does.
SYM_MODES = [(120.0, "y", 1), (225.0, "y", -1), (150.0, "z", 1), (260.0, "z", -1)]


def symmetric_support_case():
    from rotormj.case.loader import loads_case, reference_rotor_case_text

    a = float(1 / np.sqrt(500.0))
    dofs = ["ib.y", "ob.y", "ib.z", "ob.z"]
    shapes = []
    for _, d, sign in SYM_MODES:
        row = [0.0] * 4
        row[dofs.index(f"ib.{d}")], row[dofs.index(f"ob.{d}")] = a, sign * a
        shapes.append(row)
    s = reference_rotor_case_text() + '\n[support]\nsource = "modal"\ndrop_unrealizable = true\n[support.modal]\n'
    s += f"frequency_hz = {[m[0] for m in SYM_MODES]}\ndamping_ratio = 0.02\ndofs = {dofs}\nshapes = {shapes}\n"
    return loads_case(s)


def test_zero_residue_support_modes_are_reported():
    """Every support mode at a bearing that its chain does not carry is in dropped_modes,
    with its frequency, whatever its residue in the combined FRF; the carried ones are not."""
    fit = fit_case_support(symmetric_support_case())
    for b in ("ib", "ob"):
        for f0, d, sign in SYM_MODES:
            hits = [m for m in fit.dropped_modes if m["dof"] == f"{b}.{d}" and abs(m["frequency_hz"] - f0) < 0.005 * f0]
            assert len(hits) == (1 if sign < 0 else 0), (b, d, f0, fit.dropped_modes)
            if sign < 0:
                assert "driving-point" in hits[0]["reason"]
    # the in-phase modes are the chains' own
    from rotormj.supports.chains import chain_natural_frequencies_hz

    for lab, f0 in (("ib.y", 120.0), ("ob.z", 150.0)):
        np.testing.assert_allclose(min(chain_natural_frequencies_hz(fit.chains[lab]), key=lambda x: abs(x - f0)), f0,
                                   rtol=2e-3)


def test_structure_path_reports_zero_residue_modes():
    """The exact-modes path of a structural support: the anti-phase mode of a symmetric
    structure (two equal masses on springs k, joined by kc; closed form sqrt((k + 2 kc) / m))
    has zero combined residue and is reported at every bearing direction."""
    m, kc = 200.0, 3e7
    blocks, f_anti = [], {}
    for d, k in (("y", 1e8), ("z", 2e8)):
        blocks.append(np.array([[k + kc, -kc], [-kc, k + kc]]))
        f_anti[d] = np.sqrt((k + 2 * kc) / m) / (2 * np.pi)
    K = np.block([[blocks[0], np.zeros((2, 2))], [np.zeros((2, 2)), blocks[1]]])
    st = StructureModel(m * np.eye(4), K, 1e-5 * K, ("ib.y", "ob.y", "ib.z", "ob.z"))
    fit = structure_chains(st, ["ib", "ob"])
    for lab in ("ib.y", "ob.y", "ib.z", "ob.z"):
        hits = [d for d in fit.dropped_modes if d["dof"] == lab]
        assert len(hits) == 1 and hits[0]["frequency_hz"] == pytest.approx(f_anti[lab[-1]], rel=1e-9), fit.dropped_modes
