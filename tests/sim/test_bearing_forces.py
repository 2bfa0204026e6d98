"""General bearings in MuJoCo: forces exact in every integrator stage, the callback installed
and removed safely, and the linearised model against the FE eigenvalues (issue 11 acceptance:
frequency within 0.3 %, damping ratio within 0.002 absolute, at three speeds)."""

import mujoco
import numpy as np
import pytest

from rotormj.analysis.modal import modal_analysis
from rotormj.case.loader import loads_case, reference_rotor_case_text
from rotormj.mjcf.generator import build_spec
from rotormj.sim.bearing_forces import bearing_forces
from rotormj.sim.cases import CROSS_SPEEDS_RPM, table4_case, table4_cross_coupled_case, with_bearing_tables
from rotormj.sim.linearize import linearize
from rotormj.sim.reference import fe_system
from tests.analysis.test_speed_dependent_bearings import table_text

RPM = np.pi / 30


@pytest.fixture(scope="module")
def cross():
    return table4_cross_coupled_case()


def test_forces_are_the_table_at_the_stage_speed(cross):
    m = build_spec(cross, 8, unbalance=False).compile()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    d.qpos[:] = m.qpos0 + 1e-5 * rng.standard_normal(m.nq)
    d.qvel[:] = 1e-2 * rng.standard_normal(m.nv)
    w = 4321 * RPM
    d.qvel[m.joint("spin").dofadr[0]] = w
    with bearing_forces(m, d) as f:
        mujoco.mj_forward(m, d)
        for b in cross.bearings:
            k, c = b.coefficients(w)
            ty, tz = m.tendon(f"{b.name}.y").id, m.tendon(f"{b.name}.z").id
            x = d.ten_length[[ty, tz]] - m.tendon_lengthspring[[ty, tz], 0]
            v = d.ten_velocity[[ty, tz]]
            got = d.ctrl[[m.actuator(f"{b.name}.force.y").id, m.actuator(f"{b.name}.force.z").id]]
            np.testing.assert_allclose(got, -(k @ x + c @ v), rtol=1e-12)
            assert abs(k[0, 1] * x[1]) > 1e-3 * abs(k[0, 0] * x[0])  # the cross-coupling is really in there
        n0 = f.calls
        mujoco.mj_step(m, d)
        assert f.calls - n0 == 4  # RK4: one evaluation per stage
    assert mujoco.get_mjcb_control() is None


def test_callback_path_equals_native_springs_step_by_step():
    # A constant, uncoupled bearing written as a one-value table goes through the callback; the
    # trajectory must equal the native tendon springs' to round-off (a force one stage or one
    # step stale would differ at O(h) after the first step).
    plain = table4_case(3e-4, bearing_c_n_s_per_m=3e5)
    tab = {b: {"k_yy_n_per_m": k, "k_zz_n_per_m": k, "c_yy_n_s_per_m": 3e5, "c_zz_n_s_per_m": 3e5}
           for b, k in (("ib", 2.76e8), ("ob", 5.03e8))}
    general = loads_case(with_bearing_tables(plain.source_text, tab, [0.0, 1e4]))
    runs = []
    for case in (plain, general):
        m = build_spec(case, 8).compile()
        m.opt.timestep = 2e-5
        d = mujoco.MjData(m)
        d.qvel[m.joint("spin").dofadr[0]] = 300.0
        d.ctrl[m.actuator("spin_servo").id] = 300.0
        d.qpos[m.joint("root_y").qposadr[0]] = 1e-5
        with bearing_forces(m, d):
            for _ in range(300):
                mujoco.mj_step(m, d)
        runs.append((d.qpos.copy(), d.qvel.copy(), m.nu))
    (q1, v1, nu1), (q2, v2, nu2) = runs
    assert (nu1, nu2) == (1, 5)
    np.testing.assert_allclose(q2, q1, rtol=0, atol=1e-12 * np.max(np.abs(q1[:4])) + 1e-15)
    np.testing.assert_allclose(v2, v1, rtol=0, atol=1e-9 * np.max(np.abs(v1)))


def test_callback_restored_and_nested(cross):
    m = build_spec(cross, 6, unbalance=False, visual=False).compile()
    d1, d2 = mujoco.MjData(m), mujoco.MjData(m)
    seen = []

    def foreign(mm, dd):
        seen.append(dd._address)

    # models are compiled before any Python control callback is installed: MuJoCo's bindings
    # cannot hand the compiler's temporary data to Python ("engine error: Python exception raised")
    other = mujoco.MjData(build_spec(table4_case(), 6).compile())
    mujoco.set_mjcb_control(foreign)
    try:
        with bearing_forces(m, d1) as f1:
            with bearing_forces(m, d2) as f2:
                mujoco.mj_forward(m, d1)
                mujoco.mj_forward(m, d2)
                mujoco.mj_forward(other.model, other)
            assert (f1.calls, f2.calls) == (2, 2)  # on entry + one forward each
            assert seen == [other._address]        # the foreign callback still serves other data
        assert mujoco.get_mjcb_control() is foreign
        with pytest.raises(RuntimeError):
            with bearing_forces(m, d1):
                raise RuntimeError("boom")
        assert mujoco.get_mjcb_control() is foreign
    finally:
        mujoco.set_mjcb_control(None)


def _max_errors(case, rpm, n=20, f_max_hz=300.0):
    """Largest frequency and damping-ratio errors of the linearised MJCF against the FE model
    with the same shear setting as the MJCF shaft (rotormj.sim.reference.fe_system: Timoshenko
    by default) over the FE modes below ``f_max_hz`` that are not overdamped, each paired with
    the nearest MJCF eigenvalue."""
    w = rpm * RPM
    r = modal_analysis(fe_system(case, elements_per_shaft=60), w)
    sel = (r.frequency_hz < f_max_hz) & (r.damping_ratio < 0.5)
    lam = np.linalg.eigvals(linearize(build_spec(case, n, unbalance=False, visual=False).compile(), w).A)
    lam = lam[lam.imag > 1.0]
    ref = r.eigenvalues[sel]
    got = np.array([lam[np.argmin(np.abs(lam - x))] for x in ref])
    return (np.max(np.abs(got.imag / ref.imag - 1)), np.max(np.abs(-got.real / np.abs(got) + ref.real / np.abs(ref))), ref.size,
            r.damping_ratio[sel])


@pytest.mark.parametrize("rpm", [1000.0, 4000.0, 8000.0])
def test_linearised_mjcf_matches_fe_eigenvalues_on_chains(cross, rpm):
    # 12 modes below 300 Hz (rotor on the Table 4 chains, cross-coupled bearing tables)
    ef, ez, nmodes, _ = _max_errors(cross, rpm)
    print(f"chains, {rpm:.0f} rpm, {nmodes} modes: frequency {100 * ef:.3f} %, damping ratio {ez:.1e}")
    assert nmodes >= 10
    assert ef < 3e-3 and ez < 2e-3, (ef, ez)


@pytest.mark.parametrize("rpm", [500.0, 2250.0, 5000.0])
def test_linearised_mjcf_matches_fe_eigenvalues_grounded(rpm):
    # the rotor on rigid ground with strongly cross-coupled tables: the forward mode's damping
    # goes through zero (unstable at 2250 and 5000 rpm), so the damping ratios are a real check
    ef, ez, nmodes, zeta = _max_errors(loads_case(table_text()), rpm)
    print(f"grounded, {rpm:.0f} rpm, {nmodes} modes (zeta {zeta.min():.4f}..{zeta.max():.4f}): frequency "
          f"{100 * ef:.3f} %, damping ratio {ez:.1e}")
    assert nmodes == 2
    assert ef < 3e-3 and ez < 2e-3, (ef, ez)
    if rpm > 2000:
        assert np.min(zeta) < 0


def test_linearisation_discriminates_the_speed(cross):
    # the same comparison against the FE model at the wrong speed fails: the check sees the
    # coefficients follow the speed (the 411-477 Hz rotor modes move by several %)
    w = 8000 * RPM
    r = modal_analysis(fe_system(cross, elements_per_shaft=60), 1000 * RPM)
    sel = (r.frequency_hz < 700) & (r.damping_ratio < 0.5)
    lam = np.linalg.eigvals(linearize(build_spec(cross, 20, unbalance=False, visual=False).compile(), w).A)
    lam = lam[lam.imag > 1.0]
    got = np.array([lam[np.argmin(np.abs(lam - x))] for x in r.eigenvalues[sel]])
    assert np.max(np.abs(got.imag / r.eigenvalues[sel].imag - 1)) > 0.02


def test_linearize_and_runup_refuse_outside_the_table(cross):
    from rotormj.errors import CaseError
    from rotormj.sim.profile import SpeedProfile
    from rotormj.sim.runup import run_profile

    m = build_spec(cross, 6, unbalance=False, visual=False).compile()
    with pytest.raises(CaseError, match=r"bearing 'ib': spin speed 9500 rpm is outside its coefficient table \(0 to 9000 rpm\)"):
        linearize(m, 9500 * RPM)
    # before any step: the profile's top speed is checked against the tables
    with pytest.raises(CaseError, match=r"bearing 'ib': spin speed 9600 rpm is outside"):
        run_profile(cross, SpeedProfile.ramp(8000.0, 9600.0, 1000.0), model=m, timestep_s=1e-5)


def test_compiled_and_python_callbacks_agree(cross, monkeypatch):
    from rotormj.sim import native_forces

    if native_forces.load() is None:
        pytest.skip("no C compiler: only the Python callback exists here")
    m = build_spec(cross, 8).compile()
    m.opt.timestep = 2e-5
    out = []
    for native in (True, False):
        if not native:
            monkeypatch.setattr(native_forces, "load", lambda: None)
        d = mujoco.MjData(m)
        d.qvel[m.joint("spin").dofadr[0]] = 3000 * RPM
        d.ctrl[m.actuator("spin_servo").id] = 3000 * RPM
        d.qpos[m.joint("root_y").qposadr[0]] = 1e-5
        with bearing_forces(m, d) as f:
            assert (f.native is not None) == native
            for _ in range(200):
                mujoco.mj_step(m, d)
            assert f.calls == 1 + 4 * 200
        out.append((d.qpos.copy(), d.qvel.copy()))
    (q1, v1), (q2, v2) = out
    np.testing.assert_allclose(q1, q2, rtol=0, atol=1e-10 * np.max(np.abs(q1[:4])))
    np.testing.assert_allclose(v1, v2, rtol=0, atol=1e-8 * np.max(np.abs(v1[:4])))
