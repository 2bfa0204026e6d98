"""Shared pieces of the API: case coercion, argument checks, JSON-ready documents.

Every API function checks its own arguments (the CLI's option ranges) so that a script gets
the same :class:`~rotormj.errors.RotormjError` a command line would, naming the argument.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Mapping, Sequence, Union

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import RotormjError

RPM = math.pi / 30.0  # rad/s per rpm

#: What every API function accepts as its case: a :class:`~rotormj.case.schema.Case`, a case
#: file path, TOML text, a dict shaped like the TOML, or None (the built-in reference pump).
CaseLike = Union[Case, str, Path, Mapping[str, Any], None]
PathLike = Union[str, Path]


def as_case(case: CaseLike) -> Case:
    from rotormj.api.case import load_case  # noqa: PLC0415  (case.py imports this module)

    return case if isinstance(case, Case) else load_case(case)


def jsonable(o: Any) -> Any:
    """``o`` with numpy scalars/arrays, tuples and Paths turned into JSON types (lists, floats)."""
    if isinstance(o, dict) or isinstance(o, Mapping):
        return {str(k): jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [jsonable(v) for v in o]
    if isinstance(o, np.ndarray):
        return jsonable(o.tolist())
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, Path):
        return str(o)
    return o


def dumps(doc: Mapping) -> str:
    """The JSON text the CLI prints for ``--json`` (no NaN: a NaN is a bug, not a number)."""
    return json.dumps(jsonable(doc), indent=1, allow_nan=False)


class CommandResult:
    """Base of the API's result objects: ``to_dict()`` is the CLI's ``--json`` document."""

    def _doc(self) -> dict:  # pragma: no cover - every result defines it
        raise NotImplementedError

    def to_dict(self) -> dict:
        """The JSON document of the matching CLI command's ``--json`` (plain lists, floats, str)."""
        return jsonable(self._doc())

    def to_json(self) -> str:
        """:meth:`to_dict` as the JSON text the CLI prints."""
        return dumps(self._doc())


# ----------------------------------------------------------------------------- argument checks
def _is_num(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def check_number(name: str, v, *, minimum: float | None = None, open_min: bool = False) -> float:
    """``v`` as a finite float, or a RotormjError naming ``name``."""
    if not _is_num(v) or not math.isfinite(float(v)):
        raise RotormjError(f"{name}: expected a finite number, got {v!r}")
    v = float(v)
    if minimum is not None and (v < minimum or (open_min and v == minimum)):
        raise RotormjError(f"{name}: expected a number {'>' if open_min else '>='} {minimum:g}, got {v:g}")
    return v


def check_optional_number(name: str, v, **kw) -> float | None:
    return None if v is None else check_number(name, v, **kw)


def check_int(name: str, v, minimum: int) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise RotormjError(f"{name}: expected an integer >= {minimum}, got {v!r}")
    if v < minimum:
        raise RotormjError(f"{name}: expected an integer >= {minimum}, got {v}")
    return int(v)


def check_optional_int(name: str, v, minimum: int) -> int | None:
    return None if v is None else check_int(name, v, minimum)


def check_labels(name: str, v: str | Sequence[str]) -> tuple[str, ...]:
    """One label or a sequence of them."""
    labels = (v,) if isinstance(v, str) else tuple(v)
    if not labels or not all(isinstance(x, str) for x in labels):
        raise RotormjError(f"{name}: expected one or more labels (str), got {v!r}")
    return labels


def check_choice(name: str, v, choices: Sequence[str]) -> str:
    if v not in choices:
        raise RotormjError(f"{name}: expected one of {', '.join(choices)}, got {v!r}")
    return v


def check_force(force) -> bool:
    if not isinstance(force, bool):
        raise RotormjError(f"force: expected True or False, got {force!r}")
    return force


def case_inputs(case) -> list:
    """The input files of a case argument (a path): never overwritten by an output."""
    return [case] if isinstance(case, (str, Path)) and "\n" not in str(case) and Path(case).is_file() else []


def check_outputs(*, force: bool = False, files: Sequence = (), dirs: Sequence = (), inputs: Sequence = ()) -> None:
    """Check every output path before any work (:mod:`rotormj.outputs`: the one overwrite rule).

    The API functions call this first, and the CLI calls it before it parses more than its
    options, so a script and the command line get the same :class:`~rotormj.outputs.OutputError`.

    Parameters
    ----------
    force : bool
        Overwrite existing output files (``--force``); an input is never overwritten.
    files, dirs : sequence of (name, path or None)
        Output files and directories, named as the CLI option (``"--plot"``): the message the
        CLI prints.
    inputs : sequence of path
        The command's input files.
    """
    from rotormj.outputs import check_output_dir, check_output_file  # noqa: PLC0415

    force = check_force(force)
    ins = [i for i in inputs if i]
    for what, path in files:
        if path is not None and path is not False:
            check_output_file(path, overwrite=force, inputs=ins, what=what)
    for what, path in dirs:
        if path is not None:
            check_output_dir(path, inputs=ins, what=what)


def speed_range(from_rpm: float, to_rpm: float, to_defaulted: bool = False) -> tuple[float, float]:
    """An increasing speed range, rpm (a reversed one would give descending axes).

    ``to_defaulted``: ``to_rpm`` is the case's default top speed, not the caller's (the
    message says so).  The CLI prints the same message (it does not check the range itself).
    """
    lo = check_number("from_rpm", from_rpm, minimum=0.0)
    hi = check_number("to_rpm", to_rpm, minimum=0.0, open_min=True)
    if hi <= lo:
        why = (" (the case's default top speed: [runup] stop_rpm, at least 1.25 x the maximum continuous speed; "
               "give --to-rpm)") if to_defaulted else ""
        # both spellings: the keyword a script passed and the option a command line gave
        raise RotormjError(f"to_rpm (--to-rpm): must exceed from_rpm (--from-rpm) {lo:g} rpm, got {hi:g}{why}")
    return lo, hi


def freq_grid(to_hz: float, lines: int, low_hz: float | None = None) -> np.ndarray:
    """``lines`` lines up to ``to_hz``; no 0 Hz line: free-free substructures are singular there.

    ``low_hz``: the lowest frequency of measured data the lines must stay inside (a support
    FRF file starting at 0.5 Hz); the first line is then ``max(to_hz / lines, low_hz)``."""
    lo = to_hz / lines
    if low_hz is not None and lo < low_hz < to_hz:
        lo = float(low_hz)
    return np.linspace(lo, to_hz, lines)


def peaks(x: np.ndarray, y: np.ndarray, xname: str, yname: str) -> list[dict]:
    """Local maxima of ``y`` over ``x`` as ``[{xname: x, yname: y}, ...]``."""
    from scipy.signal import find_peaks  # noqa: PLC0415

    k, _ = find_peaks(np.asarray(y))
    return [{xname: float(x[i]), yname: float(y[i])} for i in k]


def slug(name: str) -> str:
    """A file-name-safe lower-case form of a case name (default log and MJCF names)."""
    import re  # noqa: PLC0415

    return re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_").lower() or "case"


def read_user_support(c: Case, files, node_map=None, pairs: str | None = None, notes=None):
    """Support FRF files a user passes to a command, read as the case's own support would be.

    Parameters
    ----------
    c : Case
        Gives the node map and pair rule when the call does not (only a ``source = "frf"`` support).
    files : path or sequence of paths
    node_map : str ``"11=de,12=pe"``, mapping int -> str, or None
    pairs : ``"fill"`` | ``"strict"`` | None (the case's, else ``"fill"``)
    notes : callable(str) or None
        Receives what was filled, skipped or averaged.

    Returns
    -------
    rotormj.frf.assemble.SupportData
    """
    from rotormj.frf.assemble import parse_node_map  # noqa: PLC0415
    from rotormj.supports.sources import read_support_cached  # noqa: PLC0415

    files = [files] if isinstance(files, (str, Path)) else list(files)
    sp = c.support if c.support is not None and c.support.source == "frf" else None
    if node_map:
        nodes = parse_node_map(node_map) if isinstance(node_map, str) else dict(node_map)
    else:
        nodes = dict(sp.nodes) if sp else {}
    sd = read_support_cached(files, nodes, pairs or (sp.pairs if sp else "fill"))
    if notes is not None:
        for n in sd.notes:
            notes(n)
    return sd
