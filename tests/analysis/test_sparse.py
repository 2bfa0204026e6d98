"""Sparse assembly of large meshes (rotormj.rotor.assembly sparse=, rotormj.analysis.sparse).

Issue 15 item 9: a mesh beyond the dense limit must not allocate n^2 matrices.  The sparse
path assembles the same element matrices as COO triplets and solves by shift-invert Arnoldi
(modes) and one sparse LU per line (FRFs).  The reference is the dense path on the same mesh
(an independent solver: LAPACK on the full matrices)."""

import json
import subprocess
import sys

import numpy as np
import pytest

import rotormj
from rotormj.analysis.frf import receptance
from rotormj.analysis.modal import modal_analysis
from rotormj.case.loader import load_case
from rotormj.errors import CaseError
from rotormj.models import build_system


def _mesh(case, per_section):
    return rotormj.with_values(case, {"shaft[*].elements": per_section})


def test_sparse_and_dense_assemble_the_same_matrices():
    c = _mesh(load_case(), 38)          # ~300 elements, pump with its pedestal network
    d, s = build_system(c, "improved"), build_system(c, "improved", sparse=True)
    assert s.sparse and not d.sparse and d.n == s.n > 1200
    for k in "MCGK":
        a, b = getattr(d, k), getattr(s, k).toarray()
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-13 * max(np.max(np.abs(a)), 1e-300), err_msg=k)


def test_sparse_modes_are_the_dense_ones_mid_size_mesh():
    # 300 elements at rest, undamped: the dense path is LAPACK's symmetric solver
    c = _mesh(load_case(), 38)
    d, s = build_system(c, "rotor"), build_system(c, "rotor", sparse=True)
    md, ms = modal_analysis(d, 0.0, 8), modal_analysis(s, 0.0, 8)
    np.testing.assert_allclose(ms.frequency_hz, md.frequency_hz, rtol=1e-9)


def test_sparse_modes_spinning_damped_cross_coupled():
    # the compressor: speed-dependent cross-coupled bearings, damping, gyroscopics (general eig)
    c = _mesh(load_case("compressor"), 8)
    d, s = build_system(c, "rotor"), build_system(c, "rotor", sparse=True)
    for speed in (0.0, 900.0):
        md, ms = modal_analysis(d, speed, 8), modal_analysis(s, speed, 8)
        np.testing.assert_allclose(ms.frequency_hz, md.frequency_hz, rtol=1e-8)
        np.testing.assert_allclose(ms.damping_ratio, md.damping_ratio, rtol=0, atol=1e-8)
        assert ms.whirl == md.whirl
        # shapes equal up to the normalisation both apply (largest translation = 1)
        np.testing.assert_allclose(np.abs(ms.shapes), np.abs(md.shapes), rtol=0, atol=1e-6)


@pytest.mark.parametrize("synchronous", [False, True])
def test_sparse_receptance_is_the_dense_one(synchronous):
    c = _mesh(load_case("compressor"), 8)
    d, s = build_system(c, "rotor"), build_system(c, "rotor", sparse=True)
    f = np.linspace(5.0, 300.0, 40)
    kw = {"synchronous": True} if synchronous else {"speed_rad_s": 700.0}
    hd = receptance(d, f, ["wheel2.y", "de.z"], ["wheel2.y"], method="direct", **kw).h
    hs = receptance(s, f, ["wheel2.y", "de.z"], ["wheel2.y"], **kw).h
    np.testing.assert_allclose(hs, hd, rtol=1e-9, atol=1e-9 * np.max(np.abs(hd)))


def test_dense_analyses_refuse_a_large_mesh_with_a_message():
    big = _mesh(load_case(), 200)        # 1600 elements: beyond the dense limit
    with pytest.raises(CaseError, match=r"shaft: the mesh has \d+ elements: this analysis assembles the rotor dense"):
        rotormj.campbell(big, speeds=2)
    with pytest.raises(CaseError, match="at most 20000"):
        build_system(_mesh(load_case(), 2600), "rotor", sparse=True)


LARGE = """
import json, resource, sys
import numpy as np
import rotormj
c = rotormj.with_values(None, {"shaft[*].elements": 625})    # 5000 elements, 20004 DOFs
r = rotormj.modal(c, modes=4, model="rotor", speed_rpm=[0, 3000])
print(json.dumps({"f": [p.frequency_hz.tolist() for p in r.per_speed],
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def test_large_mesh_modal_in_bounded_memory():
    """5000 elements: dense M, C, G, K would take 3.2 GB each; the sparse modal analysis (at rest
    by symmetric Lanczos, spinning by Arnoldi on the gyroscopic, damped system) runs in a fresh
    process within 600 MB, and its lowest modes are the converged ones: a 300-element mesh
    gives them to 1e-5 (its discretisation error at the 415 Hz mode is 3.4e-6)."""
    out = subprocess.run([sys.executable, "-c", LARGE], capture_output=True, text=True, check=True,
                         env={"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin",
                              **{k: v for k, v in __import__("os").environ.items() if k.startswith(("ROTORMJ", "HOME",
                                                                                                     "XDG"))}})
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert doc["rss_mb"] < 600, doc
    mid = build_system(_mesh(load_case(), 38), "rotor", sparse=True)
    for f, speed in zip(doc["f"], (0.0, 3000 * np.pi / 30)):
        np.testing.assert_allclose(f, modal_analysis(mid, speed, 4).frequency_hz, rtol=1e-5)
    print(f"\n5000 elements: peak RSS {doc['rss_mb']:.0f} MB")
