"""Read-only array copies for the frozen data containers."""

from __future__ import annotations

import numpy as np


def readonly(a, dtype=None) -> np.ndarray:
    """A read-only copy of ``a`` (as ``dtype`` if given): containers never share writable arrays."""
    a = np.array(a, dtype=dtype, copy=True)
    a.setflags(write=False)
    return a


def readonly_float(a, dtype=np.float64) -> np.ndarray:
    """:func:`readonly` with a float64 default."""
    return readonly(a, dtype)
