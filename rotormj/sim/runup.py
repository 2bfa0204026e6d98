"""Run a speed profile on the MuJoCo model and record it.

The loop steps the model in C (``mj_step(..., nstep=k)``) between record samples, with the
servo's ``ctrl`` held over each record interval (the profile's speed at the interval's middle
plus a feed-forward ``J alpha / kv`` for the ramp, so the servo tracks without lag).  After
every block the state and ``d.warning`` are checked: ``mj_step`` resets a diverged state by
itself, so the warning counters are the reliable signal.  A divergence raises
:class:`~rotormj.errors.SimulationError` carrying what was recorded so far (``err.result``);
the log file, if any, is finished with an error entry.

Recorded signals (SI, stationary frame)
---------------------------------------
``speed_rpm``, ``speed_rad_s``, ``speed_target_rpm``, ``spin_angle_rad`` (unwrapped);
``<station>.y``, ``<station>.z``, ``<station>.vy``, ``<station>.vz`` for every disk, bearing,
unbalance and user station (m, m/s); ``<bearing>.force_y``, ``<bearing>.force_z``: the force
the bearing transmits to its housing, ``k (q_shaft - q_housing) + c (...)'`` (N); with a
support chain ``<bearing>.housing.y``, ``.z``, ``.vy``, ``.vz``: motion of the chain's top
mass m1 (m, m/s).  Events: ``keyphasor`` once per revolution (when the spin angle passes a
multiple of 2 pi, interpolated), with the revolution number.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import mujoco
import numpy as np

import rotormj
from rotormj.case.schema import Case
from rotormj.errors import SimulationError
from rotormj.mjcf.bearings import general_bearings
from rotormj.mjcf.generator import LEVER_M, build_spec, resolve_chains
from rotormj.sim.bearing_forces import bearing_forces
from rotormj.sim.linearize import DEFAULT_SAFETY, stable_timestep
from rotormj.sim.profile import RPM, SpeedProfile
from rotormj.arrays import readonly as _ro

# Lateral displacement of a shaft station (m) beyond which the state is taken as diverged.
DIVERGED_LIMIT = 0.05
BLOCK_SAMPLES = 2000  # samples per recorder block / progress report
RECENT_S = 0.5  # the growth rate of a diverging run is fitted over its last RECENT_S seconds
FIRST_BLOCK_SAMPLES = 100
_BAD = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL)


@dataclass(frozen=True)
class RunResult:
    """What a run produced (in memory; the same as the log file's samples).

    Attributes
    ----------
    t_s : ndarray (n,)
    fields : tuple of str
    values : ndarray (n, n_fields)
    keyphasor_s : ndarray, times of the once-per-revolution events
    status : ``"completed"``, ``"diverged"`` or ``"interrupted"``
    timestep_s, segments, record_rate_hz : the settings used
    max_speed_error_rpm : largest |speed - target| over the run (servo tracking)
    wall_s : wall-clock time of the stepping loop; realtime_factor = sim time / wall_s
    path : the log file, or None
    metadata : dict of str (as recorded)
    """

    t_s: np.ndarray
    fields: tuple
    values: np.ndarray
    keyphasor_s: np.ndarray
    status: str
    timestep_s: float
    segments: int
    record_rate_hz: float
    max_speed_error_rpm: float
    wall_s: float
    steps: int
    path: str | None = None
    metadata: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[:, self.fields.index(name)]
        except ValueError:
            raise KeyError(f"no signal {name!r}; signals: {', '.join(self.fields)}") from None

    @property
    def duration_s(self) -> float:
        # without kept arrays (long runs written to a file) the step count still tells
        return float(self.t_s[-1]) if self.t_s.size else self.steps * self.timestep_s

    @property
    def realtime_factor(self) -> float:
        return self.duration_s / self.wall_s if self.wall_s > 0 else math.inf

    @property
    def us_per_step(self) -> float:
        return 1e6 * self.wall_s / max(self.steps, 1)


class _Signals:
    """Map sensordata to the recorded fields."""

    def __init__(self, model: mujoco.MjModel, case: Case, chains: dict):
        sens = {model.sensor(i).name: int(model.sensor_adr[i]) for i in range(model.nsensor)}
        self.fields = ["speed_rpm", "speed_rad_s", "speed_target_rpm", "spin_angle_rad"]
        cols = [("vel", sens["spin.vel"], 1.0 / RPM, 0.0), ("vel", sens["spin.vel"], 1.0, 0.0), None,
                ("pos", sens["spin.pos"], 1.0, 0.0)]
        for st in case.named_positions():
            p, v = sens[f"{st}.pos"], sens[f"{st}.vel"]
            self.fields += [f"{st}.y", f"{st}.z", f"{st}.vy", f"{st}.vz"]
            cols += [("s", p + 1, 1.0, 0.0), ("s", p + 2, 1.0, 0.0), ("s", v + 1, 1.0, 0.0), ("s", v + 2, 1.0, 0.0)]
        self.forces = []
        self.general_forces = []
        general = {g.name: g for g in general_bearings(model)}
        for b in case.bearings:
            if b.name in general:
                # k(Omega), c(Omega) 2x2 at the recorded speed, both tendons (cross-coupling)
                g = general[b.name]
                self.fields += [f"{b.name}.force_y", f"{b.name}.force_z"]
                self.general_forces.append((len(self.fields) - 2, [sens[f"{b.name}.{d}.len"] for d in ("y", "z")],
                                            [sens[f"{b.name}.{d}.lenvel"] for d in ("y", "z")], np.array(g.lever_m), g))
                cols += [None, None]
                continue
            for j, d in enumerate(("y", "z")):
                self.fields.append(f"{b.name}.force_{d}")
                self.forces.append((len(self.fields) - 1, sens[f"{b.name}.{d}.len"], sens[f"{b.name}.{d}.lenvel"],
                                    float(b.k_n_per_m[j, j]), float(b.c_n_s_per_m[j, j]), float(model.tendon_lengthspring[model.tendon(f"{b.name}.{d}").id, 0])))
                cols.append(None)
        for b in case.bearings:
            for j, d in enumerate(("y", "z")):
                # the chain's top mass, or the network's housing point
                top = next((f"{b.name}.{t}.{d}" for t in ("chain1", "housing") if f"{b.name}.{t}.{d}.pos" in sens), None)
                if top is not None:
                    p, v = sens[f"{top}.pos"], sens[f"{top}.vel"]
                    self.fields += [f"{b.name}.housing.{d}", f"{b.name}.housing.v{d}"]
                    # the chain's top mass rests at -lever along d
                    cols += [("s", p + 1 + j, 1.0, LEVER_M), ("s", v + 1 + j, 1.0, 0.0)]
        self.cols = cols
        idx = [c[1] if c is not None else 0 for c in cols]
        self.idx = np.array(idx)
        self.scale = np.array([c[2] if c is not None else 0.0 for c in cols])
        self.offset = np.array([c[3] if c is not None else 0.0 for c in cols])

    def convert(self, sd: np.ndarray, target_rpm: np.ndarray) -> np.ndarray:
        """sensordata rows (n, nsensordata) -> field values (n, n_fields)."""
        v = sd[:, self.idx] * self.scale + self.offset
        v[:, 2] = target_rpm
        for col, il, iv, k, c, l0 in self.forces:
            v[:, col] = k * (sd[:, il] - l0) + c * sd[:, iv]
        for col, il, iv, l0, g in self.general_forces:
            k, c = g.coefficients_at(v[:, 1])
            x, xd = sd[:, il] - l0, sd[:, iv]
            v[:, col:col + 2] = np.einsum("nij,nj->ni", k, x) + np.einsum("nij,nj->ni", c, xd)
        return v


def _metadata(case, profile, m, h, n, rate, kv) -> dict:
    return {"rotormj": {
        "rotormj_version": rotormj.__version__, "mujoco_version": mujoco.__version__, "case": case.name,
        "integrator": "RK4", "timestep_s": repr(h), "segments": str(n), "record_rate_hz": repr(rate), "units": "SI",
        "profile": profile.description, "servo_kv_n_m_s": repr(kv), "gravity": str(bool(np.any(m.opt.gravity))),
        "frame": "stationary: x along the shaft, y horizontal, z vertical; spin +x",
    }}


def run_profile(case: Case, profile: SpeedProfile | None = None, out=None, segments: int | None = None,
                timestep_s: float | None = None, record_rate_hz: float | None = None,
                progress: Callable[[float, float, float], None] | None = None, *, chains=None,
                gravity: bool | None = None, rotating_damping: float = 0.0, safety: float = DEFAULT_SAFETY,
                model: mujoco.MjModel | None = None, keep_arrays: bool = True, stop_flag=None,
                initial_qpos: dict | None = None) -> RunResult:
    """Simulate ``profile`` (default: the case's [runup]) and record it.

    Parameters
    ----------
    case : Case
    profile : SpeedProfile, optional
    out : path, optional
        MCAP log file (with the case TOML and the MJCF attached); None: in memory only.
    segments : int, optional
        Shaft segments (default ``[simulation] segments``, else the automatic choice).
    timestep_s : float, optional
        RK4 step (default ``[simulation] timestep_s``, else from the linearised model's fastest
        eigenvalue: ``safety * 2.78 / max|lambda|``), rounded down to divide the record interval.
    record_rate_hz : float, optional
        Sample rate of the recorded signals (default ``[simulation] record_rate_hz``).
    progress : callable(sim_time_s, speed_rpm, fraction), optional
        Called after every block of samples; the library never prints.
    chains, gravity, rotating_damping : passed to :func:`rotormj.mjcf.generator.build_spec`.
    model : MjModel, optional
        A model built by the generator for this case (skips building).
    keep_arrays : bool
        Keep the samples in the result (set False for long runs written to a file).
    stop_flag : object with truthiness, optional
        E.g. the flag of :func:`rotormj.record.graceful_signals` (``raise_interrupt=False``):
        when it turns true the run stops cleanly with status ``"interrupted"``.
    initial_qpos : dict joint name -> value, optional
        Initial offsets of joints (m or rad) from the model's reference pose, e.g.
        ``{"root_y": 1e-5}`` for a free response (:mod:`rotormj.sim.stability`).

    General bearings (cross-coupled or speed-dependent coefficients) act through their stage
    callback (:mod:`rotormj.sim.bearing_forces`), installed for the run; the profile's speeds
    must lie inside their coefficient tables unless these hold their end values.

    Raises
    ------
    SimulationError
        On divergence, with ``.result`` holding the samples recorded until then.  The message
        gives the growth rate of the lateral vibration before the stop and the FE model's onset
        of instability (a self-excited rotor, e.g. on cross-coupled bearings, grows like this).
    """
    profile = profile or SpeedProfile.from_case(case)
    chains = resolve_chains(case, chains)
    spec = None
    if model is None:
        from rotormj.sim.segments import resolve_segments

        spec = build_spec(case, resolve_segments(case, segments, chains), gravity, chains, rotating_damping)
        model = spec.compile()
    n_seg = sum(1 for i in range(model.nbody) if model.body(i).name.startswith("seg"))
    for g in general_bearings(model):  # refuse before running, naming the bearing and the speed
        for rpm in (float(np.min(profile.rpm)), float(np.max(profile.rpm))):
            g.check_speed(rpm * RPM)
    rate = float(record_rate_hz or case.simulation.record_rate_hz)
    if not rate > 0:
        raise SimulationError(f"record_rate_hz: must be > 0, got {rate:g}")
    h_max = timestep_s or case.simulation.timestep_s
    if h_max is None:
        h_max = stable_timestep(model, profile.max_rpm * RPM, safety)
    dt_rec = 1.0 / rate
    given = timestep_s or case.simulation.timestep_s
    if given is not None and given > dt_rec * (1 + 1e-9):
        # an explicit step is never changed without a word (the automatic one is an upper bound)
        from rotormj.errors import CaseError

        raise CaseError("timestep_s", f"{given:g} s is longer than the record interval {dt_rec:g} s "
                        f"(record_rate_hz {rate:g}); give a timestep_s <= {dt_rec:g} s or a lower record rate")
    k = max(1, int(math.ceil(dt_rec / h_max - 1e-9)))
    h = dt_rec / k
    model.opt.timestep = h
    n_samples = int(math.floor(profile.duration_s * rate + 1e-9))
    d = mujoco.MjData(model)
    spin = model.joint("spin")
    sq, sv = int(spin.qposadr[0]), int(spin.dofadr[0])
    aid = model.actuator("spin_servo").id
    kv = float(model.actuator_gainprm[aid, 0])
    mujoco.mj_forward(model, d)
    Mfull = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, Mfull)
    j_spin = Mfull[sv, sv]
    if initial_qpos:
        for jn, val in initial_qpos.items():
            try:
                jid = model.joint(jn).id
            except KeyError:
                raise SimulationError(f"initial_qpos: no joint {jn!r} in the model") from None
            d.qpos[model.jnt_qposadr[jid]] += float(val)
    w0 = float(profile.speed_rad_s(0.0))
    d.qvel[sv] = w0
    d.ctrl[aid] = w0
    mujoco.mj_forward(model, d)

    sig = _Signals(model, case, chains)
    nf = len(sig.fields)
    # targets and controls per sample interval
    t_end = (np.arange(n_samples) + 1) * dt_rec
    t_mid = t_end - 0.5 * dt_rec
    target_rpm = profile.speed_rpm(t_end)
    ctrl = profile.speed_rad_s(t_mid) + j_spin * profile.accel_rad_s2(t_mid) / kv

    rec = None
    path = None
    meta = _metadata(case, profile, model, h, n_seg, rate, kv)
    if out is not None:
        from rotormj.record import Recorder

        att = {"model.xml": spec.to_xml().encode()} if spec is not None else {}
        from rotormj.case.writer import log_text

        # the user's text, support file paths absolute: review --predict works from any directory
        att["case.toml"] = log_text(case).encode()
        path = str(out)
        from rotormj.record.scene import scene_geometry

        # the 3D view: scene frames 5 times per simulated second (rotormj.record.scene)
        rec = Recorder(path, sig.fields, metadata=meta, attachments=att, scene=scene_geometry(case))

    kept_t, kept_v, kp_all = [], [], []
    sd_buf = np.empty((BLOCK_SAMPLES, model.nsensordata))
    warn_sum0 = sum(d.warning[w].number for w in _BAD)
    # sensordata columns that are displacements (station and support positions)
    pos_cols = np.array(sorted({sig.idx[j] for j, f in enumerate(sig.fields)
                                if f.endswith((".y", ".z")) and ".housing." not in f and sig.cols[j] is not None}), dtype=int)
    status = "completed"
    err_msg = None
    max_err = 0.0
    rev_last = math.floor(d.qpos[sq] / (2 * np.pi))
    ang_prev, t_prev = float(d.qpos[sq]), 0.0
    steps = 0
    # the largest orbit radius over the stations, last RECENT_S seconds (growth-rate diagnosis)
    st_pairs = [(sig.idx[sig.fields.index(f"{st}.y")], sig.idx[sig.fields.index(f"{st}.z")]) for st in case.named_positions()]
    recent_t, recent_r = [], []
    diagnose = None
    forces = bearing_forces(model, d)
    forces.__enter__()
    wall0 = time.perf_counter()
    try:
        # A short first block: the recorder flushes it at once, so a run killed during its
        # first seconds still leaves samples to recover.
        bounds = [0, *range(min(FIRST_BLOCK_SAMPLES, n_samples), n_samples, BLOCK_SAMPLES), n_samples]
        for b0, b1 in zip(bounds[:-1], bounds[1:]):
            nb = 0
            step = mujoco.mj_step
            warn = d.warning
            for i in range(b0, b1):
                d.ctrl[aid] = ctrl[i]
                step(model, d, nstep=k)
                sd_buf[nb] = d.sensordata
                nb += 1
                if warn[_BAD[0]].number + warn[_BAD[1]].number + warn[_BAD[2]].number != warn_sum0:
                    status = "diverged"
                    nb -= 1  # MuJoCo reset the state: not a sample
                    break
                if stop_flag is not None and stop_flag:
                    status = "interrupted"
                    break
            steps += k * (nb + (1 if status == "diverged" else 0))
            # state check per block: the first sample out of bounds ends the record
            if nb:
                big = ~np.all(np.isfinite(sd_buf[:nb]), axis=1) | np.any(np.abs(sd_buf[:nb, pos_cols]) > DIVERGED_LIMIT, axis=1)
                if big.any():
                    status = "diverged"
                    nb = int(np.argmax(big))
            if nb and st_pairs:
                rr = np.max([np.hypot(sd_buf[:nb, a], sd_buf[:nb, b]) for a, b in st_pairs], axis=0)
                recent_t.append(t_end[b0:b0 + nb])
                recent_r.append(rr)
                while len(recent_t) > 1 and recent_t[-1][-1] - recent_t[1][0] > RECENT_S:
                    recent_t.pop(0)
                    recent_r.pop(0)
            if status == "diverged":
                t_stop = t_end[min(b0 + nb, n_samples - 1)]
                rpm_stop = float(profile.speed_rpm(t_stop))
                err_msg = (f"simulation diverged at t = {t_stop:.6g} s ({rpm_stop:.0f} rpm): the lateral motion passed "
                           f"{DIVERGED_LIMIT:g} m or MuJoCo flagged a bad state (RK4 step {h:.3g} s, {n_seg} segments)")
                diagnose = rpm_stop  # growth rate and FE onset: after the loop (not in the wall time)
            tb = t_end[b0:b0 + nb]
            vb = sig.convert(sd_buf[:nb], target_rpm[b0:b0 + nb])
            if nb:
                max_err = max(max_err, float(np.max(np.abs(vb[:, 0] - vb[:, 2]))))
                # keyphasor: spin angle crossing multiples of 2 pi
                ang = np.r_[ang_prev, vb[:, 3]]
                tt = np.r_[t_prev, tb]
                revs = np.floor(ang / (2 * np.pi))
                kp = []
                for j in np.flatnonzero(np.diff(revs) > 0):
                    for r in range(int(revs[j]) + 1, int(revs[j + 1]) + 1):
                        a = 2 * np.pi * r
                        kp.append((tt[j] + (a - ang[j]) / (ang[j + 1] - ang[j]) * (tt[j + 1] - tt[j]), r))
                ang_prev, t_prev = float(ang[-1]), float(tt[-1])
                kp_all += [t for t, _ in kp]
                if rec is not None:
                    # events go with their block: the log stays in time order across channels
                    rec.write_block(tb, vb, events=[(float(t), "keyphasor", {"revolution": int(r)}) for t, r in kp])
                if keep_arrays:
                    kept_t.append(tb)
                    kept_v.append(vb)
            if progress is not None and nb:
                progress(float(tb[-1]), float(vb[-1, 0]), float(b0 + nb) / max(n_samples, 1))
            if status != "completed":
                break
    except BaseException as e:
        forces.__exit__(None, None, None)
        if rec is not None:
            rec.__exit__(type(e), e, e.__traceback__)
        raise
    wall = time.perf_counter() - wall0
    forces.__exit__(None, None, None)
    if err_msg and diagnose is not None:
        if recent_t:
            from rotormj.sim.stability import diagnose_growth

            tr, rr = np.concatenate(recent_t), np.concatenate(recent_r)
            keep = (rr > 0) & (tr >= tr[-1] - RECENT_S)
            err_msg += "; " + diagnose_growth(case, chains, tr[keep], rr[keep], diagnose,
                                              float(np.min(profile.rpm)), float(np.max(profile.rpm)))
        else:
            err_msg += "; use a smaller timestep_s"
    if rec is not None:
        if err_msg:
            rec.write_error(float(d.time), err_msg)
        elif status == "interrupted":
            rec.write_error(float(d.time), "run interrupted by a stop request", level="WARNING")
        rec.finish()
    res = RunResult(_ro(np.concatenate(kept_t) if kept_t else np.zeros(0)), tuple(sig.fields),
                    _ro(np.concatenate(kept_v) if kept_v else np.zeros((0, nf))), _ro(np.array(kp_all)), status, h,
                    n_seg, rate, max_err, wall, steps, path, {k2: dict(v) for k2, v in meta.items()})
    if err_msg:
        e = SimulationError(err_msg)
        e.result = res
        raise e
    return res
