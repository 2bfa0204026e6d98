"""An overhung rotor on a bearing frame whose two housings are coupled (the multi-port test case).

The frame: a rigid base (mass, yaw and pitch inertia) on ground springs at its four corners,
two bearing housings (point masses, y and z) each on springs to the base under it, a tie bar
joining the two housings in y and in z (so the housings are coupled directly, not only through
the base), and one inclined strut at the drive-end housing (y-z cross terms).  Its modes in
0-300 Hz are in-phase (base translation: both housings together) and anti-phase (base yaw and
pitch, the tie bar's mode: the housings against each other).  Damping is modal, 2 %.

The rotor is overhung: the impeller sits beyond the pump-end bearing, so the bearing forces
oppose each other in its first mode; the case's support is the frame's FRF matrix written to a
CSV file (FRF data only), as a user with an FE export or an impact test would give it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotormj.supports.structure import StructureModel

#: Bearing positions along the shaft (m): drive end ``de``, pump end ``pe``; impeller at 0.95 m.
BEARING_X_M = {"de": 0.10, "pe": 0.60}
#: Frame parameters (SI).  Base 600 kg, housings 40 kg, chosen so that the frame has in-phase
#: and anti-phase modes between 60 and 260 Hz.
FRAME = {"base_mass_kg": 600.0, "base_yaw_kg_m2": 30.0, "base_pitch_kg_m2": 36.0, "base_x_m": 0.35,
         "corner_dx_m": 0.45, "ground_k_n_per_m": 6.0e7, "housing_mass_kg": 40.0, "housing_k_n_per_m": 2.0e8,
         "tie_k_n_per_m": 8.0e7, "strut_k_n_per_m": 5.0e7, "strut_angle_deg": 35.0, "zeta": 0.02}


def bearing_frame_support(p: dict | None = None) -> StructureModel:
    """The frame as a :class:`StructureModel` with ports ``de.y, pe.y, de.z, pe.z``."""
    from rotormj.supports.pedestal import modal_damping_matrix

    q = dict(FRAME, **(p or {}))
    labels = ["de.y", "pe.y", "de.z", "pe.z", "base.y", "base.z", "base.rz", "base.ry"]
    n = len(labels)
    ix = {s: i for i, s in enumerate(labels)}
    M = np.diag([q["housing_mass_kg"]] * 4 + [q["base_mass_kg"]] * 2 + [q["base_yaw_kg_m2"], q["base_pitch_kg_m2"]])
    K = np.zeros((n, n))

    def spring(k, a: dict):
        v = np.zeros(n)
        for s, c in a.items():
            v[ix[s]] += c
        K[:] += k * np.outer(v, v)

    xc = q["base_x_m"]
    # base on ground springs at two corners in y and z (x = xc +- dx); y of a base point at x is
    # base.y + (x - xc) base.rz, z is base.z - (x - xc) base.ry (right-handed rotations)
    for s in (-1, 1):
        dx = s * q["corner_dx_m"]
        spring(q["ground_k_n_per_m"], {"base.y": 1.0, "base.rz": dx})
        spring(1.6 * q["ground_k_n_per_m"], {"base.z": 1.0, "base.ry": -dx})
    for b, xb in BEARING_X_M.items():
        dx = xb - xc
        spring(q["housing_k_n_per_m"], {f"{b}.y": 1.0, "base.y": -1.0, "base.rz": -dx})
        spring(1.3 * q["housing_k_n_per_m"], {f"{b}.z": 1.0, "base.z": -1.0, "base.ry": dx})
    spring(q["tie_k_n_per_m"], {"de.y": 1.0, "pe.y": -1.0})
    spring(q["tie_k_n_per_m"], {"de.z": 1.0, "pe.z": -1.0})
    a = np.radians(q["strut_angle_deg"])
    spring(q["strut_k_n_per_m"], {"de.y": np.cos(a), "de.z": np.sin(a)})
    C = modal_damping_matrix(M, K, q["zeta"])
    return StructureModel(M, K, C, tuple(labels), ("de.y", "pe.y", "de.z", "pe.z"), meta={"params": q})


CASE_TEXT = """\
[case]
name = "overhung rotor on a coupled bearing frame"
rated_speed_rpm = 3000.0

[materials.steel]
density_kg_m3 = 7850.0
youngs_modulus_pa = 2.1e11
poisson_ratio = 0.3

[[shaft]]
name = "shaft"
length_m = 1.0
outer_diameter_m = 0.09
material = "steel"

[[disk]]
name = "impeller"
position_m = 0.95
mass_kg = 45.0
polar_inertia_kg_m2 = 0.9
diametral_inertia_kg_m2 = 0.5

[[disk]]
name = "coupling"
position_m = 0.02
mass_kg = 8.0
polar_inertia_kg_m2 = 0.05
diametral_inertia_kg_m2 = 0.03

[[bearing]]
name = "de"
position_m = {de}
k_yy_n_per_m = 4.0e8
k_zz_n_per_m = 4.0e8
c_yy_n_s_per_m = {c}
c_zz_n_s_per_m = {c}

[[bearing]]
name = "pe"
position_m = {pe}
k_yy_n_per_m = 6.0e8
k_zz_n_per_m = 6.0e8
c_yy_n_s_per_m = {c}
c_zz_n_s_per_m = {c}

[[unbalance]]
name = "imbalance"
position_m = 0.95
magnitude_kg_m = 1.0e-4
phase_deg = 0.0

[damping]
alpha_1_per_s = 0.0
beta_s = 0.0

[support]
source = "frf"
file = "{file}"
"""


def write_overhung_frame_case(directory, lines: int = 2000, top_hz: float = 800.0, bearing_c_n_s_per_m: float = 0.0,
                              noise: float = 0.0, seed: int = 0, params: dict | None = None) -> Path:
    """Write ``frame_frf.csv`` (the frame's 4x4 receptance, ``lines`` lines up to ``top_hz`` plus 0 Hz,
    optional proportional complex noise of relative RMS ``noise``) and ``overhung_frame.toml``
    (the rotor with ``[support] source = "frf"``) into ``directory``; returns the case path."""
    from rotormj.frf.core import FRF
    from rotormj.frf.io import write_csv
    from rotormj.supports.structure import structure_receptance

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    s = bearing_frame_support(params)
    # a 0 Hz line (the static receptance) so that every analysis band from 0 Hz is covered
    f = np.linspace(0.0, top_hz, lines + 1)
    h = structure_receptance(s, f).h
    if noise:
        rng = np.random.default_rng(seed)
        h = h * (1 + noise * (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / np.sqrt(2))
    write_csv(FRF(f, h, s.ports, s.ports), d / "frame_frf.csv")
    text = CASE_TEXT.format(de=BEARING_X_M["de"], pe=BEARING_X_M["pe"], c=float(bearing_c_n_s_per_m), file="frame_frf.csv")
    (d / "overhung_frame.toml").write_text(text)
    return d / "overhung_frame.toml"
