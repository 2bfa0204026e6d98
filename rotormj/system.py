"""The assembled linear system that every analysis works on.

    M q'' + (C + Omega G) q' + K q = f

with ``Omega`` the spin speed in rad/s.  A rotor on grounded bearings, the improved rotor
model (rotor plus equivalent chains) and the full system (rotor plus a support FE model) are
all :class:`LinearSystem` objects, so modal, Campbell, FRF and unbalance analyses work on each
unchanged.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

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
    """

    M: np.ndarray
    C: np.ndarray
    G: np.ndarray
    K: np.ndarray
    labels: tuple[str, ...]
    aliases: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    node_x_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    name: str = ""

    def __post_init__(self):
        n = len(self.labels)
        for key in ("M", "C", "G", "K"):
            a = np.asarray(getattr(self, key), dtype=float)
            if a.shape != (n, n):
                raise RotormjError(f"LinearSystem.{key}: expected shape ({n}, {n}) to match the labels, got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise RotormjError(f"LinearSystem.{key}: contains non-finite values")
            object.__setattr__(self, key, _ro(a))
        if len(set(self.labels)) != n:
            raise RotormjError("LinearSystem.labels: duplicate DOF labels")
        scale = np.max(np.abs(self.M)) or 1.0
        if np.max(np.abs(self.M - self.M.T)) > 1e-10 * scale:
            raise RotormjError("LinearSystem.M: not symmetric")
        if np.any(np.diag(self.M) <= 0):
            i = int(np.flatnonzero(np.diag(self.M) <= 0)[0])
            raise RotormjError(f"LinearSystem.M: DOF {self.labels[i]} has no mass (diagonal {self.M[i, i]:g})")
        object.__setattr__(self, "labels", tuple(self.labels))
        object.__setattr__(self, "aliases", MappingProxyType(dict(self.aliases)))
        object.__setattr__(self, "node_x_m", _ro(self.node_x_m))
        object.__setattr__(self, "_index_map", {lab: i for i, lab in enumerate(self.labels)})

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
