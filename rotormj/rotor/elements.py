"""Element matrices: Timoshenko shaft element and rigid disk.

DOF order of a node: ``[y, z, ry, rz]``; rz = dy/dx and ry = -dz/dx (right-handed small
rotations about +y and +z).  The equations of motion are

    M q'' + (C + Omega G) q' + K q = f,

with the spin speed Omega positive about +x and G skew-symmetric.

References
----------
Friswell, Penny, Garvey, Lees, *Dynamics of Rotating Machines*, CUP 2010, section 5.4
(Timoshenko element with shear; the coefficients below are the standard ones of
Przemieniecki and of Nelson, J. Mech. Des. 102 (1980) 793-803).
Cowper, J. Appl. Mech. 33 (1966) 335-340, for the shear coefficient of circular sections.
"""

from __future__ import annotations

import numpy as np

# Element DOF index maps from the 8 element DOFs [y1 z1 ry1 rz1 y2 z2 ry2 rz2] to the two
# bending planes written as (w1, theta1, w2, theta2) with theta = dw/dx:
#   x-y plane: (y, rz);  x-z plane: (z, -ry).
_XY = np.zeros((4, 8))
_XY[0, 0] = _XY[1, 3] = _XY[2, 4] = _XY[3, 7] = 1.0
_XZ = np.zeros((4, 8))
_XZ[0, 1] = _XZ[2, 5] = 1.0
_XZ[1, 2] = _XZ[3, 6] = -1.0


def shear_coefficient(poisson_ratio: float, inner_diameter_m: float = 0.0, outer_diameter_m: float = 1.0) -> float:
    """Cowper's shear coefficient of a (hollow) circular section (dimensionless).

    Solid: 6 (1 + nu) / (7 + 6 nu).  Hollow with m = d_i / d_o:
    6 (1 + nu)(1 + m^2)^2 / ((7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2).
    """
    nu = poisson_ratio
    m2 = (inner_diameter_m / outer_diameter_m) ** 2
    return 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


def _plane_matrices(length_m, ei, rho_a, rho_i, phi):
    """Stiffness, translational mass and rotary mass of one bending plane, (w, theta) DOFs."""
    L = length_m
    p = phi
    k = ei / ((1 + p) * L**3) * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, (4 + p) * L**2, -6 * L, (2 - p) * L**2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, (2 - p) * L**2, -6 * L, (4 + p) * L**2]])
    m1 = 13 / 35 + 7 / 10 * p + p**2 / 3
    m2 = (11 / 210 + 11 / 120 * p + p**2 / 24) * L
    m3 = 9 / 70 + 3 / 10 * p + p**2 / 6
    m4 = (13 / 420 + 3 / 40 * p + p**2 / 24) * L
    m5 = (1 / 105 + p / 60 + p**2 / 120) * L**2
    m6 = (1 / 140 + p / 60 + p**2 / 120) * L**2
    mt = rho_a * L / (1 + p) ** 2 * np.array([
        [m1, m2, m3, -m4],
        [m2, m5, m4, -m6],
        [m3, m4, m1, -m2],
        [-m4, -m6, -m2, m5]])
    r1 = 6 / 5
    r2 = (1 / 10 - p / 2) * L
    r3 = (2 / 15 + p / 6 + p**2 / 3) * L**2
    r4 = (-1 / 30 - p / 6 + p**2 / 6) * L**2
    mr = rho_i / (L * (1 + p) ** 2) * np.array([
        [r1, r2, -r1, r2],
        [r2, r3, -r2, r4],
        [-r1, -r2, r1, -r2],
        [r2, r4, -r2, r3]])
    return k, mt, mr


def shaft_element(length_m: float, outer_diameter_m: float, inner_diameter_m: float, density_kg_m3: float,
                  youngs_modulus_pa: float, shear_modulus_pa: float, poisson_ratio: float, *,
                  shear: bool = True, rotary_inertia: bool = True):
    """Mass, gyroscopic and stiffness matrices of a uniform Timoshenko shaft element.

    Parameters
    ----------
    length_m, outer_diameter_m, inner_diameter_m : float
    density_kg_m3, youngs_modulus_pa, shear_modulus_pa, poisson_ratio : float
    shear : bool
        Include shear deformation (False gives the Rayleigh / Euler-Bernoulli element).
    rotary_inertia : bool
        Include rotary inertia and the gyroscopic matrix (False: Euler-Bernoulli, no gyroscopics).

    Returns
    -------
    M, G, K : ndarray, shape (8, 8)
        In the element DOF order [y1 z1 ry1 rz1 y2 z2 ry2 rz2].  G multiplies the spin speed
        (rad/s) and the velocity.
    """
    area = np.pi / 4 * (outer_diameter_m**2 - inner_diameter_m**2)
    inertia = np.pi / 64 * (outer_diameter_m**4 - inner_diameter_m**4)
    ei = youngs_modulus_pa * inertia
    if shear:
        kappa = shear_coefficient(poisson_ratio, inner_diameter_m, outer_diameter_m)
        phi = 12 * ei / (kappa * shear_modulus_pa * area * length_m**2)
    else:
        phi = 0.0
    rho_i = density_kg_m3 * inertia if rotary_inertia else 0.0
    k, mt, mr = _plane_matrices(length_m, ei, density_kg_m3 * area, rho_i, phi)
    K = _XY.T @ k @ _XY + _XZ.T @ k @ _XZ
    M = _XY.T @ (mt + mr) @ _XY + _XZ.T @ (mt + mr) @ _XZ
    # Gyroscopic: per unit length the spinning section adds Ip' Omega rz' to the ry equation and
    # -Ip' Omega ry' to the rz equation (Ip' = 2 rho I); with rz(x) = N_theta P_xy q and
    # ry(x) = -N_theta P_xz q this is 2 (A - A^T), A = P_xy^T Mr P_xz.
    a = _XY.T @ mr @ _XZ
    G = 2.0 * (a - a.T)
    return M, G, K


def disk_matrices(mass_kg: float, polar_inertia_kg_m2: float, diametral_inertia_kg_m2: float):
    """Rigid disk at one node: M, G (4 x 4, node order [y, z, ry, rz]).

    The spinning disk's angular momentum Ip Omega along the tilted axis gives
    Id ry'' + Ip Omega rz' = M_y and Id rz'' - Ip Omega ry' = M_z.
    """
    M = np.diag([mass_kg, mass_kg, diametral_inertia_kg_m2, diametral_inertia_kg_m2])
    G = np.zeros((4, 4))
    G[2, 3] = polar_inertia_kg_m2
    G[3, 2] = -polar_inertia_kg_m2
    return M, G
