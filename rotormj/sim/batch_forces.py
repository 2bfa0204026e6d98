"""General bearings' forces in a batch: a thread-safe C control callback keyed by the model.

The single run's callback (:mod:`rotormj.sim.native_forces`) is bound to one ``MjData``: it
reads that data's arrays through pointers handed over from Python.  ``mujoco.rollout`` steps
many models on a few threads, each thread with its own ``MjData`` that serves several models
in turn, so here the callback finds the coefficient table by the ``mjModel`` pointer MuJoCo
passes (one entry per point of the batch: the points may differ in their tables) and reads
the tendon lengths, velocities and spin speed from the ``mjData`` it is called with (through
MuJoCo's own headers, shipped with the Python package).  The tables are read-only while the
batch runs and each thread writes only its own data's ``ctrl``: the callback is thread-safe.
The forces are those of the single run's callback, ``-k(W) x - c(W) x'`` with the table
interpolated linearly, end values held, in every RK4 stage.

Without a C compiler (or the headers) :func:`load` returns None and
:func:`rotormj.sim.batch.batch_refusal` sends such points to the process pool.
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
import threading
from contextlib import contextmanager
from pathlib import Path

import mujoco
import numpy as np

from rotormj.mjcf.bearings import general_bearings

SOURCE = r"""
#include <mujoco/mujoco.h>

typedef struct {
    const mjModel *model;
    long spin, nb;
    const long *ty, *tz, *ay, *az, *ns, *off;
    const double *ly, *lz, *sp, *k, *c;
} rmjb_model;

static const rmjb_model *M = 0;
static long NM = 0;

void rmjb_set(const rmjb_model *m, long n) { M = m; NM = n; }

void rmjb_callback(const mjModel *m, mjData *d) {
    const rmjb_model *s = 0;
    for (long i = 0; i < NM; i++) {
        if (M[i].model == m) { s = M + i; break; }
    }
    if (!s) return;
    double w = d->qvel[s->spin];
    for (long b = 0; b < s->nb; b++) {
        long n = s->ns[b], o = s->off[b];
        const double *sp = s->sp + o, *k = s->k + 4 * o, *c = s->c + 4 * o;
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
        double dy = d->ten_length[s->ty[b]] - s->ly[b], dz = d->ten_length[s->tz[b]] - s->lz[b];
        double vy = d->ten_velocity[s->ty[b]], vz = d->ten_velocity[s->tz[b]];
        d->ctrl[s->ay[b]] = -(kk[0] * dy + kk[1] * dz + cc[0] * vy + cc[1] * vz);
        d->ctrl[s->az[b]] = -(kk[2] * dy + kk[3] * dz + cc[2] * vy + cc[3] * vz);
    }
}
"""


class _Model(ctypes.Structure):
    _fields_ = [("model", ctypes.c_void_p), ("spin", ctypes.c_long), ("nb", ctypes.c_long)] + [
        (n, ctypes.c_void_p) for n in ("ty", "tz", "ay", "az", "ns", "off", "ly", "lz", "sp", "k", "c")]


_LIB = None
_TRIED = False
_lock = threading.Lock()


def _include_dir() -> Path | None:
    p = Path(mujoco.__file__).parent / "include"
    return p if (p / "mujoco" / "mujoco.h").exists() else None


def _compile() -> Path | None:
    from rotormj.sim.native_forces import _cache_dir

    inc = _include_dir()
    if inc is None:
        return None
    digest = hashlib.sha256((SOURCE + sys.platform + mujoco.__version__).encode()).hexdigest()[:16]
    out = _cache_dir() / f"batch_forces_{digest}.so"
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
            src = Path(tmp) / "batch_forces.c"
            src.write_text(SOURCE)
            tmp_out = Path(tmp) / out.name
            subprocess.run([cc, "-O2", "-shared", "-fPIC", f"-I{inc}", "-o", str(tmp_out), str(src)], check=True,
                           capture_output=True, timeout=60)
            os.replace(tmp_out, out)  # atomic: concurrent processes never load a half-written file
    except (OSError, subprocess.SubprocessError):
        return None
    return out


def load():
    """The compiled library (ctypes CDLL), or None (no compiler or headers, or disabled by
    ``ROTORMJ_PYTHON_BEARING_FORCES``)."""
    global _LIB, _TRIED
    if os.environ.get("ROTORMJ_PYTHON_BEARING_FORCES"):
        return None
    with _lock:
        if not _TRIED:
            _TRIED = True
            path = _compile()
            if path is not None:
                try:
                    lib = ctypes.CDLL(str(path))
                    lib.rmjb_set.argtypes = [ctypes.c_void_p, ctypes.c_long]
                    lib.rmjb_callback.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
                    lib.rmjb_callback.restype = None
                    _LIB = lib
                except OSError:
                    _LIB = None
    return _LIB


class BatchForces:
    """The tables of every model of a batch, as the C callback reads them."""

    def __init__(self, lib, models):
        self.lib = lib
        self._keep = []
        self.table = (_Model * len(models))()
        f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
        i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)    # noqa: E731
        for e, m in zip(self.table, models):
            bs = general_bearings(m)
            ns = [b.speeds_rad_s.size for b in bs]
            arrs = {"ty": i64([b.tendons[0] for b in bs]), "tz": i64([b.tendons[1] for b in bs]),
                    "ay": i64([b.actuators[0] for b in bs]), "az": i64([b.actuators[1] for b in bs]),
                    "ns": i64(ns), "off": i64(np.r_[0, np.cumsum(ns)[:-1]]),
                    "ly": f64([b.lever_m[0] for b in bs]), "lz": f64([b.lever_m[1] for b in bs]),
                    "sp": f64(np.concatenate([b.speeds_rad_s for b in bs])),
                    "k": f64(np.concatenate([np.asarray(b.k).reshape(-1) for b in bs])),
                    "c": f64(np.concatenate([np.asarray(b.c).reshape(-1) for b in bs]))}
            self._keep.append(arrs)
            e.model, e.spin, e.nb = m._address, int(m.joint("spin").dofadr[0]), len(bs)
            for n, a in arrs.items():
                setattr(e, n, a.ctypes.data)
        self._models = list(models)  # the pointers in the table stay valid while this lives

    def evaluate(self, model, data) -> None:
        """Set the forces of ``data`` now (as one stage would)."""
        self.lib.rmjb_callback(model._address, data._address)


@contextmanager
def batch_forces(models):
    """Install the batch callback for ``models`` while the block runs (restoring the previous
    control callback after).  Yields the :class:`BatchForces`, or None when no model has general
    bearings.  Holds :data:`rotormj.sim.bearing_forces.session` throughout, also without general
    bearings: a single run's callback installed meanwhile by another thread would be called by
    the rollout's threads too.  Raises RuntimeError if the library is missing or a control
    callback is installed anyway."""
    from rotormj.sim import bearing_forces as bf

    with bf.session:
        if not any(general_bearings(m) for m in models):
            yield None
            return
        lib = load()
        if lib is None:
            raise RuntimeError("the batched bearing-force callback could not be compiled")
        with bf._lock:
            if mujoco.get_mjcb_control() is not None or bf._handlers:
                raise RuntimeError("a control callback is installed: general bearings cannot be batched now")
            f = BatchForces(lib, models)
            lib.rmjb_set(ctypes.addressof(f.table), len(models))
            mujoco.set_mjcb_control(lib.rmjb_callback)
        try:
            yield f
        finally:
            with bf._lock:
                mujoco.set_mjcb_control(None)
                lib.rmjb_set(None, 0)
