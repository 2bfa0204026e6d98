"""Read and validate TOML case files.

Every problem is reported as ``key.path: problem`` (a :class:`~rotormj.errors.CaseError`)
before any computation: unknown keys (with a did-you-mean), wrong types, non-positive sizes,
disks or bearings outside the shaft, two bearings at one place, duplicate names, missing
materials.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from rotormj.case.schema import (
    Bearing, Case, ChainSpec, Disk, Material, ProportionalDamping, RunupSpec, ShaftSection,
    SimulationSpec, Station, SupportSpec, Unbalance,
)
from rotormj.errors import CaseError

REFERENCE_CASE = "reference_pump.toml"
# Built-in example cases: CASE arguments by name (``rotormj demo compressor``).
BUILTIN_CASES = {"reference_pump": REFERENCE_CASE, "compressor": "compressor.toml"}
# Two positions closer than this are "the same place" (m): far below any shaft feature.
POSITION_TOL_M = 1e-9

_TOP_KEYS = ("case", "materials", "shaft", "disk", "bearing", "unbalance", "station", "damping",
             "support", "runup", "simulation")


def reference_case_text() -> str:
    """The TOML text of the built-in reference pump case."""
    return resources.files("rotormj.case").joinpath("data", REFERENCE_CASE).read_text()


def reference_rotor_case_text() -> str:
    """The built-in case without its ``[support]``: the rotor on rigid ground."""
    text = reference_case_text()
    i = text.find("\n[support]")
    # the data file keeps [support] last, after its comment block
    j = text.rfind("\n\n", 0, i)
    return text[: j + 1] if i >= 0 else text


def load_reference_case() -> Case:
    """The built-in reference pump (the seed paper's double-suction pump) on its default support,
    the built-in pedestal model."""
    return loads_case(reference_case_text(), source_path=f"<built-in {REFERENCE_CASE}>")


def load_reference_rotor_case() -> Case:
    """The built-in reference pump rotor on rigid ground (no ``[support]``)."""
    return loads_case(reference_rotor_case_text(), source_path=f"<built-in {REFERENCE_CASE}, rigid supports>")


def builtin_case_path(name: str) -> Path:
    """The packaged file of built-in case ``name`` (:data:`BUILTIN_CASES`), next to its data."""
    if name not in BUILTIN_CASES:
        raise CaseError("", f"no built-in case {name!r}; built-in: {', '.join(BUILTIN_CASES)}")
    return Path(str(resources.files("rotormj.case").joinpath("data", BUILTIN_CASES[name])))


def load_case(path: str | Path | None = None) -> Case:
    """Load a case file; ``None`` gives the built-in reference case.

    A name of :data:`BUILTIN_CASES` (``"compressor"``, ``"reference_pump"``) that is not a
    file in the current directory loads that built-in case.
    """
    if path is None:
        return load_reference_case()
    from rotormj.inputs import read_text_file

    p = Path(path)
    if not p.is_file() and str(path) in BUILTIN_CASES:
        p = builtin_case_path(str(path))
    text = read_text_file(p, lambda m: CaseError("", m), what="case file", max_bytes=16 * 2**20)
    if not text.strip():
        raise CaseError("", f"case file {str(p)!r} is empty")
    return loads_case(text, source_path=str(p))


def loads_case(text: str, source_path: str | None = None) -> Case:
    """Parse TOML text into a validated :class:`Case`."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CaseError(source_path or "<case>", f"not valid TOML: {e}") from None
    case = case_from_dict(data, base_dir=Path(source_path).parent if source_path and not source_path.startswith("<") else None)
    return case.replace(source_path=source_path, source_text=text)


def warn_implausible(case: Case) -> None:
    """:class:`~rotormj.errors.PlausibilityWarning` for each likely unit slip (the CLI prints them)."""
    import warnings

    from rotormj.case.plausibility import plausibility_warnings
    from rotormj.errors import PlausibilityWarning

    for msg in plausibility_warnings(case):
        warnings.warn(msg, PlausibilityWarning, stacklevel=3)


# ----------------------------------------------------------------------------- helpers
def _check_keys(table: Any, path: str, allowed: tuple[str, ...], required: tuple[str, ...] = ()) -> dict:
    if not isinstance(table, dict):
        raise CaseError(path, f"expected a table, got {type(table).__name__}")
    for k in table:
        if k not in allowed:
            close = difflib.get_close_matches(k, allowed, n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else f"; allowed keys: {', '.join(allowed)}"
            raise CaseError(f"{path}.{k}" if path else k, f"unknown key{hint}")
    for k in required:
        if k not in table:
            raise CaseError(f"{path}.{k}" if path else k, "required key is missing")
    return table


# Plausibility bounds by unit suffix of the key (absolute values): a value beyond them is a
# typo or a unit slip (e.g. MPa for Pa), and would overflow or silently remove every mode
# (1e300 Pa).  Documented in README.md ("Case file", limits).  suffix -> (smallest nonzero, largest)
MAGNITUDE_LIMITS = {
    "_pa": (1e3, 1e17),  # up to 1e17: a "rigid shaft" is often modelled with E x 1e4
    "_kg_m3": (1e-3, 1e6),
    "_kg_m2": (1e-12, 1e10),
    "_kg_m": (0.0, 1e3),
    "_kg": (1e-9, 1e10),
    "_n_s_per_m": (0.0, 1e13),
    "_n_per_m": (0.0, 1e16),
    "_m_per_n": (0.0, 1.0),
    "_m": (1e-7, 1e3),
    "_rpm": (0.0, 1e7),
    "_rpm_per_s": (1e-9, 1e8),
    "_hz": (1e-9, 1e8),
    "_1_per_s": (0.0, 1e6),
    "_s": (0.0, 1e6),
    "_deg": (0.0, 1e6),
}
_UNIT_NAMES = {"_pa": "Pa", "_kg_m3": "kg/m^3", "_kg_m2": "kg m^2", "_kg_m": "kg m", "_kg": "kg",
               "_n_s_per_m": "N s/m", "_n_per_m": "N/m", "_m_per_n": "m/N", "_m": "m", "_rpm": "rpm",
               "_rpm_per_s": "rpm/s", "_hz": "Hz", "_1_per_s": "1/s", "_s": "s", "_deg": "deg"}
#: Largest number of [[shaft]] sections and of elements asked for one section.
MAX_SECTIONS = 1000
MAX_ELEMENTS_PER_SECTION = 20000   # = rotormj.rotor.mesh.MAX_ELEMENTS (the whole mesh's limit)


def _limits(key: str):
    for suffix in sorted(MAGNITUDE_LIMITS, key=len, reverse=True):
        if key.endswith(suffix):
            return suffix, MAGNITUDE_LIMITS[suffix]
    return None, None


def _check_magnitude(full: str, key: str, v: float):
    suffix, lim = _limits(key)
    if lim is None or v == 0:
        return
    lo, hi = lim
    unit = _UNIT_NAMES.get(suffix, suffix[1:])
    if abs(v) > hi:
        raise CaseError(full, f"{v:g} is beyond the plausible {hi:g} {unit} (a typo or a unit slip?)")
    if abs(v) < lo:
        raise CaseError(full, f"{v:g} is below the plausible {lo:g} {unit} (a typo or a unit slip?)")


def _num(table: dict, key: str, path: str, *, default=None, positive=False, nonneg=False, required=False) -> float:
    full = f"{path}.{key}"
    if key not in table:
        if required:
            raise CaseError(full, "required key is missing")
        return default
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CaseError(full, f"expected a number, got {type(v).__name__} {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise CaseError(full, f"must be finite, got {v}")
    if positive and v <= 0:
        raise CaseError(full, f"must be > 0, got {v:g}")
    if nonneg and v < 0:
        raise CaseError(full, f"must be >= 0, got {v:g}")
    _check_magnitude(full, key, v)
    return v


def _int(table: dict, key: str, path: str, *, default=None, minimum=1, maximum=None) -> int | None:
    full = f"{path}.{key}"
    if key not in table:
        return default
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, int):
        raise CaseError(full, f"expected an integer, got {type(v).__name__} {v!r}")
    if v < minimum:
        raise CaseError(full, f"must be >= {minimum}, got {v}")
    if maximum is not None and v > maximum:
        raise CaseError(full, f"must be <= {maximum}, got {v}")
    return v


def _str(table: dict, key: str, path: str, *, default=None, required=False) -> str:
    full = f"{path}.{key}"
    if key not in table:
        if required:
            raise CaseError(full, "required key is missing")
        return default
    v = table[key]
    if not isinstance(v, str) or not v.strip():
        raise CaseError(full, f"expected a non-empty string, got {v!r}")
    return v


def _name(table: dict, path: str, default: str) -> str:
    n = _str(table, "name", path, default=default)
    bad = set(n) & set(" \t\n=,;.")
    if bad or not n:
        raise CaseError(f"{path}.name", f"{n!r}: names are used in DOF labels like '{n}.y'; avoid spaces, '=', ',', ';' and '.'")
    return n


def _array(table: dict, key: str, path: str, *, n=None, positive=False, nonneg=False, required=True):
    full = f"{path}.{key}"
    if key not in table:
        if required:
            raise CaseError(full, "required key is missing")
        return None
    v = table[key]
    if not isinstance(v, list) or not v:
        raise CaseError(full, f"expected a non-empty list of numbers, got {v!r}")
    for i, x in enumerate(v):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise CaseError(f"{full}[{i}]", f"expected a finite number, got {x!r}")
        if positive and x <= 0:
            raise CaseError(f"{full}[{i}]", f"must be > 0, got {x:g}")
        if nonneg and x < 0:
            raise CaseError(f"{full}[{i}]", f"must be >= 0, got {x:g}")
        _check_magnitude(f"{full}[{i}]", key, float(x))
    if n is not None and len(v) != n:
        raise CaseError(full, f"expected {n} values (one per mass), got {len(v)}")
    return np.array(v, dtype=float)


def _coefficient(t: dict, key: str, path: str, speeds_rpm, *, positive=False, nonneg=False):
    """A bearing coefficient: a number, or with ``speeds_rpm`` a number (constant) or a list of
    one value per table speed.  Returns a float, or an array of shape (ns,) with a table."""
    full = f"{path}.{key}"
    v = t.get(key, 0.0)
    if speeds_rpm is None:
        if isinstance(v, list):
            raise CaseError(full, "a list of values needs speeds_rpm (the table speeds) in the same [[bearing]]")
        return _num(t, key, path, default=0.0, positive=positive, nonneg=nonneg)
    ns = speeds_rpm.size
    if not isinstance(v, list):
        return np.full(ns, _num(t, key, path, default=0.0, positive=positive, nonneg=nonneg))
    if len(v) != ns:
        raise CaseError(full, f"expected {ns} values to match speeds_rpm, got {len(v)}")
    return _array(t, key, path, positive=positive, nonneg=nonneg)


def _list_of_tables(data: dict, key: str) -> list:
    v = data.get(key, [])
    if isinstance(v, dict):
        raise CaseError(key, f"use [[{key}]] (an array of tables), not [{key}]")
    if not isinstance(v, list):
        raise CaseError(key, f"expected an array of tables [[{key}]]")
    return v


def _default_stop_rpm(rated: float, mcs: float | None) -> float:
    """[runup] stop_rpm default: 1.25 x the maximum continuous speed (API 684's range of the
    critical speeds of interest), else 6000 rpm when the case gives no speed."""
    from rotormj.case.defaults import API684_SPEED_FACTOR, FALLBACK_TOP_RPM

    top = mcs or rated
    return API684_SPEED_FACTOR * top if top > 0 else FALLBACK_TOP_RPM


# ----------------------------------------------------------------------------- parse
def case_from_dict(data: dict, base_dir: Path | None = None) -> Case:
    """Validate a parsed TOML document and build the :class:`Case`."""
    _check_keys(data, "", _TOP_KEYS, required=("case", "materials", "shaft"))
    c = _check_keys(data["case"], "case", ("name", "rated_speed_rpm", "max_continuous_speed_rpm", "description"),
                    required=("name",))
    name = _str(c, "name", "case", required=True)
    rated = _num(c, "rated_speed_rpm", "case", default=0.0, nonneg=True)
    mcs = _num(c, "max_continuous_speed_rpm", "case", positive=True)
    if mcs is not None and mcs < rated:
        raise CaseError("case.max_continuous_speed_rpm", f"{mcs:g} rpm is below the rated speed {rated:g} rpm")

    mats_t = data["materials"]
    if not isinstance(mats_t, dict) or not mats_t:
        raise CaseError("materials", "expected at least one [materials.NAME] table")
    materials: dict[str, Material] = {}
    for mname, mt in mats_t.items():
        p = f"materials.{mname}"
        _check_keys(mt, p, ("density_kg_m3", "youngs_modulus_pa", "poisson_ratio", "shear_modulus_pa"),
                    required=("density_kg_m3", "youngs_modulus_pa"))
        rho = _num(mt, "density_kg_m3", p, positive=True)
        e = _num(mt, "youngs_modulus_pa", p, positive=True)
        nu = _num(mt, "poisson_ratio", p)
        g = _num(mt, "shear_modulus_pa", p, positive=True)
        if nu is None and g is None:
            raise CaseError(f"{p}.poisson_ratio", "give poisson_ratio or shear_modulus_pa")
        if nu is not None and not (-1.0 < nu < 0.5):
            raise CaseError(f"{p}.poisson_ratio", f"must be in (-1, 0.5), got {nu:g}")
        if g is not None and nu is not None and abs(g - e / (2 * (1 + nu))) > 1e-9 * g:
            raise CaseError(f"{p}.shear_modulus_pa", f"{g:g} Pa contradicts poisson_ratio {nu:g} "
                            f"(E / (2 (1 + nu)) = {e / (2 * (1 + nu)):g} Pa); give one of them")
        if g is None:
            g = e / (2 * (1 + nu))
        if nu is None:
            nu = e / (2 * g) - 1
            if not (-1.0 < nu < 0.5):
                raise CaseError(f"{p}.shear_modulus_pa", f"implies Poisson's ratio {nu:g}, outside (-1, 0.5)")
        materials[mname] = Material(mname, rho, e, g, nu)

    sections = []
    x = 0.0
    shaft_t = _list_of_tables(data, "shaft")
    if not shaft_t:
        raise CaseError("shaft", "at least one [[shaft]] section is required")
    if len(shaft_t) > MAX_SECTIONS:
        raise CaseError("shaft", f"{len(shaft_t)} sections; at most {MAX_SECTIONS} are accepted")
    for i, st in enumerate(shaft_t):
        p = f"shaft[{i}]"
        _check_keys(st, p, ("length_m", "outer_diameter_m", "inner_diameter_m", "material", "name", "elements"),
                    required=("length_m", "outer_diameter_m", "material"))
        length = _num(st, "length_m", p, positive=True)
        do = _num(st, "outer_diameter_m", p, positive=True)
        di = _num(st, "inner_diameter_m", p, default=0.0, nonneg=True)
        if di >= do:
            raise CaseError(f"{p}.inner_diameter_m", f"must be < outer_diameter_m ({do:g}), got {di:g}")
        mat = _str(st, "material", p, required=True)
        if mat not in materials:
            close = difflib.get_close_matches(mat, list(materials), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; defined: {', '.join(materials)}"
            raise CaseError(f"{p}.material", f"no material {mat!r}{hint}")
        sections.append(ShaftSection(i, _str(st, "name", p, default=f"section {i}"), x, length, do, di,
                                     materials[mat], _int(st, "elements", p, maximum=MAX_ELEMENTS_PER_SECTION)))
        x += length
    length_total = x

    names: dict[str, str] = {}

    def claim(n: str, path: str):
        if n in names:
            raise CaseError(f"{path}.name", f"duplicate name {n!r} (also {names[n]})")
        names[n] = path

    def on_shaft(pos: float, path: str):
        if pos < -POSITION_TOL_M or pos > length_total + POSITION_TOL_M:
            raise CaseError(f"{path}.position_m", f"{pos:g} m is outside the shaft (0 to {length_total:g} m)")

    disks = []
    for i, t in enumerate(_list_of_tables(data, "disk")):
        p = f"disk[{i}]"
        _check_keys(t, p, ("name", "position_m", "mass_kg", "polar_inertia_kg_m2", "diametral_inertia_kg_m2"),
                    required=("position_m", "mass_kg"))
        d = Disk(_name(t, p, f"disk{i}"), _num(t, "position_m", p, required=True),
                 _num(t, "mass_kg", p, positive=True, required=True),
                 _num(t, "polar_inertia_kg_m2", p, default=0.0, nonneg=True),
                 _num(t, "diametral_inertia_kg_m2", p, default=0.0, nonneg=True))
        on_shaft(d.position_m, p)
        claim(d.name, p)
        disks.append(d)

    bearings = []
    for i, t in enumerate(_list_of_tables(data, "bearing")):
        p = f"bearing[{i}]"
        kk = [f"k_{a}_n_per_m" for a in ("yy", "yz", "zy", "zz")]
        cc = [f"c_{a}_n_s_per_m" for a in ("yy", "yz", "zy", "zz")]
        _check_keys(t, p, ("name", "position_m", "speeds_rpm", "outside_table", *kk, *cc),
                    required=("position_m", "k_yy_n_per_m", "k_zz_n_per_m"))
        speeds_rpm = _array(t, "speeds_rpm", p, nonneg=True, required=False)
        if speeds_rpm is not None and np.any(np.diff(speeds_rpm) <= 0):
            j = int(np.flatnonzero(np.diff(speeds_rpm) <= 0)[0])
            raise CaseError(f"{p}.speeds_rpm", f"speeds must be strictly increasing, got {speeds_rpm[j]:g} then "
                            f"{speeds_rpm[j + 1]:g} rpm at positions {j} and {j + 1}")
        outside = _str(t, "outside_table", p, default="error")
        if outside not in ("error", "hold"):
            raise CaseError(f"{p}.outside_table", f"expected \"error\" or \"hold\", got {outside!r}")
        if speeds_rpm is None and "outside_table" in t:
            raise CaseError(f"{p}.outside_table", "only applies to a coefficient table: give speeds_rpm too")

        def coef(key, positive=False, nonneg=False):
            return _coefficient(t, key, p, speeds_rpm, positive=positive, nonneg=nonneg)

        k = np.stack([[coef("k_yy_n_per_m", positive=True), coef("k_yz_n_per_m")],
                      [coef("k_zy_n_per_m"), coef("k_zz_n_per_m", positive=True)]])
        cm = np.stack([[coef("c_yy_n_s_per_m", nonneg=True), coef("c_yz_n_s_per_m")],
                       [coef("c_zy_n_s_per_m"), coef("c_zz_n_s_per_m", nonneg=True)]])
        speeds = None
        if speeds_rpm is not None:
            # (2, 2, ns) -> (ns, 2, 2)
            k, cm = np.moveaxis(k, -1, 0), np.moveaxis(cm, -1, 0)
            speeds = speeds_rpm * (np.pi / 30)
        b = Bearing(_name(t, p, f"bearing{i}"), _num(t, "position_m", p, required=True), k, cm,
                    speeds_rad_s=speeds, outside_table=outside, speeds_rpm=speeds_rpm)
        on_shaft(b.position_m, p)
        claim(b.name, p)
        for j, other in enumerate(bearings):
            if abs(other.position_m - b.position_m) < POSITION_TOL_M:
                raise CaseError(f"{p}.position_m", f"two bearings at one place: {b.name!r} and bearing[{j}] {other.name!r} at {b.position_m:g} m")
        bearings.append(b)

    unbalances = []
    for i, t in enumerate(_list_of_tables(data, "unbalance")):
        p = f"unbalance[{i}]"
        _check_keys(t, p, ("name", "position_m", "magnitude_kg_m", "phase_deg"), required=("position_m", "magnitude_kg_m"))
        deg = _num(t, "phase_deg", p, default=0.0)
        u = Unbalance(_name(t, p, f"unbalance{i}"), _num(t, "position_m", p, required=True),
                      _num(t, "magnitude_kg_m", p, nonneg=True, required=True), math.radians(deg), deg)
        on_shaft(u.position_m, p)
        claim(u.name, p)
        unbalances.append(u)

    stations = []
    for i, t in enumerate(_list_of_tables(data, "station")):
        p = f"station[{i}]"
        _check_keys(t, p, ("name", "position_m"), required=("name", "position_m"))
        s = Station(_name(t, p, f"station{i}"), _num(t, "position_m", p, required=True))
        on_shaft(s.position_m, p)
        claim(s.name, p)
        stations.append(s)

    damping = ProportionalDamping()
    if "damping" in data:
        t = _check_keys(data["damping"], "damping", ("alpha_1_per_s", "beta_s"))
        damping = ProportionalDamping(_num(t, "alpha_1_per_s", "damping", default=0.0, nonneg=True),
                                      _num(t, "beta_s", "damping", default=0.0, nonneg=True))

    if "support" in data and not bearings:
        raise CaseError("support", "a [support] needs at least one [[bearing]] to carry the rotor on it")
    support = _parse_support(data["support"], bearings, base_dir) if "support" in data else None

    runup = RunupSpec(stop_rpm=_default_stop_rpm(rated, mcs))
    if "runup" in data:
        t = _check_keys(data["runup"], "runup", ("start_rpm", "stop_rpm", "rate_rpm_per_s", "dwell_s"))
        runup = RunupSpec(_num(t, "start_rpm", "runup", default=runup.start_rpm, nonneg=True),
                          _num(t, "stop_rpm", "runup", default=_default_stop_rpm(rated, mcs), nonneg=True),
                          _num(t, "rate_rpm_per_s", "runup", default=runup.rate_rpm_per_s, positive=True),
                          _num(t, "dwell_s", "runup", default=0.0, nonneg=True))
    sim = SimulationSpec()
    if "simulation" in data:
        t = _check_keys(data["simulation"], "simulation", ("segments", "timestep_s", "record_rate_hz", "gravity", "shear",
                                                           "omit_shaft_damping", "zigzag_inertia"))
        flags = {}
        for key, default in (("gravity", False), ("shear", True), ("omit_shaft_damping", False),
                             ("zigzag_inertia", True)):
            flags[key] = t.get(key, default)
            if not isinstance(flags[key], bool):
                raise CaseError(f"simulation.{key}", f"expected true or false, got {flags[key]!r}")
        sim = SimulationSpec(_int(t, "segments", "simulation", minimum=2),
                             _num(t, "timestep_s", "simulation", positive=True),
                             _num(t, "record_rate_hz", "simulation", default=sim.record_rate_hz, positive=True),
                             gravity=flags["gravity"], shear=flags["shear"], omit_shaft_damping=flags["omit_shaft_damping"],
                             zigzag_inertia=flags["zigzag_inertia"])

    case = Case(name=name, rated_speed_rpm=rated, materials=materials, shaft=tuple(sections), disks=tuple(disks),
                bearings=tuple(bearings), unbalances=tuple(unbalances), stations=tuple(stations), damping=damping,
                support=support, runup=runup, simulation=sim, max_continuous_speed_rpm=mcs)
    warn_implausible(case)
    return case


_SOURCES = ("chains", "modal", "frf", "pedestal", "network")
_EQUIVALENTS = ("network", "chains")


def _parse_network(t: Any, p: str, want: list[str]) -> dict:
    """``[support.network]``: a passive mass-spring-damper network (``rotormj fit-support --write-case``)."""
    nt = _check_keys(t.get("network", {}), f"{p}.network", ("dofs", "mass_kg", "stiffness_n_per_m", "damping_n_s_per_m"),
                     required=("dofs", "mass_kg", "stiffness_n_per_m"))
    dofs = nt["dofs"]
    if not isinstance(dofs, list) or not all(isinstance(d, str) for d in dofs):
        raise CaseError(f"{p}.network.dofs", f"expected a list of DOF labels: the bearing directions {want} first, then internal ones")
    ports = [d for d in dofs if d in want]
    if dofs[:len(ports)] != ports or sorted(ports) != sorted(want):
        raise CaseError(f"{p}.network.dofs", f"expected the bearing directions {want} (each once) first, got {dofs}")
    m = _array(nt, "mass_kg", f"{p}.network", n=len(dofs), positive=True)
    mats = {}
    for key in ("stiffness_n_per_m", "damping_n_s_per_m"):
        v = nt.get(key)
        if v is None:
            mats[key] = np.zeros((len(dofs), len(dofs)))
            continue
        if (not isinstance(v, list) or len(v) != len(dofs)
                or any(not isinstance(r, list) or len(r) != len(dofs) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in r) for r in v)):
            raise CaseError(f"{p}.network.{key}", f"expected a {len(dofs)}x{len(dofs)} matrix of numbers (one row per DOF)")
        mats[key] = np.array(v, dtype=float)
    # plain tuples, so that a case compares equal to its written and re-read copy
    return {"dofs": tuple(dofs), "ports": tuple(ports), "mass_kg": tuple(float(x) for x in m),
            **{k: tuple(tuple(float(x) for x in row) for row in v) for k, v in mats.items()}}


def _parse_support(t: Any, bearings: list[Bearing], base_dir: Path | None) -> SupportSpec:
    p = "support"
    _check_keys(t, p, ("source", "chains", "file", "modal", "pedestal", "network", "combine", "n_dof",
                       "drop_unrealizable", "nodes", "pairs", "equivalent"), required=("source",))
    equivalent = t.get("equivalent")
    if equivalent is not None and equivalent not in _EQUIVALENTS:
        raise CaseError(f"{p}.equivalent", f"expected 'network' or 'chains', got {equivalent!r}")
    drop = t.get("drop_unrealizable", False)
    if not isinstance(drop, bool):
        raise CaseError(f"{p}.drop_unrealizable", f"expected true or false, got {drop!r}")
    src = _str(t, "source", p, required=True)
    if src not in _SOURCES:
        close = difflib.get_close_matches(src, _SOURCES, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise CaseError(f"{p}.source", f"expected one of {', '.join(_SOURCES)}, got {src!r}{hint}")
    combine = _str(t, "combine", p, default="coupled")
    if combine not in ("coupled", "driving"):
        raise CaseError(f"{p}.combine", f"expected 'coupled' or 'driving', got {combine!r}")
    n_dof = _int(t, "n_dof", p)
    bnames = [b.name for b in bearings]
    want = [f"{b}.{d}" for b in bnames for d in ("y", "z")]
    chains: list[ChainSpec] = []
    frf_file = None
    if src == "chains":
        ct = t.get("chains")
        if not isinstance(ct, dict) or not ct:
            raise CaseError(f"{p}.chains", 'source = "chains" needs [support.chains."<bearing>.<y|z>"] tables')
        for label, cv in ct.items():
            cp = f'{p}.chains."{label}"'
            if label not in want:
                close = difflib.get_close_matches(label, want, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else f"; expected one of {', '.join(want)}"
                raise CaseError(cp, f"no bearing direction {label!r}{hint}")
            _check_keys(cv, cp, ("mass_kg", "stiffness_n_per_m", "damping_n_s_per_m"), required=("mass_kg", "stiffness_n_per_m"))
            m = _array(cv, "mass_kg", cp, positive=True)
            k = _array(cv, "stiffness_n_per_m", cp, n=m.size, positive=True)
            c = _array(cv, "damping_n_s_per_m", cp, n=m.size, nonneg=True, required=False)
            chains.append(ChainSpec(label, m, k, np.zeros(m.size) if c is None else c))
        missing = [w for w in want if w not in ct]
        if missing:
            raise CaseError(f"{p}.chains", f"missing chains for {', '.join(missing)} (a bearing direction without a chain would float)")
    elif src == "frf":
        from rotormj.frf.assemble import PAIRS, check_node_map

        fv = t.get("file")
        if isinstance(fv, list) and fv and all(isinstance(x, str) and x.strip() for x in fv):
            names = list(fv)
        else:
            names = [_str(t, "file", p, required=True)]
        paths = []
        for f in names:
            fp = Path(f)
            if not fp.is_absolute() and base_dir is not None:
                fp = base_dir / fp
            paths.append(str(fp))
        nodes = check_node_map(t.get("nodes", {}), f"{p}.nodes")
        pairs = _str(t, "pairs", p, default="fill")
        if pairs not in PAIRS:
            raise CaseError(f"{p}.pairs", f"expected one of {', '.join(PAIRS)}, got {pairs!r}")
        return SupportSpec(src, frf_file=paths[0], frf_files=tuple(paths[1:]), combine=combine, n_dof=n_dof,
                           drop_unrealizable=drop, nodes=nodes, pairs=pairs, equivalent=equivalent)
    elif src == "modal":
        mt = _check_keys(t.get("modal", {}), f"{p}.modal",
                         ("frequency_hz", "damping_ratio", "shapes", "dofs", "residual_flexibility_m_per_n"),
                         required=("frequency_hz", "shapes", "dofs"))
        freqs = _array(mt, "frequency_hz", f"{p}.modal", positive=True)
        dofs = mt["dofs"]
        if not isinstance(dofs, list) or not all(isinstance(d, str) for d in dofs):
            raise CaseError(f"{p}.modal.dofs", f"expected a list of DOF labels such as {want}")
        for d in dofs:
            if d not in want:
                raise CaseError(f"{p}.modal.dofs", f"unknown DOF {d!r}; expected among {', '.join(want)}")
        shapes = mt["shapes"]
        if not isinstance(shapes, list) or len(shapes) != freqs.size:
            raise CaseError(f"{p}.modal.shapes", f"expected {freqs.size} rows (one per mode) of {len(dofs)} mass-normalised values")
        for i, row in enumerate(shapes):
            if not isinstance(row, list) or len(row) != len(dofs) or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in row):
                raise CaseError(f"{p}.modal.shapes[{i}]", f"expected {len(dofs)} numbers (one per DOF in modal.dofs)")
            for j, v in enumerate(row):
                if not math.isfinite(v):
                    raise CaseError(f"{p}.modal.shapes[{i}][{j}]", f"must be finite, got {v}")
        zeta = mt.get("damping_ratio", 0.0)
        if isinstance(zeta, (int, float)) and not isinstance(zeta, bool):
            zeta = [float(zeta)] * freqs.size
        zeta = _array({"damping_ratio": zeta}, "damping_ratio", f"{p}.modal", n=freqs.size, nonneg=True)
        resid = mt.get("residual_flexibility_m_per_n")
        if resid is not None:
            if not isinstance(resid, list) or len(resid) != len(dofs) or any(not isinstance(r, list) or len(r) != len(dofs) for r in resid):
                raise CaseError(f"{p}.modal.residual_flexibility_m_per_n", f"expected a {len(dofs)}x{len(dofs)} matrix")
            for i, row in enumerate(resid):
                for j, v in enumerate(row):
                    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                        raise CaseError(f"{p}.modal.residual_flexibility_m_per_n[{i}][{j}]",
                                        f"expected a finite number (m/N), got {type(v).__name__}")
        modal = {"frequency_hz": freqs, "damping_ratio": zeta, "shapes": np.array(shapes, float), "dofs": tuple(dofs),
                 "residual_flexibility_m_per_n": None if resid is None else np.array(resid, float)}
        return SupportSpec(src, modal=modal, combine=combine, n_dof=n_dof, drop_unrealizable=drop, equivalent=equivalent)
    elif src == "pedestal":
        pt = t.get("pedestal", {})
        if not isinstance(pt, dict):
            raise CaseError(f"{p}.pedestal", "expected a table of pedestal parameters")
        return SupportSpec(src, pedestal=dict(pt), combine=combine, n_dof=n_dof, drop_unrealizable=drop,
                           equivalent=equivalent)
    elif src == "network":
        return SupportSpec(src, network=_parse_network(t, p, want), combine=combine, n_dof=n_dof,
                           drop_unrealizable=drop, equivalent=equivalent)
    if src == "chains" and equivalent == "network":
        raise CaseError(f"{p}.equivalent", 'a "chains" support has no transfer FRFs: its equivalent is its chains')
    return SupportSpec(src, chains=tuple(chains), frf_file=frf_file, combine=combine, n_dof=n_dof,
                       drop_unrealizable=drop, equivalent=equivalent)
