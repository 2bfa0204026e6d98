"""The general bearings' stage callback in C (optional fast path of :mod:`rotormj.sim.bearing_forces`).

MuJoCo's Python bindings accept a ctypes function pointer as ``mjcb_control`` and call it
natively, without entering Python.  The callback below does what
:class:`rotormj.sim.bearing_forces.StageForces` does (forces ``-k(W) x - c(W) x'`` from the
tendon lengths and velocities and the spin speed of the stage, the table interpolated
linearly, end values held) for one registered ``MjData``: it reads and writes that data's
arrays through pointers handed over from Python and does nothing for any other data.

It is compiled on first use with the system's C compiler into a per-user cache
(``$XDG_CACHE_HOME/rotormj`` or ``~/.cache/rotormj``, keyed by a hash of the source); without a
compiler, or with ``ROTORMJ_PYTHON_BEARING_FORCES=1``, :func:`load` returns None and the
Python callback is used (same forces, more time per step: see docs/bearings.md).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

import numpy as np

SOURCE = r"""
typedef struct {
    const double *ten_length, *ten_velocity, *qvel;
    double *ctrl;
    const void *data;
    long spin, nb;
    const long *ty, *tz, *ay, *az, *ns, *off;  /* per bearing; off: start of its table */
    const double *ly, *lz;                     /* per bearing: tendon rest lengths */
    const double *sp, *k, *c;                  /* tables, concatenated: sp[ns], k[ns*4], c[ns*4] */
    long calls;
} rmj_state;

static rmj_state *S = 0;

void rmj_set(rmj_state *s) { S = s; }

void rmj_callback(const void *m, void *d) {
    (void)m;
    if (!S || d != S->data) return;
    S->calls++;
    double w = S->qvel[S->spin];
    for (long b = 0; b < S->nb; b++) {
        long n = S->ns[b], o = S->off[b];
        const double *sp = S->sp + o, *k = S->k + 4 * o, *c = S->c + 4 * o;
        double kk[4], cc[4];
        if (n == 1 || w <= sp[0]) {
            for (int q = 0; q < 4; q++) { kk[q] = k[q]; cc[q] = c[q]; }
        } else if (w >= sp[n - 1]) {
            for (int q = 0; q < 4; q++) { kk[q] = k[4 * (n - 1) + q]; cc[q] = c[4 * (n - 1) + q]; }
        } else {
            long i = 0;
            while (i < n - 2 && w >= sp[i + 1]) i++;
            double t = (w - sp[i]) / (sp[i + 1] - sp[i]);
            for (int q = 0; q < 4; q++) {
                kk[q] = (1 - t) * k[4 * i + q] + t * k[4 * (i + 1) + q];
                cc[q] = (1 - t) * c[4 * i + q] + t * c[4 * (i + 1) + q];
            }
        }
        double dy = S->ten_length[S->ty[b]] - S->ly[b], dz = S->ten_length[S->tz[b]] - S->lz[b];
        double vy = S->ten_velocity[S->ty[b]], vz = S->ten_velocity[S->tz[b]];
        S->ctrl[S->ay[b]] = -(kk[0] * dy + kk[1] * dz + cc[0] * vy + cc[1] * vz);
        S->ctrl[S->az[b]] = -(kk[2] * dy + kk[3] * dz + cc[2] * vy + cc[3] * vz);
    }
}

long rmj_calls(void) { return S ? S->calls : 0; }
"""


class _State(ctypes.Structure):
    _fields_ = [("ten_length", ctypes.c_void_p), ("ten_velocity", ctypes.c_void_p), ("qvel", ctypes.c_void_p),
                ("ctrl", ctypes.c_void_p), ("data", ctypes.c_void_p), ("spin", ctypes.c_long), ("nb", ctypes.c_long),
                ("ty", ctypes.c_void_p), ("tz", ctypes.c_void_p), ("ay", ctypes.c_void_p), ("az", ctypes.c_void_p),
                ("ns", ctypes.c_void_p), ("off", ctypes.c_void_p), ("ly", ctypes.c_void_p), ("lz", ctypes.c_void_p),
                ("sp", ctypes.c_void_p), ("k", ctypes.c_void_p), ("c", ctypes.c_void_p), ("calls", ctypes.c_long)]


_LIB = None
_TRIED = False


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rotormj"


def _compile() -> Path | None:
    digest = hashlib.sha256((SOURCE + sys.platform).encode()).hexdigest()[:16]
    out = _cache_dir() / f"bearing_forces_{digest}.so"
    if out.exists():
        return out
    cc = os.environ.get("CC") or (sysconfig.get_config_var("CC") or "cc").split()[0]
    if shutil.which(cc) is None:
        cc = shutil.which("cc") or shutil.which("gcc")
        if cc is None:
            return None
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory() as tmp:
            src = Path(tmp) / "bearing_forces.c"
            src.write_text(SOURCE)
            tmp_out = Path(tmp) / out.name
            subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(tmp_out), str(src)], check=True,
                           capture_output=True, timeout=60)
            os.replace(tmp_out, out)  # atomic: concurrent workers never load a half-written file
    except (OSError, subprocess.SubprocessError):
        return None
    return out


def load():
    """The compiled library (ctypes CDLL), or None (no compiler, or disabled)."""
    global _LIB, _TRIED
    if os.environ.get("ROTORMJ_PYTHON_BEARING_FORCES"):
        return None
    if not _TRIED:
        _TRIED = True
        path = _compile()
        if path is not None:
            try:
                lib = ctypes.CDLL(str(path))
                lib.rmj_set.argtypes = [ctypes.c_void_p]
                lib.rmj_calls.restype = ctypes.c_long
                lib.rmj_callback.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
                lib.rmj_callback.restype = None
                _LIB = lib
            except OSError:
                _LIB = None
    return _LIB


class NativeForces:
    """The C callback bound to one MjData (keeps every array it points to alive)."""

    def __init__(self, lib, model, data, bearings):
        self.lib = lib
        self.data = data
        f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
        i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)    # noqa: E731
        ns = [b.speeds_rad_s.size for b in bearings]
        self._keep = {
            "ty": i64([b.tendons[0] for b in bearings]), "tz": i64([b.tendons[1] for b in bearings]),
            "ay": i64([b.actuators[0] for b in bearings]), "az": i64([b.actuators[1] for b in bearings]),
            "ns": i64(ns), "off": i64(np.r_[0, np.cumsum(ns)[:-1]]),
            "ly": f64([b.lever_m[0] for b in bearings]), "lz": f64([b.lever_m[1] for b in bearings]),
            "sp": f64(np.concatenate([b.speeds_rad_s for b in bearings])),
            "k": f64(np.concatenate([np.asarray(b.k).reshape(-1) for b in bearings])),
            "c": f64(np.concatenate([np.asarray(b.c).reshape(-1) for b in bearings])),
        }
        for name in ("ten_length", "ten_velocity", "qvel", "ctrl"):
            a = getattr(data, name)
            assert a.dtype == np.float64 and a.flags["C_CONTIGUOUS"]
        self.state = _State(data.ten_length.ctypes.data, data.ten_velocity.ctypes.data, data.qvel.ctypes.data,
                            data.ctrl.ctypes.data, data._address, int(model.joint("spin").dofadr[0]), len(bearings),
                            *(self._keep[n].ctypes.data for n in ("ty", "tz", "ay", "az", "ns", "off", "ly", "lz",
                                                                  "sp", "k", "c")), 0)
        self.callback = lib.rmj_callback

    def activate(self) -> None:
        self.lib.rmj_set(ctypes.addressof(self.state))

    def deactivate(self) -> None:
        self.lib.rmj_set(None)

    def evaluate(self) -> None:
        """Set the forces now (as one stage would)."""
        self.lib.rmj_callback(None, self.data._address)

    @property
    def calls(self) -> int:
        return int(self.state.calls)
