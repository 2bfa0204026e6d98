"""The case's ``[support]``: its FRFs at the bearings, its structure model, its chains.

Sources (``[support] source = ...``):

- ``"chains"``: serial chains per bearing and direction (eq. 25), e.g. Table 4.
- ``"modal"``: natural frequencies, modal damping and mass-normalised mode-shape values at
  the bearing DOFs (eqs. 5-6), with optional residual flexibility.
- ``"frf"``: a file of measured or computed FRFs (CSV, UFF58, npz) at the bearing DOFs.
- ``"pedestal"``: the built-in FE model of the pump's casing and pedestals.
- ``"network"``: a passive mass-spring-damper network (:mod:`rotormj.supports.network`), as
  ``rotormj fit-support --equivalent network --write-case`` writes it.
"""

from __future__ import annotations

import numpy as np

from rotormj.case.schema import Case, SupportSpec
from rotormj.errors import CaseError, FRFError, RotormjError
from rotormj.frf.core import FRF
from rotormj.supports.chains import Chain, chain_receptance


def port_labels(case: Case) -> list[str]:
    """Support DOFs at the bearings: ``<bearing>.y`` for every bearing, then ``<bearing>.z``."""
    return [f"{b.name}.{d}" for d in ("y", "z") for b in case.bearings]


def _spec(case: Case) -> SupportSpec:
    if case.support is None:
        raise CaseError("support", "the case has no [support] table")
    return case.support


def case_chains(case: Case) -> dict[str, Chain]:
    """The chains given in the case (``source = "chains"``), keyed ``<bearing>.<y|z>``."""
    spec = _spec(case)
    if spec.source != "chains":
        raise CaseError("support.source", f"expected 'chains' for given chains, got {spec.source!r}")
    return {c.label: Chain(c.mass_kg, c.stiffness_n_per_m, c.damping_n_s_per_m) for c in spec.chains}


def pedestal_params(case: Case):
    """:class:`PedestalParams` from the case's ``[support.pedestal]`` overrides."""
    from rotormj.supports.pedestal import PedestalParams

    over = dict(_spec(case).pedestal)
    try:
        return PedestalParams(**over)
    except TypeError as e:
        import dataclasses
        import difflib

        names = [f.name for f in dataclasses.fields(PedestalParams)]
        bad = [k for k in over if k not in names]
        if bad:
            close = difflib.get_close_matches(bad[0], names, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise CaseError(f"support.pedestal.{bad[0]}", f"unknown pedestal parameter{hint}") from None
        raise CaseError("support.pedestal", str(e)) from None


#: The built-in pedestal's two bearing housings: ``ib`` (the first, at ``x_ib_m``) and ``ob``.
PEDESTAL_HOUSINGS = ("ib", "ob")


def pedestal_housing_map(case: Case) -> dict[str, str]:
    """Pedestal housing -> case bearing: by name if the case's bearings are ``ib`` and ``ob``,
    else by order (the first ``[[bearing]]`` sits in housing ``ib``, the second in ``ob``).

    Raises
    ------
    CaseError
        Unless the case has exactly two bearings.
    """
    names = [b.name for b in case.bearings]
    if len(names) != 2:
        raise CaseError("support.source", f'the built-in "pedestal" support has two bearing housings (ib, ob); the '
                        f"case has {len(names)} bearing(s) ({', '.join(names) or 'none'}): give two [[bearing]] "
                        "tables (the first goes in housing ib, the second in ob) or another [support] source")
    if sorted(names) == sorted(PEDESTAL_HOUSINGS):
        return {h: h for h in PEDESTAL_HOUSINGS}
    return dict(zip(PEDESTAL_HOUSINGS, names))


def pedestal_on_bearings(structure, case: Case):
    """The pedestal :class:`StructureModel` with its housing DOFs named after the case's bearings
    (:func:`pedestal_housing_map`): ports ``<first>.y, <second>.y, <first>.z, <second>.z``."""
    from dataclasses import replace

    m = pedestal_housing_map(case)
    if all(k == v for k, v in m.items()):
        return structure
    head = {f"{h}.": f"{b}." for h, b in m.items()}

    def rename(label: str) -> str:
        for old, new in head.items():
            if label.startswith(old):
                return new + label[len(old):]
        return label

    labels = tuple(rename(x) for x in structure.dof_labels)
    clash = sorted({x for x in labels if labels.count(x) > 1})
    if clash:
        raise CaseError("bearing", f"bearing names {', '.join(m.values())} clash with the pedestal model's own DOFs "
                        f"({', '.join(clash[:3])}); rename the bearings")
    meta = dict(structure.meta, housings=dict(m))
    return replace(structure, dof_labels=labels, ports=tuple(rename(x) for x in structure.ports), meta=meta)


def support_structure(case: Case):
    """The support's :class:`StructureModel` where one exists (``pedestal``), else None."""
    spec = _spec(case)
    if spec.source == "pedestal":
        from rotormj.supports.pedestal import pedestal_support

        return pedestal_on_bearings(pedestal_support(pedestal_params(case)), case)
    if spec.source == "network":
        from rotormj.supports.equivalent import case_network_from_spec
        from rotormj.supports.network import network_structure

        return network_structure(case_network_from_spec(case))
    return None


def support_frf(case: Case, freq_hz: np.ndarray) -> FRF:
    """Receptance of the support at the bearing DOFs (``port_labels(case)``), shape (nf, 2 nb, 2 nb)."""
    spec = _spec(case)
    freq_hz = np.asarray(freq_hz, dtype=float)
    ports = port_labels(case)
    if spec.source == "chains":
        chains = case_chains(case)
        h = np.zeros((freq_hz.size, len(ports), len(ports)), dtype=complex)
        for i, p in enumerate(ports):
            h[:, i, i] = chain_receptance(chains[p], freq_hz)
        return FRF(freq_hz, h, tuple(ports), tuple(ports), meta={"system": "support chains"})
    if spec.source in ("pedestal", "network"):
        from rotormj.supports.structure import structure_receptance

        s = support_structure(case)
        return structure_receptance(s, freq_hz, ports, ports)
    if spec.source == "modal":
        return modal_support_frf(spec.modal, freq_hz, ports)
    if spec.source == "frf":
        try:
            data = support_data(case).require(ports, "support.file")
        except FRFError as e:
            raise CaseError("support.file", str(e)) from None
        lo, hi = data.freq_hz[0], data.freq_hz[-1]
        if freq_hz[0] < lo or freq_hz[-1] > hi:
            raise CaseError("support.file", f"{spec.frf_file}: covers {lo:g}..{hi:g} Hz, but {freq_hz[0]:g}..{freq_hz[-1]:g} Hz "
                            "was asked for; the support FRF cannot be extrapolated")
        return data.select(ports, ports).interpolate(freq_hz)
    raise RotormjError(f"support.source {spec.source!r} not handled")


def support_low_hz(case: Case) -> float | None:
    """The lowest frequency of a ``source = "frf"`` support's data (None for other supports):
    frequency grids of the support start there, FRF data are not extrapolated."""
    if case.support is None or case.support.source != "frf":
        return None
    return float(support_data(case).frf.freq_hz[0])


def support_data(case: Case):
    """The measured support of a ``source = "frf"`` case as
    :class:`~rotormj.frf.assemble.SupportData` (files, ``nodes``, ``pairs`` of ``[support]``).

    Read once per process for the same files (content-hashed) and settings."""
    spec = _spec(case)
    if spec.source != "frf":
        raise CaseError("support.source", f"expected 'frf' for measured support data, got {spec.source!r}")
    return read_support_cached(spec.files, spec.nodes, spec.pairs)


_DATA_MEMO: dict = {}


def file_digest(path) -> str:
    """SHA-256 of a file's bytes (hex); the identity of measured data for caches."""
    import hashlib
    from pathlib import Path

    p = Path(path)
    try:
        return hashlib.sha256(p.read_bytes()).hexdigest()
    except OSError as e:
        raise FRFError(f"{p}: cannot read ({e})") from None


def read_support_cached(files, nodes=None, pairs: str = "fill"):
    """:func:`~rotormj.frf.assemble.read_support_frf`, memoised on file contents and settings."""
    from rotormj.frf.assemble import read_support_frf

    key = (tuple((str(f), file_digest(f)) for f in files), tuple(sorted((nodes or {}).items())), pairs)
    if key not in _DATA_MEMO:
        if len(_DATA_MEMO) > 8:
            _DATA_MEMO.clear()
        _DATA_MEMO[key] = read_support_frf(list(files), nodes, pairs)
    return _DATA_MEMO[key]


def modal_support_frf(modal: dict, freq_hz: np.ndarray, ports: list[str]) -> FRF:
    """Eq. 6: H_jk = sum_r phi_jr phi_kr / (w_r^2 - w^2 + 2 j zeta_r w_r w) (+ residual flexibility)."""
    dofs = list(modal["dofs"])
    missing = [p for p in ports if p not in dofs]
    if missing:
        raise CaseError("support.modal.dofs", f"no mode-shape values for {', '.join(missing)}")
    idx = [dofs.index(p) for p in ports]
    wr = 2 * np.pi * np.asarray(modal["frequency_hz"])
    zr = np.asarray(modal["damping_ratio"])
    phi = np.asarray(modal["shapes"])[:, idx]        # (n_modes, n_ports)
    w = 2 * np.pi * np.asarray(freq_hz)
    den = wr[None] ** 2 - w[:, None] ** 2 + 2j * zr[None] * wr[None] * w[:, None]   # (nf, nm)
    h = np.einsum("mi,fm,mj->fij", phi, 1.0 / den, phi)
    if modal.get("residual_flexibility_m_per_n") is not None:
        h = h + np.asarray(modal["residual_flexibility_m_per_n"])[np.ix_(idx, idx)][None]
    return FRF(freq_hz, h, tuple(ports), tuple(ports), meta={"system": "support (modal)"})


def combined_frf(frf: FRF, bearings: list[str], direction: str, combine: str = "coupled") -> dict[str, np.ndarray]:
    """Per bearing, the FRF a chain is fitted to (eq. 12).

    ``coupled`` (m = 1): H_bb + sum of H_b,other over the other bearings (in-phase forces);
    ``driving`` (m = 0): H_bb.
    """
    out = {}
    for b in bearings:
        lab = f"{b}.{direction}"
        h = frf.values(lab, lab)
        if combine == "coupled":
            for o in bearings:
                if o != b:
                    h = h + frf.values(lab, f"{o}.{direction}")
        elif combine != "driving":
            raise CaseError("support.combine", f"expected 'coupled' or 'driving', got {combine!r}")
        out[lab] = h
    return out
