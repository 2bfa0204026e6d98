"""Equivalent chains of a case's support: given, or fitted to its FRFs (eq. 12 and 25-28)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import CaseError
from rotormj.frf.core import FRF
from rotormj.supports.chains import Chain
from rotormj.supports.sources import case_chains, combined_frf, support_frf

# Band and resolution the chains of a non-chain support are fitted on: far enough above the
# 0-300 Hz band of interest that the chains' out-of-band modes carry the residual.
FIT_BAND_HZ = (1.0, 800.0)
FIT_LINES = 2000
# The band of interest over which the chains' errors are reported (the paper's 0-300 Hz).
ERROR_BAND_HZ = 300.0


@dataclass(frozen=True)
class SupportFit:
    """Chains fitted to every bearing direction, with their errors."""

    chains: dict
    fit_error_db: dict
    dropped_modes: list
    data: dict = field(default_factory=dict, repr=False)   # label -> (freq_hz, h_target, h_fit)
    # every entry of the support's FRF matrix per direction: (out, in) -> (freq_hz, h)
    entries: dict = field(default_factory=dict, repr=False)
    # identified modes per chain label: [{frequency_hz, frequency_std_hz, damping_ratio,
    # damping_ratio_std, residue_per_kg, residue_std_per_kg}] (standard errors linearised)
    modes: dict = field(default_factory=dict)
    # every entry's modal fit (poles of its direction, residues per entry): "o/i" -> {max, rms} dB
    entry_error_db: dict = field(default_factory=dict)
    entry_fits: dict = field(default_factory=dict, repr=False)   # "o/i" -> (freq_hz, h, h_model)


def fit_support_chains(frf: FRF, bearings: list[str], combine: str = "coupled", n_dof: int | None = None,
                       drop_unrealizable: bool = False, *, ports: dict | None = None, progress=None,
                       max_lines: int | None = None) -> SupportFit:
    """Fit one chain per bearing and direction to the support FRF (eq. 12 with m = 1 or 0).

    The FRF-data path (no structural model): :func:`~rotormj.supports.chains.fit_chain` on
    each combined FRF; modes with negative residues are dropped and reported with their
    frequency (``drop_unrealizable``), the modes above the data's top line become one
    residual DOF. ``fit_error_db[label]``: max / rms dB over 0-:data:`ERROR_BAND_HZ` Hz
    (like :func:`structure_chains`), and fit_chain's full-band figures under ``"full_band"``.

    Long data are fitted on at most about ``max_lines`` lines (default
    :data:`rotormj.frf.decimate.MAX_FIT_LINES`): every resonance at full resolution and an even
    spread of the rest (:func:`rotormj.frf.decimate.fit_lines`); the errors are computed on
    every line.  ``progress(done, total)`` is called before and after each chain.
    """
    from rotormj.errors import FitError
    from rotormj.frf.decimate import MAX_FIT_LINES, fit_lines
    from rotormj.supports.chains import chain_receptance, fit_chain

    max_lines = MAX_FIT_LINES if max_lines is None else int(max_lines)
    chains, errs, dropped, data = {}, {}, [], {}
    modes: dict = {}
    poles_dir: dict = {}
    todo = []
    for d in ("y", "z"):
        bs = bearings if ports is None else [lab.rpartition(".")[0] for lab in ports[d]]
        if bs:
            todo += [(d, bs, lab, h) for lab, h in combined_frf(frf, bs, d, combine).items()]
    if progress is not None:
        progress(0, len(todo))
    for k, (d, bs, lab, h) in enumerate(todo):
        if True:  # (keeps the block of the former per-direction loop)
            f_all = np.array(frf.freq_hz)
            sel_fit = fit_lines(f_all, h, max_lines)
            try:
                r = fit_chain((f_all[sel_fit], h[sel_fit]), n_dof=n_dof, drop_unrealizable=drop_unrealizable)
            except FitError as e:
                raise FitError(f"{lab} ({combine} FRF): {e}") from None
            chains[lab] = r.chain
            hf = chain_receptance(r.chain, frf.freq_hz)
            f = np.array(frf.freq_hz)
            # As structure_chains: max / rms dB over the band of interest (anti-resonances and
            # dropped modes included); fit_chain's own figures over the whole data band (away
            # from the chain's anti-resonances) under "full_band".
            sel = f <= ERROR_BAND_HZ
            e = 20 * np.log10(np.abs(hf[sel]) / np.abs(h[sel])) if np.any(sel) else np.zeros(0)
            errs[lab] = {"max": float(np.max(np.abs(e))) if e.size else float("nan"),
                         "rms": float(np.sqrt(np.mean(e**2))) if e.size else float("nan"),
                         "band_hz": ERROR_BAND_HZ, "full_band": dict(r.fit_error_db)}
            dropped += [{"dof": lab, **m} for m in r.dropped_modes]
            modes[lab] = _mode_table(r.poles)
            poles_dir.setdefault(d, []).append(r.poles)
            if combine == "coupled" and len(bs) > 1:
                carried = [m["frequency_hz"] for m in r.dropped_modes] + list(r.poles.natural_freq_hz)
                hd = frf.values(lab, lab)
                sd = fit_lines(f, hd, max_lines)
                dropped += _modes_missing_from_combined(lab, f[sd], hd[sd], carried)
            data[lab] = (f, h, hf)
            if progress is not None:
                progress(k + 1, len(todo))
    per_dir = {d: (bearings if ports is None else [lab.rpartition(".")[0] for lab in ports[d]]) for d in ("y", "z")}
    entries = {(o, i): (np.array(frf.freq_hz), frf.values(o, i)) for d in ("y", "z")
               for o in (f"{b}.{d}" for b in per_dir[d]) for i in (f"{b}.{d}" for b in per_dir[d])}
    efits, eerr = entry_fits(entries, poles_dir)
    return SupportFit(chains, errs, dropped, data, entries, modes, eerr, efits)


def _mode_table(pr) -> list[dict]:
    return [{"frequency_hz": float(pr.natural_freq_hz[j]), "frequency_std_hz": float(pr.natural_freq_std_hz[j]),
             "damping_ratio": float(pr.damping_ratio[j]), "damping_ratio_std": float(pr.damping_ratio_std[j]),
             "residue_per_kg": float(pr.residues_per_kg[j]), "residue_std_per_kg": float(pr.residue_std_per_kg[j])}
            for j in range(pr.n_modes)]


def entry_fits(entries: dict, poles_by_direction: dict) -> tuple[dict, dict]:
    """A modal fit of every FRF entry and its error (the per-entry check of the identification).

    For each direction the poles identified in its chain fits (merged within 0.2 % in
    frequency) are shared by all the entries of that direction; each entry gets its own real
    residues and residual terms by weighted linear least squares (relative error, as the pole
    fit). An entry the poles do not explain (a mode seen in a transfer term only, a sign error
    in a file) shows as a large error. Returns ``({"o/i": (freq_hz, h, h_model)},
    {"o/i": {"max": dB, "rms": dB}})``; entries that are zero (uncoupled) are left out.
    """
    from rotormj.supports.polefit import _Problem

    fits, errs = {}, {}
    for (o, i), (f, h) in entries.items():
        d = o.rpartition(".")[2]
        prs = poles_by_direction.get(d, [])
        if not prs or not np.all(np.abs(h) > 0):
            continue
        wn, zeta = [], []
        for pr in prs:
            for fj, zj in zip(pr.natural_freq_hz, pr.damping_ratio):
                if all(abs(fj - x) > 2e-3 * fj for x in wn):
                    wn.append(float(fj))
                    zeta.append(float(zj))
        f = np.asarray(f)
        prob = _Problem(2 * np.pi * f, np.asarray(h), bool(f[0] > 0))
        x, _, _ = prob.linear(2 * np.pi * np.array(wn), np.array(zeta))
        hm = prob.basis(2 * np.pi * np.array(wn), np.array(zeta)) @ x
        e = 20 * np.log10(np.abs(hm) / np.abs(h))
        fits[f"{o}/{i}"] = (f, np.asarray(h), hm)
        errs[f"{o}/{i}"] = {"max": float(np.max(np.abs(e))), "rms": float(np.sqrt(np.mean(e**2)))}
    return fits, errs


def _modes_missing_from_combined(lab: str, f: np.ndarray, h_driving: np.ndarray, carried) -> list[dict]:
    """Modes of the driving-point FRF ``lab`` absent from the combined FRF's fit (issue 16).

    A support mode in which the bearings move against each other with equal amplitude (the
    anti-phase mode of a symmetric support) has zero residue in H_driving + H_transfer: the
    chain fit never sees it, but the rotor (pitching) excites it.  Such a mode is found in the
    driving point: an identified, significant in-band pole with no pole of the combined fit
    (kept or dropped) within two half-power bandwidths (at least 0.5 %).
    """
    from rotormj.supports.polefit import fit_poles_residues

    pr = fit_poles_residues(f, h_driving, None)
    carried = np.asarray([c for c in carried if np.isfinite(c)], dtype=float)
    out = []
    for fj, zj, rj, pk, sg in zip(pr.natural_freq_hz, pr.damping_ratio, pr.residues_per_kg, pr.peak_fraction,
                                  pr.significance):
        if fj > f[-1] or fj < f[0] or sg < 5.0 or pk < 3 * pr.noise_level:
            continue
        tol = max(2 * zj, 5e-3) * fj
        if carried.size and np.min(np.abs(carried - fj)) <= tol:
            continue
        out.append({"dof": lab, "frequency_hz": float(fj), "residue_per_kg": 0.0,
                    "driving_point_residue_per_kg": float(rj),
                    "reason": f"in the driving-point FRF {lab} (residue {rj:.3g} 1/kg) but not in H_driving + H_transfer "
                              "(eq. 12): the bearings move against each other with equal amplitude, so no chain "
                              "carries this mode"})
    return out


def chain_ports(data, bearings: list[str] | None = None) -> dict[str, list[str]]:
    """Driving points a chain can be fitted to, per direction: ``{"y": [...], "z": [...]}``.

    Every measured lateral (y, z) driving point of ``data`` (a SupportData); with
    ``bearings`` only those stations, if the data hold any of them (a file labelled with
    the case's bearing names), else all.
    """
    dps = [lab for lab in data.driving_points() if lab.rpartition(".")[2] in ("y", "z")]
    if bearings:
        mine = [lab for lab in dps if lab.rpartition(".")[0] in bearings]
        if mine:
            dps = mine
    return {d: [lab for lab in dps if lab.endswith("." + d)] for d in ("y", "z")}


def fit_support_data(data, bearings: list[str] | None = None, combine: str = "coupled", n_dof: int | None = None,
                     drop_unrealizable: bool = False, progress=None) -> SupportFit:
    """One chain per measured driving point of ``data`` (a :class:`~rotormj.frf.assemble.SupportData`).

    ``combine = "coupled"`` adds the transfer terms to the other driving points of the same
    direction (eq. 12, m = 1); a transfer term the files do not hold is a FitError that says
    so and suggests ``combine = "driving"``. A file with one driving point gives one chain.
    """
    from rotormj.errors import FitError

    if combine not in ("coupled", "driving"):
        raise CaseError("support.combine", f"expected 'coupled' or 'driving', got {combine!r}")
    ports = chain_ports(data, bearings)
    if not ports["y"] and not ports["z"]:
        raise FitError(f"{', '.join(data.sources)}: no y or z driving-point FRF to fit a chain to "
                       f"(the data hold {', '.join(f'{a}/{b}' for a, b in _measured_pairs(data)) or 'nothing'})")
    if combine == "coupled":
        for d, labs in ports.items():
            for a in labs:
                for b in labs:
                    if a != b and data.is_missing(a, b):
                        raise FitError(f"combine coupled (eq. 12, m = 1) needs the transfer FRF {a}/{b}, which "
                                       f"{', '.join(data.sources)} does not hold; use --combine driving "
                                       "([support] combine = \"driving\") to fit the driving points alone")
    frf = data.frf
    keep = frf.freq_hz > 0  # a 0 Hz line carries no modal information
    if not np.all(keep):
        frf = FRF(frf.freq_hz[keep], frf.h[keep], frf.outputs, frf.inputs)
    labs = ports["y"] + ports["z"]
    sub = frf.select(labs, labs)
    stations = sorted({lab.rpartition(".")[0] for lab in labs}, key=lambda st: [x.rpartition(".")[0] for x in labs].index(st))
    return fit_support_chains(sub, stations, combine, n_dof, drop_unrealizable, ports=ports, progress=progress)


def _measured_pairs(data):
    return [(a, b) for i, a in enumerate(data.labels) for j, b in enumerate(data.labels) if data.measured[i, j]]


# Modes of a structural support model kept in its chains: those up to this multiple of the
# 0-300 Hz band of interest; the rest enter through one residual-compliance DOF (the paper's
# "one DOF more than the resonances of interest").
MODAL_BAND_HZ = 500.0
# A mode whose residue at a DOF is below this fraction of the largest is not seen there
# (e.g. the vertical modes in a horizontal FRF of a structure symmetric about x-z).
UNSEEN = 1e-6


def structure_chains(structure, bearings: list[str], combine: str = "coupled", band_hz: float = MODAL_BAND_HZ,
                     drop_unrealizable: bool = True) -> SupportFit:
    """Chains of a support that has a structural model, from its exact modes.

    The poles and residues of the combined FRF (eq. 12) are known exactly from the model's
    mass-normalised modes, r_j = phi_bj (phi_bj + sum_o phi_oj) (coupled) or phi_bj^2
    (driving), so no identification is needed; the synthesis (Lanczos) is the same as for
    measured data.  Modes above ``band_hz`` are lumped into one extra DOF carrying their
    static (residual) compliance; negative residues (anti-phase modes of the bearings,
    which eq. 12 with m = 1 cannot represent) are dropped and reported.  Dampers c_i >= 0
    are fitted to the modal damping of the kept modes.
    """
    from rotormj.errors import FitError
    from rotormj.supports.chains import _fit_dampers, chain_receptance, synthesize_chain
    from rotormj.supports.structure import structure_modes

    fr, phi = structure_modes(structure)
    w = 2 * np.pi * fr
    # modal damping ratio of each mode from the model's C (classical: diagonal in modal space)
    zeta = np.diag(phi.T @ structure.C @ phi) / (2 * w)
    freq = np.linspace(band_hz / 1000, band_hz, 1000)
    chains, errs, dropped, data = {}, {}, [], {}
    for d in ("y", "z"):
        for b in bearings:
            lab = f"{b}.{d}"
            pb = phi[structure.index([lab])[0]]
            if combine == "coupled":
                po = sum(phi[structure.index([f"{o}.{d}"])[0]] for o in bearings if o != b)
                r = pb * (pb + po)
            else:
                r = pb**2
            seen = np.abs(r) > UNSEEN * np.max(np.abs(r))
            band = seen & (fr <= band_hz)
            neg = band & (r < 0)
            # seen at the bearing (driving point) but not in the combined FRF: zero residue
            at_b = (pb**2 > UNSEEN * np.max(pb**2)) & ~seen & (fr <= band_hz)
            for j in np.flatnonzero(at_b):
                dropped.append({"dof": lab, "frequency_hz": float(fr[j]), "residue_per_kg": float(r[j]),
                                "driving_point_residue_per_kg": float(pb[j] ** 2),
                                "reason": f"in the driving-point FRF {lab} but not in the {combine} FRF (eq. 12): the "
                                          "bearings move against each other with equal amplitude, so no chain carries "
                                          "this mode"})
            for j in np.flatnonzero(neg):
                m = {"dof": lab, "frequency_hz": float(fr[j]), "residue_per_kg": float(r[j]),
                     "reason": f"negative residue in the {combine} FRF (eq. 12): the bearings move against each "
                               "other in this mode, which no chain can carry"}
                if not drop_unrealizable:
                    raise FitError(f"{lab}: mode at {fr[j]:.2f} Hz has a negative residue ({r[j]:.3g} 1/kg): {m['reason']}")
                dropped.append(m)
            keep = band & ~neg
            high = seen & (fr > band_hz)
            resid = float(np.sum(r[high] / w[high] ** 2))
            f_k, r_k, z_k = list(fr[keep]), list(r[keep]), list(zeta[keep])
            if resid > 0:
                we = 2 * np.pi * 2 * band_hz  # the residual DOF: stiff, above the band
                f_k.append(we / (2 * np.pi))
                r_k.append(resid * we**2)
                # its damping is immaterial far above the band; the band's typical value keeps
                # the damper fit (relative error per mode) from forcing every damper to zero
                z_k.append(float(np.median(zeta[keep])) if np.any(keep) else 0.0)
            elif resid < 0:
                dropped.append({"dof": lab, "frequency_hz": float("nan"), "residue_per_kg": resid,
                                "reason": "negative residual compliance of the modes above the band: not representable"})
            order = np.argsort(f_k)
            f_k, r_k, z_k = np.array(f_k)[order], np.array(r_k)[order], np.array(z_k)[order]
            ch = synthesize_chain(f_k, r_k)
            wk = 2 * np.pi * f_k
            target = np.sum(r_k[None] / (wk[None] ** 2 - (2 * np.pi * freq[:, None]) ** 2
                                         + 2j * z_k[None] * wk[None] * 2 * np.pi * freq[:, None]), axis=1)
            ch = ch.with_damping(_fit_dampers(ch, wk, z_k, freq, target))
            chains[lab] = ch
            h_true = np.sum(r[None] / (w[None] ** 2 - (2 * np.pi * freq[:, None]) ** 2
                                       + 2j * zeta[None] * w[None] * 2 * np.pi * freq[:, None]), axis=1)
            h_fit = chain_receptance(ch, freq)
            e = 20 * np.log10(np.abs(h_fit) / np.abs(h_true))
            in300 = freq <= 300.0
            errs[lab] = {"max": float(np.max(np.abs(e[in300]))), "rms": float(np.sqrt(np.mean(e[in300] ** 2))),
                         "band_hz": 300.0}
            data[lab] = (freq, h_true, h_fit)
    entries = {}
    for d in ("y", "z"):
        for o in bearings:
            for i in bearings:
                po_, pi_ = phi[structure.index([f"{o}.{d}"])[0]], phi[structure.index([f"{i}.{d}"])[0]]
                entries[(f"{o}.{d}", f"{i}.{d}")] = (freq, np.sum((po_ * pi_)[None] / (
                    w[None] ** 2 - (2 * np.pi * freq[:, None]) ** 2 + 2j * zeta[None] * w[None] * 2 * np.pi * freq[:, None]),
                    axis=1))
    return SupportFit(chains, errs, dropped, data, entries)


def support_chains(case: Case, **kw) -> dict[str, Chain]:
    """The case's chains (``source = "chains"``) or chains fitted to its support FRFs."""
    if case.support is None:
        raise CaseError("support", "the case has no [support]")
    if case.support.source == "chains":
        return case_chains(case)
    return fit_case_support(case, use_cache=True, **kw).chains


def fit_case_support(case: Case, n_dof: int | None = None, combine: str | None = None,
                     drop_unrealizable: bool | None = None, *, use_cache: bool = False,
                     progress=None) -> SupportFit:
    """Chains of the case's support: exact from its modes when it has a structural model,
    else fitted to its FRF over :data:`FIT_BAND_HZ`.  ``drop_unrealizable`` defaults to the
    case's ``[support] drop_unrealizable``.

    Every fit is stored (:mod:`rotormj.supports.cache`), keyed by the support files' content
    and the fit options; with ``use_cache=True`` a stored fit is returned instead of fitting,
    without its plot data (``SupportFit.data``, ``entries``, ``entry_fits`` empty).
    :func:`support_chains` (every model build) uses it.
    """
    from rotormj.supports import cache

    spec = case.support
    if spec is None:
        raise CaseError("support", "the case has no [support]")
    opts = {"n_dof": n_dof if n_dof is not None else spec.n_dof, "combine": combine or spec.combine,
            "drop_unrealizable": spec.drop_unrealizable if drop_unrealizable is None else bool(drop_unrealizable)}
    if use_cache:
        hit = cache.load(case, **opts)
        if hit is not None:
            return hit
    fit = _fit_case_support(case, n_dof, combine, drop_unrealizable, progress)
    cache.store(case, fit, **opts)
    return fit


def _fit_case_support(case: Case, n_dof, combine, drop_unrealizable, progress=None) -> SupportFit:
    spec = case.support
    if drop_unrealizable is None:
        drop_unrealizable = spec.drop_unrealizable
    comb = combine or spec.combine
    from rotormj.supports.sources import support_structure

    structure = support_structure(case)
    if structure is not None and n_dof is None and spec.n_dof is None:
        return structure_chains(structure, [b.name for b in case.bearings], comb, drop_unrealizable=drop_unrealizable)
    freq = np.linspace(*FIT_BAND_HZ, FIT_LINES)
    if spec.source == "frf":
        from rotormj.supports.sources import port_labels, support_data

        data = support_data(case)
        bnames = [b.name for b in case.bearings]
        ports = chain_ports(data, bnames)
        have = set(ports["y"] + ports["z"])
        lack = [p for p in port_labels(case) if p not in have]
        if lack:
            raise CaseError("support.file", f"{', '.join(data.sources)}: no driving-point FRF for {', '.join(lack)} "
                            f"(the data hold driving points {', '.join(data.driving_points()) or 'none'}; name "
                            "stations with [support] nodes = {11 = \"de\", ...})")
        return fit_support_data(data, bnames, comb, n_dof if n_dof is not None else spec.n_dof, drop_unrealizable,
                                progress=progress)
    frf = support_frf(case, freq)
    return fit_support_chains(frf, [b.name for b in case.bearings], combine or spec.combine,
                              n_dof if n_dof is not None else spec.n_dof, drop_unrealizable, progress=progress)
