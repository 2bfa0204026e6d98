"""Support FRF matrices from files as test systems write them.

A support is linear, passive and non-gyroscopic, so its receptance matrix is symmetric
(Maxwell-Betti reciprocity). Measured files rarely hold the whole matrix: an impact test
measures a few references, often same-direction pairs only, sometimes one file per driving
point. :func:`read_support_frf` reads one or more files (CSV, UFF58, npz), names their
stations (a node map ``{11: "de", 12: "pe"}`` for UFF node numbers) and builds the square
matrix over every DOF the files hold:

- a pair measured both ways (multi-reference data, H_ab and H_ba differ by noise): its
  reciprocity error is reported and the symmetric part (H_ab + H_ba) / 2 is used;
- a pair measured one way: its transpose is filled by reciprocity (H_ba = H_ab);
- files without any y-z pair (same-direction pairs only): an uncoupled support, the y-z
  cross terms are zero;
- anything else unmeasured (e.g. the transfer between two bearings when only driving
  points were measured) is zero and listed in ``missing``; commands that need it (the
  coupling, ``combine = "coupled"``) refuse with a message naming it.

``pairs = "strict"`` turns the filling off: every unmeasured pair is missing and nothing
is averaged. Every step taken is said in ``notes``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np

from rotormj.arrays import readonly as _readonly
from rotormj.errors import CaseError, FRFError
from rotormj.frf.core import FRF

__all__ = ["SupportData", "read_support_frf", "parse_node_map", "check_node_map", "PAIRS"]

#: Policies for unmeasured DOF pairs: "fill" (reciprocity, uncoupled y-z; documented above)
#: or "strict" (only what was measured).
PAIRS = ("fill", "strict")
_DIR_ORDER = {"y": 0, "z": 1, "ry": 2, "rz": 3}


def _split(label: str) -> tuple[str, str]:
    st, dot, d = label.rpartition(".")
    return (st, d) if dot else ("", label)


@dataclass(frozen=True)
class SupportData:
    """A square support receptance assembled from measured pairs.

    Attributes
    ----------
    frf : FRF
        Receptance, SI, ``h`` shape (nf, n, n), outputs == inputs.
    measured : bool array, shape (n, n)
        ``measured[a, b]``: H_ab was in a file (not filled, not zero by assumption).
    missing : tuple of str
        ``"<out>/<in>"`` pairs neither measured nor filled (zero in ``frf``), each once
        (upper triangle).
    notes : tuple of str
        What was done, in words (filled pairs, zero cross terms, skipped records,
        reciprocity errors, conversions).
    reciprocity_error : dict
        ``"<a>/<b>"`` -> ``{"rms": ..., "max": ...}`` over the lines of
        |H_ab - H_ba| / |(H_ab + H_ba) / 2|, for pairs measured both ways (lines where both
        are zero are left out; pairs zero both ways too).
    uncoupled_yz : bool
        True when the y-z cross terms were set to zero (no y-z pair in the files).
    skipped : tuple of dict
        Records of other function types (coherence, ...) that were skipped.
    sources : tuple of str
        The files read.
    """

    frf: FRF
    measured: np.ndarray
    missing: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    reciprocity_error: dict = field(default_factory=dict)
    uncoupled_yz: bool = False
    skipped: tuple = ()
    sources: tuple[str, ...] = ()

    def __post_init__(self):
        m = np.asarray(self.measured, dtype=bool)
        n = len(self.frf.outputs)
        if m.shape != (n, n) or self.frf.outputs != self.frf.inputs:
            raise FRFError(f"SupportData: expected a square FRF with a ({n}, {n}) mask, got {m.shape}")
        object.__setattr__(self, "measured", _readonly(m))

    @property
    def labels(self) -> tuple[str, ...]:
        return self.frf.outputs

    def driving_points(self) -> tuple[str, ...]:
        """Labels whose driving-point FRF was measured."""
        return tuple(lab for i, lab in enumerate(self.labels) if self.measured[i, i])

    def is_missing(self, a: str, b: str) -> bool:
        return f"{a}/{b}" in self.missing or f"{b}/{a}" in self.missing

    def require(self, labels: Sequence[str], where: str) -> FRF:
        """The FRF over ``labels`` (square), refusing labels or pairs the files do not hold."""
        absent = [lab for lab in labels if lab not in self.labels]
        if absent:
            raise FRFError(f"{where}: no FRF for {', '.join(absent)} (the data hold {', '.join(self.labels)}; "
                           "name stations with a node map, e.g. --node-map 11=de,12=pe or [support] nodes)")
        miss = [f"{a}/{b}" for i, a in enumerate(labels) for b in labels[i:] if self.is_missing(a, b)]
        if miss:
            raise FRFError(f"{where}: DOF pair(s) {', '.join(miss)} not measured (neither way); the coupling "
                           "needs the full matrix at the bearings")
        return self.frf.select(list(labels), list(labels))

    def summary(self) -> dict:
        """JSON-ready description (for the CLI)."""
        return {"sources": list(self.sources), "dofs": list(self.labels), "driving_points": list(self.driving_points()),
                "missing_pairs": list(self.missing), "uncoupled_yz": self.uncoupled_yz,
                "reciprocity_error": self.reciprocity_error, "skipped_records": list(self.skipped),
                "notes": list(self.notes)}


# --------------------------------------------------------------------------------- node maps
def parse_node_map(text: str | None, where: str = "--node-map") -> dict[int, str]:
    """``"11=de,12=pe"`` -> ``{11: "de", 12: "pe"}``; an empty/None text gives ``{}``."""
    if not text:
        return {}
    out: dict[str, str] = {}
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        k, eq, v = item.partition("=")
        if not eq:
            raise FRFError(f"{where}: {item!r} is not NODE=STATION (e.g. 11=de,12=pe)")
        out[k.strip()] = v.strip()
    try:
        return check_node_map(out, where)
    except CaseError as e:
        raise FRFError(str(e)) from None


def check_node_map(m, where: str) -> dict[int, str]:
    """Validate a node map (TOML table or parsed text): integer nodes, distinct station names."""
    if not isinstance(m, Mapping):
        raise CaseError(where, f'expected a table of node numbers to station names, e.g. {{11 = "de", 12 = "pe"}}, '
                               f"got {m!r}")
    out: dict[int, str] = {}
    for k, v in m.items():
        try:
            n = int(str(k).strip())
        except ValueError:
            raise CaseError(f"{where}.{k}", "node numbers must be integers (the UFF node number)") from None
        if not isinstance(v, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_\-]*", v):
            raise CaseError(f"{where}.{k}", f"expected a station name such as 'de' (letters, digits, _ or -), got {v!r}")
        if v in out.values():
            other = next(a for a, b in out.items() if b == v)
            raise CaseError(f"{where}.{k}", f"station {v!r} is already node {other}")
        out[n] = v
    return out


def _relabel(frf: FRF, node_map: Mapping[int, str], used: set) -> FRF:
    """Rename stations by node number (UFF ``meta["node_numbers"]``; CSV/npz ``n<k>`` or ``<k>``)."""
    if not node_map:
        return frf
    numbers = dict(frf.meta.get("node_numbers", {}))

    def station(st: str) -> str:
        k = numbers.get(st)
        if k is None:
            m = re.fullmatch(r"n?(\d+)", st)
            k = int(m.group(1)) if m else None
        if k is not None and k in node_map:
            used.add(k)
            return node_map[k]
        return st

    def lab(x: str) -> str:
        st, d = _split(x)
        return f"{station(st)}.{d}"

    outs = tuple(lab(x) for x in frf.outputs)
    ins = tuple(lab(x) for x in frf.inputs)
    for name, labs, orig in (("outputs", outs, frf.outputs), ("inputs", ins, frf.inputs)):
        if len(set(labs)) != len(labs):
            dup = sorted({x for x in labs if labs.count(x) > 1})
            raise FRFError(f"{frf.meta.get('source', 'FRF')}: the node map gives two {name} the same label {dup} "
                           f"(from {list(orig)})")
    return FRF._trusted(frf.freq_hz, np.array(frf.h), outs, ins, frf.kind, dict(frf.meta))


# ------------------------------------------------------------------------------------ reading
def _read_one(path: Path, kind: str | None) -> FRF:
    from rotormj.frf.io import read_csv, read_npz, read_uff

    suf = path.suffix.lower()
    if suf == ".csv":
        return read_csv(path, missing_pairs="zero", drop_zero_hz=True)
    if suf in (".uff", ".unv"):
        return read_uff(path, kind=kind, missing_pairs="zero", drop_zero_hz=True, skip_other_functions=True)
    if suf == ".npz":
        return read_npz(path, drop_zero_hz=True)
    raise FRFError(f"{path}: unknown FRF file type {path.suffix!r}; expected .csv, .uff, .unv or .npz")


def read_support_frf(paths: str | PathLike | Iterable[str | PathLike], node_map: Mapping[int, str] | None = None,
                     pairs: str = "fill", *, kind: str | None = None) -> SupportData:
    """Read support FRF file(s) into a square, reciprocal receptance matrix (module notes).

    Parameters
    ----------
    paths : path or sequence of paths
        CSV, UFF58 (``.uff``/``.unv``) or npz files on one frequency axis; several files
        (e.g. one per driving point) are merged, a pair may appear in one file only.
    node_map : dict[int, str], optional
        UFF node number -> station (``{11: "de", 12: "pe"}``); also renames CSV/npz
        stations ``n<k>`` or ``<k>``. Every node in the map must occur in the files.
    pairs : {"fill", "strict"}
        Unmeasured pairs: filled by reciprocity / zero y-z cross terms (default), or left
        missing (``"strict"``; pairs measured both ways are then not averaged either).
    kind : str, optional
        For UFF records whose ordinate type does not say (see :func:`read_uff`).

    Returns
    -------
    SupportData
        DOFs ordered by direction (y, z, ry, rz), then station (first appearance), as
        :func:`rotormj.supports.sources.port_labels`.

    Raises
    ------
    FRFError
        Unreadable files, different frequency axes, a pair in two files, a node map entry
        that matches nothing, an unknown ``pairs``.
    """
    if pairs not in PAIRS:
        raise FRFError(f"pairs: expected one of {', '.join(PAIRS)}, got {pairs!r}")
    if isinstance(paths, (str, PathLike)):
        paths = [paths]
    paths = [Path(p) for p in paths]
    if not paths:
        raise FRFError("read_support_frf: no file given")
    node_map = dict(node_map or {})
    used: set = set()
    notes: list[str] = []
    skipped: list = []
    entries: dict[tuple[str, str], np.ndarray] = {}
    origin: dict[tuple[str, str], str] = {}
    f0 = None
    f0_src = None
    stations: list[str] = []
    for p in paths:
        raw = _read_one(p, kind)
        miss_raw = set(raw.meta.get("missing_pairs", ()))
        absent = np.array([[f"{o}/{i}" in miss_raw for i in raw.inputs] for o in raw.outputs], dtype=bool)
        frf = _relabel(raw, node_map, used)
        for rec in frf.meta.get("skipped", ()):
            skipped.append({"file": str(p), **rec})
        if f0 is None:
            f0, f0_src = np.array(frf.freq_hz), p
        elif frf.nf != f0.size or not np.allclose(frf.freq_hz, f0, rtol=1e-9, atol=0):
            raise FRFError(f"{p}: frequency axis ({frf.nf} lines {frf.freq_hz[0]:g}..{frf.freq_hz[-1]:g} Hz) differs "
                           f"from {f0_src} ({f0.size} lines {f0[0]:g}..{f0[-1]:g} Hz); give files on one axis")
        fk = frf.meta.get("file_kind", frf.kind)
        if fk and fk != "receptance":
            notes.append(f"{p.name}: {fk} converted to receptance (divided by (j w)^{1 if fk == 'mobility' else 2})")
        for a, o in enumerate(frf.outputs):
            for b, i in enumerate(frf.inputs):
                if absent[a, b]:
                    continue
                if (o, i) in entries:
                    raise FRFError(f"{p}: DOF pair {o}/{i} is also in {origin[(o, i)]}")
                entries[(o, i)] = np.array(frf.h[:, a, b])
                origin[(o, i)] = str(p)
                for lab in (o, i):
                    st = _split(lab)[0]
                    if st not in stations:
                        stations.append(st)
    unused = sorted(set(node_map) - used)
    if unused:
        raise FRFError(f"node map: node(s) {unused} not in {', '.join(str(p) for p in paths)}")
    if skipped:
        kinds = sorted({s["function"] for s in skipped})
        notes.append(f"skipped {len(skipped)} record(s) of other function types ({', '.join(kinds)})")
    if not entries:
        raise FRFError(f"{', '.join(str(p) for p in paths)}: no FRF entries")

    labels = sorted({lab for q in entries for lab in q},
                    key=lambda x: (_DIR_ORDER.get(_split(x)[1], 9), stations.index(_split(x)[0]), x))
    n = len(labels)
    idx = {lab: k for k, lab in enumerate(labels)}
    nf = f0.size
    h = np.zeros((nf, n, n), dtype=complex)
    measured = np.zeros((n, n), dtype=bool)
    for (o, i), v in entries.items():
        h[:, idx[o], idx[i]] = v
        measured[idx[o], idx[i]] = True
    has_yz = any({_split(o)[1], _split(i)[1]} == {"y", "z"} for o, i in entries)
    recip: dict = {}
    filled: list[str] = []
    missing: list[str] = []
    zero_yz = False
    for a in range(n):
        for b in range(a + 1, n):
            ab, ba = measured[a, b], measured[b, a]
            la, lb = labels[a], labels[b]
            if ab and ba:
                x, y = h[:, a, b], h[:, b, a]
                sym = 0.5 * (x + y)
                nz = np.abs(sym) > 0
                if np.any(nz):
                    # per line, relative: for proportional noise this is the noise itself
                    # (sqrt(2) x its level for two independent measurements)
                    d = np.abs(x - y)[nz] / np.abs(sym)[nz]
                    recip[f"{la}/{lb}"] = {"rms": float(np.sqrt(np.mean(d**2))), "max": float(np.max(d))}
                if pairs == "fill":
                    h[:, a, b] = h[:, b, a] = sym
            elif ab or ba:
                if pairs == "fill":
                    src = h[:, a, b] if ab else h[:, b, a]
                    h[:, a, b] = h[:, b, a] = src
                    filled.append(f"{lb}/{la}" if ab else f"{la}/{lb}")
                else:
                    missing.append(f"{lb}/{la}" if ab else f"{la}/{lb}")
            else:
                if pairs == "fill" and not has_yz and {_split(la)[1], _split(lb)[1]} == {"y", "z"}:
                    zero_yz = True
                else:
                    missing.append(f"{la}/{lb}")
    for a in range(n):
        if not measured[a, a]:
            missing.append(f"{labels[a]}/{labels[a]}")
    if filled:
        notes.append(f"filled {len(filled)} pair(s) by reciprocity (H_ba = H_ab): "
                     + ", ".join(filled[:6]) + (" ..." if len(filled) > 6 else ""))
    if zero_yz:
        notes.append("no y-z pair measured: uncoupled support, y-z cross terms set to zero")
    if recip:
        worst = max(recip.items(), key=lambda kv: kv[1]["rms"])
        notes.append(f"{len(recip)} pair(s) measured both ways: reciprocity error up to {100 * worst[1]['rms']:.2g} % rms "
                     f"({worst[0]})" + ("; fitted their symmetric part" if pairs == "fill" else ""))
    if missing:
        notes.append(f"not measured: {', '.join(missing[:6])}" + (" ..." if len(missing) > 6 else ""))
    meta = {"source": ", ".join(str(p) for p in paths), "format": "support data", "pairs": pairs}
    frf = FRF(f0, h, tuple(labels), tuple(labels), "receptance", meta)
    return SupportData(frf, measured, tuple(missing), tuple(notes), recip, zero_yz, tuple(skipped),
                       tuple(str(p) for p in paths))
