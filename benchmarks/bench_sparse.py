"""Sparse against dense assembly and modal analysis of a large mesh (issue 15 item 9).

Prints, on the reference pump's rotor (grounded bearings) spinning at 3000 rpm:
- 300 elements (1228 DOFs): the dense eigensolution of the 2456-state matrix against the
  sparse shift-invert Arnoldi, both times, their ratio and the largest frequency difference;
- the same for a 100-line FRF (dense: one eigendecomposition and a modal sum; sparse: one LU a line);
- 5000 elements (20016 DOFs): the sparse path alone (the dense one would need 3.2 GB a matrix),
  assembly, modal and FRF times and the process's peak RSS.

Run: ``python benchmarks/bench_sparse.py``.
"""

import resource
import time

import numpy as np

import rotormj
from rotormj.analysis.modal import modal_analysis
from rotormj.models import build_system

SPEED = 3000 * np.pi / 30


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def main():
    mid = rotormj.with_values(None, {"shaft[*].elements": 38})
    d, td_build = timed(lambda: build_system(mid, "rotor"))
    s, ts_build = timed(lambda: build_system(mid, "rotor", sparse=True))
    md, td = timed(lambda: modal_analysis(d, SPEED, 8))
    ms, ts = timed(lambda: modal_analysis(s, SPEED, 8))
    diff = np.max(np.abs(ms.frequency_hz - md.frequency_hz) / md.frequency_hz)
    print(f"{d.n} DOFs: assembly dense {td_build:.2f} s, sparse {ts_build:.2f} s; modal (8 modes, 3000 rpm) "
          f"dense {td:.2f} s, sparse {ts:.3f} s, ratio {td / ts:.0f}x; max relative frequency difference {diff:.1e}")
    from rotormj.analysis.frf import receptance

    f = np.linspace(1.5, 300.0, 100)
    hd, tfd = timed(lambda: receptance(d, f, ["impeller.y"], ["impeller.y"], speed_rad_s=SPEED).h)
    hs, tfs = timed(lambda: receptance(s, f, ["impeller.y"], ["impeller.y"], speed_rad_s=SPEED).h)
    print(f"{d.n} DOFs: frf 100 lines dense (modal pencil) {tfd:.2f} s, sparse (LU per line) {tfs:.2f} s, ratio "
          f"{tfd / tfs:.1f}x; max relative difference {np.max(np.abs(hs - hd) / np.abs(hd)):.1e}")
    big = rotormj.with_values(None, {"shaft[*].elements": 625})
    b, tb_build = timed(lambda: build_system(big, "rotor", sparse=None))
    mb, tb = timed(lambda: modal_analysis(b, SPEED, 8))
    _, tfb = timed(lambda: receptance(b, f, ["impeller.y"], ["impeller.y"], speed_rad_s=SPEED))
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{b.n} DOFs (sparse {b.sparse}): assembly {tb_build:.2f} s, modal (8 modes) {tb:.2f} s, peak RSS {rss:.0f} MB; "
          f"frf 100 lines {tfb:.1f} s; dense M, C, G, K would take {4 * b.n**2 * 8 / 1e9:.1f} GB; lowest {np.round(mb.frequency_hz[:4], 3)} Hz")


if __name__ == "__main__":
    main()
