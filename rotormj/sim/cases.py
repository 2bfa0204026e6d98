"""Ready-made cases for the simulator's tests and benchmarks: the reference pump on the
paper's Table 4 chains (../shared/reference/README.md, masses in t -> kg, N/mm -> N/m)."""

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


def write_reference_models(directory=None) -> list:
    """Regenerate the checked-in models, default settings (segments from
    :func:`rotormj.sim.segments.default_segments`): ``mjcf/reference_pump.xml`` (the built-in
    case: the chains of the pedestal support), ``mjcf/reference_pump_rigid.xml`` (grounded
    bearings) and ``mjcf/reference_pump_table4.xml`` (Table 4 chains)."""
    from pathlib import Path

    from rotormj.case.loader import load_reference_case, load_reference_rotor_case
    from rotormj.mjcf.generator import write_mjcf
    from rotormj.sim.segments import default_segments

    d = Path(directory) if directory else Path(__file__).resolve().parents[2] / "mjcf"
    out = []
    for case, name in ((load_reference_case(), "reference_pump.xml"), (load_reference_rotor_case(), "reference_pump_rigid.xml"),
                       (table4_case(), "reference_pump_table4.xml")):
        out.append(write_mjcf(case, d / name, segments=default_segments(case)))
    return out
