"""Cases for scripts: load from a file, TOML text or a dict; change by parameter path."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from rotormj.api._common import CaseLike, PathLike
from rotormj.case.schema import Case
from rotormj.errors import CaseError


def load_case(source: CaseLike = None, *, base_dir: PathLike | None = None) -> Case:
    """A validated case from a file, TOML text, a dict, or the built-in reference pump.

    Parameters
    ----------
    source : Case, str, Path, dict or None
        ``None``: the built-in reference pump on its pedestal support (what every CLI command
        uses without a CASE argument).  A :class:`Path`, or a ``str`` without a newline: a case
        file.  A ``str`` with a newline (or starting with ``[``): TOML text.  A dict: the
        parsed TOML document (``{"case": {"name": ...}, "shaft": [...], ...}``).  A Case is
        returned as it is.
    base_dir : path, optional
        Where relative paths inside TOML text or a dict start (``[support] file``); default
        the current directory.  A case file's paths start at its own directory.

    Returns
    -------
    Case

    Raises
    ------
    CaseError
        ``key.path: problem`` for the first problem found (the message the CLI prints).
    """
    from rotormj.case import loader  # noqa: PLC0415
    from rotormj.case.writer import case_to_toml  # noqa: PLC0415

    if source is None or isinstance(source, Case):
        return loader.load_case(None) if source is None else source
    bd = Path(base_dir) if base_dir is not None else None
    if isinstance(source, Mapping):
        case = loader.case_from_dict(copy.deepcopy(_plain(source)), base_dir=bd)
        # the text a run-up attaches to its log (review --predict and --extract-case read it)
        return case.replace(source_text=case_to_toml(case))
    if isinstance(source, str) and ("\n" in source or source.lstrip().startswith("[")):
        try:
            data = tomllib.loads(source)
        except tomllib.TOMLDecodeError as e:
            raise CaseError("<case>", f"not valid TOML: {e}") from None
        return loader.case_from_dict(data, base_dir=bd).replace(source_text=source)
    if isinstance(source, (str, Path)):
        return loader.load_case(source)
    raise CaseError("", f"expected a case file path, TOML text, a dict or a Case, got {type(source).__name__}")


def with_values(case: CaseLike, values: Mapping[str, Any] | None = None, /, *,
                scale: Mapping[str, float] | None = None) -> Case:
    """A copy of ``case`` with values set (or scaled) by the sweeps' parameter paths.

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        The base case (see :func:`load_case`); it is not changed.
    values : mapping of str to value, optional
        Parameter path -> new value, e.g. ``{"bearing[ib].k_yy_n_per_m": 2e8}``.  Paths are
        those of a study's ``[vary]`` table (docs/sweeps.md): dotted case-file keys with
        ``[index]``, ``[name]`` or ``[*]`` selectors on arrays of tables, quoted keys for
        labels with dots (``support.chains."ib.y".stiffness_n_per_m``).  Values are in the
        case file's units (SI; rpm where the key says so).  A scalar set on an array key
        fills the array.
    scale : mapping of str to float, optional
        Parameter path -> factor the existing value is multiplied by (applied after
        ``values``), e.g. ``{"bearing[*].k_zz_n_per_m": 0.5}``.

    Returns
    -------
    Case
        Validated again, like the loaded file would be.

    Raises
    ------
    CaseError
        Naming the path: an unknown key (with a did-you-mean), a selector that matches
        nothing, or a value the case rejects.

    Examples
    --------
    >>> import rotormj
    >>> soft = rotormj.with_values(None, {"bearing[ib].k_yy_n_per_m": 5e7})
    >>> float(soft.bearings[0].k_n_per_m[0, 0])
    50000000.0
    """
    from rotormj.case.loader import case_from_dict  # noqa: PLC0415
    from rotormj.case.writer import case_to_toml  # noqa: PLC0415
    from rotormj.sweep.study import StudyError, apply_path  # noqa: PLC0415

    base = load_case(case)
    data, base_dir = _editable(base)
    for mapping, is_scale in ((values or {}, False), (scale or {}, True)):
        for path, v in mapping.items():
            v = _plain(v)
            if is_scale and not _finite_number(v):
                raise CaseError(str(path), f"scale factor: expected a finite number, got {v!r}")
            try:
                apply_path(data, str(path), v, str(path), scale=is_scale)
            except StudyError as e:
                raise CaseError(str(path), e.problem) from None
    new = case_from_dict(data, base_dir=base_dir)
    return new.replace(source_text=case_to_toml(new))


def _editable(case: Case) -> tuple[dict, Path | None]:
    """The TOML document to edit for ``case`` and the directory its relative paths start from.

    Its own source text when that still describes it (as a study edits its base case's text,
    so a path means the same in both; ``Case.replace`` keeps a stale text, hence the check),
    else the canonical TOML of the object.
    """
    from rotormj.case.loader import case_from_dict  # noqa: PLC0415
    from rotormj.case.writer import case_to_toml  # noqa: PLC0415

    if case.source_text:
        sp = case.source_path
        base_dir = Path(sp).parent if sp and not sp.startswith("<") else None
        try:
            data = tomllib.loads(case.source_text)
            if case_from_dict(copy.deepcopy(data), base_dir=base_dir) == case:
                return data, base_dir
        except (tomllib.TOMLDecodeError, CaseError):
            pass
    data = tomllib.loads(case_to_toml(case))
    if case_from_dict(copy.deepcopy(data)) != case:
        raise CaseError("", "this case cannot be written to TOML exactly (case_to_toml misses a setting), so it "
                        "cannot be changed by parameter path; load it from its file instead")
    return data, None


def _finite_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _plain(v):
    """numpy scalars/arrays and tuples as the plain numbers and lists tomllib would give."""
    if isinstance(v, Mapping):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, np.generic):
        return v.item()
    return v
