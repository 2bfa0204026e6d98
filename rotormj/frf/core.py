"""The FRF container: frequency first, ``h[nf, n_out, n_in]``, sliced by DOF label."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from rotormj.errors import DOFError, FRFError
from rotormj.arrays import readonly as _readonly


@dataclass(frozen=True)
class FRF:
    """Receptance matrix sampled on a frequency axis.

    Parameters
    ----------
    freq_hz : array, shape (nf,)
        Strictly increasing frequencies, Hz, >= 0.
    h : complex array, shape (nf, n_out, n_in)
        Receptance, m/N (or rad/N, m/(N m) for rotational DOFs).
    outputs, inputs : sequence of str
        DOF labels of the rows and columns, e.g. ``"ib.y"``.
    kind : str
        ``"receptance"`` (default), ``"mobility"`` or ``"accelerance"``.
    """

    freq_hz: np.ndarray
    h: np.ndarray
    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    kind: str = "receptance"
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        f = np.asarray(self.freq_hz, dtype=float)
        h = np.asarray(self.h)
        if f.ndim != 1 or f.size == 0:
            raise FRFError(f"freq_hz: expected a non-empty 1-D array, got shape {f.shape}")
        if not np.all(np.isfinite(f)):
            i = int(np.flatnonzero(~np.isfinite(f))[0])
            raise FRFError(f"freq_hz[{i}]: not finite ({f[i]})")
        if np.any(f < 0):
            i = int(np.flatnonzero(f < 0)[0])
            raise FRFError(f"freq_hz[{i}]: must be >= 0, got {f[i]}")
        if f.size > 1 and np.any(np.diff(f) <= 0):
            i = int(np.flatnonzero(np.diff(f) <= 0)[0]) + 1
            raise FRFError(f"freq_hz[{i}]: frequencies must be strictly increasing ({f[i-1]} then {f[i]})")
        outs, ins = tuple(self.outputs), tuple(self.inputs)
        if h.ndim != 3 or h.shape != (f.size, len(outs), len(ins)):
            raise FRFError(
                f"h: expected shape (nf, n_out, n_in) = ({f.size}, {len(outs)}, {len(ins)}), got {h.shape}"
            )
        for name, labels in (("outputs", outs), ("inputs", ins)):
            if len(set(labels)) != len(labels):
                dup = sorted({x for x in labels if labels.count(x) > 1})
                raise FRFError(f"{name}: duplicate DOF labels {dup}")
        bad = ~np.isfinite(h)
        if np.any(bad):
            k, i, j = (int(v) for v in np.argwhere(bad)[0])
            raise FRFError(f"h[{k}] ({f[k]:g} Hz), DOF pair ({outs[i]}, {ins[j]}): not finite")
        if self.kind not in ("receptance", "mobility", "accelerance"):
            raise FRFError(f"kind: expected receptance, mobility or accelerance, got {self.kind!r}")
        object.__setattr__(self, "freq_hz", _readonly(f))
        object.__setattr__(self, "h", _readonly(h.astype(complex, copy=False)))  # one copy, not two
        object.__setattr__(self, "outputs", outs)
        object.__setattr__(self, "inputs", ins)

    @classmethod
    def _trusted(cls, freq_hz: np.ndarray, h: np.ndarray, outputs, inputs, kind: str = "receptance",
                 meta: dict | None = None) -> "FRF":
        """Wrap arrays a rotormj computation has just made and owns (no copy, no re-validation).

        For results computed from validated FRFs whose finiteness the caller has checked on
        the (much smaller) factors; the arrays are made read-only in place.
        """
        obj = object.__new__(cls)
        f = np.asarray(freq_hz, dtype=float)
        h = np.asarray(h, dtype=complex)
        if h.shape != (f.size, len(outputs), len(inputs)):
            raise FRFError(f"h: expected shape ({f.size}, {len(outputs)}, {len(inputs)}), got {h.shape}")
        f.setflags(write=False)
        h.setflags(write=False)
        for k, v in (("freq_hz", f), ("h", h), ("outputs", tuple(outputs)), ("inputs", tuple(inputs)), ("kind", kind),
                     ("meta", dict(meta or {}))):
            object.__setattr__(obj, k, v)
        return obj

    # ------------------------------------------------------------------ access
    @property
    def omega(self) -> np.ndarray:
        """Angular frequency, rad/s, shape (nf,)."""
        return 2 * np.pi * self.freq_hz

    @property
    def nf(self) -> int:
        return self.freq_hz.size

    def _index(self, labels: Sequence[str] | str, pool: tuple[str, ...], what: str) -> list[int]:
        if isinstance(labels, str):
            labels = [labels]
        out = []
        for lab in labels:
            try:
                out.append(pool.index(lab))
            except ValueError:
                raise DOFError(f"{what} DOF {lab!r} not in this FRF; available: {', '.join(pool)}") from None
        return out

    def select(self, outputs: Sequence[str] | str | None = None, inputs: Sequence[str] | str | None = None) -> "FRF":
        """New FRF with the given rows and columns, in the given order (never squeezed)."""
        io = self._index(outputs, self.outputs, "output") if outputs is not None else list(range(len(self.outputs)))
        ii = self._index(inputs, self.inputs, "input") if inputs is not None else list(range(len(self.inputs)))
        return FRF(self.freq_hz, self.h[:, io][:, :, ii], tuple(self.outputs[i] for i in io),
                   tuple(self.inputs[i] for i in ii), self.kind, dict(self.meta))

    def __getitem__(self, key) -> "FRF":
        """``frf["ob.y", "ib.y"]`` or ``frf[["ib.y", "ob.y"], ["ib.y"]]``."""
        if not (isinstance(key, tuple) and len(key) == 2):
            raise DOFError("index an FRF by (outputs, inputs) labels, e.g. frf['ib.y', 'ib.y']")
        return self.select(key[0], key[1])

    def values(self, output: str, input: str) -> np.ndarray:
        """The complex samples of one DOF pair, shape (nf,)."""
        i = self._index(output, self.outputs, "output")[0]
        j = self._index(input, self.inputs, "input")[0]
        return np.array(self.h[:, i, j])

    # ------------------------------------------------------------ conversions
    def _as_receptance_h(self) -> np.ndarray:
        jw = 1j * self.omega[:, None, None]
        if self.kind == "receptance":
            return np.array(self.h)
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.kind == "mobility":
                r = self.h / jw
            else:
                r = self.h / jw**2
        if self.freq_hz[0] == 0:
            raise FRFError("cannot convert to receptance: the 0 Hz line of a mobility/accelerance is undefined")
        return r

    def to(self, kind: str) -> "FRF":
        """Convert between receptance (m/N), mobility (m/s/N) and accelerance (m/s^2/N)."""
        r = self._as_receptance_h()
        jw = 1j * self.omega[:, None, None]
        h = {"receptance": r, "mobility": r * jw, "accelerance": r * jw**2}.get(kind)
        if h is None:
            raise FRFError(f"kind: expected receptance, mobility or accelerance, got {kind!r}")
        return FRF(self.freq_hz, h, self.outputs, self.inputs, kind, dict(self.meta))

    def interpolate(self, freq_hz: np.ndarray) -> "FRF":
        """Linear interpolation of real and imaginary parts onto ``freq_hz`` (inside the band only)."""
        f = np.asarray(freq_hz, dtype=float)
        lo, hi = self.freq_hz[0], self.freq_hz[-1]
        if f.size and (f.min() < lo - 1e-12 * max(1.0, hi) or f.max() > hi * (1 + 1e-12)):
            src = self.meta.get("source")
            where = f"{src}: " if src else "interpolate: "
            raise FRFError(f"{where}requested {float(f.min()):g}..{float(f.max()):g} Hz, outside the data "
                           f"{float(lo):g}..{float(hi):g} Hz; FRF data cannot be extrapolated (lower --to-hz, or "
                           "measure a wider band)")
        flat = self.h.reshape(self.nf, -1)
        out = np.empty((f.size, flat.shape[1]), dtype=complex)
        for c in range(flat.shape[1]):  # loop over DOF pairs (few), not frequencies
            out[:, c] = np.interp(f, self.freq_hz, flat[:, c].real) + 1j * np.interp(f, self.freq_hz, flat[:, c].imag)
        return FRF(f, out.reshape(f.size, *self.h.shape[1:]), self.outputs, self.inputs, self.kind, dict(self.meta))

    def __repr__(self) -> str:
        return (f"FRF({self.kind}, {self.nf} lines {self.freq_hz[0]:g}..{self.freq_hz[-1]:g} Hz, "
                f"outputs={list(self.outputs)}, inputs={list(self.inputs)})")
