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
from rotormj.rotor.mesh import (DEFAULT_ELEMENTS_PER_SHAFT, DENSE_MAX_ELEMENTS, MAX_ELEMENTS, SPARSE_FROM_ELEMENTS, Mesh,
                                mesh_case)
from rotormj.system import LinearSystem, SpeedTerm, node_label

DIRS = ("y", "z", "ry", "rz")


def _dense_refused(n_el: int) -> CaseError:
    return CaseError("shaft", f"the mesh has {n_el} elements: this analysis assembles the rotor dense, which is "
                     f"limited to {DENSE_MAX_ELEMENTS} elements ({4 * (DENSE_MAX_ELEMENTS + 1)} DOFs, 128 MB a "
                     f"matrix); `modal` and `frf` take up to {MAX_ELEMENTS} (sparse); set fewer [[shaft]] "
                     "elements for the others")


def shaft_matrices(case: Case, mesh: Mesh, *, shear: bool = True, rotary_inertia: bool = True,
                   sparse: bool = False):
    """Free-free shaft plus disks: M, G, K (4 n_nodes square) and the Rayleigh damping C.

    ``sparse``: ``scipy.sparse`` CSR arrays (any mesh size up to ``MAX_ELEMENTS``); dense
    arrays otherwise, refused beyond ``DENSE_MAX_ELEMENTS`` elements (CaseError).
    """
    nn = mesh.node_x_m.size
    n = 4 * nn
    if sparse:
        return _sparse_shaft_matrices(case, mesh, shear=shear, rotary_inertia=rotary_inertia)
    if len(mesh.element_nodes) > DENSE_MAX_ELEMENTS:
        raise _dense_refused(len(mesh.element_nodes))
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


def _sparse_shaft_matrices(case: Case, mesh: Mesh, *, shear: bool, rotary_inertia: bool):
    """:func:`shaft_matrices` as CSR arrays: element blocks gathered as COO triplets (the same
    element matrices, so the dense and sparse systems agree to round-off)."""
    import scipy.sparse  # noqa: PLC0415

    nn = mesh.node_x_m.size
    n = 4 * nn
    rows, cols, vm, vg, vk = [], [], [], [], []
    cache = {}
    for (a, b), si in zip(mesh.element_nodes, mesh.element_section):
        s = case.shaft[si]
        mat = s.material
        key = (round(float(mesh.node_x_m[b] - mesh.node_x_m[a]), 15), si)
        if key not in cache:   # equal elements of a section are assembled from one computation
            cache[key] = shaft_element(mesh.node_x_m[b] - mesh.node_x_m[a], s.outer_diameter_m, s.inner_diameter_m,
                                       mat.density_kg_m3, mat.youngs_modulus_pa, mat.shear_modulus_pa,
                                       mat.poisson_ratio, shear=shear, rotary_inertia=rotary_inertia)
        me, ge, ke = cache[key]
        idx = np.r_[4 * a:4 * a + 4, 4 * b:4 * b + 4]
        rows.append(np.repeat(idx, 8))
        cols.append(np.tile(idx, 8))
        vm.append(me.ravel())
        vg.append(ge.ravel())
        vk.append(ke.ravel())
    for d in case.disks:
        i = mesh.station_node[d.name]
        md, gd = disk_matrices(d.mass_kg, d.polar_inertia_kg_m2, d.diametral_inertia_kg_m2)
        idx = np.arange(4 * i, 4 * i + 4)
        rows.append(np.repeat(idx, 4))
        cols.append(np.tile(idx, 4))
        vm.append(md.ravel())
        vg.append(gd.ravel())
        vk.append(np.zeros(16))
    r, c = np.concatenate(rows), np.concatenate(cols)

    def csr(v):
        v = np.concatenate(v)
        return scipy.sparse.csr_array((v, (r, c)), shape=(n, n))

    # the shaft's Rayleigh damping uses the shaft's M and K only (without the disks), as the dense path
    n_el = len(mesh.element_nodes)
    M_shaft = scipy.sparse.csr_array((np.concatenate(vm[:n_el]), (np.concatenate(rows[:n_el]), np.concatenate(cols[:n_el]))),
                                     shape=(n, n))
    M, G, K = csr(vm), csr(vg), csr(vk)
    C = case.damping.alpha_1_per_s * M_shaft + case.damping.beta_s * K
    return M, scipy.sparse.csr_array(C), G, K


def rotor_system(case: Case, *, attached: LinearSystem | None = None,
                 housings: Mapping[str, tuple[str, str]] | None = None,
                 bearings: bool = True, shear: bool = True, rotary_inertia: bool = True,
                 elements_per_shaft: int = DEFAULT_ELEMENTS_PER_SHAFT, name: str | None = None,
                 sparse: bool | None = False) -> LinearSystem:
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
    sparse : bool or None, default False
        True: ``scipy.sparse`` matrices (for the analyses that take them: modal, receptance);
        None: sparse when the mesh has more than ``SPARSE_FROM_ELEMENTS`` elements; False:
        dense, refused (CaseError) beyond ``DENSE_MAX_ELEMENTS``.

    Returns
    -------
    LinearSystem
        Bearings with coefficient tables over speed are its ``speed_terms`` (use
        ``at_speed``); constant bearings are in K and C.  Rotor DOFs ``node=<i>.<y|z|ry|rz>`` (:func:`rotormj.system.node_label`) first; aliases ``<station>.<dir>`` for every disk,
        bearing, unbalance and station; the attached DOFs keep their labels.
    """
    mesh = mesh_case(case, elements_per_shaft)
    if sparse is None:
        sparse = len(mesh.element_nodes) > SPARSE_FROM_ELEMENTS
    M, C, G, K = shaft_matrices(case, mesh, shear=shear, rotary_inertia=rotary_inertia, sparse=sparse)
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
        if sparse:
            import scipy.sparse  # noqa: PLC0415

            M, C, G, K = (scipy.sparse.block_diag((small, scipy.sparse.csr_array(sub)), format="lil")
                          for small, sub in ((M, attached.M), (C, attached.C), (G, attached.G), (K, attached.K)))
        else:
            Mt, Ct, Gt, Kt = (np.zeros((n, n)) for _ in range(4))
            for big, small, sub in ((Mt, M, attached.M), (Ct, C, attached.C), (Gt, G, attached.G), (Kt, K, attached.K)):
                big[:nr, :nr] = small
                big[nr:, nr:] = sub
            M, C, G, K = Mt, Ct, Gt, Kt
        labels += list(attached.labels)
        aliases.update(attached.aliases)
    index = {lab: i for i, lab in enumerate(labels)}
    if sparse:  # the bearings are added entry by entry
        K, C = K.tolil(), C.tolil()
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
            elif sparse:
                ix = np.ix_(idx, idx)
                K[ix] = K[ix].toarray() + T.T @ b.k_n_per_m @ T
                C[ix] = C[ix].toarray() + T.T @ b.c_n_s_per_m @ T
            else:
                K[np.ix_(idx, idx)] += T.T @ b.k_n_per_m @ T
                C[np.ix_(idx, idx)] += T.T @ b.c_n_s_per_m @ T
            if b.name in housings:
                aliases[f"{b.name}.housing.y"] = labels[h_idx[0]]
                aliases[f"{b.name}.housing.z"] = labels[h_idx[1]]
    return LinearSystem(M, C, G, K, tuple(labels), aliases, mesh.node_x_m,
                        name or (case.name if attached is None else f"{case.name} + {attached.name}"),
                        speed_terms=tuple(terms))
