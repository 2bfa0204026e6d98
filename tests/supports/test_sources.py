"""Support sources of a case: modal data (eqs. 5-6) against the structure they came from."""

import numpy as np
import pytest

from rotormj.case.loader import loads_case, reference_rotor_case_text
from rotormj.errors import CaseError
from rotormj.supports.sources import support_frf, support_structure
from rotormj.supports.structure import structure_modes, structure_receptance

PORTS = ["ib.y", "ob.y", "ib.z", "ob.z"]


def _modal_case_text(structure, n_modes, residual: bool):
    fr, phi = structure_modes(structure)
    idx = structure.index(PORTS)
    shapes = phi[idx, :n_modes].T  # (modes, dofs), mass-normalised
    s = reference_rotor_case_text() + '\n[support]\nsource = "modal"\n[support.modal]\n'
    s += f"frequency_hz = {fr[:n_modes].tolist()}\ndamping_ratio = 0.02\ndofs = {PORTS}\n"
    s += "shapes = [" + ", ".join(str(r.tolist()) for r in shapes) + "]\n"
    if residual:
        w = 2 * np.pi * fr[n_modes:]
        R = phi[idx, n_modes:] @ np.diag(1 / w**2) @ phi[idx, n_modes:].T  # static compliance of the rest
        s += "residual_flexibility_m_per_n = [" + ", ".join(str(r.tolist()) for r in R) + "]\n"
    return s


def test_modal_source_all_modes_equals_structure(pedestal_case):
    # Eq. 6 over every mode of the (classically damped) pedestal model is its receptance exactly.
    st = support_structure(pedestal_case)
    case = loads_case(_modal_case_text(st, st.n_dof, residual=False))
    f = np.linspace(1, 400, 200)
    a = support_frf(case, f).h
    b = structure_receptance(st, f, PORTS, PORTS).h
    np.testing.assert_allclose(a, b, atol=1e-10 * np.abs(b).max())


def test_modal_source_truncated_with_residual(pedestal_case):
    # 8 modes (up to 957 Hz) plus the static residual of the rest (first at 1107 Hz): below
    # 300 Hz the truncated modes respond quasi-statically, the error is their dynamic
    # amplification, ~(300 / 1107)^2 = 7 % of the residual.  Measured: 0.43 % at most with the
    # residual, 17 % without it; bound 1 %.
    st = support_structure(pedestal_case)
    case = loads_case(_modal_case_text(st, 8, residual=True))
    f = np.linspace(1, 300, 200)
    a = support_frf(case, f).h
    b = structure_receptance(st, f, PORTS, PORTS).h
    for i in range(4):
        np.testing.assert_allclose(a[:, i, i], b[:, i, i], rtol=1e-2)
    bare = support_frf(loads_case(_modal_case_text(st, 8, residual=False)), f).h
    assert np.max(np.abs(bare[:, 2, 2] / b[:, 2, 2] - 1)) > 0.05  # the residual term matters


def test_modal_source_errors():
    base = reference_rotor_case_text() + '\n[support]\nsource = "modal"\n[support.modal]\nfrequency_hz = [100.0, 200.0]\n'
    with pytest.raises(CaseError, match=r"support\.modal\.shapes: expected 2 rows"):
        loads_case(base + 'dofs = ["ib.y"]\nshapes = [[1.0]]\n')
    with pytest.raises(CaseError, match=r"support\.modal\.dofs: unknown DOF 'ib\.x'"):
        loads_case(base + 'dofs = ["ib.x"]\nshapes = [[1.0], [1.0]]\n')
    with pytest.raises(CaseError, match=r"support\.modal\.shapes\[1\]: expected 2 numbers"):
        loads_case(base + 'dofs = ["ib.y", "ob.y"]\nshapes = [[1.0, 2.0], [1.0]]\n')
