"""Built-in pedestal support model and the generic StructureModel container.

Reference values: the Table 4 chains of the seed paper (tonnes / N/mm reading), as tabulated
in /work/shared/reference/README.md, and closed-form beam results.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rotormj.errors import DOFError, RotormjError
from rotormj.supports.pedestal import (
    PedestalParams,
    PedestalParamsError,
    _Frame,
    box_section,
    modal_damping_matrix,
    pedestal_support,
)
from rotormj.supports.structure import (
    StructureError,
    StructureModel,
    structure_modes,
    structure_receptance,
)

# Table 4 (README), N/m.  Chain static compliance = sum of 1/k_i (springs in series).
K_Y = [6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10]
K_Z = [1.40e9, 7.21e9, 1.79e10, 7.98e10, 9.90e11, 1.55e13]
CHAIN_STATIC = {"y": sum(1 / k for k in K_Y), "z": sum(1 / k for k in K_Z)}
# First resonances of the chains (README, computed from Table 4).
CHAIN_F1 = {"y": 101.7, "z": 212.0}
# Brief's bounds: the FE model stands in for the NASTRAN model, whose first resonances the
# chains were fitted to; 3 % (y) matters because it sits next to the rotor's 99.2 Hz.
F1_RTOL = {"y": 0.03, "z": 0.05}


@pytest.fixture(scope="module")
def model():
    return pedestal_support()


def combined(frf, d):
    """Eq. 12 with m = 1: response at ob for equal in-phase unit forces at ob and ib."""
    return frf.values(f"ob.{d}", f"ob.{d}") + frf.values(f"ob.{d}", f"ib.{d}")


# ---------------------------------------------------------------- matrices
def test_matrices_symmetric_definite(model):
    M, K, C = model.M, model.K, model.C
    for a in (M, K, C):
        # assembly symmetrises exactly; 1e-12 relative leaves room for any BLAS
        assert np.max(np.abs(a - a.T)) <= 1e-12 * np.max(np.abs(a))
        assert not a.flags.writeable
    np.linalg.cholesky(M)
    # grounded at the baseplate: no rigid-body mode, so K is positive definite
    np.linalg.cholesky(K)
    assert np.linalg.eigvalsh(K)[0] > 0
    assert model.ports == ("ib.y", "ob.y", "ib.z", "ob.z")
    assert len(model.dof_labels) == model.n_dof == M.shape[0]
    # small enough for a fast full FRF
    assert model.n_dof <= 150


def test_damping_is_two_percent_on_every_mode(model):
    f, phi = structure_modes(model)
    np.testing.assert_allclose(phi.T @ model.M @ phi, np.eye(model.n_dof), atol=1e-9)
    cm = phi.T @ model.C @ phi
    w = 2 * np.pi * f
    # off-diagonal terms are round-off of the M Phi products
    np.testing.assert_allclose(cm, np.diag(2 * 0.02 * w), atol=1e-8 * np.max(np.abs(cm)))
    z = np.diag(cm) / (2 * w)
    np.testing.assert_allclose(z, 0.02, rtol=1e-8)
    assert model.meta["params"]["damping_ratio"] == 0.02


def test_total_mass_plausible(model):
    # Sum of x-translation mass = total moving mass; a 16x14-16 casing with its pedestals
    # is of the order of a tonne.
    ix = [i for i, lab in enumerate(model.dof_labels) if lab.endswith(".x")]
    u = np.zeros(model.n_dof)
    u[ix] = 1.0
    total = u @ model.M @ u
    assert 500 < total < 3000


# ---------------------------------------------------------------- tuning
@pytest.mark.parametrize("d", ["y", "z"])
def test_first_resonance_from_frf_peak(model, d):
    # 0.02 Hz grid: the peak of |H| of a 2 %-damped mode sits at w_r sqrt(1 - 2 zeta^2),
    # 0.04 % below w_r, far inside the 3 % / 5 % bounds.
    f = np.arange(1.0, 300.0, 0.02)
    h = np.abs(combined(structure_receptance(model, f), d))
    # first local maximum that is a genuine resonance (at least half the global maximum)
    peaks = np.flatnonzero((h[1:-1] > h[:-2]) & (h[1:-1] > h[2:])) + 1
    big = [i for i in peaks if h[i] > 0.5 * h.max()]
    f1 = f[big[0]]
    assert f1 == pytest.approx(CHAIN_F1[d], rel=F1_RTOL[d])


@pytest.mark.parametrize("d", ["y", "z"])
def test_first_resonance_from_residues(model, d):
    f, phi = structure_modes(model)
    iob, iib = model.index([f"ob.{d}", f"ib.{d}"])
    res = phi[iob] * (phi[iob] + phi[iib])  # residue of H_ob,ob + H_ob,ib per mode
    contrib = res / (2 * np.pi * f) ** 2
    share = contrib / contrib.sum()
    # a mode carrying < 5 % of the static compliance does not show as a resonance
    f1 = f[np.flatnonzero(share > 0.05)[0]]
    assert f1 == pytest.approx(CHAIN_F1[d], rel=F1_RTOL[d])
    # and that mode dominates the combined FRF (it is the chain's first mode)
    assert share.max() == share[np.flatnonzero(share > 0.05)[0]]


@pytest.mark.parametrize("d", ["y", "z"])
def test_static_compliance_same_order_as_chains(model, d):
    h0 = combined(structure_receptance(model, [0.0]), d)[0]
    assert abs(h0.imag) < 1e-12 * abs(h0)
    # The brief allows a factor 2-3; the tuned model is within 12 % (see the docstring), a
    # factor 1.5 keeps the test meaningful without freezing the tuning.
    assert 1 / 1.5 < h0.real / CHAIN_STATIC[d] < 1.5


def test_static_receptance_is_flexibility(model):
    # The modal sum over all n modes at 0 Hz is exactly K^-1 (not a truncation).
    ip = model.index(model.ports)
    flex = np.linalg.inv(model.K)[np.ix_(ip, ip)]
    h0 = structure_receptance(model, [0.0]).h[0]
    np.testing.assert_allclose(h0.real, flex, rtol=1e-8, atol=1e-10 * np.abs(flex).max())


# ---------------------------------------------------------------- FRF properties
def test_modal_sum_matches_direct_solve(model):
    f = np.array([0.0, 55.0, 101.7, 173.0, 212.0, 640.0])
    h = structure_receptance(model, f).h
    ip = model.index(model.ports)
    for k, fk in enumerate(f):
        w = 2 * np.pi * fk
        Z = model.K - w**2 * model.M + 1j * w * model.C
        ref = np.linalg.solve(Z, np.eye(model.n_dof)[:, ip])[ip]
        # both are exact; the difference is conditioning round-off near resonance
        np.testing.assert_allclose(h[k], ref, rtol=1e-7, atol=1e-9 * np.abs(ref).max())


def test_reciprocity(model):
    h = structure_receptance(model, np.linspace(0, 500, 201)).h
    # symmetric M, K, C give H = H^T up to round-off
    np.testing.assert_allclose(h, np.swapaxes(h, 1, 2), rtol=1e-10, atol=1e-12 * np.abs(h).max())


def test_y_z_asymmetric_and_uncoupled(model):
    frf = structure_receptance(model, [0.0])
    sy, sz = combined(frf, "y")[0].real, combined(frf, "z")[0].real
    # horizontal much softer than vertical: the chains give 5.0; require at least 3
    assert sy / sz > 3
    # the structure is symmetric about the x-z plane: y-z cross terms are round-off only
    cross = frf.select(["ib.y", "ob.y"], ["ib.z", "ob.z"]).h
    assert np.abs(cross).max() < 1e-9 * sz


def test_bearings_are_coupled(model):
    frf = structure_receptance(model, np.array([0.0, 50.0, 100.0]))
    for d in "yz":
        t = np.abs(frf.values(f"ob.{d}", f"ib.{d}"))
        dr = np.abs(frf.values(f"ob.{d}", f"ob.{d}"))
        # the casing ties the pedestal tops; vertical coupling is weaker (each pedestal
        # carries its own load statically) but far above round-off
        assert np.all(t > (0.1 if d == "y" else 0.01) * dr)


def test_in_phase_and_anti_phase_modes_in_y(model):
    f, phi = structure_modes(model)
    iy = model.index(["ib.y", "ob.y"])
    amp = np.abs(phi[iy]).max(axis=0)
    strong = amp > 0.2 * amp.max()  # modes that move the bearings in y noticeably
    prod = phi[iy[0]] * phi[iy[1]]
    ratio = np.minimum(np.abs(phi[iy[0]]), np.abs(phi[iy[1]])) / np.maximum(amp, 1e-300)
    both = strong & (ratio > 0.5)  # both bearings move comparably
    anti = np.flatnonzero(both & (prod < 0) & (f < 800))
    inph = np.flatnonzero(both & (prod > 0) & (f < 800))
    assert anti.size >= 1 and inph.size >= 1
    # the first y resonance is the in-phase sway, the yaw comes above it
    assert f[inph[0]] < f[anti[0]]


def test_frf_vectorised_shape_and_labels(model):
    f = np.linspace(0, 300, 1000)
    frf = structure_receptance(model, f, outputs=["ob.y"], inputs=["ib.y", "ob.y"])
    assert frf.h.shape == (1000, 1, 2)
    assert frf.outputs == ("ob.y",) and frf.inputs == ("ib.y", "ob.y")
    assert frf.meta["method"] == "modal"
    with pytest.raises(DOFError, match="ob.q"):
        structure_receptance(model, f, outputs=["ob.q"])


# ---------------------------------------------------------------- element code
E, NU, RHO = 2.1e11, 0.3, 7850.0
G = E / (2 * (1 + NU))


def cantilever(L, sec, n):
    fr = _Frame()
    prev = fr.node("root", (0.0, 0.0, 0.0))
    fr.clamp(prev)
    for i in range(1, n + 1):
        nid = fr.node("tip" if i == n else f"n{i}", (0.0, 0.0, L * i / n))
        fr.element(prev, nid, sec, E, G, RHO, (0.0, 1.0, 0.0))
        prev = nid
    K, M, labels = fr.matrices()
    return K, M, labels


def tip_compliance(K, labels, dof):
    i = labels.index(f"tip.{dof}")
    return np.linalg.inv(K)[i, i]


@pytest.mark.parametrize("n", [1, 4])
def test_cantilever_tip_stiffness_euler_bernoulli(n):
    # A vertical column of the frame, as the pedestal legs are built: local y' = global y.
    L = 0.6
    sec = box_section(0.134, 0.25, 0.012, shear=False)
    K, _, labels = cantilever(L, sec, n)
    # cubic elements are exact for an end-loaded beam: round-off tolerance
    assert 1 / tip_compliance(K, labels, "y") == pytest.approx(3 * E * sec.i_z / L**3, rel=1e-9)
    assert 1 / tip_compliance(K, labels, "x") == pytest.approx(3 * E * sec.i_y / L**3, rel=1e-9)
    assert 1 / tip_compliance(K, labels, "z") == pytest.approx(E * sec.area / L, rel=1e-9)
    assert 1 / tip_compliance(K, labels, "rz") == pytest.approx(G * sec.j_t / L, rel=1e-9)


def test_cantilever_tip_stiffness_timoshenko():
    L = 0.6
    sec = box_section(0.134, 0.25, 0.012, shear=True)
    K, _, labels = cantilever(L, sec, 3)
    # Timoshenko cantilever: bending plus shear compliance, exact for this element
    ref = L**3 / (3 * E * sec.i_z) + L / (G * sec.as_y)
    assert tip_compliance(K, labels, "y") == pytest.approx(ref, rel=1e-9)


def test_cantilever_first_frequency_consistent_mass():
    # Euler-Bernoulli cantilever: f1 = (1.87510407^2 / 2 pi) sqrt(E I / (rho A L^4)).
    L = 2.0
    sec = box_section(0.05, 0.08, 0.05, shear=False)  # solid, slender (L/h = 25-40)
    K, M, _ = cantilever(L, sec, 12)
    M = M + 0.0  # element consistent mass only
    m = StructureModel(M, K, np.zeros_like(K), tuple(f"d{i}" for i in range(K.shape[0])), ports=())
    f, _ = structure_modes(m)
    ref = 1.87510407**2 / (2 * np.pi) * math.sqrt(E * sec.i_z / (RHO * sec.area * L**4))
    # 12 cubic elements converge the first mode to ~1e-7; rotary inertia is neglected by
    # the element and by the formula alike.  The soft direction is the lowest mode.
    assert f[0] == pytest.approx(ref, rel=1e-5)


def test_box_section_solid_limit():
    s = box_section(0.1, 0.2, 0.1)
    assert s.area == pytest.approx(0.02)
    assert s.i_z == pytest.approx(0.2 * 0.1**3 / 12)
    assert s.i_y == pytest.approx(0.1 * 0.2**3 / 12)


# ---------------------------------------------------------------- validation
def test_params_validation_names_field():
    with pytest.raises(PedestalParamsError, match="leg_wall_m"):
        PedestalParams(leg_wall_m=-0.01)
    with pytest.raises(PedestalParamsError, match="x_ob_m"):
        PedestalParams(x_ob_m=0.1)
    with pytest.raises(PedestalParamsError, match="damping_ratio"):
        PedestalParams(damping_ratio=1.5)
    with pytest.raises(PedestalParamsError, match="n_leg_elements"):
        PedestalParams(n_leg_elements=0)
    with pytest.raises(PedestalParamsError, match="casing_inertia_kg_m2"):
        PedestalParams(casing_inertia_kg_m2=(1.0, 2.0))
    with pytest.raises(PedestalParamsError, match="youngs_modulus_pa"):
        PedestalParams(youngs_modulus_pa=float("nan"))
    assert issubclass(PedestalParamsError, RotormjError)


def test_structure_model_validation_names_matrix():
    n = 3
    I = np.eye(n)
    lab = ("a.y", "b.y", "c.y")
    with pytest.raises(StructureError, match="^K"):
        StructureModel(I, np.triu(np.ones((n, n))), 0 * I, lab, ports=("a.y",))
    with pytest.raises(StructureError, match="^M: not positive definite"):
        StructureModel(np.diag([1.0, 0.0, 1.0]), I, 0 * I, lab, ports=("a.y",))
    with pytest.raises(StructureError, match="^C: expected shape"):
        StructureModel(I, I, np.eye(2), lab, ports=("a.y",))
    with pytest.raises(StructureError, match="^M\\[0, 1\\]: not finite"):
        StructureModel(np.array([[1, np.nan, 0], [np.nan, 1, 0], [0, 0, 1.0]]), I, 0 * I, lab, ports=())
    with pytest.raises(StructureError, match="ports"):
        StructureModel(I, I, 0 * I, lab, ports=("ib.y",))
    with pytest.raises(StructureError, match="dof_labels"):
        StructureModel(I, I, 0 * I, ("a", "a", "b"), ports=())


def test_non_classical_damping_direct_path():
    # two DOFs, a damper on one only: not proportional, so the direct batched solve runs
    M = np.diag([1.0, 2.0])
    K = np.array([[2.0, -1.0], [-1.0, 1.0]]) * 1e4
    C = np.diag([5.0, 0.0])
    m = StructureModel(M, K, C, ("a.y", "b.y"), ports=("a.y", "b.y"))
    f = np.linspace(0, 40, 50)
    frf = structure_receptance(m, f)
    assert frf.meta["method"] == "direct"
    w = 2 * np.pi * f[17]
    ref = np.linalg.inv(K - w**2 * M + 1j * w * C)
    np.testing.assert_allclose(frf.h[17], ref, rtol=1e-12)


@settings(max_examples=6, deadline=None)
@given(
    leg=st.floats(0.08, 0.25),
    sad=st.floats(0.08, 0.3),
    mc=st.floats(0.0, 2000.0),
    zeta=st.floats(0.0, 0.1),
)
def test_any_valid_params_give_valid_model(leg, sad, mc, zeta):
    p = PedestalParams(leg_depth_y_m=leg, saddle_height_z_m=sad, casing_mass_kg=mc, damping_ratio=zeta)
    m = pedestal_support(p)
    np.linalg.cholesky(m.K)
    frf = structure_receptance(m, np.array([0.0, 100.0]))
    h = frf.h
    np.testing.assert_allclose(h, np.swapaxes(h, 1, 2), rtol=1e-9, atol=1e-12 * np.abs(h).max())
    # static driving-point compliances are positive
    assert np.all(np.diag(h[0].real) > 0)
