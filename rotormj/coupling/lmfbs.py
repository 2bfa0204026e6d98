"""Impedance coupling of two substructures from their FRFs (seed paper eqs. 13-24).

Compatibility X_c1 = X_c2 and equilibrium F_c1 + F_c2 = F_c give, for substructure 1 (the
rotor, DOFs r1 and c) and 2 (the support, DOFs c and r2):

    H_A = blockdiag(H1, H2) - L (H1_cc + H2_cc)^-1 R,
    L = [H1_r1c; H1_cc; -H2_r2c]   (column blocks),
    R = [H1_cr1, H1_cc, -H2_cr2]   (row blocks).

Equation 24 as printed uses R = L^T, which holds only for reciprocal substructures; a spinning
rotor is gyroscopic (H1(Omega)^T = H1(-Omega)), so the general form is used.  Only the rows
and columns that the requested outputs and inputs need are touched, and the DOFs are ordered
once so that the frequency loop is a pair of batched LAPACK calls.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from rotormj.errors import DOFError, FRFError
from rotormj.frf.core import FRF


def _pos(labels: Sequence[str], lab: str, what: str) -> int:
    try:
        return labels.index(lab)
    except ValueError:
        raise DOFError(f"{what}: DOF {lab!r} missing; it has {', '.join(labels)}") from None


def _as_index(idx):
    """A contiguous ascending index list as a slice (a view, not a copy)."""
    if len(idx) and list(idx) == list(range(idx[0], idx[0] + len(idx))):
        return slice(idx[0], idx[0] + len(idx))
    return np.asarray(idx, dtype=int)


def _block(h: np.ndarray, rows, cols) -> np.ndarray:
    """h[:, rows, cols] in one gather (or a view when both are contiguous)."""
    r, c = _as_index(rows), _as_index(cols)
    if isinstance(r, slice) or isinstance(c, slice):
        return h[:, r, c]
    return h[:, r[:, None], c[None, :]]


def _put(dst: np.ndarray, rows, cols, val) -> None:
    """dst[:, rows, cols] = val, with None meaning all; slices where possible."""
    r = slice(None) if rows is None else _as_index(rows)
    c = slice(None) if cols is None else _as_index(cols)
    if (not isinstance(r, slice) and r.size == 0) or (not isinstance(c, slice) and c.size == 0):
        return
    if isinstance(r, slice) or isinstance(c, slice):
        dst[:, r, c] = val  # one advanced index at most: the natural shape
    else:
        dst[:, r[:, None], c[None, :]] = val


def couple(h1: FRF, h2: FRF, interface: Mapping[str, str], outputs: Sequence[str], inputs: Sequence[str],
           *, transpose_form: bool = False) -> FRF:
    """Coupled receptance of substructures 1 and 2 joined at ``interface``.

    Parameters
    ----------
    h1, h2 : FRF
        Receptances of the two free substructures on the same frequency axis.  ``h1`` must
        contain the rows of its requested outputs and of the interface, and the columns of
        its requested inputs and of the interface (likewise ``h2``).
    interface : mapping label_in_h1 -> label_in_h2
        The coupled DOF pairs.  In the result a coupled DOF carries its ``h1`` label.
    outputs, inputs : sequence of str
        DOF labels of the coupled system: labels of ``h1`` (including interface labels) or
        non-interface labels of ``h2``.
    transpose_form : bool
        Use eq. 24 exactly as printed (R = L^T).  Wrong for gyroscopic substructures; kept
        only so that tests can show it.

    Returns
    -------
    FRF, shape (nf, len(outputs), len(inputs)).
    """
    if h1.freq_hz.shape != h2.freq_hz.shape or not np.allclose(h1.freq_hz, h2.freq_hz, rtol=1e-12, atol=0):
        raise FRFError("couple: the two substructures' FRFs must share one frequency axis (interpolate one first)")
    c1 = list(interface.keys())
    c2 = [interface[k] for k in c1]
    o1, i1 = list(h1.outputs), list(h1.inputs)
    o2, i2 = list(h2.outputs), list(h2.inputs)
    r2_names = set(o2) | set(i2)
    clash = (set(o1) | set(i1)) & (r2_names - set(c2))
    side = {}
    for lab in list(outputs) + list(inputs):
        in1 = lab in o1 or lab in i1
        in2 = lab in r2_names and lab not in c2
        if in1 and in2 or lab in clash:
            raise DOFError(f"couple: DOF {lab!r} is in both substructures; rename one (it is not an interface DOF)")
        if not (in1 or in2):
            raise DOFError(f"couple: DOF {lab!r} is in neither substructure")
        side[lab] = 1 if in1 else 2

    # ordered once: row/column positions into the two FRF arrays
    dup = [c for c in c2 if c2.count(c) > 1]
    if dup:
        raise DOFError(f"couple: support DOF {dup[0]!r} is coupled to more than one DOF of h1")
    rc1 = [_pos(o1, c, "h1 rows (interface)") for c in c1]
    cc1 = [_pos(i1, c, "h1 columns (interface)") for c in c1]
    rc2 = [_pos(o2, c, "h2 rows (interface)") for c in c2]
    cc2 = [_pos(i2, c, "h2 columns (interface)") for c in c2]
    nf, nc = h1.nf, len(c1)
    Z = h1.h[:, rc1][:, :, cc1] + h2.h[:, rc2][:, :, cc2]             # (nf, nc, nc)

    out_1 = [k for k, lab in enumerate(outputs) if side[lab] == 1]
    out_2 = [k for k, lab in enumerate(outputs) if side[lab] == 2]
    in_1 = [k for k, lab in enumerate(inputs) if side[lab] == 1]
    in_2 = [k for k, lab in enumerate(inputs) if side[lab] == 2]
    ro1 = [_pos(o1, outputs[k], "h1 rows") for k in out_1]
    ro2 = [_pos(o2, outputs[k], "h2 rows") for k in out_2]
    ci1 = [_pos(i1, inputs[k], "h1 columns") for k in in_1]
    ci2 = [_pos(i2, inputs[k], "h2 columns") for k in in_2]

    no, ni = len(outputs), len(inputs)
    # column blocks L_a = [H1_(out1)c; -H2_(out2)c], row blocks R_b = [H1_c(in1), -H2_c(in2)]
    L1 = _block(h1.h, ro1, cc1)
    L2 = -_block(h2.h, ro2, cc2)
    if transpose_form:
        # eq. 24 as printed: right factor = left factor transposed (reciprocal substructures only)
        R1 = np.swapaxes(_block(h1.h, [_pos(o1, inputs[k], "h1 rows") for k in in_1], cc1), 1, 2)
        R2 = -np.swapaxes(_block(h2.h, [_pos(o2, inputs[k], "h2 rows") for k in in_2], cc2), 1, 2)
    else:
        R1 = _block(h1.h, rc1, ci1)
        R2 = -_block(h2.h, rc2, ci2)
    H = np.empty((nf, no, ni), dtype=complex)
    X1 = X2 = None
    if nc:
        try:
            Zinv = np.linalg.inv(Z)  # (nf, nc, nc): small; one inverse serves both column groups
        except np.linalg.LinAlgError:
            Zinv = np.full_like(Z, np.nan)
        bad = ~np.all(np.isfinite(Zinv), axis=(1, 2))
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            raise FRFError(f"couple: singular interface at {h1.freq_hz[k]:g} Hz (H1_cc + H2_cc not invertible)")
        X1, X2 = Zinv @ R1, Zinv @ R2
    # each output block written once: H_ab = blockdiag_ab - L_a X_b
    for rows, L, h, ro, a in ((out_1, L1, h1.h, ro1, 1), (out_2, L2, h2.h, ro2, 2)):
        for cols, X, ci, b in ((in_1, X1, ci1, 1), (in_2, X2, ci2, 2)):
            if not rows or not cols:
                continue
            diag = _block(h, ro, ci) if a == b else 0.0
            r, c = _as_index(rows), _as_index(cols)
            if X is not None and isinstance(r, slice) and isinstance(c, slice):
                # the usual layout (outputs and inputs of each side contiguous): write the
                # product straight into H and subtract in place, no temporaries
                view = H[:, r, c]
                np.matmul(L, X, out=view)
                np.subtract(diag, view, out=view)
            else:
                _put(H, rows, cols, diag - L @ X if X is not None else diag)
    meta = {"coupled": f"{h1.meta.get('system', 'h1')} + {h2.meta.get('system', 'h2')}", **h1.meta}
    # inputs were validated FRFs and X is finite: wrap without another pass over H
    return FRF._trusted(h1.freq_hz, H, tuple(outputs), tuple(inputs), meta=meta)
