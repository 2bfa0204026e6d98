"""A generic linear support-structure model (M, K, C on labelled DOFs) and its receptances.

The support side of the coupling needs only three things from a structure: its matrices, the
labels of its DOFs and which of them are the bearing "ports" (``"ib.y"``, ``"ob.y"``, ...).
:class:`StructureModel` holds exactly that, so a built-in frame model
(:mod:`rotormj.supports.pedestal`) and any matrices exported from another FE code can be used
the same way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import scipy.linalg

from rotormj.errors import DOFError, RotormjError
from rotormj.frf.core import FRF
from rotormj.arrays import readonly_float as _readonly

__all__ = ["StructureError", "StructureModel", "structure_modes", "structure_receptance"]

# Relative tolerance on symmetry.  The matrices come from assembly sums of T^T k T products,
# whose round-off is ~1e-16 relative; 1e-10 leaves ample margin while still catching a
# genuinely unsymmetric (e.g. gyroscopic or mis-assembled) matrix.
_SYM_RTOL = 1e-10

# Off-diagonal tolerance (relative to the diagonal) for treating Phi^T C Phi as diagonal, i.e.
# the damping as classical, so that the real-mode sum is exact.
_CLASSICAL_RTOL = 1e-8


class StructureError(RotormjError, ValueError):
    """A malformed structure model; the message names the offending matrix or label."""


def _check_square_symmetric(name: str, a: np.ndarray, n: int | None) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise StructureError(f"{name}: expected a square matrix, got shape {a.shape}")
    if n is not None and a.shape[0] != n:
        raise StructureError(f"{name}: expected shape ({n}, {n}) like M, got {a.shape}")
    if not np.all(np.isfinite(a)):
        i, j = (int(v) for v in np.argwhere(~np.isfinite(a))[0])
        raise StructureError(f"{name}[{i}, {j}]: not finite ({a[i, j]})")
    scale = np.max(np.abs(a)) if a.size else 0.0
    asym = np.max(np.abs(a - a.T)) if a.size else 0.0
    if asym > _SYM_RTOL * max(scale, np.finfo(float).tiny):
        i, j = (int(v) for v in np.unravel_index(np.argmax(np.abs(a - a.T)), a.shape))
        raise StructureError(
            f"{name}: not symmetric (|{name}[{i},{j}] - {name}[{j},{i}]| = {asym:.3g}, "
            f"{asym / scale:.3g} of max |{name}|, tolerance {_SYM_RTOL:g})"
        )
    return a


@dataclass(frozen=True)
class StructureModel:
    """Linear structure ``M x'' + C x' + K x = f`` on labelled DOFs.

    Parameters
    ----------
    M, K, C : array, shape (n, n)
        Mass (kg, kg m^2), stiffness (N/m, N m/rad, ...) and viscous damping (N s/m, ...)
        matrices of the constrained (grounded) structure.  Symmetric; M positive definite.
        Stored read-only.
    dof_labels : sequence of str, length n
        Unique DOF labels, e.g. ``"ib.y"`` or ``"casing.3.rz"``.
    ports : sequence of str
        The interface DOFs (a subset of ``dof_labels``), in the order used by default for the
        rows and columns of :func:`structure_receptance`; for a pump support
        ``("ib.y", "ob.y", "ib.z", "ob.z")``.
    meta : dict
        Free-form provenance (builder parameters, node coordinates, ...); not compared.

    Notes
    -----
    K is not required to be positive definite (a free-free structure is a valid model), but
    then its receptance is unbounded at 0 Hz.
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    dof_labels: tuple[str, ...]
    ports: tuple[str, ...] = ("ib.y", "ob.y", "ib.z", "ob.z")
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        M = _check_square_symmetric("M", self.M, None)
        n = M.shape[0]
        if n == 0:
            raise StructureError("M: the model has no DOFs")
        K = _check_square_symmetric("K", self.K, n)
        C = _check_square_symmetric("C", self.C, n)
        labels = tuple(str(s) for s in self.dof_labels)
        if len(labels) != n:
            raise StructureError(f"dof_labels: expected {n} labels (the size of M), got {len(labels)}")
        if len(set(labels)) != n:
            dup = sorted({s for s in labels if labels.count(s) > 1})
            raise StructureError(f"dof_labels: duplicate labels {dup}")
        ports = (self.ports,) if isinstance(self.ports, str) else tuple(str(s) for s in self.ports)
        missing = [p for p in ports if p not in labels]
        if missing:
            raise StructureError(f"ports: {missing} not among dof_labels")
        if len(set(ports)) != len(ports):
            raise StructureError(f"ports: duplicate labels in {list(ports)}")
        try:
            # scipy's LAPACK, like the eigensolver: numpy and scipy wheels bundle separate
            # BLAS thread pools, and the first call after switching pools was measured at
            # ~0.2 s on a loaded 2-core machine, 1000x the factorisation itself.
            scipy.linalg.cholesky(M, check_finite=False)
        except np.linalg.LinAlgError:
            w = scipy.linalg.eigvalsh(M, check_finite=False)
            raise StructureError(f"M: not positive definite (smallest eigenvalue {w[0]:.3g})") from None
        object.__setattr__(self, "M", _readonly(M))
        object.__setattr__(self, "K", _readonly(K))
        object.__setattr__(self, "C", _readonly(C))
        object.__setattr__(self, "dof_labels", labels)
        object.__setattr__(self, "ports", ports)

    @property
    def n_dof(self) -> int:
        """Number of DOFs n."""
        return self.M.shape[0]

    def index(self, labels: Sequence[str] | str) -> list[int]:
        """Positions of DOF labels in the matrices; raises :class:`DOFError` naming an unknown one."""
        if isinstance(labels, str):
            labels = [labels]
        out = []
        for lab in labels:
            try:
                out.append(self.dof_labels.index(lab))
            except ValueError:
                raise DOFError(f"DOF {lab!r} not in this structure model; ports: {', '.join(self.ports)}") from None
        return out

    def _modes(self) -> tuple[np.ndarray, np.ndarray]:
        # Cached on the instance: eigh is the only O(n^3) step and the model is immutable.
        cached = self.__dict__.get("_modes_cache")
        if cached is None:
            lam, phi = scipy.linalg.eigh(self.K, self.M)
            lam = np.where(np.abs(lam) < 1e-9 * max(np.max(np.abs(lam)), 1.0), 0.0, lam)
            lam.setflags(write=False)
            phi.setflags(write=False)
            cached = (lam, phi)
            self.__dict__["_modes_cache"] = cached
        return cached


def structure_modes(model: StructureModel) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies and mass-normalised mode shapes.

    Parameters
    ----------
    model : StructureModel

    Returns
    -------
    freq_hz : array, shape (n,)
        Natural frequencies, Hz, ascending (0 for rigid-body modes; a negative eigenvalue of
        an unstable K is returned as a negative frequency ``-sqrt(-lambda)/2pi``).
    shapes : array, shape (n, n)
        Column r is mode r, normalised so that ``shapes.T @ M @ shapes = I``.
    """
    lam, phi = model._modes()
    f = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    return f, np.array(phi)


def structure_receptance(
    model: StructureModel,
    freq_hz: np.ndarray,
    outputs: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
) -> FRF:
    """Receptance ``H(w) = (K - w^2 M + i w C)^-1`` between labelled DOFs.

    Parameters
    ----------
    model : StructureModel
    freq_hz : array, shape (nf,)
        Strictly increasing frequencies, Hz, >= 0.
    outputs, inputs : sequence of str, optional
        Response and force DOF labels; default ``model.ports`` for both.

    Returns
    -------
    FRF
        ``h`` of shape (nf, n_out, n_in), m/N for translations.  ``meta["method"]`` records
        ``"modal"`` or ``"direct"``.

    Notes
    -----
    If C is classical (``Phi^T C Phi`` diagonal for the mass-normalised undamped modes Phi),
    the receptance is the sum over *all* n modes
    ``sum_r phi_r phi_r^T / (w_r^2 - w^2 + i w c_r)``, which is exact, not a truncation.
    Otherwise the dynamic stiffness is solved directly for every line in one batched
    ``numpy.linalg.solve``.  Neither path loops over frequencies in Python.
    """
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or f.size == 0:
        raise StructureError(f"freq_hz: expected a non-empty 1-D array, got shape {f.shape}")
    outs = tuple(model.ports) if outputs is None else ((outputs,) if isinstance(outputs, str) else tuple(outputs))
    ins = tuple(model.ports) if inputs is None else ((inputs,) if isinstance(inputs, str) else tuple(inputs))
    io, ii = model.index(outs), model.index(ins)
    w = 2 * np.pi * f
    lam, phi = model._modes()
    cm = phi.T @ model.C @ phi
    d = np.diag(cm).copy()
    off = cm - np.diag(d)
    scale = max(np.max(np.abs(d)), np.finfo(float).tiny)
    if np.max(np.abs(off)) <= _CLASSICAL_RTOL * scale or not np.any(model.C):
        # Modal sum: (nf, n_modes) denominators times (n_out, n_modes) x (n_in, n_modes) shapes.
        den = lam[None, :] - w[:, None] ** 2 + 1j * w[:, None] * d[None, :]
        if np.any(den == 0):
            k = int(np.argwhere(den == 0)[0][0])
            raise StructureError(f"freq_hz[{k}] = {f[k]:g} Hz: undamped resonance or rigid-body mode at 0 Hz, receptance is infinite")
        h = np.einsum("or,fr,ir->foi", phi[io], 1.0 / den, phi[ii], optimize=True)
        method = "modal"
    else:
        Z = (model.K[None] - (w**2)[:, None, None] * model.M[None] + 1j * w[:, None, None] * model.C[None])
        rhs = np.zeros((model.n_dof, len(ii)), dtype=complex)
        rhs[ii, np.arange(len(ii))] = 1.0
        try:
            x = np.linalg.solve(Z, np.broadcast_to(rhs, (f.size, *rhs.shape)))
        except np.linalg.LinAlgError:
            raise StructureError("dynamic stiffness singular at some line (undamped resonance or rigid-body mode at 0 Hz)") from None
        h = x[:, io, :]
        method = "direct"
    return FRF(f, h, outs, ins, "receptance", {"source": "structure_receptance", "method": method})
