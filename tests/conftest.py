"""Shared test fixtures: small cases built from TOML text."""

import os

# Small dense matrices: BLAS threads only contend on the 2-core CI machine (measured: the
# rotor tests take 100 s with threads, 5 s without).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import tempfile

# Stored support fits (rotormj.supports.cache) go to a fresh directory per test session, never
# to the user's cache or beside the repository's files.
os.environ["ROTORMJ_CACHE_DIR"] = tempfile.mkdtemp(prefix="rotormj-test-cache-")

import numpy as np
import pytest

from rotormj.case.loader import loads_case, reference_case_text, reference_rotor_case_text

# Table 4 of the seed paper in SI (masses in t -> kg, stiffness N/mm -> N/m; see
# ../shared/reference/README.md for why).
TABLE4_Y = {"mass_kg": [36.0, 311.0, 793.0, 868.0, 3650.0, 16760.0],
            "stiffness_n_per_m": [6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10]}
TABLE4_Z = {"mass_kg": [125.0, 1067.0, 4834.0, 19060.0, 205500.0, 6264000.0],
            "stiffness_n_per_m": [1.40e9, 7.21e9, 1.79e10, 7.98e10, 9.90e11, 1.55e13]}


def table4_case_text(beta_s: float = 0.0) -> str:
    """The reference pump on the Table 4 chains (same chain at both bearings, eq. 12 m = 1),
    optionally with stiffness-proportional chain dampers c_i = beta k_i."""
    s = reference_rotor_case_text() + '\n[support]\nsource = "chains"\n'
    for b in ("ib", "ob"):
        for d, t in (("y", TABLE4_Y), ("z", TABLE4_Z)):
            s += f'\n[support.chains."{b}.{d}"]\nmass_kg = {t["mass_kg"]}\nstiffness_n_per_m = {t["stiffness_n_per_m"]}\n'
            if beta_s:
                s += f"damping_n_s_per_m = {[beta_s * k for k in t['stiffness_n_per_m']]}\n"
    return s


@pytest.fixture(scope="session")
def reference_case():
    """The reference pump rotor on rigid ground (the rotor FE tests)."""
    return loads_case(reference_rotor_case_text())


@pytest.fixture(scope="session")
def table4_case():
    return loads_case(table4_case_text(beta_s=1e-5))


@pytest.fixture(scope="session")
def pedestal_case():
    """The built-in case as shipped: the pump on the pedestal support model."""
    return loads_case(reference_case_text())


def uniform_case_text(length_m=1.0, diameter_m=0.05, density=7800.0, e=2.1e11, nu=0.3, bearings=(), disks=(),
                      elements=None, extra="") -> str:
    """A uniform shaft case; bearings = [(name, x, k)], disks = [(name, x, m, ip, id)]."""
    s = f"""
[case]
name = "uniform"
rated_speed_rpm = 3000.0
[materials.steel]
density_kg_m3 = {density!r}
youngs_modulus_pa = {e!r}
poisson_ratio = {nu!r}
[[shaft]]
length_m = {length_m!r}
outer_diameter_m = {diameter_m!r}
material = "steel"
"""
    if elements:
        s += f"elements = {elements}\n"
    for name, x, k in bearings:
        s += f'[[bearing]]\nname = "{name}"\nposition_m = {x!r}\nk_yy_n_per_m = {k!r}\nk_zz_n_per_m = {k!r}\n'
    for name, x, m, ip, idd in disks:
        s += (f'[[disk]]\nname = "{name}"\nposition_m = {x!r}\nmass_kg = {m!r}\npolar_inertia_kg_m2 = {ip!r}\n'
              f"diametral_inertia_kg_m2 = {idd!r}\n")
    return s + extra


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def centre_disk_case(length_m, diameter_m, e_pa, k_n_per_m, mass_kg, ip, idd, nu=0.3):
    """A disk at mid-span of a "massless" shaft (density 1 kg/m3, two elements) on two equal
    bearings at its ends, and the closed-form Euler-Bernoulli stiffnesses of its modes:
    tilt 1/k_t = L / (12 EI) + 2 / (L^2 k) (bending + bearing reactions M/L) and translation
    1/k_y = L^3 / (48 EI) + 1 / (2 k).  Returns (case, k_t, k_y)."""
    L, k = length_m, k_n_per_m
    case = loads_case(uniform_case_text(L, diameter_m, density=1.0, e=e_pa, nu=nu, elements=2,
                                        bearings=[("a", 0.0, k), ("b", L, k)], disks=[("disk", L / 2, mass_kg, ip, idd)]))
    EI = e_pa * np.pi * diameter_m**4 / 64
    return case, 1 / (L / (12 * EI) + 2 / (L**2 * k)), 1 / (L**3 / (48 * EI) + 1 / (2 * k))


def table_bearing_lines(name: str, x: float, speeds_rpm, **coefs) -> str:
    """A ``[[bearing]]`` with a coefficient table; ``coefs``: k_yy=[...], c_yz=... (units implied)."""
    s = f'[[bearing]]\nname = "{name}"\nposition_m = {x!r}\nspeeds_rpm = {[float(v) for v in speeds_rpm]!r}\n'
    for key, v in coefs.items():
        unit = "n_per_m" if key.startswith("k") else "n_s_per_m"
        v = [float(a) for a in v] if isinstance(v, (list, tuple, np.ndarray)) else float(v)
        s += f"{key}_{unit} = {v!r}\n"
    return s


def rigid_rotor_text(length_m=1.0, diameter_m=0.1, e=1e13, k0=1e5, k1=0.0, q1=0.0, c=0.0, top_rpm=6000.0,
                     elements=4, extra="") -> str:
    """A uniform, practically rigid shaft (E = 1e13 Pa, 50 x steel, the loader's plausible limit:
    48 EI / L^3 = 2.4e9 N/m against 2 k0 = 2e5 N/m) on two equal bearings at
    its ends whose coefficients are linear in the spin speed W (rad/s), tabulated at 0 and
    ``top_rpm`` (so the table's linear interpolation is exact):
    k_yy = k_zz = k0 + k1 W, k_yz = -k_zy = q1 W, c_yy = c_zz = c.

    Its cylindrical (translational) forward mode obeys m s^2 + 2 c s + 2 (k0 + k1 W) - 2 j q1 W = 0
    for r = y + j z (m the shaft mass), independent of the conical modes (bearings symmetric
    about the centre of mass) and of the gyroscopic terms (which act on rotations only)."""
    top = top_rpm * np.pi / 30
    s = uniform_case_text(length_m, diameter_m, e=e, elements=elements)
    for name, x in (("a", 0.0), ("b", length_m)):
        s += table_bearing_lines(name, x, [0.0, top_rpm], k_yy=[k0, k0 + k1 * top], k_zz=[k0, k0 + k1 * top],
                                 k_yz=[0.0, q1 * top], k_zy=[0.0, -q1 * top], c_yy=c, c_zz=c)
    return s + extra
