"""Case data containers: the rotor, its bearings and unbalances, and the optional support.

All values SI.  The containers are frozen; :mod:`rotormj.case.loader` builds them from TOML
and checks every cross-reference before any computation.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from rotormj.errors import CaseError
from rotormj.arrays import readonly_float as _ro


@dataclass(frozen=True)
class Material:
    """Isotropic elastic material.

    Parameters
    ----------
    name : str
    density_kg_m3 : float
    youngs_modulus_pa : float
    shear_modulus_pa : float
        Given directly or from Poisson's ratio, G = E / (2 (1 + nu)).
    poisson_ratio : float
    """

    name: str
    density_kg_m3: float
    youngs_modulus_pa: float
    shear_modulus_pa: float
    poisson_ratio: float


@dataclass(frozen=True)
class ShaftSection:
    """A uniform piece of shaft from ``start_m`` to ``start_m + length_m``."""

    index: int
    name: str
    start_m: float
    length_m: float
    outer_diameter_m: float
    inner_diameter_m: float
    material: Material
    elements: int | None = None  # None: chosen by the mesher

    @property
    def end_m(self) -> float:
        return self.start_m + self.length_m

    @property
    def area_m2(self) -> float:
        return np.pi / 4 * (self.outer_diameter_m**2 - self.inner_diameter_m**2)

    @property
    def second_moment_m4(self) -> float:
        return np.pi / 64 * (self.outer_diameter_m**4 - self.inner_diameter_m**4)


@dataclass(frozen=True)
class Disk:
    """Rigid disk: mass and inertias about its centre."""

    name: str
    position_m: float
    mass_kg: float
    polar_inertia_kg_m2: float
    diametral_inertia_kg_m2: float


OUTSIDE_TABLE = ("error", "hold")
# A speed this little outside a coefficient table (relative to its span) is still inside:
# the ends of a run-up profile land on the table ends up to rounding.
_TABLE_TOL = 1e-9


@dataclass(frozen=True)
class Bearing:
    """Linear bearing between the shaft station and its housing (ground or support).

    ``k`` and ``c`` are 2x2 in (y, z): force on the shaft = -k (q_shaft - q_housing) - c (...).
    Cross-coupled terms (``k[0, 1]`` = k_yz ...) are allowed; K need not be symmetric.

    Parameters
    ----------
    name : str
    position_m : float
    k_n_per_m, c_n_s_per_m : ndarray, shape (2, 2), or (ns, 2, 2) with ``speeds_rad_s``
        N/m and N s/m.  With a coefficient table, one 2x2 per table speed.
    speeds_rad_s : ndarray, shape (ns,), optional
        Strictly increasing spin speeds (rad/s) of a coefficient table (the form bearing
        programs export).  Between table speeds the coefficients are interpolated linearly.
    outside_table : {"error", "hold"}
        Outside the table: refuse (naming the bearing and the speed), or hold the end values.
    speeds_rpm : ndarray, optional
        The table speeds as written in the case file (for exact round trips; not compared).
    """

    name: str
    position_m: float
    k_n_per_m: np.ndarray
    c_n_s_per_m: np.ndarray
    speeds_rad_s: np.ndarray | None = None
    outside_table: str = "error"
    speeds_rpm: np.ndarray | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        p = f"bearing {self.name!r}"
        if self.outside_table not in OUTSIDE_TABLE:
            raise CaseError(f"{p}.outside_table", f"expected 'error' or 'hold', got {self.outside_table!r}")
        if self.speeds_rad_s is None:
            for key in ("k_n_per_m", "c_n_s_per_m"):
                a = np.asarray(getattr(self, key), dtype=float)
                if a.size != 4:
                    raise CaseError(f"{p}.{key}", f"expected a 2x2 matrix (no speeds_rad_s table), got shape {a.shape}")
                object.__setattr__(self, key, _ro(a).reshape(2, 2))
            return
        sp = np.asarray(self.speeds_rad_s, dtype=float).reshape(-1)
        if sp.size < 1 or not np.all(np.isfinite(sp)):
            raise CaseError(f"{p}.speeds_rad_s", "expected at least one finite speed")
        if np.any(np.diff(sp) <= 0):
            i = int(np.flatnonzero(np.diff(sp) <= 0)[0])
            raise CaseError(f"{p}.speeds_rad_s", f"speeds must be strictly increasing, got {sp[i]:g} then {sp[i + 1]:g} rad/s")
        if sp[0] < 0:
            raise CaseError(f"{p}.speeds_rad_s", f"speeds must be >= 0, got {sp[0]:g} rad/s")
        object.__setattr__(self, "speeds_rad_s", _ro(sp))
        for key in ("k_n_per_m", "c_n_s_per_m"):
            a = np.asarray(getattr(self, key), dtype=float)
            if a.size == 4:
                a = np.broadcast_to(a.reshape(2, 2), (sp.size, 2, 2))
            if a.shape != (sp.size, 2, 2):
                raise CaseError(f"{p}.{key}", f"expected shape ({sp.size}, 2, 2) to match speeds_rad_s, got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise CaseError(f"{p}.{key}", "contains non-finite values")
            object.__setattr__(self, key, _ro(a))
        if self.speeds_rpm is not None:
            object.__setattr__(self, "speeds_rpm", _ro(self.speeds_rpm))

    @property
    def speed_dependent(self) -> bool:
        """True for a coefficient table over speed."""
        return self.speeds_rad_s is not None

    @property
    def cross_coupled(self) -> bool:
        """True if any k_yz, k_zy, c_yz, c_zy is non-zero (at any table speed)."""
        k, c = self.k_n_per_m.reshape(-1, 2, 2), self.c_n_s_per_m.reshape(-1, 2, 2)
        return bool(np.any(k[:, 0, 1]) or np.any(k[:, 1, 0]) or np.any(c[:, 0, 1]) or np.any(c[:, 1, 0]))

    def _weights(self, speeds_rad_s: np.ndarray):
        """Interpolation indices and weights for speeds (rad/s), checking the table range."""
        sp = self.speeds_rad_s
        w = np.asarray(speeds_rad_s, dtype=float)
        tol = _TABLE_TOL * max(sp[-1] - sp[0], sp[-1], 1.0)
        if self.outside_table == "error":
            bad = (w < sp[0] - tol) | (w > sp[-1] + tol) | ~np.isfinite(w)
            if np.any(bad):
                x = float(w[bad][0])
                raise CaseError(f"bearing {self.name!r}",
                                f"spin speed {x * 30 / np.pi:.6g} rpm ({x:.6g} rad/s) is outside its coefficient table "
                                f"({sp[0] * 30 / np.pi:.6g} to {sp[-1] * 30 / np.pi:.6g} rpm); extend speeds_rpm or set "
                                'outside_table = "hold"')
        w = np.clip(w, sp[0], sp[-1])
        if sp.size == 1:
            return np.zeros(w.shape, int), np.zeros(w.shape)
        i = np.clip(np.searchsorted(sp, w, side="right") - 1, 0, sp.size - 2)
        t = (w - sp[i]) / (sp[i + 1] - sp[i])
        return i, t

    def coefficients(self, speed_rad_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness (N/m) and damping (N s/m), each 2x2, at a spin speed (rad/s)."""
        if self.speeds_rad_s is None:
            return self.k_n_per_m, self.c_n_s_per_m
        k, c = self.coefficients_at(np.array([float(speed_rad_s)]))
        return k[0], c[0]

    def coefficients_at(self, speeds_rad_s) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping at many speeds (rad/s): two arrays of shape (ns, 2, 2)."""
        w = np.atleast_1d(np.asarray(speeds_rad_s, dtype=float))
        if self.speeds_rad_s is None:
            return (np.broadcast_to(self.k_n_per_m, (w.size, 2, 2)).copy(),
                    np.broadcast_to(self.c_n_s_per_m, (w.size, 2, 2)).copy())
        i, t = self._weights(w)
        if self.speeds_rad_s.size == 1:
            return self.k_n_per_m[i].copy(), self.c_n_s_per_m[i].copy()
        t = t[:, None, None]
        k = (1 - t) * self.k_n_per_m[i] + t * self.k_n_per_m[i + 1]
        c = (1 - t) * self.c_n_s_per_m[i] + t * self.c_n_s_per_m[i + 1]
        return k, c

    def speed_range_rad_s(self) -> tuple[float, float] | None:
        """(lowest, highest) speed the coefficients are defined for; None: any speed."""
        if self.speeds_rad_s is None or self.outside_table == "hold":
            return None
        return float(self.speeds_rad_s[0]), float(self.speeds_rad_s[-1])

    def __eq__(self, other):
        def same(a, b):
            return (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))
        return (isinstance(other, Bearing) and self.name == other.name and self.position_m == other.position_m
                and np.array_equal(self.k_n_per_m, other.k_n_per_m) and np.array_equal(self.c_n_s_per_m, other.c_n_s_per_m)
                and same(self.speeds_rad_s, other.speeds_rad_s) and self.outside_table == other.outside_table)

    __hash__ = None


@dataclass(frozen=True)
class Unbalance:
    """Mass unbalance: ``magnitude_kg_m`` = m e, at angle ``phase_rad`` from +y towards +z at t = 0."""

    name: str
    position_m: float
    magnitude_kg_m: float
    phase_rad: float
    phase_deg: float | None = field(default=None, compare=False)  # as written in the file, for exact round trips


@dataclass(frozen=True)
class Station:
    """A user-named position along the shaft (for outputs and sensors)."""

    name: str
    position_m: float


@dataclass(frozen=True)
class ProportionalDamping:
    """Rayleigh damping of the shaft elements, C = alpha M + beta K (stationary)."""

    alpha_1_per_s: float = 0.0
    beta_s: float = 0.0


@dataclass(frozen=True)
class ChainSpec:
    """A serial spring-mass chain as given in a case (m1 at the bearing, last spring to ground)."""

    label: str
    mass_kg: np.ndarray
    stiffness_n_per_m: np.ndarray
    damping_n_s_per_m: np.ndarray

    def __post_init__(self):
        for k in ("mass_kg", "stiffness_n_per_m", "damping_n_s_per_m"):
            object.__setattr__(self, k, _ro(getattr(self, k)))

    def __eq__(self, other):
        return (isinstance(other, ChainSpec) and self.label == other.label
                and all(np.array_equal(getattr(self, k), getattr(other, k))
                        for k in ("mass_kg", "stiffness_n_per_m", "damping_n_s_per_m")))

    __hash__ = None


@dataclass(frozen=True)
class SupportSpec:
    """The ``[support]`` table: where the support's dynamics come from.

    ``source`` is one of ``"chains"``, ``"modal"``, ``"frf"``, ``"pedestal"``.  The
    source-specific parameters are kept as validated plain data; the ``supports`` package
    turns them into models.
    """

    source: str
    chains: tuple[ChainSpec, ...] = ()
    frf_file: str | None = None
    modal: dict = field(default_factory=dict)
    pedestal: dict = field(default_factory=dict)
    combine: str = "coupled"  # how chains are fitted from a full support: "coupled" (eq. 12, m=1) or "driving"
    n_dof: int | None = None
    drop_unrealizable: bool = False  # drop (and report) modes no chain can represent instead of failing
    # the support's equivalent in the improved model and MuJoCo: "network" (every mode at every
    # bearing, rotormj.supports.network) or "chains" (the paper's eq. 12); None: "network"
    # where the support has transfer FRFs (not source = "chains")
    equivalent: str | None = None
    network: dict = field(default_factory=dict)  # source = "network": dofs, mass_kg, stiffness/damping matrices
    # source = "frf": more files (one per driving point, say) beside frf_file, UFF node number ->
    # station name, and how unmeasured DOF pairs are treated (rotormj.supports.data)
    frf_files: tuple[str, ...] = ()
    nodes: dict = field(default_factory=dict)
    pairs: str = "fill"

    @property
    def files(self) -> tuple[str, ...]:
        """Every FRF file of the support (``frf_file`` first)."""
        return ((self.frf_file,) if self.frf_file else ()) + tuple(self.frf_files)


@dataclass(frozen=True)
class RunupSpec:
    start_rpm: float = 0.0
    stop_rpm: float = 6000.0
    rate_rpm_per_s: float = 600.0
    dwell_s: float = 0.0


@dataclass(frozen=True)
class SimulationSpec:
    segments: int | None = None
    timestep_s: float | None = None
    record_rate_hz: float = 10000.0
    gravity: bool = False
    shear: bool = True  # shear compliance (kappa G A) in the MuJoCo shaft; False: the no-shear hinge chain
    # inertia on the hinge chain's zig-zag patterns (rotormj.mjcf.generator.ZIGZAG_CAP_FACTOR):
    # a 2-3x longer stable step; False: the chain without it (the code path before issue 17)
    zigzag_inertia: bool = True
    # The MuJoCo model cannot carry [damping] (stationary shaft damping): simulate without it
    # only when the user says so (rotormj.mjcf.generator.check_shaft_damping).
    omit_shaft_damping: bool = False


@dataclass(frozen=True)
class Case:
    """A complete case.  Positions in m from the drive end, x along the shaft."""

    name: str
    rated_speed_rpm: float
    materials: dict
    shaft: tuple[ShaftSection, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    unbalances: tuple[Unbalance, ...] = ()
    stations: tuple[Station, ...] = ()
    damping: ProportionalDamping = ProportionalDamping()
    support: SupportSpec | None = None
    runup: RunupSpec = RunupSpec()
    simulation: SimulationSpec = SimulationSpec()
    # API 684's maximum continuous speed (rpm); None: the rated speed
    max_continuous_speed_rpm: float | None = None
    source_path: str | None = field(default=None, compare=False)
    source_text: str | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if not self.shaft:
            raise CaseError("shaft", "at least one [[shaft]] section is required")

    @property
    def length_m(self) -> float:
        return self.shaft[-1].end_m

    def named_positions(self) -> dict[str, float]:
        """Station name -> x (disks, bearings, unbalances, user stations)."""
        out: dict[str, float] = {}
        for group in (self.disks, self.bearings, self.unbalances, self.stations):
            for item in group:
                out[item.name] = item.position_m
        return out

    def replace(self, **changes) -> "Case":
        return replace(self, **changes)
