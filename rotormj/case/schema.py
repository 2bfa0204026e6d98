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


@dataclass(frozen=True)
class Bearing:
    """Linear bearing between the shaft station and its housing (ground or support).

    ``k`` and ``c`` are 2x2 in (y, z): force on the shaft = -k (q_shaft - q_housing) - c (...).
    """

    name: str
    position_m: float
    k_n_per_m: np.ndarray
    c_n_s_per_m: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "k_n_per_m", _ro(self.k_n_per_m).reshape(2, 2))
        object.__setattr__(self, "c_n_s_per_m", _ro(self.c_n_s_per_m).reshape(2, 2))

    def __eq__(self, other):
        return (isinstance(other, Bearing) and self.name == other.name and self.position_m == other.position_m
                and np.array_equal(self.k_n_per_m, other.k_n_per_m) and np.array_equal(self.c_n_s_per_m, other.c_n_s_per_m))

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
