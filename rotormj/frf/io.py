"""Readers and writers of support FRFs: CSV, Universal File Format dataset 58, ``.npz``.

Every reader returns an :class:`~rotormj.frf.core.FRF` holding a **receptance in SI units**
(m/N for translational DOF pairs); mobilities and accelerances are converted at the edge.
Every error is an :class:`~rotormj.errors.FRFError` naming the file and the offending line
(CSV, 1-based), record (UFF, 0-based dataset index in the file), key (npz) or DOF pair.

The CSV layout is documented in ``docs/frf-files.md``.

Public API
----------
read_frf, write_frf
    Dispatch on the file suffix (``.csv``, ``.uff``/``.unv``, ``.npz``).
read_csv, write_csv
read_uff, write_uff
read_npz, write_npz
"""

from __future__ import annotations

import gc
import math
import re
import warnings
from os import PathLike
from pathlib import Path
from typing import Mapping

import numpy as np

from rotormj.errors import FRFError
from rotormj.inputs import excerpt
from rotormj.frf.core import FRF

__all__ = [
    "read_frf", "write_frf",
    "read_csv", "write_csv",
    "read_uff", "write_uff",
    "read_npz", "write_npz",
    "CSV_UNITS",
]

_KINDS = ("receptance", "mobility", "accelerance")
_ROT_DIRS = ("ry", "rz")

# ----------------------------------------------------------------------------- shared helpers


def _split_label(label: str) -> tuple[str, str]:
    """``"ib.y"`` -> ``("ib", "y")``; the direction is the part after the last dot."""
    station, dot, d = label.rpartition(".")
    return (station, d) if dot else ("", label)


def _is_rotational(label: str) -> bool:
    return _split_label(label)[1] in _ROT_DIRS


def _assemble(pairs: Mapping[tuple[str, str], np.ndarray], nf: int, symmetric: bool,
              where: str, missing_pairs: str = "error",
              meta: dict | None = None) -> tuple[np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """Full ``h[nf, n_out, n_in]`` from per-pair samples; outputs/inputs in first-seen order.

    With ``symmetric=True`` a missing pair (a, b) is taken from (b, a) (reciprocity).
    A pair missing both ways is an error listing the missing pairs, unless
    ``missing_pairs="zero"``: then it is left at zero and listed in ``meta["missing_pairs"]``
    as ``"<out>/<in>"`` (the caller decides what an unmeasured pair means; see
    :mod:`rotormj.supports.data`).
    """
    outs: list[str] = []
    ins: list[str] = []
    for o, i in pairs:
        if o not in outs:
            outs.append(o)
        if i not in ins:
            ins.append(i)
    h = np.empty((nf, len(outs), len(ins)), dtype=complex)
    missing = []
    for a, o in enumerate(outs):
        for b, i in enumerate(ins):
            if (o, i) in pairs:
                h[:, a, b] = pairs[(o, i)]
            elif symmetric and (i, o) in pairs:
                h[:, a, b] = pairs[(i, o)]
            else:
                missing.append(f"{o}/{i}")
    if meta is not None:
        meta["missing_pairs"] = list(missing)
    if missing and missing_pairs == "zero":
        for m in missing:
            o, i = m.split("/", 1)
            h[:, outs.index(o), ins.index(i)] = 0.0
        missing = []
    if missing:
        hint = "" if symmetric else " (pass symmetric=True to complete a reciprocal matrix from its transpose)"
        shown = ", ".join(missing[:8]) + (f", ... ({len(missing)} in all)" if len(missing) > 8 else "")
        raise FRFError(
            f"{where}: the DOF pairs do not form a full outputs x inputs matrix "
            f"(outputs {outs}, inputs {ins}); missing DOF pair(s) {shown}{hint}"
        )
    return h, tuple(outs), tuple(ins)


def _to_receptance(freq_hz: np.ndarray, h: np.ndarray, outs, ins, kind: str, drop_zero_hz: bool,
                   where: str, zero_where: str, meta: dict) -> FRF:
    """Build the FRF in ``kind`` and convert it to receptance (0 Hz handling documented)."""
    if kind != "receptance" and freq_hz.size and freq_hz[0] == 0.0:
        if not drop_zero_hz:
            raise FRFError(
                f"{zero_where}: a 0 Hz line in a {kind} cannot be converted to receptance "
                f"(division by j*omega = 0); remove it or pass drop_zero_hz=True"
            )
        freq_hz, h = freq_hz[1:], h[1:]
        if freq_hz.size == 0:
            raise FRFError(f"{where}: no frequency lines left after dropping 0 Hz")
    try:
        frf = FRF(freq_hz, h, outs, ins, kind, meta)
    except FRFError as e:
        raise FRFError(f"{where}: {e}") from None
    return frf.to("receptance") if kind != "receptance" else frf


def _check_labels(frf: FRF, forbidden: str, where: str) -> None:
    for lab in frf.outputs + frf.inputs:
        bad = [c for c in forbidden if c in lab]
        if not lab or lab != lab.strip() or bad or "\n" in lab or "\r" in lab:
            raise FRFError(f"{where}: DOF label {lab!r} cannot be written (empty, padded, or contains "
                           f"one of {forbidden!r})")


# ----------------------------------------------------------------------------------------- CSV

#: Accepted ``# units = ...`` values: unit string -> (kind, factor to SI).
CSV_UNITS: dict[str, tuple[str, float]] = {}
for _p, _fac in (("m", 1.0), ("mm", 1e-3), ("um", 1e-6)):
    CSV_UNITS[f"{_p}/N"] = ("receptance", _fac)
    CSV_UNITS[f"{_p}/s/N"] = ("mobility", _fac)
    CSV_UNITS[f"{_p}/s^2/N"] = ("accelerance", _fac)
    CSV_UNITS[f"{_p}/s2/N"] = ("accelerance", _fac)
_SI_UNITS = {"receptance": "m/N", "mobility": "m/s/N", "accelerance": "m/s^2/N"}
_SUFFIXES = {"re": "reim", "im": "reim", "mag": "magphase", "phase_deg": "magphase"}
_PARTNER = {"re": "im", "im": "re", "mag": "phase_deg", "phase_deg": "mag"}
_META_RE = re.compile(r"^#\s*([A-Za-z_]+)\s*[=:]\s*(.*?)\s*$")


def read_csv(path: str | PathLike, *, symmetric: bool = False, drop_zero_hz: bool = False,
             missing_pairs: str = "error") -> FRF:
    """Read a support FRF from the documented CSV layout (``docs/frf-files.md``).

    Parameters
    ----------
    path : str or path-like
        The CSV file (UTF-8, a byte-order mark is tolerated).
    symmetric : bool
        Complete a missing DOF pair (a, b) from (b, a). Support structures are reciprocal
        (linear, passive, no gyroscopic terms), so their receptance matrix is symmetric;
        use this for files that store only one triangle. Default False: every pair of the
        outputs x inputs matrix must be present.
    drop_zero_hz : bool
        A mobility or accelerance cannot be converted to receptance at 0 Hz. By default a
        0 Hz line in such a file is an error; with True it is dropped. Ignored for
        receptance files (a 0 Hz receptance is the static compliance and is kept).
    missing_pairs : {"error", "zero"}
        A DOF pair of the outputs x inputs matrix absent from the file (and not completed
        by ``symmetric``): an error (default), or zero and listed in ``meta["missing_pairs"]``.

    Returns
    -------
    FRF
        Receptance, m/N, ``h`` of shape (nf, n_out, n_in); outputs and inputs in the order of
        their first appearance in the header. ``meta`` holds ``source``, ``format``,
        ``file_kind``, ``file_units`` and any other ``# key = value`` comments.

    Raises
    ------
    FRFError
        Naming the 1-based line: non-numeric or non-finite values, negative or non-increasing
        frequencies, wrong column counts, unknown units/kind, unknown column suffixes,
        duplicate or unpaired columns; naming the DOF pair when the matrix is incomplete.
    """
    from rotormj.inputs import read_text_file

    p = Path(path)
    text = read_text_file(p, lambda m: FRFError(m), what="FRF file", encoding="utf-8-sig")
    lines = text.splitlines()

    kind: str | None = None
    kind_line = 0
    units: str | None = None
    units_line = 0
    extra_meta: dict[str, str] = {}
    header: list[str] | None = None
    header_line = 0
    rows: list[tuple[int, list[str]]] = []
    for n, raw in enumerate(lines, start=1):
        s = raw.strip()
        if not s:
            continue
        if s.startswith("#"):
            m = _META_RE.match(s)
            if m and header is None:
                key, val = m.group(1).lower(), m.group(2)
                if key == "kind":
                    if val not in _KINDS:
                        raise FRFError(f"{p}, line {n}: unknown kind {excerpt(val)}; expected one of {', '.join(_KINDS)}")
                    kind, kind_line = val, n
                elif key == "units":
                    if val not in CSV_UNITS:
                        raise FRFError(f"{p}, line {n}: unknown units {excerpt(val)}; expected one of "
                                       f"{', '.join(CSV_UNITS)}")
                    units, units_line = val, n
                else:
                    extra_meta[key] = val
            continue
        fields = [c.strip() for c in s.split(",")]
        if header is None:
            header, header_line = fields, n
        else:
            rows.append((n, fields))

    if header is None:
        raise FRFError(f"{p}: no header row (expected 'freq_hz, <out>/<in>.re, <out>/<in>.im, ...')")
    if header[0] != "freq_hz":
        raise FRFError(f"{p}, line {header_line}: first column must be 'freq_hz', got {excerpt(header[0])} "
                       "(is this an FRF CSV file?)")

    # kind and units
    if units is not None:
        ukind, factor = CSV_UNITS[units]
        if kind is not None and kind != ukind:
            raise FRFError(f"{p}, line {units_line}: units {units!r} are a {ukind}, but line {kind_line} "
                           f"declares kind = {kind}")
        kind = ukind
    else:
        kind = kind or "receptance"
        factor = 1.0

    # header columns -> DOF pairs
    cols: dict[tuple[str, str], dict[str, int]] = {}
    seen: dict[str, int] = {}
    for c, name in enumerate(header[1:], start=1):
        if name in seen:
            raise FRFError(f"{p}, line {header_line}: duplicate column {excerpt(name)} (columns {seen[name] + 1} "
                           f"and {c + 1})")
        seen[name] = c
        pair_s, dot, suffix = name.rpartition(".")
        if not dot or suffix not in _SUFFIXES:
            raise FRFError(f"{p}, line {header_line}, column {c + 1}: {excerpt(name)} has an unknown suffix "
                           f"{excerpt(suffix, 12)}; expected <out>/<in>.re|.im|.mag|.phase_deg")
        out, slash, inp = pair_s.partition("/")
        if not slash or not out or not inp or "/" in inp:
            raise FRFError(f"{p}, line {header_line}, column {c + 1}: {excerpt(name)} is not "
                           f"<out>/<in>.<suffix> (e.g. ob.y/ib.y.re)")
        cols.setdefault((out, inp), {})[suffix] = c
    pairs_cols: dict[tuple[str, str], tuple[str, int, int]] = {}
    for (out, inp), d in cols.items():
        if len(d) != 2 or _SUFFIXES[next(iter(d))] != _SUFFIXES[list(d)[-1]]:
            have = ", ".join(f"{out}/{inp}.{s}" for s in d)
            s0 = next(iter(d))
            raise FRFError(f"{p}, line {header_line}: DOF pair {out}/{inp} needs exactly the columns "
                           f"{out}/{inp}.{s0} and {out}/{inp}.{_PARTNER[s0]}; found {have}")
        if "re" in d:
            pairs_cols[(out, inp)] = ("reim", d["re"], d["im"])
        else:
            pairs_cols[(out, inp)] = ("magphase", d["mag"], d["phase_deg"])
    if not pairs_cols:
        raise FRFError(f"{p}, line {header_line}: no DOF pair columns after freq_hz")
    if factor != 1.0:
        rot = [f"{o}/{i}" for o, i in pairs_cols if _is_rotational(o) or _is_rotational(i)]
        if rot:
            raise FRFError(f"{p}, line {units_line}: scaled units {units!r} apply to translational DOF "
                           f"pairs only; rotational pair {rot[0]} must be given in SI (units = "
                           f"{_SI_UNITS[kind]})")

    # data
    if not rows:
        raise FRFError(f"{p}: no data lines after the header (line {header_line})")
    ncol = len(header)
    data = np.empty((len(rows), ncol))
    for r, (n, fields) in enumerate(rows):
        if len(fields) != ncol:
            raise FRFError(f"{p}, line {n}: expected {ncol} columns (as the header on line {header_line}), "
                           f"got {len(fields)}")
        for c, v in enumerate(fields):
            try:
                x = float(v)
            except ValueError:
                raise FRFError(f"{p}, line {n}, column {c + 1} ({excerpt(header[c], quote=False)}): not a number: {excerpt(v)}") from None
            if not math.isfinite(x):
                raise FRFError(f"{p}, line {n}, column {c + 1} ({excerpt(header[c], quote=False)}): not finite: {excerpt(v)}")
            data[r, c] = x
    f = data[:, 0]
    if f[0] < 0:
        raise FRFError(f"{p}, line {rows[0][0]}: negative frequency {float(f[0]):g} Hz")
    bad = np.flatnonzero(np.diff(f) <= 0)
    if bad.size:
        r = int(bad[0]) + 1
        raise FRFError(f"{p}, line {rows[r][0]}: frequencies must be strictly increasing "
                       f"({float(f[r - 1]):g} Hz on line {rows[r - 1][0]}, then {float(f[r]):g} Hz)")

    pairs: dict[tuple[str, str], np.ndarray] = {}
    for key, (form, c1, c2) in pairs_cols.items():
        if form == "reim":
            v = data[:, c1] + 1j * data[:, c2]
        else:
            neg = np.flatnonzero(data[:, c1] < 0)
            if neg.size:
                r = int(neg[0])
                raise FRFError(f"{p}, line {rows[r][0]}, column {c1 + 1} ({header[c1]}): negative magnitude")
            v = data[:, c1] * np.exp(1j * np.deg2rad(data[:, c2]))
        pairs[key] = v * factor if factor != 1.0 else v
    meta = {"source": str(p), "format": "csv", "file_kind": kind, "file_units": units or _SI_UNITS[kind],
            **extra_meta}
    h, outs, ins = _assemble(pairs, f.size, symmetric, str(p), missing_pairs, meta)
    zero_where = f"{p}, line {rows[0][0]}"
    return _to_receptance(f, h, outs, ins, kind, drop_zero_hz, str(p), zero_where, meta)


def write_csv(frf: FRF, path: str | PathLike, form: str = "reim") -> None:
    """Write an FRF in the documented CSV layout, SI units, in the FRF's own ``kind``.

    Floats are written with ``repr`` (shortest round-trip form), so ``read_csv`` of a
    receptance written with ``form="reim"`` gives back the identical numbers.

    Parameters
    ----------
    frf : FRF
        ``h`` of shape (nf, n_out, n_in); receptance m/N, mobility m/s/N or accelerance
        m/s^2/N (written with the matching ``# kind`` and ``# units`` lines).
    path : str or path-like
        Destination, overwritten.
    form : {"reim", "magphase"}
        Real and imaginary parts (``.re``, ``.im``; exact) or magnitude and phase in degrees
        (``.mag``, ``.phase_deg``; round trip to about 1e-15 relative).

    Raises
    ------
    FRFError
        Unknown ``form``, or a DOF label that cannot appear in a header (contains ``,``, ``/``
        or ``#``, is empty or padded).
    """
    if form not in ("reim", "magphase"):
        raise FRFError(f"write_csv: form must be 'reim' or 'magphase', got {form!r}")
    p = Path(path)
    _check_labels(frf, ",/#", f"{p}")
    s1, s2 = ("re", "im") if form == "reim" else ("mag", "phase_deg")
    names = ["freq_hz"]
    cols = []
    for a, o in enumerate(frf.outputs):
        for b, i in enumerate(frf.inputs):
            names += [f"{o}/{i}.{s1}", f"{o}/{i}.{s2}"]
            v = frf.h[:, a, b]
            if form == "reim":
                cols += [v.real, v.imag]
            else:
                with np.errstate(over="ignore"):
                    mag = np.abs(v)
                if not np.all(np.isfinite(mag)):
                    raise FRFError(f"{p}: DOF pair {o}/{i}: magnitude overflows float64; use form='reim'")
                cols += [mag, np.rad2deg(np.angle(v))]
    table = np.column_stack([frf.freq_hz] + cols)
    out = [f"# rotormj FRF: h[out/in], {frf.nf} lines",
           f"# kind = {frf.kind}", f"# units = {_SI_UNITS[frf.kind]}", ", ".join(names)]
    out += [",".join(repr(float(x)) for x in row) for row in table]
    p.write_text("\n".join(out) + "\n", encoding="utf-8")


# ----------------------------------------------------------------------------------------- UFF

_UFF_DIRS = {2: "y", 3: "z", 5: "ry", 6: "rz"}
_UFF_DIR_CODES = {v: k for k, v in _UFF_DIRS.items()}
_UFF_DIR_NAMES = {1: "X (axial)", 4: "RX (torsion)"}
_FUNC_TYPES = {0: "general or unknown", 1: "time response", 2: "auto spectrum", 3: "cross spectrum",
               4: "frequency response function", 5: "transmissibility", 6: "coherence",
               7: "auto correlation", 8: "cross correlation", 9: "power spectral density",
               10: "energy spectral density", 11: "probability density function", 12: "spectrum",
               13: "cumulative frequency distribution", 14: "peaks valley", 15: "stress/cycles",
               16: "strain/cycles", 17: "orbit", 18: "mode indicator function", 19: "force pattern",
               20: "partial power", 21: "partial coherence", 22: "eigenvalue", 23: "eigenvector",
               24: "shock response spectrum", 25: "finite impulse response filter",
               26: "multiple coherence", 27: "order function"}
# ordinate numerator specific data type -> kind
_ORD_KIND = {8: "receptance", 11: "mobility", 12: "accelerance"}
_KIND_ORD = {v: k for k, v in _ORD_KIND.items()}
_ORD_UNKNOWN = (0, 1)
_DENOM_OK = (0, 1, 9, 13)          # unknown, general, reaction force, excitation force
_ABSCISSA_OK = (0, 1, 18)          # unknown, general, frequency
_ABSCISSA_UNITS_OK = ("", "none", "hz", "1/s", "cps")


def _dof_label(node: int, direction: int, node_labels: Mapping[int, str] | None, where: str) -> tuple[str, int]:
    """UFF (node, direction) -> (DOF label, sign)."""
    d = abs(int(direction))
    if d not in _UFF_DIRS:
        what = _UFF_DIR_NAMES.get(d, "scalar/unknown" if d == 0 else f"code {direction}")
        raise FRFError(f"{where}: direction {direction} ({what}) is not a lateral DOF; expected +-2 (Y), "
                       f"+-3 (Z), +-5 (RY) or +-6 (RZ)")
    if node_labels is None:
        station = f"n{int(node)}"
    else:
        try:
            station = node_labels[int(node)]
        except KeyError:
            raise FRFError(f"{where}: node {node} not in node_labels (known nodes: "
                           f"{sorted(node_labels)})") from None
    return f"{station}.{_UFF_DIRS[d]}", (-1 if direction < 0 else 1)


_G_LABELS = ("g", "g's", "gs", "g/n", "g/lbf")
#: Standard gravity, m/s^2 (CGPM 1901), for accelerances in g.
STANDARD_GRAVITY = 9.80665
_ID1_RE = re.compile(r"^rotormj (receptance|mobility|accelerance) (\S+)/(\S+)$")


def _rotormj_stations(records) -> dict[int, str] | None:
    """Node -> station map recorded by :func:`write_uff` in every record's ``id1``, or None.

    Used only when every FRF record carries ``rotormj <kind> <out>/<in>`` whose directions
    agree with the record's direction codes and whose stations map to the node numbers
    one-to-one; anything else (another writer, an edited file) gives None (``n<k>`` names).
    """
    nodes: dict[int, str] = {}
    seen = False
    for _, d in records:
        if int(d.get("func_type", -1)) != 4:
            continue
        m = _ID1_RE.match(str(d.get("id1", "")).strip())
        if not m:
            return None
        for lab, node, dcode in ((m.group(2), d.get("rsp_node"), d.get("rsp_dir")),
                                 (m.group(3), d.get("ref_node"), d.get("ref_dir"))):
            st, dd = _split_label(lab)
            if not st or _UFF_DIRS.get(abs(int(dcode))) != dd:
                return None
            if nodes.setdefault(int(node), st) != st:
                return None
        seen = True
    if not seen or len(set(nodes.values())) != len(nodes):
        return None
    return nodes


def read_uff(path: str | PathLike, node_labels: Mapping[int, str] | None = None, *,
             kind: str | None = None, symmetric: bool = False, drop_zero_hz: bool = False,
             skip_other_functions: bool = False, missing_pairs: str = "error") -> FRF:
    """Read support FRFs from a Universal File (dataset 58 records, via pyuff).

    Each dataset 58 record is one DOF pair: response (rsp_node, rsp_dir) over reference
    (ref_node, ref_dir). Directions: 2 = +Y -> ``".y"`` (horizontal), 3 = +Z -> ``".z"``
    (vertical), 5 = +RY -> ``".ry"``, 6 = +RZ -> ``".rz"``; a negative code is the opposite
    direction and flips the sign of the samples (once for the response, once for the
    reference). Axial (1) and torsional (4) directions are rejected.

    Parameters
    ----------
    path : str or path-like
        ``.uff`` / ``.unv`` file, ASCII or binary (58b).
    node_labels : dict[int, str], optional
        UFF node number -> station name, e.g. ``{1: "ib", 2: "ob"}``. Default (None): the
        station names a rotormj writer recorded (record line 1, ``id1 = "rotormj <kind>
        <out>/<in>"``, checked against the record's node and direction codes), else node
        ``k`` becomes station ``"n<k>"`` (node 7, direction 3 -> ``"n7.z"``). A node missing
        from a given map is an error. ``meta["node_numbers"]`` maps each station back to its
        node number.
    kind : {"receptance", "mobility", "accelerance"}, optional
        The quantity of records whose ordinate specific data type is 0 (unknown) or 1
        (general). Records typed 8 (displacement), 11 (velocity) or 12 (acceleration) over
        force carry their own kind; passing a different ``kind`` for them is an error.
    symmetric : bool
        Complete a missing pair (a, b) from (b, a) (supports are reciprocal).
    drop_zero_hz : bool
        Drop a 0 Hz line of a mobility/accelerance instead of raising (see ``read_csv``).
    skip_other_functions : bool
        Ignore dataset 58 records whose function type is not 4 (FRF), e.g. coherences.
        Default False: such a record is an error. Skipped records are listed in
        ``meta["skipped"]`` (record index, function type, DOF pair).
    missing_pairs : {"error", "zero"}
        As in :func:`read_csv`.

    Returns
    -------
    FRF
        Receptance, SI (m/N translational), shape (nf, n_out, n_in); outputs and inputs in
        order of first appearance. A dataset 164 (units) in the file is applied (file values
        divided by its length/force factors, per the UFF definition); without one the data
        are taken as SI. An ordinate axis labelled ``g`` (``g``, ``g's``, ``gs``;
        accelerance in g per force unit) is converted with g = 9.80665 m/s^2 (standard
        gravity) instead of the 164 length factor. Frequency in Hz.

    Raises
    ------
    FRFError
        Naming the record (0-based dataset index in the file): unsupported function type,
        non-FRF ordinate/abscissa types, real data, NaN, frequency axes that differ between
        records, duplicate DOF pairs; naming the DOF pair when the matrix is incomplete.
    """
    import pyuff

    p = Path(path)
    if kind is not None and kind not in _KINDS:
        raise FRFError(f"read_uff: kind must be one of {', '.join(_KINDS)} or None, got {kind!r}")
    if not p.is_file():
        raise FRFError(f"{p}: no such file")
    try:
        uff = pyuff.UFF(str(p))
        types = [int(t) for t in uff.get_set_types()]
    except Exception as e:  # pyuff raises bare Exceptions
        raise FRFError(f"{p}: not a readable Universal File ({excerpt(e, 120)})") from None

    def read(i):
        try:
            return uff.read_sets(i)
        except Exception as e:
            raise FRFError(f"{p}, record {i} (dataset {types[i]}): pyuff cannot parse it ({excerpt(e, 120)})") from None

    # units (dataset 164): SI = file value / factor
    length_f = force_f = 1.0
    units_rec = None
    for i, t in enumerate(types):
        if t == 164:
            d = read(i)
            lf, ff = float(d["length"]), float(d["force"])
            if not (lf > 0 and ff > 0 and math.isfinite(lf) and math.isfinite(ff)):
                raise FRFError(f"{p}, record {i} (dataset 164): length/force factors must be positive, "
                               f"got {lf}, {ff}")
            if units_rec is not None and (lf, ff) != (length_f, force_f):
                raise FRFError(f"{p}, record {i} (dataset 164): units differ from record {units_rec}")
            length_f, force_f, units_rec = lf, ff, i

    f0: np.ndarray | None = None
    f0_rec = -1
    pairs: dict[tuple[str, str], np.ndarray] = {}
    pair_rec: dict[tuple[str, str], int] = {}
    pair_kind: dict[tuple[str, str], str] = {}
    skipped: list[dict] = []
    node_of: dict[str, int] = {}
    records = [(i, read(i)) for i, t in enumerate(types) if t == 58]
    written = None if node_labels is not None else _rotormj_stations(records)
    for i, d in records:
        where = f"{p}, record {i}"
        ft = int(d.get("func_type", -1))
        if ft != 4:
            if skip_other_functions:
                skipped.append({"record": i, "function_type": ft, "function": _FUNC_TYPES.get(ft, "unknown"),
                                "response": f"{d.get('rsp_node')}:{d.get('rsp_dir')}",
                                "reference": f"{d.get('ref_node')}:{d.get('ref_dir')}"})
                continue
            raise FRFError(f"{where}: unsupported function type {ft} ({_FUNC_TYPES.get(ft, 'unknown')}); "
                           f"expected 4 (frequency response function)")
        if d.get("ord_data_type") not in (5, 6) or not np.iscomplexobj(d["data"]):
            raise FRFError(f"{where}: ordinate data type {d.get('ord_data_type')} is real; an FRF record "
                           f"must be complex (5 or 6)")
        ab = int(d.get("abscissa_spec_data_type", 0))
        if ab not in _ABSCISSA_OK:
            raise FRFError(f"{where}: abscissa specific data type {ab} is not a frequency (expected 18, or 0)")
        ab_units = str(d.get("abscissa_axis_units_lab", "")).strip()
        if ab_units.lower() not in _ABSCISSA_UNITS_OK:
            raise FRFError(f"{where}: abscissa units {ab_units!r}; expected Hz")
        num = int(d.get("ordinate_spec_data_type", 0))
        den = int(d.get("orddenom_spec_data_type", 0))
        if den not in _DENOM_OK:
            raise FRFError(f"{where}: ordinate denominator specific data type {den}; expected a force "
                           f"(13 excitation force, 9 reaction force, or 0 unknown)")
        if num in _ORD_KIND:
            k = _ORD_KIND[num]
            if kind is not None and kind != k:
                raise FRFError(f"{where}: the record is a {k} (ordinate specific data type {num}) but "
                               f"kind={kind!r} was passed")
        elif num in _ORD_UNKNOWN:
            if kind is None:
                raise FRFError(f"{where}: ordinate specific data type {num} does not say displacement, "
                               f"velocity or acceleration; pass kind='receptance'|'mobility'|'accelerance'")
            k = kind
        else:
            raise FRFError(f"{where}: ordinate specific data type {num}; expected 8 (displacement), "
                           f"11 (velocity) or 12 (acceleration) over force")
        labels = node_labels if node_labels is not None else written
        out, s_out = _dof_label(d["rsp_node"], d["rsp_dir"], labels, f"{where} (response)")
        inp, s_in = _dof_label(d["ref_node"], d["ref_dir"], labels, f"{where} (reference)")
        node_of[_split_label(out)[0]] = int(d["rsp_node"])
        node_of[_split_label(inp)[0]] = int(d["ref_node"])
        x = np.asarray(d["x"], dtype=float)
        v = np.asarray(d["data"], dtype=complex)
        if x.shape != v.shape or x.size == 0:
            raise FRFError(f"{where}: {x.size} abscissa values for {v.size} ordinates")
        badx = np.flatnonzero(~np.isfinite(x))
        if badx.size:
            raise FRFError(f"{where}: frequency sample {int(badx[0])} is not finite")
        badv = np.flatnonzero(~np.isfinite(v))
        if badv.size:
            j = int(badv[0])
            raise FRFError(f"{where}, DOF pair {out}/{inp}: sample {j} ({x[j]:g} Hz) is not finite ({v[j]})")
        if f0 is None:
            f0, f0_rec = x, i
            if f0[0] < 0:
                raise FRFError(f"{where}: negative frequency {f0[0]:g} Hz")
            badf = np.flatnonzero(np.diff(f0) <= 0)
            if badf.size:
                j = int(badf[0]) + 1
                raise FRFError(f"{where}: frequencies must be strictly increasing (sample {j - 1}: "
                               f"{f0[j - 1]:g} Hz, sample {j}: {f0[j]:g} Hz)")
        else:
            if x.size != f0.size:
                raise FRFError(f"{where}: frequency axis has {x.size} lines, record {f0_rec} has {f0.size}")
            tol = 1e-9 * max(1.0, float(np.max(np.abs(f0))))
            off = np.flatnonzero(np.abs(x - f0) > tol)
            if off.size:
                j = int(off[0])
                raise FRFError(f"{where}: frequency axis does not match record {f0_rec} (sample {j}: "
                               f"{float(x[j]):.9g} Hz vs {float(f0[j]):.9g} Hz)")
        if (out, inp) in pairs:
            raise FRFError(f"{where}: duplicate DOF pair {out}/{inp} (also record {pair_rec[(out, inp)]})")
        in_g = str(d.get("ordinate_axis_units_lab", "")).strip().lower() in _G_LABELS
        if in_g and (k != "accelerance" or _is_rotational(out)):
            raise FRFError(f"{where}: ordinate axis units 'g' on a {k} of {out}; g is a translational "
                           f"acceleration (ordinate specific data type 12)")
        num_f = STANDARD_GRAVITY if in_g else (1.0 if _is_rotational(out) else 1.0 / length_f)
        scale = s_out * s_in * num_f * (force_f * length_f if _is_rotational(inp) else force_f)
        pairs[(out, inp)] = v * scale if scale != 1.0 else v
        pair_rec[(out, inp)] = i
        pair_kind[(out, inp)] = k

    if f0 is None:
        raise FRFError(f"{p}: no dataset 58 FRF records (dataset types found: {sorted(set(types))})")
    # convert each pair to receptance (records may mix kinds)
    if f0[0] == 0.0 and set(pair_kind.values()) - {"receptance"}:
        if not drop_zero_hz:
            q = next(q for q, kk in pair_kind.items() if kk != "receptance")
            raise FRFError(f"{p}, record {pair_rec[q]}: a 0 Hz line in a {pair_kind[q]} "
                           f"cannot be converted to receptance; remove it or pass drop_zero_hz=True")
        f0 = f0[1:]
        if f0.size == 0:
            raise FRFError(f"{p}: no frequency lines left after dropping 0 Hz")
        pairs = {q: v[1:] for q, v in pairs.items()}
    jw = 1j * 2 * np.pi * f0
    rec_pairs = {q: (v if pair_kind[q] == "receptance" else v / jw if pair_kind[q] == "mobility" else v / jw**2)
                 for q, v in pairs.items()}
    meta = {"source": str(p), "format": "uff", "file_kind": "+".join(sorted(set(pair_kind.values()))),
            "node_numbers": node_of, "skipped": skipped, "first_line_hz": float(f0[0])}
    h, outs, ins = _assemble(rec_pairs, f0.size, symmetric, str(p), missing_pairs, meta)
    try:
        return FRF(f0, h, outs, ins, "receptance", meta)
    except FRFError as e:
        raise FRFError(f"{p}: {e}") from None


def write_uff(frf: FRF, path: str | PathLike, node_labels: Mapping[int, str] | None = None, *,
              binary: bool = False) -> dict[int, str]:
    """Write an FRF as Universal File dataset 58 records (one per DOF pair), with a SI 164.

    Records are written output-major (row by row), in the FRF's own ``kind`` (ordinate
    specific data type 8/11/12 over 13, excitation force), uneven abscissa in Hz, complex
    double precision. In ASCII the abscissa has 6 significant digits (``E13.5``, fixed by the
    format) and the data 12; ``binary=True`` (58b) stores both as doubles, bit-exact.

    Parameters
    ----------
    frf : FRF
        Labels must be ``<station>.<y|z|ry|rz>``.
    path : str or path-like
        Destination, overwritten.
    node_labels : dict[int, str], optional
        Node number -> station, as for :func:`read_uff`. Default: station ``"n<k>"`` is node
        ``k``; other stations get the next free numbers in order of first appearance.
    binary : bool
        Write binary 58b records.

    Returns
    -------
    dict[int, str]
        The node map used; pass it to :func:`read_uff` to get the same labels back.

    Raises
    ------
    FRFError
        A label without a lateral direction, a station missing from ``node_labels``, or
        frequencies that ASCII rounding would make non-increasing (use ``binary=True``).
    """
    import pyuff

    p = Path(path)
    stations: list[str] = []
    for lab in frf.outputs + frf.inputs:
        st, d = _split_label(lab)
        if not st or d not in _UFF_DIR_CODES:
            raise FRFError(f"{p}: DOF label {lab!r} is not <station>.<y|z|ry|rz>")
        if st not in stations:
            stations.append(st)
    if node_labels is not None:
        inv = {}
        for k, v in node_labels.items():
            if v in inv:
                raise FRFError(f"{p}: node_labels maps nodes {inv[v]} and {k} to the same station {v!r}")
            inv[v] = int(k)
        for st in stations:
            if st not in inv:
                raise FRFError(f"{p}: station {st!r} not in node_labels (values: {sorted(inv)})")
        nodes = {st: inv[st] for st in stations}
    else:
        nodes = {}
        for st in stations:
            m = re.fullmatch(r"n(\d+)", st)
            if m:
                nodes[st] = int(m.group(1))
        nxt = max(nodes.values(), default=0) + 1
        for st in stations:
            if st not in nodes:
                nodes[st] = nxt
                nxt += 1
    if not binary:
        fr = np.array([float("%13.5e" % x) for x in frf.freq_hz])
        if fr.size > 1 and np.any(np.diff(fr) <= 0):
            j = int(np.flatnonzero(np.diff(fr) <= 0)[0]) + 1
            raise FRFError(f"{p}: frequencies {float(frf.freq_hz[j - 1]):.9g} and {float(frf.freq_hz[j]):.9g} Hz coincide at "
                           f"the 6 significant digits of an ASCII UFF abscissa; use binary=True")
    if frf.nf < 2:
        raise FRFError(f"{p}: a UFF dataset 58 record needs at least 2 frequency lines (pyuff)")
    sets = [{"type": 164, "units_code": 1, "units_description": "SI", "temp_mode": 1,
             "length": 1.0, "force": 1.0, "temp": 1.0, "temp_offset": 273.15}]
    ords = {"receptance": ("m", 8), "mobility": ("m/s", 11), "accelerance": ("m/s^2", 12)}
    olab, ospec = ords[frf.kind]
    x = np.array(frf.freq_hz, dtype=float)
    for a, o in enumerate(frf.outputs):
        for b, i in enumerate(frf.inputs):
            so, do = _split_label(o)
            si, di = _split_label(i)
            sets.append(pyuff.prepare_58(
                binary=1 if binary else 0, id1=f"rotormj {frf.kind} {o}/{i}"[:80], id2="NONE",
                id3="NONE", id4="NONE", id5="NONE", func_type=4, ver_num=0, load_case_id=0,
                rsp_ent_name=so[:10], rsp_node=nodes[so], rsp_dir=_UFF_DIR_CODES[do],
                ref_ent_name=si[:10], ref_node=nodes[si], ref_dir=_UFF_DIR_CODES[di],
                abscissa_spacing=0, abscissa_spec_data_type=18, abscissa_axis_units_lab="Hz",
                ordinate_spec_data_type=ospec, ordinate_axis_units_lab=olab,
                orddenom_spec_data_type=13, orddenom_axis_units_lab="N",
                data=np.array(frf.h[:, a, b], dtype=complex), x=x))
    if p.exists():
        p.unlink()
    try:
        with warnings.catch_warnings():
            # pyuff's binary 58b writer leaves file objects open; close them here, silently
            warnings.simplefilter("ignore", ResourceWarning)
            pyuff.UFF(str(p)).write_sets(sets, mode="overwrite")
            if binary:
                gc.collect()
    except Exception as e:
        raise FRFError(f"{p}: pyuff could not write the file ({e})") from None
    return {n: st for st, n in nodes.items()}


# ----------------------------------------------------------------------------------------- npz

_NPZ_KEYS = ("freq_hz", "h", "outputs", "inputs", "kind")


def write_npz(frf: FRF, path: str | PathLike) -> None:
    """Write an FRF losslessly to ``.npz`` (no pickles).

    Keys: ``freq_hz`` float64 (nf,), ``h`` complex128 (nf, n_out, n_in), ``outputs`` and
    ``inputs`` unicode (n_out,), (n_in,), ``kind`` unicode scalar. ``meta`` is not stored.
    """
    np.savez(Path(path), freq_hz=np.asarray(frf.freq_hz, dtype=np.float64),
             h=np.asarray(frf.h, dtype=np.complex128), outputs=np.array(frf.outputs, dtype=str),
             inputs=np.array(frf.inputs, dtype=str), kind=np.array(frf.kind, dtype=str))


def read_npz(path: str | PathLike, *, drop_zero_hz: bool = False) -> FRF:
    """Read an FRF written by :func:`write_npz` (``allow_pickle=False``).

    Parameters
    ----------
    path : str or path-like
    drop_zero_hz : bool
        As in :func:`read_csv`, for stored mobilities/accelerances.

    Returns
    -------
    FRF
        Receptance (a stored receptance comes back bit-exact), shape (nf, n_out, n_in).

    Raises
    ------
    FRFError
        Naming the missing or malformed key.
    """
    import zipfile
    import zlib

    p = Path(path)
    if not p.is_file():
        raise FRFError(f"{p}: no such file" if not p.exists() else f"{p}: not a regular file")
    try:
        z = np.load(p, allow_pickle=False)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
        raise FRFError(f"{p}: not a readable .npz ({excerpt(e, 120)})") from None
    if not isinstance(z, np.lib.npyio.NpzFile):
        raise FRFError(f"{p}: a single .npy array, not an .npz archive of the keys {list(_NPZ_KEYS)} "
                       "(write it with rotormj.frf.io.write_npz)")
    with z:
        missing = [k for k in _NPZ_KEYS if k not in z.files]
        if missing:
            raise FRFError(f"{p}: missing key(s) {missing}; expected {list(_NPZ_KEYS)}")
        try:
            arr = {k: z[k] for k in _NPZ_KEYS}
        except ValueError as e:  # object arrays need pickles
            raise FRFError(f"{p}: a key holds Python objects, which are not read ({excerpt(e, 120)})") from None
        except (OSError, EOFError, zipfile.BadZipFile, zlib.error) as e:
            raise FRFError(f"{p}: a damaged member in the archive ({excerpt(e, 120)})") from None
    for k in ("outputs", "inputs"):
        if arr[k].ndim != 1 or arr[k].dtype.kind != "U":
            raise FRFError(f"{p}, key {k!r}: expected a 1-D unicode array, got {arr[k].dtype} {arr[k].shape}")
    if arr["kind"].ndim != 0 or arr["kind"].dtype.kind != "U":
        raise FRFError(f"{p}, key 'kind': expected a unicode scalar, got {arr['kind'].dtype} {arr['kind'].shape}")
    if arr["freq_hz"].dtype.kind not in "fiu":
        raise FRFError(f"{p}, key 'freq_hz': expected real numbers, got {arr['freq_hz'].dtype}")
    if arr["h"].dtype.kind not in "cfiu":
        raise FRFError(f"{p}, key 'h': expected complex numbers, got {arr['h'].dtype}")
    kind = str(arr["kind"])
    if kind not in _KINDS:
        raise FRFError(f"{p}, key 'kind': expected one of {', '.join(_KINDS)}, got {kind!r}")
    f = np.asarray(arr["freq_hz"], dtype=float)
    zero_where = f"{p}, key 'freq_hz'"
    return _to_receptance(f, arr["h"], tuple(str(s) for s in arr["outputs"]),
                          tuple(str(s) for s in arr["inputs"]), kind, drop_zero_hz, str(p), zero_where,
                          {"source": str(p), "format": "npz", "file_kind": kind})


# ------------------------------------------------------------------------------------ dispatch

_READERS = {".csv": read_csv, ".uff": read_uff, ".unv": read_uff, ".npz": read_npz}
_WRITERS = {".csv": write_csv, ".uff": write_uff, ".unv": write_uff, ".npz": write_npz}


def read_frf(path: str | PathLike, **kw) -> FRF:
    """Read an FRF file, choosing the reader by suffix (case-insensitive).

    ``.csv`` -> :func:`read_csv`, ``.uff`` / ``.unv`` -> :func:`read_uff`, ``.npz`` ->
    :func:`read_npz`; keyword arguments go to that reader. Returns a receptance (SI).

    Raises
    ------
    FRFError
        Other suffixes, or a keyword the chosen reader does not take.
    """
    p = Path(path)
    reader = _READERS.get(p.suffix.lower())
    if reader is None:
        raise FRFError(f"{p}: unknown FRF file type {p.suffix!r}; expected .csv, .uff, .unv or .npz")
    try:
        return reader(p, **kw)
    except TypeError as e:
        if "argument" in str(e):
            raise FRFError(f"{p}: {reader.__name__}: {e}") from None
        raise


def write_frf(frf: FRF, path: str | PathLike, **kw):
    """Write an FRF, choosing the writer by suffix (as :func:`read_frf`); returns its result."""
    p = Path(path)
    writer = _WRITERS.get(p.suffix.lower())
    if writer is None:
        raise FRFError(f"{p}: unknown FRF file type {p.suffix!r}; expected .csv, .uff, .unv or .npz")
    return writer(frf, p, **kw)
