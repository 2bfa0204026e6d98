"""Impedance coupling throughput: 10,000 lines, 40 DOFs, 4 coupling DOFs.

Compares, in the same run, rotormj's coupler (general eq. 24, DOFs ordered once, only the
requested blocks touched) with pyFBS's documented LM-FBS recipe (block-diagonal Y, signed
Boolean B, Y_c = Y - Y B^T (B Y B^T)^+ B Y with a pseudo-inverse).  pyFBS 1.0.7 ships no
LM-FBS function, only this recipe in its docs (examples/07_coupling); it is run here with
numpy exactly as documented, and once more with its products re-associated by hand, the
best a user of the recipe could do.  All give the same coupled matrix (checked).

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_coupling.py
"""

import time

import numpy as np

from rotormj.coupling.lmfbs import couple
from rotormj.frf.core import FRF

NF, N1, N2, NC = 10_000, 28, 16, 4  # 28 + 16 - 4 = 40 coupled DOFs


def random_frf(rng, n, labels, f):
    # a damped random mass-spring system: a physical, invertible receptance
    A = rng.normal(size=(n, n))
    K = A @ A.T + n * np.eye(n)
    M = np.diag(rng.uniform(0.5, 2, n))
    w = 2 * np.pi * f[:, None, None]
    return FRF(f, np.linalg.inv(K[None] - w**2 * M[None] + 1j * w * 0.02 * K[None]), labels, labels)


def _boolean(Y1, Y2, pairs):
    n1, n2 = Y1.shape[1], Y2.shape[1]
    Y = np.zeros((Y1.shape[0], n1 + n2, n1 + n2), dtype=complex)
    Y[:, :n1, :n1] = Y1
    Y[:, n1:, n1:] = Y2
    B = np.zeros((len(pairs), n1 + n2))
    for k, (i, j) in enumerate(pairs):
        B[k, i], B[k, n1 + j] = 1.0, -1.0
    return Y, B


def pyfbs_recipe(Y1, Y2, pairs):
    """pyFBS's documented LM-FBS (examples/07_coupling): ``Y_int = Bu@Y_AnB@Bf.T``,
    ``Y_ABn = Y_AnB - Y_AnB@Bf.T@np.linalg.pinv(Y_int)@Bu@Y_AnB``, as written (Python
    evaluates the chain left to right, so its last product is a full n x n x n matmul)."""
    Y, B = _boolean(Y1, Y2, pairs)
    Y_int = B @ Y @ B.T
    return Y - Y @ B.T @ np.linalg.pinv(Y_int) @ B @ Y


def pyfbs_recipe_reassociated(Y1, Y2, pairs):
    """The same recipe with the products re-associated by hand (n x 4 blocks only)."""
    Y, B = _boolean(Y1, Y2, pairs)
    YBt = Y @ B.T
    return Y - YBt @ np.linalg.pinv(B @ YBt) @ (B @ Y)


def main():
    rng = np.random.default_rng(0)
    f = np.linspace(1, 500, NF)
    l1 = [f"r{i}" for i in range(N1 - NC)] + [f"c{i}" for i in range(NC)]
    l2 = [f"s{i}" for i in range(NC)] + [f"q{i}" for i in range(N2 - NC)]
    h1, h2 = random_frf(rng, N1, l1, f), random_frf(rng, N2, l2, f)
    iface = {f"c{i}": f"s{i}" for i in range(NC)}
    outs = l1 + l2[NC:]
    pairs = [(N1 - NC + i, i) for i in range(NC)]

    def best(fn, n=3):
        t = []
        for _ in range(n):
            t0 = time.perf_counter()
            r = fn()
            t.append(time.perf_counter() - t0)
        return min(t), r

    t_us, r_us = best(lambda: couple(h1, h2, iface, outs, outs))
    t_fbs, r_fbs = best(lambda: pyfbs_recipe(h1.h, h2.h, pairs))
    t_re, r_re = best(lambda: pyfbs_recipe_reassociated(h1.h, h2.h, pairs))
    # pyFBS's coupled matrix has both copies of the interface DOFs; keep one (the h1 copy)
    keep = list(range(N1)) + list(range(N1 + NC, N1 + N2))
    err = np.abs(r_us.h - r_fbs[:, keep][:, :, keep]).max() / np.abs(r_fbs).max()
    t_few, _ = best(lambda: couple(h1, h2, iface, ["r0", "r1"], ["r0"]))
    print(f"{NF} lines, {N1 + N2 - NC} coupled DOFs, {NC} coupling DOFs; max difference {err:.1e}")
    print(f"rotormj, full coupled matrix   {NF / t_us:12,.0f} lines/s")
    err_re = np.abs(r_re - r_fbs).max() / np.abs(r_fbs).max()
    print(f"pyFBS recipe as documented     {NF / t_fbs:12,.0f} lines/s")
    print(f"pyFBS recipe re-associated     {NF / t_re:12,.0f} lines/s   (same result to {err_re:.0e})")
    print(f"ratio rotormj / pyFBS          {t_fbs / t_us:12.1f} x   (target >= 3)")
    print(f"ratio rotormj / re-associated  {t_re / t_us:12.1f} x")
    print(f"rotormj, 2 outputs x 1 input   {NF / t_few:12,.0f} lines/s   ({t_fbs / t_few:.0f} x pyFBS full)")


if __name__ == "__main__":
    main()
