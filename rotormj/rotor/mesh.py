"""Mesher: nodes at every section end, disk, bearing, unbalance and station."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import CaseError

# Default target element length as a fraction of the shaft length.  With 24 elements over
# the shaft the first four modes of the reference pump are within 0.05 % of an 8x finer mesh
# (tests/rotor/test_assembly.py::test_default_mesh_converged); the case-file key
# ``elements`` overrides it per section.
DEFAULT_ELEMENTS_PER_SHAFT = 24
MERGE_TOL_M = 1e-9
#: Largest mesh assembled dense (elements over the whole shaft): 1000 elements are 4004 DOFs,
#: whose dense M, C, G, K take 128 MB each.  Larger meshes are assembled sparse
#: (``scipy.sparse``, about 1 kB per element), which ``modal`` and ``frf`` take; the other
#: analyses refuse them with a message (rotormj.rotor.assembly).  Documented in README.md.
DENSE_MAX_ELEMENTS = 1000
#: Where ``sparse=None`` (modal, frf) switches to sparse assembly: at 300 elements the dense
#: eigensolution of the 2456-state pump takes ~30 s, the sparse one 0.05 s, with frequencies
#: equal to 2e-10 (benchmarks/bench_sparse.py, tests/analysis/test_sparse.py).
SPARSE_FROM_ELEMENTS = 200
#: Largest mesh accepted at all (refused before any allocation): 20000 elements are 80004 DOFs,
#: about 20 MB of sparse matrices; the lowest modes take seconds, not hours.
MAX_ELEMENTS = 20000


@dataclass(frozen=True)
class Mesh:
    """Shaft nodes and elements.

    Attributes
    ----------
    node_x_m : ndarray, shape (n_nodes,)
    element_nodes : ndarray of int, shape (n_el, 2)
    element_section : ndarray of int, shape (n_el,)
        Index into ``case.shaft`` of each element.
    station_node : dict str -> int
        Node index of each named station (disks, bearings, unbalances, stations).
    """

    node_x_m: np.ndarray
    element_nodes: np.ndarray
    element_section: np.ndarray
    station_node: dict


def mesh_case(case: Case, elements_per_shaft: int = DEFAULT_ELEMENTS_PER_SHAFT) -> Mesh:
    """Place nodes: every section end and named position is a node; sections are subdivided.

    A section with ``elements = n`` in the case gets at least n elements (more if named
    positions fall inside it); otherwise each interval between fixed nodes gets
    ``ceil(length / (shaft_length / elements_per_shaft))`` elements.
    """
    total = case.length_m
    h_max = total / elements_per_shaft
    named = case.named_positions()
    asked = sum(s.elements or 0 for s in case.shaft) + len(named)
    if asked > MAX_ELEMENTS or elements_per_shaft > MAX_ELEMENTS:
        raise CaseError("shaft", f"the mesh would have at least {max(asked, elements_per_shaft)} elements "
                        f"(sections' elements plus named positions); at most {MAX_ELEMENTS} are accepted")
    xs, secs = [], []
    for s in case.shaft:
        fixed = [s.start_m, s.end_m] + [x for x in named.values() if s.start_m + MERGE_TOL_M < x < s.end_m - MERGE_TOL_M]
        fixed = np.unique(np.round(np.array(fixed), 12))
        if s.elements is not None:
            # user count: spread over the section, then split at named positions
            grid = np.linspace(s.start_m, s.end_m, s.elements + 1)
            # grid points that nearly coincide with a fixed one would make sliver elements
            tol = 1e-6 * s.length_m
            extra = [g for g in grid if np.min(np.abs(fixed - g)) > tol]
            pts = np.unique(np.concatenate([fixed, extra]))
        else:
            pts = [fixed[0]]
            for a, b in zip(fixed[:-1], fixed[1:]):
                n = max(1, int(np.ceil((b - a) / h_max - 1e-9)))
                pts.extend(np.linspace(a, b, n + 1)[1:])
            pts = np.array(pts)
        for a, b in zip(pts[:-1], pts[1:]):
            xs.append((a, b))
            secs.append(s.index)
    if len(xs) > MAX_ELEMENTS:
        raise CaseError("shaft", f"the mesh has {len(xs)} elements; at most {MAX_ELEMENTS} are accepted")
    node_x = [xs[0][0]] + [b for _, b in xs]
    node_x = np.array(node_x)
    el = np.column_stack([np.arange(len(xs)), np.arange(1, len(xs) + 1)])
    station_node = {}
    for name, x in named.items():
        i = int(np.argmin(np.abs(node_x - x)))
        station_node[name] = i
    return Mesh(node_x, el, np.array(secs, dtype=int), station_node)
