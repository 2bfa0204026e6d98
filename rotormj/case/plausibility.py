"""Plausibility of a case's geometry and materials: unit slips are warned about, not refused.

A whole case in millimetres runs (modes at 0.01 Hz), and so does ``outer_diameter_m = 110``
on a 1.2 m shaft; both are almost certainly unit slips.  The bounds are far outside machine
practice (steels 7700-8100 kg/m3 and 190-215 GPa, titanium 4400 kg/m3 and 110 GPa, aluminium
2700 kg/m3 and 70 GPa, tungsten 19300 kg/m3; turbomachine shafts 0.01-2 m in diameter and
longer than they are thick), so a warning means the value is wrong or the machine unusual.
"""

from __future__ import annotations

from rotormj.case.schema import Case

DENSITY_KG_M3 = (500.0, 25000.0)
MODULUS_PA = (1e9, 1e12)
DIAMETER_M = (1e-3, 5.0)
LENGTH_M = (1e-2, 50.0)
# shaft length over its largest outer diameter: below this it is a disk, not a shaft
MIN_SLENDERNESS = 1.0


def _slip(value: float, target_lo: float, target_hi: float, factors: dict[str, float]) -> str:
    """The unit slip that brings ``value`` into range, e.g. ``"mm instead of m (x 0.001)"``."""
    for what, f in factors.items():
        if target_lo <= value * f <= target_hi:
            return f"; {what}? ({value:g} x {f:g} = {value * f:g})"
    return ""


def plausibility_warnings(case: Case) -> list[str]:
    """One message per implausible value, naming the case-file key, the value and the likely slip."""
    out = []
    for m in case.materials.values():
        p = f"materials.{m.name}"
        if not DENSITY_KG_M3[0] <= m.density_kg_m3 <= DENSITY_KG_M3[1]:
            out.append(f"{p}.density_kg_m3 = {m.density_kg_m3:g} kg/m3 is far outside machine materials "
                       f"({DENSITY_KG_M3[0]:g}-{DENSITY_KG_M3[1]:g})"
                       + _slip(m.density_kg_m3, *DENSITY_KG_M3, {"g/cm3 instead of kg/m3": 1e3,
                                                                 "t/mm3 (an mm-t-s model) instead of kg/m3": 1e12,
                                                                 "kg/mm3 instead of kg/m3": 1e9}))
        if not MODULUS_PA[0] <= m.youngs_modulus_pa <= MODULUS_PA[1]:
            out.append(f"{p}.youngs_modulus_pa = {m.youngs_modulus_pa:g} Pa is far outside machine materials "
                       f"({MODULUS_PA[0]:g}-{MODULUS_PA[1]:g})"
                       + _slip(m.youngs_modulus_pa, *MODULUS_PA, {"MPa (N/mm2) instead of Pa": 1e6, "GPa instead of Pa": 1e9,
                                                                 "kPa instead of Pa": 1e3}))
    mm = {"mm instead of m": 1e-3, "cm instead of m": 1e-2}
    for s in case.shaft:
        p = f"shaft[{s.index}]"
        for key, v, rng in (("outer_diameter_m", s.outer_diameter_m, DIAMETER_M), ("length_m", s.length_m, LENGTH_M)):
            if not rng[0] <= v <= rng[1]:
                out.append(f"{p}.{key} = {v:g} m is far outside machine practice ({rng[0]:g}-{rng[1]:g} m)"
                           + _slip(v, *rng, mm))
    d_max = max(s.outer_diameter_m for s in case.shaft)
    if case.length_m < MIN_SLENDERNESS * d_max:
        i = max(case.shaft, key=lambda s: s.outer_diameter_m).index
        out.append(f"shaft[{i}].outer_diameter_m = {d_max:g} m on a {case.length_m:g} m shaft: the shaft is thicker than "
                   "it is long" + _slip(d_max, 0.0, case.length_m / 3, mm))
    return out
