"""The assembled linear system that every analysis works on.

    M q'' + (C + Omega G) q' + K q = f

with ``Omega`` the spin speed in rad/s.  A rotor on grounded bearings, the improved rotor
model (rotor plus equivalent chains) and the full system (rotor plus a support FE model) are
all :class:`LinearSystem` objects, so modal, Campbell, FRF and unbalance analyses work on each
unchanged.

Bearings whose coefficients depend on the spin speed (tables over speed) are held as
:class:`SpeedTerm` objects beside the constant matrices: ``K(Omega) = K + sum T' k(Omega) T``
(and the same for C).  :meth:`LinearSystem.at_speed` evaluates them and returns the constant
system at one speed; the analyses call it wherever they fix a speed, so a speed-dependent
system is never analysed with the bearings left out.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import scipy.sparse

from rotormj.errors import DOFError, RotormjError
from rotormj.arrays import readonly_float as _ro

_X_LABEL = re.compile(r"^x=([-+0-9.eE]+)\.(y|z|ry|rz)$")
# Canonical labels of shaft node DOFs are ``node=<i>.<dir>``: case-file names cannot contain
# "=", so no station, bearing or UFF-derived name ("n7") can collide with them (issue 16).
NODE_LABEL_PREFIX = "node="


def node_label(i: int, direction: str) -> str:
    """Canonical label of shaft node ``i``'s DOF ``direction`` (y, z, ry, rz): ``node=<i>.<dir>``.

    Internal: users address shaft nodes by station name or ``x=<position>.<dir>``.
    """
    return f"{NODE_LABEL_PREFIX}{i}.{direction}"
# A label "x=0.85.y" resolves to a shaft node within this distance (m).
X_LABEL_TOL_M = 1e-6


@dataclass(frozen=True)
class SpeedTerm:
    """A bearing whose 2x2 stiffness and damping follow the spin speed.

    Parameters
    ----------
    idx : tuple of int
        System DOFs the bearing acts on (journal y, z, then housing y, z if not grounded).
    T : ndarray, shape (2, len(idx))
        Relative-motion map: bearing deflection (y, z) = T q[idx].
    bearing : object
        Anything with ``name`` and ``coefficients_at(speeds_rad_s) -> (k, c)``, each
        shape (ns, 2, 2) (a :class:`rotormj.case.schema.Bearing`).
    """

    idx: tuple
    T: np.ndarray
    bearing: object

    def __post_init__(self):
        object.__setattr__(self, "idx", tuple(int(i) for i in self.idx))
        T = _ro(self.T)
        if T.shape != (2, len(self.idx)):
            raise RotormjError(f"SpeedTerm {getattr(self.bearing, 'name', '?')}: T has shape {T.shape}, "
                               f"expected (2, {len(self.idx)})")
        object.__setattr__(self, "T", T)

    def matrices_at(self, speeds_rad_s) -> tuple[np.ndarray, np.ndarray]:
        """T' k T and T' c T at each speed: two arrays of shape (ns, m, m), m = len(idx)."""
        k, c = self.bearing.coefficients_at(np.atleast_1d(np.asarray(speeds_rad_s, dtype=float)))
        return (np.einsum("ai,sab,bj->sij", self.T, k, self.T), np.einsum("ai,sab,bj->sij", self.T, c, self.T))


@dataclass(frozen=True)
class LinearSystem:
    """Mass, damping, gyroscopic and stiffness matrices with DOF labels.

    Parameters
    ----------
    M, C, G, K : ndarray, shape (n, n)
        kg (or kg m^2), N s/m, kg (per rad/s of spin), N/m.  M symmetric positive
        definite; G skew-symmetric; K may be unsymmetric (cross-coupled bearings).
    labels : tuple of str, length n
        Canonical DOF labels, e.g. ``"node=12.y"`` for shaft node 12 (:func:`node_label`), ``"ib.chain1.y"``.
    aliases : mapping str -> str
        Extra names of DOFs, e.g. ``"impeller.y" -> "node=21.y"``; aliases win over canonical labels.
    node_x_m : ndarray, shape (n_nodes,)
        Axial positions of the shaft nodes ``node=0 .. node=<n_nodes-1>`` (for shapes and ``x=`` labels).
    name : str
    speed_terms : tuple of SpeedTerm
        Bearings with speed-dependent coefficients, not included in ``K`` and ``C``: use
        :meth:`at_speed` (or :meth:`stiffness_damping_at`) to get the matrices at a speed.
    """

    M: np.ndarray
    C: np.ndarray
    G: np.ndarray
    K: np.ndarray
    labels: tuple[str, ...]
    aliases: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    node_x_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    name: str = ""
    speed_terms: tuple = ()

    def __post_init__(self):
        n = len(self.labels)
        # sparse (scipy.sparse) matrices stay sparse, as CSR: a large mesh (rotormj.rotor.sparse)
        sparse = any(scipy.sparse.issparse(getattr(self, key)) for key in ("M", "C", "G", "K"))
        for key in ("M", "C", "G", "K"):
            a = getattr(self, key)
            a = scipy.sparse.csr_array(a, dtype=float) if sparse else np.asarray(a, dtype=float)
            if a.shape != (n, n):
                raise RotormjError(f"LinearSystem.{key}: expected shape ({n}, {n}) to match the labels, got {a.shape}")
            if not np.all(np.isfinite(a.data if sparse else a)):
                raise RotormjError(f"LinearSystem.{key}: contains non-finite values")
            object.__setattr__(self, key, a if sparse else _ro(a))
        object.__setattr__(self, "_sparse", sparse)
        if len(set(self.labels)) != n:
            raise RotormjError("LinearSystem.labels: duplicate DOF labels")
        M = self.M
        scale = (abs(M).max() if sparse else np.max(np.abs(M))) or 1.0
        asym = abs(M - M.T).max() if sparse else np.max(np.abs(M - M.T))
        if asym > 1e-10 * scale:
            raise RotormjError("LinearSystem.M: not symmetric")
        diag = M.diagonal()
        if np.any(diag <= 0):
            i = int(np.flatnonzero(diag <= 0)[0])
            raise RotormjError(f"LinearSystem.M: DOF {self.labels[i]} has no mass (diagonal {diag[i]:g})")
        object.__setattr__(self, "labels", tuple(self.labels))
        object.__setattr__(self, "aliases", MappingProxyType(dict(self.aliases)))
        object.__setattr__(self, "node_x_m", _ro(self.node_x_m))
        object.__setattr__(self, "_index_map", {lab: i for i, lab in enumerate(self.labels)})
        terms = tuple(self.speed_terms)
        for t in terms:
            if not isinstance(t, SpeedTerm):
                raise RotormjError(f"LinearSystem.speed_terms: expected SpeedTerm objects, got {type(t).__name__}")
            if any(i < 0 or i >= n for i in t.idx):
                raise RotormjError(f"LinearSystem.speed_terms: bearing {t.bearing.name!r} acts on DOFs outside the system")
        object.__setattr__(self, "speed_terms", terms)

    @property
    def sparse(self) -> bool:
        """True if M, C, G, K are ``scipy.sparse`` CSR arrays (a mesh assembled sparse; only
        the analyses that say so take it: modal, receptance)."""
        return self._sparse

    @property
    def speed_dependent(self) -> bool:
        """True if some bearing coefficients follow the spin speed (see :meth:`at_speed`)."""
        return bool(self.speed_terms)

    def at_speed(self, speed_rad_s: float) -> "LinearSystem":
        """The constant system at spin speed ``speed_rad_s`` (rad/s): speed-dependent bearing
        coefficients evaluated there and added to K and C.  ``self`` if nothing depends on speed.

        Raises :class:`~rotormj.errors.CaseError` (naming the bearing and the speed) outside a
        bearing's coefficient table unless it holds its end values.
        """
        if not self.speed_terms:
            return self
        if self.sparse:
            K, C = self.K.tolil(), self.C.tolil()
            for t in self.speed_terms:
                kt, ct = t.matrices_at([speed_rad_s])
                ix = np.ix_(t.idx, t.idx)
                K[ix] = K[ix].toarray() + kt[0]
                C[ix] = C[ix].toarray() + ct[0]
            return LinearSystem(self.M, C.tocsr(), self.G, K.tocsr(), self.labels, self.aliases, self.node_x_m, self.name)
        K, C = self.stiffness_damping_at([speed_rad_s])
        return LinearSystem(self.M, C[0], self.G, K[0], self.labels, self.aliases, self.node_x_m, self.name)

    def stiffness_damping_at(self, speeds_rad_s) -> tuple[np.ndarray, np.ndarray]:
        """K and C at each of ``speeds_rad_s``: two arrays of shape (ns, n, n)."""
        if self.sparse:
            raise RotormjError(f"{self.name or 'system'}: {self.n} DOFs assembled sparse; K and C over speed are "
                               "dense (ns, n, n): use at_speed(speed) one speed at a time")
        w = np.atleast_1d(np.asarray(speeds_rad_s, dtype=float))
        K = np.repeat(self.K[None], w.size, axis=0)
        C = np.repeat(self.C[None], w.size, axis=0)
        for t in self.speed_terms:
            kt, ct = t.matrices_at(w)
            ix = np.ix_(t.idx, t.idx)
            K[(slice(None),) + ix] += kt
            C[(slice(None),) + ix] += ct
        return K, C

    def speed_range_rad_s(self) -> tuple[float, float] | None:
        """Spin speeds (rad/s) every bearing table covers; None: any speed."""
        lo, hi = -np.inf, np.inf
        for t in self.speed_terms:
            r = t.bearing.speed_range_rad_s() if hasattr(t.bearing, "speed_range_rad_s") else None
            if r is not None:
                lo, hi = max(lo, r[0]), min(hi, r[1])
        return None if (lo == -np.inf and hi == np.inf) else (float(lo), float(hi))

    @property
    def n(self) -> int:
        return len(self.labels)

    def resolve(self, label: str) -> str:
        """Canonical label of ``label`` (an alias, ``x=0.85.y`` or a canonical label).

        Station names (aliases) are looked up first: a user's name always means the user's
        station.
        """
        if label in self.aliases:
            return self.aliases[label]
        if label in self._index_map:
            return label
        m = _X_LABEL.match(label)
        if m and self.node_x_m.size:
            x = float(m.group(1))
            i = int(np.argmin(np.abs(self.node_x_m - x)))
            if abs(self.node_x_m[i] - x) > X_LABEL_TOL_M:
                raise DOFError(f"DOF {label!r}: no shaft node at x = {x:g} m (nearest {self.node_x_m[i]:g} m); "
                               "add a [[station]] there so the mesher places a node")
            return node_label(i, m.group(2))
        stations = sorted({a.rsplit(".", 1)[0] for a in self.aliases})
        raise DOFError(f"unknown DOF {label!r}: expected <station>.<y|z|ry|rz> with a station among "
                       f"{', '.join(stations)}, or x=<position>.<dir>")

    def index(self, labels) -> np.ndarray:
        """Integer indices of DOF labels (aliases resolved), shape (len(labels),)."""
        if isinstance(labels, str):
            labels = [labels]
        return np.array([self._index_map[self.resolve(lab)] for lab in labels], dtype=int)

    def stations(self) -> list[str]:
        """Names usable in ``<station>.<dir>`` labels."""
        seen = []
        for a in self.aliases:
            s = a.rsplit(".", 1)[0]
            if s not in seen:
                seen.append(s)
        return seen

    def shaft_dofs(self, direction: str) -> np.ndarray:
        """Indices of the shaft nodes' DOFs in ``direction`` (y, z, ry, rz), in node order."""
        return self.index([node_label(i, direction) for i in range(self.node_x_m.size)])
