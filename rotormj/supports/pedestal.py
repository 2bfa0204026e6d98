"""Built-in FE model of the pump's support structure (stand-in for the paper's NASTRAN model).

Two portal-frame pedestals stand on a rigid baseplate (z = 0) under the bearings, at
x = 0.25 m (in-board, ``ib``) and x = 1.45 m (out-board, ``ob``): each is two box-section
legs, clamped at their feet, joined at the shaft centre height by a saddle (cross-head) beam
whose centre carries the bearing housing (a lumped mass).  The pump casing, a stiff box beam
along x with a lumped mass and rotary inertia at its centre, joins the two saddle centres,
so the bearings are coupled.  Everything is built from 12-DOF space-frame elements
(Timoshenko stiffness, consistent Euler-Bernoulli mass), see :func:`frame_element_matrices`.

Frame: x along the shaft from the drive end, y horizontal, z vertical up.  The bearing
housing nodes ``ib`` and ``ob`` carry the port DOFs ``ib.y, ob.y, ib.z, ob.z``.

The structure is symmetric about the x-z plane and its masses lie on the shaft line, so y
motion (sway, roll, yaw) is uncoupled from z motion (bounce, surge, pitch): the paper's own
approximation (eq. 12) that forces perpendicular to a response have negligible effect holds
exactly here.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np
import scipy.linalg

from rotormj.errors import RotormjError
from rotormj.supports.structure import StructureModel

__all__ = [
    "PedestalParams",
    "PedestalParamsError",
    "box_section",
    "frame_element_matrices",
    "pedestal_support",
    "BoxSection",
    "modal_damping_matrix",
]

_DOF_NAMES = ("x", "y", "z", "rx", "ry", "rz")


class PedestalParamsError(RotormjError, ValueError):
    """Invalid pedestal parameters; the message names the field."""


# --------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class BoxSection:
    """Cross-section properties of a frame element, SI.

    Attributes
    ----------
    area : float
        A, m^2.
    i_y, i_z : float
        Second moments of area about the local y' and z' axes, m^4 (``i_z`` governs bending
        with displacement along y').
    j_t : float
        Torsion constant, m^4.
    as_y, as_z : float
        Shear areas for shear along y' and z', m^2 (``inf`` switches shear deformation off).
    """

    area: float
    i_y: float
    i_z: float
    j_t: float
    as_y: float
    as_z: float


def box_section(b_y: float, h_z: float, wall: float, shear: bool = True) -> BoxSection:
    """Thin-/thick-walled rectangular hollow section.

    Parameters
    ----------
    b_y, h_z : float
        Outer dimensions along the local y' and z' axes, m.
    wall : float
        Wall thickness, m; ``wall >= min(b_y, h_z) / 2`` gives the solid rectangle.
    shear : bool
        If False the shear areas are infinite (Euler-Bernoulli stiffness).

    Returns
    -------
    BoxSection

    Notes
    -----
    Torsion: Bredt's formula ``4 A_m^2 t / p_m`` on the wall mid-line (solid: Saint-Venant's
    series approximation ``beta a b^3``).  Shear areas: the walls parallel to the shear force
    carry it, ``A * b / (b + h)`` for shear along b; a solid rectangle uses 5/6 A.
    """
    b, h, t = float(b_y), float(h_z), float(wall)
    solid = 2 * t >= min(b, h)
    if solid:
        area = b * h
        i_z = h * b**3 / 12
        i_y = b * h**3 / 12
        a, c = max(b, h), min(b, h)
        j_t = c**3 * a * (1 / 3 - 0.21 * c / a * (1 - c**4 / (12 * a**4)))
        as_y = as_z = 5 / 6 * area
    else:
        bi, hi = b - 2 * t, h - 2 * t
        area = b * h - bi * hi
        i_z = (h * b**3 - hi * bi**3) / 12
        i_y = (b * h**3 - bi * hi**3) / 12
        am = (b - t) * (h - t)
        j_t = 4 * am**2 * t / (2 * ((b - t) + (h - t)))
        as_y = area * b / (b + h)
        as_z = area * h / (b + h)
    if not shear:
        as_y = as_z = math.inf
    return BoxSection(area, i_y, i_z, j_t, as_y, as_z)


# --------------------------------------------------------------------------- element
def frame_element_matrices(
    p1: np.ndarray,
    p2: np.ndarray,
    sec: BoxSection,
    e_pa: float,
    g_pa: float,
    rho_kg_m3: float,
    y_ref: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Global stiffness and mass matrices of a 2-node, 12-DOF space-frame element.

    Parameters
    ----------
    p1, p2 : array, shape (3,)
        End-node coordinates, m.
    sec : BoxSection
        Section, with local y' and z' as its principal axes.
    e_pa, g_pa : float
        Young's and shear moduli, Pa.
    rho_kg_m3 : float
        Density, kg/m^3.
    y_ref : array, shape (3,)
        A global vector giving the local y' axis (its component normal to the element axis).

    Returns
    -------
    k, m : array, shape (12, 12)
        Global matrices on ``[ux, uy, uz, rx, ry, rz]`` of node 1 then node 2 (N/m, N,
        N m/rad; kg, kg m, kg m^2).

    Notes
    -----
    Stiffness: Timoshenko (Przemieniecki), shear parameter ``phi = 12 E I / (G A_s L^2)``;
    exact for end-loaded prismatic beams, so one element per member reproduces the cantilever
    tip stiffness.  Mass: consistent Euler-Bernoulli cubic interpolation plus polar inertia
    ``rho (I_y + I_z) L`` for torsion; rotary inertia of bending is neglected (the
    members are short and their mass is small next to the lumped masses).
    """
    p1, p2 = np.asarray(p1, float), np.asarray(p2, float)
    d = p2 - p1
    L = float(np.linalg.norm(d))
    ex = d / L
    ey = np.asarray(y_ref, float) - np.dot(y_ref, ex) * ex
    ey /= np.linalg.norm(ey)
    ez = np.cross(ex, ey)
    R = np.vstack([ex, ey, ez])

    E, G, A = e_pa, g_pa, sec.area
    k = np.zeros((12, 12))
    # axial and torsion
    for (i, j), s in (((0, 6), E * A / L), ((3, 9), G * sec.j_t / L)):
        k[i, i] += s; k[j, j] += s; k[i, j] -= s; k[j, i] -= s
    # bending in x'-y' (v, theta_z) and x'-z' (w, theta_y, with theta_y = -dw/dx')
    for (v1, t1, v2, t2), I, As, sg in (((1, 5, 7, 11), sec.i_z, sec.as_y, 1.0),
                                        ((2, 4, 8, 10), sec.i_y, sec.as_z, -1.0)):
        phi = 12 * E * I / (G * As * L**2) if math.isfinite(As) else 0.0
        c = E * I / ((1 + phi) * L**3)
        kb = c * np.array([
            [12, sg * 6 * L, -12, sg * 6 * L],
            [sg * 6 * L, (4 + phi) * L**2, -sg * 6 * L, (2 - phi) * L**2],
            [-12, -sg * 6 * L, 12, -sg * 6 * L],
            [sg * 6 * L, (2 - phi) * L**2, -sg * 6 * L, (4 + phi) * L**2],
        ])
        ix = [v1, t1, v2, t2]
        k[np.ix_(ix, ix)] += kb

    mass = rho_kg_m3 * A * L
    m = np.zeros((12, 12))
    for (i, j), s in (((0, 6), mass), ((3, 9), rho_kg_m3 * (sec.i_y + sec.i_z) * L)):
        m[i, i] += s / 3; m[j, j] += s / 3; m[i, j] += s / 6; m[j, i] += s / 6
    for (v1, t1, v2, t2), sg in (((1, 5, 7, 11), 1.0), ((2, 4, 8, 10), -1.0)):
        mb = mass / 420 * np.array([
            [156, sg * 22 * L, 54, -sg * 13 * L],
            [sg * 22 * L, 4 * L**2, sg * 13 * L, -3 * L**2],
            [54, sg * 13 * L, 156, -sg * 22 * L],
            [-sg * 13 * L, -3 * L**2, -sg * 22 * L, 4 * L**2],
        ])
        ix = [v1, t1, v2, t2]
        m[np.ix_(ix, ix)] += mb

    T = np.kron(np.eye(4), R)
    return T.T @ k @ T, T.T @ m @ T


# --------------------------------------------------------------------------- assembly
class _Frame:
    """Minimal space-frame assembler: named nodes, elements, lumped masses, clamped nodes."""

    def __init__(self):
        self.names: list[str] = []
        self.xyz: list[np.ndarray] = []
        self.elems: list[tuple[int, int, BoxSection, float, float, float, np.ndarray]] = []
        self.lumped: list[tuple[int, np.ndarray]] = []
        self.fixed: set[int] = set()

    def node(self, name: str, xyz) -> int:
        self.names.append(name)
        self.xyz.append(np.asarray(xyz, float))
        return len(self.names) - 1

    def element(self, a: int, b: int, sec: BoxSection, e, g, rho, y_ref):
        self.elems.append((a, b, sec, e, g, rho, np.asarray(y_ref, float)))

    def mass(self, n: int, m_kg: float, inertia_kg_m2=(0.0, 0.0, 0.0)):
        self.lumped.append((n, np.array([m_kg, m_kg, m_kg, *inertia_kg_m2], float)))

    def clamp(self, n: int):
        self.fixed.add(n)

    def matrices(self) -> tuple[np.ndarray, np.ndarray, list[str]]:
        nn = len(self.names)
        K = np.zeros((6 * nn, 6 * nn))
        M = np.zeros((6 * nn, 6 * nn))
        for a, b, sec, e, g, rho, yr in self.elems:
            ke, me = frame_element_matrices(self.xyz[a], self.xyz[b], sec, e, g, rho, yr)
            ix = np.r_[6 * a:6 * a + 6, 6 * b:6 * b + 6]
            K[np.ix_(ix, ix)] += ke
            M[np.ix_(ix, ix)] += me
        for n, md in self.lumped:
            M[6 * n:6 * n + 6, 6 * n:6 * n + 6] += np.diag(md)
        free = [i for i in range(6 * nn) if i // 6 not in self.fixed]
        labels = [f"{self.names[i // 6]}.{_DOF_NAMES[i % 6]}" for i in free]
        K = K[np.ix_(free, free)]
        M = M[np.ix_(free, free)]
        # Assembly is symmetric up to round-off in T^T k T; symmetrise exactly.
        return 0.5 * (K + K.T), 0.5 * (M + M.T), labels


def modal_damping_matrix(M: np.ndarray, K: np.ndarray, zeta: float) -> np.ndarray:
    """``C = M Phi diag(2 zeta w_r) Phi^T M``: the same damping ratio on every mode.

    Parameters
    ----------
    M, K : array, shape (n, n)
        Mass and stiffness, K positive definite.
    zeta : float
        Modal damping ratio (0.02 = 2 %).

    Returns
    -------
    C : array, shape (n, n)
        Classical damping: ``Phi^T C Phi = diag(2 zeta w_r)`` for the mass-normalised modes.
    """
    lam, phi = scipy.linalg.eigh(K, M)
    w = np.sqrt(np.clip(lam, 0.0, None))
    mp = M @ phi
    C = (mp * (2 * zeta * w)) @ mp.T
    return 0.5 * (C + C.T)


# --------------------------------------------------------------------------- parameters
_NONNEG = ("casing_mass_kg", "ib_housing_mass_kg", "ob_housing_mass_kg", "damping_ratio")
_ANY_SIGN = ("x_ib_m", "x_ob_m", "casing_cg_x_m")


@dataclass(frozen=True)
class PedestalParams:
    """Physical parameters of the built-in pedestal support, SI units.

    Each pedestal is a portal frame across the shaft: two box-section legs at
    ``y = +-leg_spacing_y_m / 2`` clamped to the baseplate, joined at the shaft centre height
    by a box-section saddle (cross-head) that carries the bearing housing at its centre.  The
    casing, a stiff box beam along x, joins the two saddle centres.  The defaults are the
    tuned reference pump support (first combined-FRF resonances 101.7 Hz in y, 212 Hz in
    z); :func:`pedestal_support` documents the tuning and the resulting modes.

    Attributes
    ----------
    x_ib_m, x_ob_m : float
        Bearing (pedestal) positions along the shaft, m.
    shaft_height_m : float
        Shaft centre height above the baseplate = leg height, m.
    youngs_modulus_pa, poisson_ratio, density_kg_m3 : float
        Structural steel, Pa, -, kg/m^3.
    leg_spacing_y_m : float
        Distance between the two legs of a pedestal (saddle span), m.
    leg_depth_y_m, leg_width_x_m, leg_wall_m : float
        Leg box section: outer size across the shaft (y), along the shaft (x), wall, m.
    saddle_height_z_m, saddle_width_x_m, saddle_wall_m : float
        Saddle box section: outer height (z), width along the shaft (x), wall, m.
    casing_width_y_m, casing_height_z_m, casing_wall_m : float
        Box beam standing for the casing's stiffness (its steel mass counts too), m.
    casing_mass_kg : float
        Lumped casing mass beyond the casing beam's own (liquid, flanges, feet), kg, at the
        casing node nearest ``casing_cg_x_m``.
    casing_inertia_kg_m2 : tuple of 3 float
        Its rotary inertias about x (roll), y (pitch), z (yaw), kg m^2.
    casing_cg_x_m : float
        Axial position of the lumped casing mass, m (snapped to the nearest casing node).
    ib_housing_mass_kg, ob_housing_mass_kg : float
        Bearing housing masses at the saddle centres, kg (the out-board thrust bearing
        housing is the heavier one, which also makes the two pedestals differ).
    n_leg_elements, n_saddle_elements, n_casing_elements : int
        Mesh: elements per leg, per half saddle, along the casing.
    shear_deformation : bool
        Timoshenko (True) or Euler-Bernoulli (False) member stiffness.
    damping_ratio : float
        Modal damping ratio on every mode (0.02 = 2 %).
    """

    x_ib_m: float = 0.25
    x_ob_m: float = 1.45
    shaft_height_m: float = 0.6
    youngs_modulus_pa: float = 2.1e11
    poisson_ratio: float = 0.3
    density_kg_m3: float = 7850.0
    # Tuned to the Table 4 first resonances (see pedestal_support, Notes): leg spacing and
    # depth, saddle height and lumped casing mass (+ its inertias, 0.135 x mass).
    leg_spacing_y_m: float = 0.53
    leg_depth_y_m: float = 0.134
    leg_width_x_m: float = 0.25
    leg_wall_m: float = 0.012
    saddle_height_z_m: float = 0.152
    saddle_width_x_m: float = 0.25
    saddle_wall_m: float = 0.012
    casing_width_y_m: float = 0.60
    casing_height_z_m: float = 0.60
    casing_wall_m: float = 0.025
    casing_mass_kg: float = 329.0
    casing_inertia_kg_m2: tuple[float, float, float] = (44.4, 44.4, 44.4)
    casing_cg_x_m: float = 0.85
    ib_housing_mass_kg: float = 60.0
    ob_housing_mass_kg: float = 90.0
    n_leg_elements: int = 3
    n_saddle_elements: int = 2
    n_casing_elements: int = 6
    shear_deformation: bool = True
    damping_ratio: float = 0.02

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "shear_deformation":
                if not isinstance(v, (bool, np.bool_)):
                    raise PedestalParamsError(f"{f.name}: expected a bool, got {v!r}")
                continue
            if f.name.startswith("n_"):
                if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                    raise PedestalParamsError(f"{f.name}: expected an integer >= 1, got {v!r}")
                continue
            if f.name == "casing_inertia_kg_m2":
                try:
                    vals = tuple(float(x) for x in v)
                except (TypeError, ValueError):
                    raise PedestalParamsError(f"{f.name}: expected 3 numbers (roll, pitch, yaw), got {v!r}") from None
                if len(vals) != 3 or not all(math.isfinite(x) and x >= 0 for x in vals):
                    raise PedestalParamsError(f"{f.name}: expected 3 finite values >= 0 (roll, pitch, yaw), got {v!r}")
                object.__setattr__(self, f.name, vals)
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(v):
                raise PedestalParamsError(f"{f.name}: expected a finite number, got {v!r}")
            if f.name in _ANY_SIGN:
                continue
            if f.name == "poisson_ratio":
                if not -1.0 < v < 0.5:
                    raise PedestalParamsError(f"{f.name}: must lie in (-1, 0.5), got {v}")
            elif f.name in _NONNEG:
                if v < 0:
                    raise PedestalParamsError(f"{f.name}: must be >= 0, got {v}")
            elif v <= 0:
                raise PedestalParamsError(f"{f.name}: must be > 0, got {v}")
        if not self.x_ob_m > self.x_ib_m:
            raise PedestalParamsError(f"x_ob_m: must exceed x_ib_m = {self.x_ib_m}, got {self.x_ob_m}")
        if not self.x_ib_m <= self.casing_cg_x_m <= self.x_ob_m:
            raise PedestalParamsError(
                f"casing_cg_x_m: must lie between the bearings [{self.x_ib_m}, {self.x_ob_m}], got {self.casing_cg_x_m}")
        if self.damping_ratio >= 1:
            raise PedestalParamsError(f"damping_ratio: must be < 1 (underdamped), got {self.damping_ratio}")
        if self.leg_depth_y_m >= self.leg_spacing_y_m:
            raise PedestalParamsError(
                f"leg_depth_y_m: the legs ({self.leg_depth_y_m} m deep) overlap at spacing {self.leg_spacing_y_m} m")


# --------------------------------------------------------------------------- model
def pedestal_support(params: PedestalParams | None = None) -> StructureModel:
    """Finite-element model of the pump support: casing on two portal pedestals.

    Parameters
    ----------
    params : PedestalParams, optional
        Physical parameters; default the tuned reference pump support.

    Returns
    -------
    StructureModel
        DOFs: 6 per free node (``<node>.x|y|z|rx|ry|rz``); the leg feet are clamped to the
        rigid baseplate, so K is positive definite.  Ports ``("ib.y", "ob.y", "ib.z",
        "ob.z")`` are the translations of the bearing housing nodes ``ib`` and ``ob`` at
        the shaft centre.  ``meta`` holds the parameters and node coordinates.

    Notes
    -----
    Why a portal: the published support is about 5 times stiffer vertically than
    horizontally (Table 4: sum of 1/k_i is 9.2e-10 m/N in z, 4.6e-9 m/N in y) yet soft in
    absolute terms.  Steel columns loaded axially are far too stiff in z; a saddle beam in
    bending gives the vertical compliance, the sway of the legs the horizontal one, and the
    two can be tuned independently.

    Damping: ``C = M Phi diag(2 zeta w_r) Phi^T M`` with the mass-normalised undamped modes
    Phi, i.e. exactly ``zeta = params.damping_ratio`` on every mode (``Phi^T C Phi =
    diag(2 zeta w_r)``), so the receptance is an exact real-mode sum.

    Tuning (defaults).  Target: the out-board combined FRF ``H_ob,ob + H_ob,ib`` (eq. 12,
    m = 1) should have its first resonance at the published support's, 101.7 Hz in y and
    212 Hz in z (the seed paper's Table 4 chains, read in t and N/mm), and a static
    compliance near the chains' (sum of 1/k_i, aimed at 4.3e-9 m/N in y, 8.7e-10 m/N in z).  The
    geometry and steel were fixed by judgement; ``scipy.optimize.least_squares`` on log
    errors (frequencies weighted 10x) then chose the leg depth, saddle height, leg spacing
    and lumped casing mass (casing inertias tied to 0.135 x mass, a ~0.9 m cube); the leg
    spacing and depth were rounded to 0.53 m and 0.134 m and the saddle height and casing
    mass solved again for the two frequencies exactly, then rounded (0.152 m, 329 kg).
    The "first resonance" is the lowest mode carrying > 5 % of the combined FRF's static
    compliance (its residue ``phi_ob (phi_ob + phi_ib) / w_r^2``).

    Result with the defaults (138 DOFs, 997 kg moving mass, 2 % damping):

    ======  =============================================================
    Hz      mode (ports)
    ======  =============================================================
    101.7   y sway, ib and ob **in phase** (99 % of the y combined static)
    126.5   x surge (axial); slight anti-phase z through pitch
    173.4   y yaw, ib and ob in **anti-phase**
    179.6   casing roll about x, small in-phase y
    212.0   z bounce, ib and ob **in phase** (89 % of the z combined static)
    340.6   z pitch, ib and ob in **anti-phase**
    825.4   y, in phase (leg/saddle bending)
    956.6   z, in phase (saddle bending)
    ======  =============================================================

    Combined-FRF first resonances 101.70 Hz (y) and 212.00 Hz (z); static compliances
    4.10e-9 m/N (y) and 9.27e-10 m/N (z), against the Table 4 chains' exact sums of 1/k_i,
    4.63e-9 and 9.22e-10 m/N (0.89 and 1.01 times).  Mesh-converged: doubling and
    quadrupling every element count moves these by < 0.02 %.  Shear deformation matters
    (short box members): with Euler-Bernoulli stiffness the same geometry gives 133 Hz
    and 319 Hz.  Anti-phase
    modes are nearly absent from the combined FRF because the two pedestals differ only
    in their housing masses (60 and 90 kg).
    """
    p = params or PedestalParams()
    E = p.youngs_modulus_pa
    G = E / (2 * (1 + p.poisson_ratio))
    rho = p.density_kg_m3
    h = p.shaft_height_m
    a = p.leg_spacing_y_m / 2
    gy = np.array([0.0, 1.0, 0.0])
    gx = np.array([1.0, 0.0, 0.0])
    # Legs: local x' up, y' = global y, so b_y is the depth across the shaft (the sway
    # direction) and h_z the width along the shaft.
    leg = box_section(p.leg_depth_y_m, p.leg_width_x_m, p.leg_wall_m, p.shear_deformation)
    # Saddle: local x' along global y, y' = global x, z' = x' x y' = -z: b_y is the width
    # along the shaft, h_z the height (vertical bending, the z compliance).
    sad = box_section(p.saddle_width_x_m, p.saddle_height_z_m, p.saddle_wall_m, p.shear_deformation)
    cas = box_section(p.casing_width_y_m, p.casing_height_z_m, p.casing_wall_m, p.shear_deformation)

    fr = _Frame()
    centre = {}
    for name, x in (("ib", p.x_ib_m), ("ob", p.x_ob_m)):
        c = fr.node(name, (x, 0.0, h))
        centre[name] = c
        for side, ys in (("-", -a), ("+", a)):
            prev = fr.node(f"{name}.foot{side}", (x, ys, 0.0))
            fr.clamp(prev)
            nl = p.n_leg_elements
            for i in range(1, nl + 1):
                nid = fr.node(f"{name}.leg{side}.{i}", (x, ys, h * i / nl))
                fr.element(prev, nid, leg, E, G, rho, gy)
                prev = nid
            ns = p.n_saddle_elements
            for i in range(1, ns + 1):
                nid = c if i == ns else fr.node(f"{name}.saddle{side}.{i}", (x, ys * (1 - i / ns), h))
                # orient every saddle element from -y to +y so the section is placed alike
                if side == "-":
                    fr.element(prev, nid, sad, E, G, rho, gx)
                else:
                    fr.element(nid, prev, sad, E, G, rho, gx)
                prev = nid

    nc = p.n_casing_elements
    xs = np.linspace(p.x_ib_m, p.x_ob_m, nc + 1)
    prev = centre["ib"]
    cas_nodes = [prev]
    for i in range(1, nc + 1):
        nid = centre["ob"] if i == nc else fr.node(f"casing.{i}", (xs[i], 0.0, h))
        fr.element(prev, nid, cas, E, G, rho, gy)
        cas_nodes.append(nid)
        prev = nid
    icg = int(np.argmin(np.abs(xs - p.casing_cg_x_m)))
    fr.mass(cas_nodes[icg], p.casing_mass_kg, p.casing_inertia_kg_m2)
    fr.mass(centre["ib"], p.ib_housing_mass_kg)
    fr.mass(centre["ob"], p.ob_housing_mass_kg)

    K, M, labels = fr.matrices()
    C = modal_damping_matrix(M, K, p.damping_ratio)
    meta = {
        "source": "rotormj.supports.pedestal.pedestal_support",
        "params": asdict(p),
        "nodes": {n: tuple(float(v) for v in xyz) for n, xyz in zip(fr.names, fr.xyz)},
    }
    return StructureModel(M, K, C, tuple(labels), ("ib.y", "ob.y", "ib.z", "ob.z"), meta)
