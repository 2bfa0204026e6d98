"""Choosing the lines a fit uses from a long FRF: `fit_lines`.

A measured or exported support FRF can have hundreds of thousands of lines; the pole-residue
fit's cost grows with the line count while a few thousand lines already resolve every mode of
interest.  `fit_lines` keeps at most about ``max_lines`` lines: every resonance at its full
resolution (the lines within a few half-power bandwidths of each prominent peak of |h|, so
that a sharp, lightly damped peak is not stepped over) and an even spread of the rest of the
band.  The fit then sees the same peaks and the same band; the fitted chain is still compared
against every line of the data.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fit_lines", "MAX_FIT_LINES"]

#: Lines a fit uses at most (about: the peaks' lines come on top, at most 25 % more).
MAX_FIT_LINES = 2000
_MAX_PEAKS = 40
_PEAK_LINES = 12  # lines kept per peak (each side of the maximum, at most)


def fit_lines(freq_hz, h, max_lines: int = MAX_FIT_LINES) -> np.ndarray:
    """Indices of the lines to fit, increasing.

    Parameters
    ----------
    freq_hz : ndarray, shape (nf,)
        Frequencies, Hz, increasing.
    h : complex ndarray, shape (nf,)
        The FRF whose peaks must be kept.
    max_lines : int
        Target line count; all lines are kept if there are no more than this.

    Returns
    -------
    ndarray of int
        Between ``min(nf, max_lines)`` and about ``1.25 max_lines`` indices.
    """
    from scipy.signal import find_peaks

    f = np.asarray(freq_hz, float)
    n = f.size
    if n <= max_lines:
        return np.arange(n)
    a = np.abs(np.asarray(h))
    loga = np.log(np.maximum(a, np.finfo(float).tiny))
    # prominent peaks in log |h| (a factor of 1.3 and more above their surroundings: noise of a
    # few % does not make peaks)
    pk, props = find_peaks(loga, prominence=0.25)
    if pk.size > _MAX_PEAKS:
        pk = pk[np.argsort(props["prominences"])[::-1][:_MAX_PEAKS]]
    keep = [np.unique(np.linspace(0, n - 1, max_lines).round().astype(int))]
    budget = max_lines // 4
    per_peak = max(2, min(_PEAK_LINES, budget // max(1, pk.size) // 2))
    for i in pk:
        # half-power band of the peak in the data, then 3 bandwidths each side
        half = a[i] / np.sqrt(2)
        lo = i
        while lo > 0 and a[lo] > half and i - lo < n // 10:
            lo -= 1
        hi = i
        while hi < n - 1 and a[hi] > half and hi - i < n // 10:
            hi += 1
        w = max(hi - lo, 2)
        a0, b0 = max(0, i - 3 * w), min(n - 1, i + 3 * w)
        keep.append(np.unique(np.r_[np.linspace(a0, i, per_peak + 1), np.linspace(i, b0, per_peak + 1)]
                              .round().astype(int)))
        keep.append(np.array([lo, i, hi]))
    return np.unique(np.concatenate(keep))
