"""Assemble the rotor FE model (shaft elements, disks, bearings) into a LinearSystem.

The bearings connect each journal to its housing.  The housing is rigid ground, or a DOF of
an attached structure (the improved model's chains, the full system's support model) given
as a second :class:`~rotormj.system.LinearSystem` appended block-diagonally.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import CaseError
from rotormj.rotor.elements import disk_matrices, shaft_element
from rotormj.rotor.mesh import DEFAULT_ELEMENTS_PER_SHAFT, Mesh, mesh_case
from rotormj.system import LinearSystem, SpeedTerm, node_label

DIRS = ("y", "z", "ry", "rz")


def shaft_matrices(case: Case, mesh: Mesh, *, shear: bool = True, rotary_inertia: bool = True):
    """Free-free shaft plus disks: M, G, K (4 n_nodes square) and the Rayleigh damping C."""
    nn = mesh.node_x_m.size
    n = 4 * nn
    M = np.zeros((n, n))
    G = np.zeros((n, n))
    K = np.zeros((n, n))
    for (a, b), si in zip(mesh.element_nodes, mesh.element_section):
        s = case.shaft[si]
        mat = s.material
        me, ge, ke = shaft_element(mesh.node_x_m[b] - mesh.node_x_m[a], s.outer_diameter_m, s.inner_diameter_m,
                                   mat.density_kg_m3, mat.youngs_modulus_pa, mat.shear_modulus_pa, mat.poisson_ratio,
                                   shear=shear, rotary_inertia=rotary_inertia)
        idx = np.r_[4 * a:4 * a + 4, 4 * b:4 * b + 4]
        M[np.ix_(idx, idx)] += me
        G[np.ix_(idx, idx)] += ge
        K[np.ix_(idx, idx)] += ke
    # Rayleigh damping of the shaft only (a stationary, structural approximation)
    C = case.damping.alpha_1_per_s * M + case.damping.beta_s * K
    for d in case.disks:
        i = mesh.station_node[d.name]
        md, gd = disk_matrices(d.mass_kg, d.polar_inertia_kg_m2, d.diametral_inertia_kg_m2)
        idx = np.arange(4 * i, 4 * i + 4)
        M[np.ix_(idx, idx)] += md
        G[np.ix_(idx, idx)] += gd
    return M, C, G, K


def rotor_system(case: Case, *, attached: LinearSystem | None = None,
                 housings: Mapping[str, tuple[str, str]] | None = None,
                 bearings: bool = True, shear: bool = True, rotary_inertia: bool = True,
                 elements_per_shaft: int = DEFAULT_ELEMENTS_PER_SHAFT, name: str | None = None) -> LinearSystem:
    """Assemble the rotor, optionally on an attached support structure.

    Parameters
    ----------
    case : Case
    attached : LinearSystem, optional
        A support (chains or FE model), appended block-diagonally after the rotor DOFs.
    housings : mapping bearing name -> (label_y, label_z), optional
        The DOFs of ``attached`` that each bearing's housing is joined to.  Bearings not
        listed are grounded.
    bearings : bool
        False gives the free-free rotor (no bearings at all).
    shear, rotary_inertia : bool
        Timoshenko (default) or simplified shaft elements.
    elements_per_shaft : int
        Mesh density (see :func:`rotormj.rotor.mesh.mesh_case`).

    Returns
    -------
    LinearSystem
        Bearings with coefficient tables over speed are its ``speed_terms`` (use
        ``at_speed``); constant bearings are in K and C.  Rotor DOFs ``node=<i>.<y|z|ry|rz>`` (:func:`rotormj.system.node_label`) first; aliases ``<station>.<dir>`` for every disk,
        bearing, unbalance and station; the attached DOFs keep their labels.
    """
    mesh = mesh_case(case, elements_per_shaft)
    M, C, G, K = shaft_matrices(case, mesh, shear=shear, rotary_inertia=rotary_inertia)
    nn = mesh.node_x_m.size
    labels = [node_label(i, d) for i in range(nn) for d in DIRS]
    aliases = {f"{st}.{d}": node_label(i, d) for st, i in mesh.station_node.items() for d in DIRS}
    nr = 4 * nn
    if attached is not None:
        if attached.speed_dependent:
            raise CaseError("support", f"attached system {attached.name!r} has speed-dependent terms; only the rotor's "
                            "bearings may depend on speed")
        clash = set(attached.labels) & set(labels)
        if clash:
            raise CaseError("support", f"attached DOF labels clash with rotor labels: {sorted(clash)}")
        n = nr + attached.n
        Mt, Ct, Gt, Kt = (np.zeros((n, n)) for _ in range(4))
        for big, small, sub in ((Mt, M, attached.M), (Ct, C, attached.C), (Gt, G, attached.G), (Kt, K, attached.K)):
            big[:nr, :nr] = small
            big[nr:, nr:] = sub
        M, C, G, K = Mt, Ct, Gt, Kt
        labels += list(attached.labels)
        aliases.update(attached.aliases)
    index = {lab: i for i, lab in enumerate(labels)}
    housings = dict(housings or {})
    unknown = set(housings) - {b.name for b in case.bearings}
    if unknown:
        raise CaseError("support", f"housing given for unknown bearings {sorted(unknown)}")
    terms: list[SpeedTerm] = []
    if bearings:
        for b in case.bearings:
            j = mesh.station_node[b.name]
            shaft_idx = [4 * j, 4 * j + 1]
            if b.name in housings:
                hy, hz = housings[b.name]
                try:
                    h_idx = [index[attached.aliases.get(hy, hy)], index[attached.aliases.get(hz, hz)]]
                except KeyError as e:
                    raise CaseError("support", f"bearing {b.name!r}: housing DOF {e.args[0]!r} not in the support model") from None
                idx = shaft_idx + h_idx
                # the bearing acts on the relative motion journal - housing
                T = np.array([[1, 0, -1, 0], [0, 1, 0, -1]], dtype=float)
            else:
                idx = shaft_idx
                T = np.eye(2)
            if b.speed_dependent:
                terms.append(SpeedTerm(tuple(idx), T, b))
            else:
                K[np.ix_(idx, idx)] += T.T @ b.k_n_per_m @ T
                C[np.ix_(idx, idx)] += T.T @ b.c_n_s_per_m @ T
            if b.name in housings:
                aliases[f"{b.name}.housing.y"] = labels[h_idx[0]]
                aliases[f"{b.name}.housing.z"] = labels[h_idx[1]]
    return LinearSystem(M, C, G, K, tuple(labels), aliases, mesh.node_x_m,
                        name or (case.name if attached is None else f"{case.name} + {attached.name}"),
                        speed_terms=tuple(terms))
