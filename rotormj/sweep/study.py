"""Study files: the base case, the parameters to vary, what to run; point generation.

A study file is TOML (format in docs/sweeps.md)::

    [study]
    name = "bearing stiffness"
    case = "pump.toml"          # relative to the study file; omitted: the built-in reference case
    seed = 1                    # for the random draws
    combine = "grid"            # or "zip"

    [vary]
    "bearing[ib].k_yy_n_per_m" = {scale = [0.5, 1, 2]}
    "unbalance[0].phase_deg" = {uniform = [0, 360], samples = 64}

    [run]
    analyses = ["campbell", "unbalance"]

A point is applied by editing the base case's parsed TOML (``tomllib`` of
``case.source_text``) and validating it again with :func:`~rotormj.case.loader.case_from_dict`,
so a value the case rejects gives the loader's message naming the key.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import itertools
import json
import math
import re
import tomllib
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rotormj.case.loader import case_from_dict, reference_case_text
from rotormj.case.schema import Case
from rotormj.case.writer import case_to_toml
from rotormj.errors import CaseError, RotormjError

ANALYSES = ("modal", "campbell", "unbalance", "coupling", "runup")
MODES_DETERMINISTIC = ("values", "scale", "range", "logrange")
MODES_RANDOM = ("uniform", "normal")
_SPEC_KEYS = (*MODES_DETERMINISTIC, *MODES_RANDOM, "samples", "relative", "with")
_STUDY_KEYS = ("name", "case", "seed", "combine", "description")
_RUN_KEYS = ("analyses", "model", "from_rpm", "to_rpm", "speeds", "modes", "modal_speed_rpm", "criticals", "stations",
             "min_operating_rpm", "max_continuous_rpm", "amplitude_limit_um", "runup")
_RUNUP_KEYS = ("start_rpm", "stop_rpm", "rate_rpm_per_s", "dwell_s", "segments", "timestep_s", "record_rate_hz",
               "keep_log")


class StudyError(RotormjError, ValueError):
    """A malformed study file; the message starts with the key path in the study file."""

    def __init__(self, path: str, problem: str):
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}" if path else problem)


# ----------------------------------------------------------------------------- parameter paths
_SEG = re.compile(r'\s*(?:"([^"]*)"|([A-Za-z_][A-Za-z0-9_]*))\s*(?:\[\s*([^\]]*?)\s*\])?\s*')


def parse_path(path: str) -> list[tuple[str, str | None]]:
    """``'bearing[ib].k_yy_n_per_m'`` -> ``[('bearing', 'ib'), ('k_yy_n_per_m', None)]``.

    Segments are bare or double-quoted keys separated by dots, each optionally followed by a
    selector ``[i]`` (index), ``[name]`` (the array-of-tables entry with that ``name``) or
    ``[*]`` (every entry).
    """
    out, i = [], 0
    while True:
        m = _SEG.match(path, i)
        if not m or m.end() == i:
            raise StudyError(f'vary."{path}"', f"cannot parse the parameter path at {path[i:]!r}; "
                             'expected keys like bearing[ib].k_yy_n_per_m or support.chains."ib.y".stiffness_n_per_m')
        out.append((m.group(1) if m.group(1) is not None else m.group(2), m.group(3)))
        i = m.end()
        if i == len(path):
            return out
        if path[i] != ".":
            raise StudyError(f'vary."{path}"', f"expected '.' at {path[i:]!r}")
        i += 1


def _hint(word: str, options) -> str:
    options = [str(o) for o in options]
    close = difflib.get_close_matches(str(word), options, n=1, cutoff=0.5)
    if close:
        return f"; did you mean {close[0]!r}?"
    return f"; available: {', '.join(options)}" if options else ""


def _fmt(segs) -> str:
    out = []
    for k, s in segs:
        key = f'"{k}"' if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", k) else k
        out.append(key + (f"[{s}]" if s is not None else ""))
    return ".".join(out)


def resolve(data: dict, path: str, where: str) -> list[tuple[Any, Any, str]]:
    """Targets of ``path`` in the case dict: (container, key, case key path), one per match.

    Raises :class:`StudyError` naming ``where`` (the study key) with a did-you-mean.
    """
    segs = parse_path(path)
    cur = [(data, "")]
    for n, (key, sel) in enumerate(segs):
        last = n == len(segs) - 1
        nxt = []
        for node, cpath in cur:
            if not isinstance(node, dict):
                raise StudyError(where, f"{cpath or 'the case'} is not a table; cannot take key {key!r}")
            qk = key if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", key) else f'"{key}"'
            kpath = f"{cpath}.{qk}" if cpath else qk
            if key not in node:
                if last and sel is None:
                    nxt.append((node, key, kpath))  # a new leaf: the loader checks that it is allowed
                    continue
                raise StudyError(where, f"the case has no {kpath!r}{_hint(key, node.keys())}")
            if sel is None:
                if last:
                    nxt.append((node, key, kpath))
                else:
                    nxt.append((node[key], kpath))
                continue
            arr = node[key]
            if not isinstance(arr, list):
                raise StudyError(where, f"{kpath} is not an array; drop the selector [{sel}]")
            if sel == "*":
                idx = list(range(len(arr)))
            elif re.fullmatch(r"-?\d+", sel):
                i = int(sel)
                if not -len(arr) <= i < len(arr):
                    raise StudyError(where, f"{kpath}[{i}]: index out of range ({len(arr)} entries)")
                idx = [i % len(arr)]
            else:
                names = [e.get("name") if isinstance(e, dict) else None for e in arr]
                # entries without a name get the loader's default names
                names = [nm if nm is not None else f"{key}{j}" for j, nm in enumerate(names)]
                if sel not in names:
                    raise StudyError(where, f"no {key} named {sel!r}{_hint(sel, names)}")
                idx = [names.index(sel)]
            for i in idx:
                if last:
                    nxt.append((arr, i, f"{kpath}[{i}]"))
                else:
                    nxt.append((arr[i], f"{kpath}[{i}]"))
        cur = nxt
    return cur


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def apply_path(data: dict, path: str, value: Any, where: str, *, scale: bool = False) -> dict:
    """Set (or, with ``scale``, multiply) every target of ``path`` in the case dict ``data``
    in place; returns {case key path: new value}.

    A scalar set on an array key fills the array; a list replaces it.  The sweeps and
    :func:`rotormj.with_values` share this, so a path means the same in a study and a script.
    """
    applied = {}
    for node, key, cpath in resolve(data, path, where):
        old = node[key] if (isinstance(node, list) or key in node) else None
        if scale:
            if old is None:
                raise StudyError(where, f"{cpath} is not in the base case: nothing to scale"
                                 f"{_hint(key, node.keys())} (or give values instead)")
            new = [x * value for x in old] if isinstance(old, list) else old * value
        else:
            new = value if isinstance(value, list) else [value] * len(old) if isinstance(old, list) else value
        node[key] = new
        applied[cpath] = new
    return applied


# ----------------------------------------------------------------------------- parameters
@dataclass(frozen=True)
class Parameter:
    """One varied quantity: a column of the results table.

    ``mode`` is one of values / scale / range / logrange / uniform / normal; ``values`` the
    numbers it takes (for scale and ``relative`` draws: the factors); ``paths`` every parameter
    path set to that number (the key and its ``with`` list).
    """

    name: str
    mode: str
    values: tuple
    paths: tuple
    relative: bool = False

    @property
    def random(self) -> bool:
        return self.mode in MODES_RANDOM


#: Most points a study may have (each point is at least a Campbell diagram: ~1 s).  Counted from
#: the parameter sizes before any point is built (docs/sweeps.md).
MAX_POINTS = 100_000


def _seed_for(seed: int, name: str) -> np.random.Generator:
    # one stream per parameter name: adding a parameter leaves the others' draws unchanged
    return np.random.default_rng([int(seed), zlib.crc32(name.encode())])


def _parse_parameter(name: str, spec: Any, seed: int) -> Parameter:
    where = f'vary."{name}"'
    if not isinstance(spec, dict):
        if isinstance(spec, list):
            spec = {"values": spec}
        else:
            raise StudyError(where, "expected a table such as {values = [...]}, {scale = [...]}, {range = [start, stop, n]}, "
                             "{logrange = [start, stop, n]}, {uniform = [lo, hi], samples = N} or {normal = [mean, sd], samples = N}")
    for k in spec:
        if k not in _SPEC_KEYS:
            raise StudyError(f"{where}.{k}", f"unknown key{_hint(k, _SPEC_KEYS)}")
    modes = [k for k in spec if k in MODES_DETERMINISTIC + MODES_RANDOM]
    if len(modes) != 1:
        raise StudyError(where, f"give exactly one of {', '.join(MODES_DETERMINISTIC + MODES_RANDOM)}"
                         + (f" (got {', '.join(modes)})" if modes else ""))
    mode = modes[0]
    arg = spec[mode]
    p = f"{where}.{mode}"
    if not isinstance(arg, list) or not arg or not all(_num(x) and math.isfinite(x) for x in arg):
        raise StudyError(p, f"expected a non-empty list of finite numbers, got {arg!r}")
    relative = spec.get("relative", False)
    if not isinstance(relative, bool):
        raise StudyError(f"{where}.relative", f"expected true or false, got {relative!r}")
    samples = spec.get("samples")
    if mode in MODES_RANDOM:
        if not (isinstance(samples, int) and not isinstance(samples, bool) and samples >= 1):
            raise StudyError(f"{where}.samples", f"{mode} draws need samples = N (an integer >= 1), got {samples!r}")
        if samples > MAX_POINTS:
            raise StudyError(f"{where}.samples", f"{samples} draws; a study has at most {MAX_POINTS} points")
        if len(arg) != 2:
            raise StudyError(p, f"expected two numbers, got {len(arg)}")
        rng = _seed_for(seed, name)
        if mode == "uniform":
            lo, hi = arg
            if not hi > lo:
                raise StudyError(p, f"expected [low, high] with high > low, got {arg}")
            vals = rng.uniform(lo, hi, samples)
        else:
            mean, sd = arg
            if not sd >= 0:
                raise StudyError(p, f"the standard deviation must be >= 0, got {sd:g}")
            vals = rng.normal(mean, sd, samples)
    else:
        if samples is not None:
            raise StudyError(f"{where}.samples", f"samples goes with uniform or normal draws, not {mode}")
        if relative:
            raise StudyError(f"{where}.relative", "relative goes with uniform or normal draws (use scale for factors)")
        if mode in ("range", "logrange"):
            if len(arg) != 3 or not (isinstance(arg[2], int) or float(arg[2]).is_integer()) or arg[2] < 1:
                raise StudyError(p, f"expected [start, stop, n] with an integer n >= 1, got {arg}")
            a, b, n = float(arg[0]), float(arg[1]), int(arg[2])
            if n > MAX_POINTS:
                raise StudyError(p, f"{n} values; a study has at most {MAX_POINTS} points")
            if mode == "logrange":
                if not (a > 0 and b > 0):
                    raise StudyError(p, f"logrange needs start and stop > 0, got {arg}")
                vals = np.geomspace(a, b, n)
            else:
                vals = np.linspace(a, b, n)
        else:
            vals = np.array(arg, dtype=float)
    extra = spec.get("with", [])
    if not isinstance(extra, list) or not all(isinstance(s, str) for s in extra):
        raise StudyError(f"{where}.with", f"expected a list of parameter paths, got {extra!r}")
    return Parameter(name, mode, tuple(float(v) for v in vals), (name, *extra), relative)


# ----------------------------------------------------------------------------- run options
@dataclass(frozen=True)
class RunOptions:
    """The ``[run]`` table (defaults in docs/sweeps.md)."""

    analyses: tuple = ("campbell", "unbalance")
    model: str = "auto"
    from_rpm: float = 0.0
    to_rpm: float | None = None
    speeds: int = 400
    modes: int = 6
    modal_speed_rpm: float = 0.0
    criticals: int = 4
    stations: tuple | None = None
    min_operating_rpm: float | None = None
    max_continuous_rpm: float | None = None
    amplitude_limit_um: float | None = None
    runup: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__}
        d["analyses"] = list(self.analyses)
        d["stations"] = None if self.stations is None else list(self.stations)
        d["runup"] = dict(sorted(self.runup.items()))
        return d


def _parse_run(t: Any) -> RunOptions:
    if t is None:
        return RunOptions()
    if not isinstance(t, dict):
        raise StudyError("run", "expected a table")
    for k in t:
        if k not in _RUN_KEYS:
            raise StudyError(f"run.{k}", f"unknown key{_hint(k, _RUN_KEYS)}")
    kw: dict[str, Any] = {}
    if "analyses" in t:
        a = t["analyses"]
        if not isinstance(a, list) or not a or not all(isinstance(x, str) for x in a):
            raise StudyError("run.analyses", f"expected a list among {', '.join(ANALYSES)}")
        for x in a:
            if x not in ANALYSES:
                raise StudyError("run.analyses", f"unknown analysis {x!r}{_hint(x, ANALYSES)}")
        kw["analyses"] = tuple(dict.fromkeys(a))
    if "model" in t:
        if t["model"] not in ("auto", "rotor", "improved", "full"):
            raise StudyError("run.model", f"expected auto, rotor, improved or full, got {t['model']!r}")
        kw["model"] = t["model"]
    for k in ("from_rpm", "to_rpm", "modal_speed_rpm", "min_operating_rpm", "max_continuous_rpm", "amplitude_limit_um"):
        if k in t:
            v = t[k]
            if not _num(v) or not math.isfinite(v) or v < 0 or (k in ("to_rpm", "amplitude_limit_um") and v <= 0):
                raise StudyError(f"run.{k}", f"expected a number {'> 0' if k in ('to_rpm', 'amplitude_limit_um') else '>= 0'}, got {v!r}")
            kw[k] = float(v)
    for k, lo in (("speeds", 8), ("modes", 1), ("criticals", 1)):
        if k in t:
            v = t[k]
            if not isinstance(v, int) or isinstance(v, bool) or v < lo:
                raise StudyError(f"run.{k}", f"expected an integer >= {lo}, got {v!r}")
            kw[k] = v
    if "stations" in t:
        s = t["stations"]
        if not isinstance(s, list) or not s or not all(isinstance(x, str) for x in s):
            raise StudyError("run.stations", "expected a list of station names")
        kw["stations"] = tuple(s)
    if "runup" in t:
        r = t["runup"]
        if not isinstance(r, dict):
            raise StudyError("run.runup", "expected a table")
        for k, v in r.items():
            if k not in _RUNUP_KEYS:
                raise StudyError(f"run.runup.{k}", f"unknown key{_hint(k, _RUNUP_KEYS)}")
            if k == "keep_log":
                if not isinstance(v, bool):
                    raise StudyError(f"run.runup.{k}", f"expected true or false, got {v!r}")
            elif k == "segments":
                if not isinstance(v, int) or isinstance(v, bool) or v < 2:
                    raise StudyError(f"run.runup.{k}", f"expected an integer >= 2, got {v!r}")
            elif not _num(v) or not math.isfinite(v) or v < 0 or (k in ("rate_rpm_per_s", "timestep_s", "record_rate_hz") and v <= 0):
                raise StudyError(f"run.runup.{k}", f"expected a positive number, got {v!r}")
        kw["runup"] = dict(r)
    ro = RunOptions(**kw)
    if ro.to_rpm is not None and ro.to_rpm <= ro.from_rpm:
        raise StudyError("run.to_rpm", f"must exceed from_rpm ({ro.from_rpm:g}), got {ro.to_rpm:g}")
    return ro


# ----------------------------------------------------------------------------- the study
@dataclass(frozen=True)
class Point:
    """One point of a study: its index, parameter values and the case it gives.

    ``case`` is None and ``error`` set when the edited case does not validate (the point
    is recorded as failed).  ``key`` is the point's result key: sha256 of the canonical case
    TOML (:func:`~rotormj.case.writer.case_to_toml`) and the run options.
    """

    index: int
    params: dict
    applied: dict
    key: str
    case_toml: str | None
    error: str | None = None


@dataclass(frozen=True)
class Study:
    name: str
    base_text: str
    base_dir: str | None
    base_path: str | None
    parameters: tuple
    run: RunOptions
    seed: int
    combine: str
    source_path: str | None = None

    @property
    def base_data(self) -> dict:
        return tomllib.loads(self.base_text)

    def base_case(self) -> Case:
        return _build(self.base_data, self.base_dir, self.base_text)

    @property
    def n_points(self) -> int:
        """Number of points, counted without building them (grid: product of the sizes)."""
        if self.combine == "zip":
            return max((len(p.values) for p in self.parameters), default=1)
        n = 1
        for p in self.parameters:
            if not p.random:
                n *= len(p.values)
        rnd = [len(p.values) for p in self.parameters if p.random]
        return n * (max(rnd) if rnd else 1)

    def combinations(self) -> list[dict]:
        """Parameter values of every point, in order (grid: the last parameter fastest).

        Raises
        ------
        StudyError
            Beyond `MAX_POINTS` points (checked before any is built).
        """
        det = [p for p in self.parameters if not p.random]
        rnd = [p for p in self.parameters if p.random]
        n_pts = self.n_points
        if n_pts > MAX_POINTS:
            sizes = " x ".join(f"{p.name}: {len(p.values)}" for p in self.parameters)
            raise StudyError("vary", f"{n_pts:.3g} points ({sizes}); a study has at most {MAX_POINTS} points: "
                             "use fewer values, or split the study")
        if self.combine == "zip":
            n = {len(p.values) for p in self.parameters}
            if len(n) > 1:
                raise StudyError("study.combine", "zip needs every parameter to have the same number of values; got "
                                 + ", ".join(f"{p.name}: {len(p.values)}" for p in self.parameters))
            m = n.pop() if n else 1
            return [{p.name: p.values[i] for p in self.parameters} for i in range(m)]
        ns = {len(p.values) for p in rnd}
        if len(ns) > 1:
            raise StudyError("vary", "random draws are zipped: give every uniform/normal parameter the same samples; got "
                             + ", ".join(f"{p.name}: {len(p.values)}" for p in rnd))
        draws = [{p.name: p.values[i] for p in rnd} for i in range(ns.pop())] if rnd else [{}]
        grid = [dict(zip([p.name for p in det], combo)) for combo in itertools.product(*(p.values for p in det))]
        return [{**g, **r} for g in grid for r in draws]

    def apply(self, values: dict, data: dict | None = None) -> tuple[dict, dict]:
        """The case dict with ``values`` applied, and {case key path: value set}."""
        data = copy.deepcopy(self.base_data if data is None else data)
        applied = {}
        byname = {p.name: p for p in self.parameters}
        for name, v in values.items():
            p = byname[name]
            for path in p.paths:
                applied.update(apply_path(data, path, v, f'vary."{name}"' if path == name else f'vary."{name}".with',
                                          scale=p.mode == "scale" or p.relative))
        return data, applied

    def points(self) -> list[Point]:
        out = []
        run_json = json.dumps(self.run.as_dict(), sort_keys=True)
        for i, values in enumerate(self.combinations()):
            data, applied = self.apply(values)
            try:
                case = _build(data, self.base_dir)
                text, err = case_to_toml(case), None
                key = hashlib.sha256((text + "\n#run " + run_json).encode()).hexdigest()
            except RotormjError as e:
                text, err = None, str(e)
                key = hashlib.sha256(("#invalid " + json.dumps(data, sort_keys=True, default=str) + "\n#run " + run_json).encode()).hexdigest()
            out.append(Point(i, dict(values), applied, key, text, err))
        return out


def _build(data: dict, base_dir: str | None, text: str | None = None) -> Case:
    case = case_from_dict(copy.deepcopy(data), base_dir=Path(base_dir) if base_dir else None)
    return case.replace(source_text=text if text is not None else case_to_toml(case))


def _check_paths(study: Study) -> None:
    """Every parameter path resolves, and a new leaf is a key the case loader knows."""
    base = study.base_data
    for p in study.parameters:
        data, applied = study.apply({p.name: p.values[0]}, base)
        try:
            case_from_dict(data, base_dir=Path(study.base_dir) if study.base_dir else None)
        except CaseError as e:
            if e.problem.startswith("unknown key") or e.problem.startswith("no bearing direction"):
                raise StudyError(f'vary."{p.name}"', f"{e}") from None
            # any other complaint is about the value: that point fails, the study goes on


def loads_study(text: str, source_path: str | None = None, base_dir: str | Path | None = None) -> Study:
    """Parse a study file's text.  ``base_dir``: where a relative ``case`` path starts
    (default: the study file's directory)."""
    where = source_path or "<study>"
    try:
        t = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        hint = ""
        if re.search(r'^\s*[A-Za-z_][\w.]*\[[^\]]*\]\s*\.', text, re.M):
            hint = '; parameter keys are not bare TOML keys: put them, quoted, in the [vary] table: "bearing[ib].k_yy_n_per_m" = {...}'
        raise StudyError(where, f"not valid TOML: {e}{hint}") from None
    for k in t:
        if k not in ("study", "vary", "run"):
            hint = _hint(k, ("study", "vary", "run"))
            if k in ("case", "materials", "shaft", "disk", "bearing", "unbalance", "station", "damping", "support"):
                hint += '; parameters go in the [vary] table, quoted: "bearing[ib].k_yy_n_per_m" = {...}'
            raise StudyError(k, f"unknown table{hint}")
    st = t.get("study", {})
    if not isinstance(st, dict):
        raise StudyError("study", "expected a table")
    for k in st:
        if k not in _STUDY_KEYS:
            raise StudyError(f"study.{k}", f"unknown key{_hint(k, _STUDY_KEYS)}")
    if base_dir is None and source_path and not source_path.startswith("<"):
        base_dir = Path(source_path).parent
    seed = st.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise StudyError("study.seed", f"expected an integer >= 0, got {seed!r}")
    combine = st.get("combine", "grid")
    if combine not in ("grid", "zip"):
        raise StudyError("study.combine", f"expected 'grid' or 'zip', got {combine!r}")
    case_rel = st.get("case")
    if case_rel is None:
        base_text, case_dir, case_path = reference_case_text(), None, None
    else:
        if not isinstance(case_rel, str) or not case_rel:
            raise StudyError("study.case", f"expected a path to a case file, got {case_rel!r}")
        cp = Path(case_rel)
        if not cp.is_absolute() and base_dir is not None:
            cp = Path(base_dir) / cp
        from rotormj.inputs import read_text_file

        base_text = read_text_file(cp, lambda m: StudyError("study.case", m), what="case file", max_bytes=16 * 2**20)
        case_dir, case_path = str(cp.parent), str(cp)
    try:
        tomllib.loads(base_text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError("study.case", f"{case_path}: not valid TOML: {e}") from None
    vary = t.get("vary", {})
    if not isinstance(vary, dict):
        raise StudyError("vary", "expected a table of parameters")
    params = tuple(_parse_parameter(k, v, seed) for k, v in vary.items())
    name = st.get("name") or (Path(source_path).stem if source_path and not source_path.startswith("<") else "study")
    study = Study(str(name), base_text, case_dir, case_path, params, _parse_run(t.get("run")), seed, combine, source_path)
    try:
        study.base_case()
    except CaseError as e:
        raise StudyError("study.case", f"the base case does not validate: {e}") from None
    _check_paths(study)
    study.combinations()  # sizes agree
    return study


def load_study(path: str | Path) -> Study:
    from rotormj.inputs import read_text_file

    p = Path(path)
    text = read_text_file(p, lambda m: StudyError("", m), what="study file", max_bytes=16 * 2**20)
    if not text.strip():
        raise StudyError("", f"study file {str(p)!r} is empty")
    return loads_study(text, source_path=str(p))
