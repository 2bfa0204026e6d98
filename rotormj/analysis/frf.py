"""Receptance FRFs of a LinearSystem, at a fixed spin speed or synchronous."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from rotormj.analysis.pencil import (direct_receptance, fixed_speed_pencil, pencil_receptance,
                                     synchronous_direct_receptance, synchronous_pencil)
from rotormj.errors import RotormjError
from rotormj.frf.core import FRF
from rotormj.system import LinearSystem

# Above this eigenvector condition number (or with rigid-body roots) the modal sum loses
# digits; the batched direct solve is used instead.
_MAX_COND = 1e8


def _matrices(system: LinearSystem, speed_rad_s: float, synchronous: bool):
    A0 = system.K.astype(complex)
    if synchronous:
        return A0, 1j * system.C.astype(complex), -(system.M - 1j * system.G)
    return A0, 1j * (system.C + speed_rad_s * system.G), -system.M.astype(complex)


def receptance(system: LinearSystem, freq_hz: np.ndarray, outputs: Sequence[str], inputs: Sequence[str], *,
               speed_rad_s: float = 0.0, synchronous: bool = False, method: str = "auto") -> FRF:
    """Receptance between DOFs over frequency.

    Parameters
    ----------
    system : LinearSystem
    freq_hz : array, shape (nf,)
        Excitation frequencies, Hz (strictly increasing).
    outputs, inputs : sequence of str
        DOF labels (``impeller.y``, ``x=0.85.z``, ``n3.ry``...).
    speed_rad_s : float
        Spin speed (ignored when ``synchronous``); speed-dependent bearings are taken there.
    synchronous : bool
        Spin speed equal to the excitation frequency at every line (unbalance-type forcing);
        speed-dependent bearings follow it, line by line (direct solves).
    method : {"auto", "modal", "direct"}
        ``modal``: one eigendecomposition, then a modal sum (fast); ``direct``: batched
        solves (robust for free-free systems); ``auto`` picks modal when it is well conditioned.

    Returns
    -------
    FRF
        ``h[nf, n_out, n_in]`` in m/N (rad/N, m/(N m) for rotations), labels as requested.
    """
    freq_hz = np.asarray(freq_hz, dtype=float)
    oi, ii = system.index(list(outputs)), system.index(list(inputs))
    omega = 2 * np.pi * freq_hz
    if method not in ("auto", "modal", "direct"):
        raise RotormjError(f"method: expected auto, modal or direct, got {method!r}")
    h = None
    if system.sparse:   # a large mesh: one sparse LU per line (rotormj.analysis.sparse)
        from rotormj.analysis.sparse import sparse_receptance  # noqa: PLC0415

        if method == "modal":
            raise RotormjError("method='modal': a sparse system (a large mesh) has no full modal decomposition; "
                               "use 'auto' or 'direct'")
        if not synchronous:
            system = system.at_speed(speed_rad_s)
        h = sparse_receptance(system, omega, oi, ii, speed_rad_s=speed_rad_s, synchronous=synchronous)
    elif synchronous and system.speed_dependent:
        if method == "modal":
            raise RotormjError("method='modal': the bearing coefficients depend on speed, so the synchronous receptance "
                               "has no single modal decomposition; use 'auto' or 'direct'")
        h = synchronous_direct_receptance(system, omega, oi, ii)
    elif not synchronous:
        system = system.at_speed(speed_rad_s)
    if h is None and method in ("auto", "modal"):
        p = synchronous_pencil(system) if synchronous else fixed_speed_pencil(system, speed_rad_s)
        rigid = np.min(np.abs(p.mu)) < 1e-6 * max(1.0, np.max(np.abs(p.mu)))
        if method == "modal" or (p.cond < _MAX_COND and not rigid):
            h = pencil_receptance(p, omega, oi, ii)
    if h is None:
        A0, A1, A2 = _matrices(system, speed_rad_s, synchronous)
        h = direct_receptance(A0, A1, A2, omega, oi, ii)
    if not np.all(np.isfinite(h)):
        bad = np.flatnonzero(~np.all(np.isfinite(h), axis=(1, 2)))
        raise RotormjError(f"receptance is infinite at {freq_hz[bad[0]]:g} Hz: an undamped resonance (or a rigid-body "
                           "mode at 0 Hz) lies exactly on a frequency line; shift the grid or add damping")
    meta = {"speed_rad_s": None if synchronous else float(speed_rad_s), "synchronous": bool(synchronous),
            "system": system.name}
    return FRF(freq_hz, h, tuple(outputs), tuple(inputs), meta=meta)
