"""Ready-made cases for the simulator's tests and benchmarks: the reference pump on the
paper's Table 4 chains (Kim, "An improved rotor model with equivalent dynamic effects of the
support structure"; the table's masses read in t -> kg, stiffnesses in N/mm -> N/m)."""

from __future__ import annotations

from rotormj.case.loader import loads_case, reference_rotor_case_text
from rotormj.case.schema import Case

TABLE4_Y = {"mass_kg": [36.0, 311.0, 793.0, 868.0, 3650.0, 16760.0],
            "stiffness_n_per_m": [6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10]}
TABLE4_Z = {"mass_kg": [125.0, 1067.0, 4834.0, 19060.0, 205500.0, 6264000.0],
            "stiffness_n_per_m": [1.40e9, 7.21e9, 1.79e10, 7.98e10, 9.90e11, 1.55e13]}


def table4_text(chain_beta_s: float = 0.0, extra: str = "", bearing_c_n_s_per_m: float = 0.0) -> str:
    """TOML of the reference pump on the Table 4 chains (same y chain at ib and ob, same z).

    ``chain_beta_s``: stiffness-proportional dampers on the chains only, c_i = beta k_i
    (stationary damping, so that a dwell reaches steady state).  ``bearing_c_n_s_per_m``:
    dashpots c_yy = c_zz in both bearings (the vertical rotor mode hardly moves the stiff z
    chains, so only bearing dashpots damp it).
    """
    base = reference_rotor_case_text()
    if bearing_c_n_s_per_m:
        c = f"{bearing_c_n_s_per_m!r}"
        for k in ("2.76e8", "5.03e8"):
            base = base.replace(f"k_zz_n_per_m = {k}", f"k_zz_n_per_m = {k}\nc_yy_n_s_per_m = {c}\nc_zz_n_s_per_m = {c}")
    s = base + extra + '\n[support]\nsource = "chains"\n'
    for b in ("ib", "ob"):
        for d, ch in (("y", TABLE4_Y), ("z", TABLE4_Z)):
            c = [chain_beta_s * k for k in ch["stiffness_n_per_m"]]
            s += (f'\n[support.chains."{b}.{d}"]\nmass_kg = {ch["mass_kg"]}\n'
                  f'stiffness_n_per_m = {ch["stiffness_n_per_m"]}\ndamping_n_s_per_m = {c}\n')
    return s


def table4_case(chain_beta_s: float = 0.0, extra: str = "", bearing_c_n_s_per_m: float = 0.0) -> Case:
    """The reference pump on the Table 4 chains (see :func:`table4_text`)."""
    return loads_case(table4_text(chain_beta_s, extra, bearing_c_n_s_per_m), source_path="<reference pump + Table 4 chains>")


SHORT_THICK_ROTOR = """
# A short, thick rotor where shear matters: a 1 m solid steel shaft of 0.2 m diameter
# (L/d = 5), a 60 kg disk at mid-span, stiff bearings near the ends; shear lowers the first
# natural frequency by 3.7 % (Timoshenko 358.6 Hz at rest against 372.0 Hz without shear).
[case]
name = "short thick rotor"
rated_speed_rpm = 16000.0

[materials.steel]
density_kg_m3 = 7850.0
youngs_modulus_pa = 2.1e11
poisson_ratio = 0.3

[[shaft]]
length_m = 1.0
outer_diameter_m = 0.2
material = "steel"

[[disk]]
name = "disk"
position_m = 0.5
mass_kg = 60.0
polar_inertia_kg_m2 = 1.2
diametral_inertia_kg_m2 = 0.6

[[bearing]]
name = "de"
position_m = 0.05
k_yy_n_per_m = 5e9
k_zz_n_per_m = 5e9

[[bearing]]
name = "nde"
position_m = 0.95
k_yy_n_per_m = 5e9
k_zz_n_per_m = 5e9

[[unbalance]]
name = "u"
position_m = 0.5
magnitude_kg_m = 1e-4

[runup]
stop_rpm = 16000.0
"""


def short_thick_rotor_case() -> Case:
    """A short thick rotor on stiff bearings where shear moves the first mode by 3.7 %
    (see :data:`SHORT_THICK_ROTOR`)."""
    return loads_case(SHORT_THICK_ROTOR, source_path="<short thick rotor>")


def reference_chains_case() -> Case:
    """The built-in case with ``[support] equivalent = "chains"`` (the paper's method)."""
    from dataclasses import replace

    from rotormj.case.loader import load_reference_case

    c = load_reference_case()
    return replace(c, support=replace(c.support, equivalent="chains"))


def write_reference_models(directory=None) -> list:
    """Regenerate the checked-in models, default settings (segments from
    :func:`rotormj.sim.segments.default_segments`): ``mjcf/reference_pump.xml`` (the built-in
    case: the network of the pedestal support, its default equivalent),
    ``mjcf/reference_pump_chains.xml`` (the same case on the paper's chains,
    ``[support] equivalent = "chains"``), ``mjcf/reference_pump_rigid.xml`` (grounded
    bearings) and ``mjcf/reference_pump_table4.xml`` (Table 4 chains)."""
    from pathlib import Path

    from rotormj.case.loader import load_reference_case, load_reference_rotor_case
    from rotormj.mjcf.generator import write_mjcf
    from rotormj.sim.segments import default_segments

    d = Path(directory) if directory else Path(__file__).resolve().parents[2] / "mjcf"
    out = []
    for case, name in ((load_reference_case(), "reference_pump.xml"), (reference_chains_case(), "reference_pump_chains.xml"),
                       (load_reference_rotor_case(), "reference_pump_rigid.xml"), (table4_case(), "reference_pump_table4.xml")):
        out.append(write_mjcf(case, d / name, segments=default_segments(case)))
    return out


# Illustrative fluid-film-like coefficient tables for the reference pump's bearings (C: chosen
# for this project, not published): direct stiffness and damping growing with speed from the
# ball-bearing values, and cross-coupled stiffness k_yz = -k_zy growing with speed (the
# destabilising, circulatory part), with a little cross damping.  Stable up to 9000 rpm with
# the 3e5 N s/m direct damping (damping ratio of the first forward mode > 0 throughout).
CROSS_SPEEDS_RPM = [0.0, 1500.0, 3000.0, 4500.0, 6000.0, 9000.0]
CROSS_TABLES = {
    "ib": {"k_yy_n_per_m": [2.76e8, 2.85e8, 3.0e8, 3.2e8, 3.45e8, 4.0e8],
           "k_zz_n_per_m": [2.76e8, 2.8e8, 2.9e8, 3.05e8, 3.25e8, 3.7e8],
           "k_yz_n_per_m": [0.0, 1.0e7, 2.2e7, 3.5e7, 5.0e7, 8.0e7],
           "k_zy_n_per_m": [0.0, -1.0e7, -2.2e7, -3.5e7, -5.0e7, -8.0e7],
           "c_yy_n_s_per_m": [8e5, 7.8e5, 7.5e5, 7.2e5, 6.9e5, 6.4e5],
           "c_zz_n_s_per_m": [8e5, 7.9e5, 7.6e5, 7.3e5, 7.0e5, 6.6e5],
           "c_yz_n_s_per_m": [0.0, 2e3, 4e3, 6e3, 8e3, 1.2e4], "c_zy_n_s_per_m": [0.0, 2e3, 4e3, 6e3, 8e3, 1.2e4]},
    "ob": {"k_yy_n_per_m": [5.03e8, 5.1e8, 5.3e8, 5.6e8, 6.0e8, 6.8e8],
           "k_zz_n_per_m": [5.03e8, 5.05e8, 5.2e8, 5.4e8, 5.7e8, 6.4e8],
           "k_yz_n_per_m": [0.0, 1.5e7, 3.0e7, 4.6e7, 6.5e7, 1.0e8],
           "k_zy_n_per_m": [0.0, -1.4e7, -2.8e7, -4.4e7, -6.2e7, -9.5e7],
           "c_yy_n_s_per_m": [8e5, 7.8e5, 7.5e5, 7.2e5, 6.9e5, 6.4e5], "c_zz_n_s_per_m": 8e5},
}


def with_bearing_tables(text: str, tables: dict, speeds_rpm, outside_table: str = "error") -> str:
    """Case text with the ``[[bearing]]`` tables named in ``tables`` given coefficient tables over
    ``speeds_rpm`` (each value a list, or a number for a constant); other keys of those bearings
    (name, position) are kept."""
    import tomllib

    doc = tomllib.loads(text)
    blocks = text.split("[[bearing]]")
    out = [blocks[0]]
    for blk, b in zip(blocks[1:], doc["bearing"]):
        # the bearing block ends where the next table starts
        end = len(blk)
        for marker in ("\n[[", "\n["):
            j = blk.find(marker)
            if j >= 0:
                end = min(end, j)
        rest = blk[end:]
        if b["name"] in tables:
            lines = [f'\nname = "{b["name"]}"', f"position_m = {b['position_m']!r}",
                     f"speeds_rpm = {[float(v) for v in speeds_rpm]!r}", f'outside_table = "{outside_table}"']
            for key, v in tables[b["name"]].items():
                lines.append(f"{key} = {[float(a) for a in v]!r}" if isinstance(v, (list, tuple)) else f"{key} = {float(v)!r}")
            blk = "\n".join(lines) + "\n" + rest
        out.append(blk)
    return "[[bearing]]".join(out)


def table4_cross_coupled_case(chain_beta_s: float = 3e-4, direct_damping_n_s_per_m: float | None = None) -> Case:
    """The reference pump on the Table 4 chains with the cross-coupled, speed-dependent bearing
    tables :data:`CROSS_TABLES` (the orbit tests' general-bearing case).

    ``direct_damping_n_s_per_m``: replace the tables' c_yy, c_zz by this constant (the
    benchmark uses the plain case's 3e5 N s/m, so that both runs get the same automatic RK4
    step: heavier bearing dashpots add a fast real eigenvalue, 6.4-8e5 N s/m cut the step from
    20 to 16.7 us here)."""
    tables = CROSS_TABLES
    if direct_damping_n_s_per_m is not None:
        tables = {b: {**t, "c_yy_n_s_per_m": float(direct_damping_n_s_per_m), "c_zz_n_s_per_m": float(direct_damping_n_s_per_m)}
                  for b, t in CROSS_TABLES.items()}
    return loads_case(with_bearing_tables(table4_text(chain_beta_s), tables, CROSS_SPEEDS_RPM),
                      source_path="<reference pump + Table 4 chains, cross-coupled bearing tables>")
