"""General bearings (cross-coupled and/or speed-dependent) as MuJoCo model elements.

MuJoCo's passive elements are potentials and dissipators: a tendon spring can carry a
symmetric, constant stiffness, but not the skew (circulatory) part of a cross-coupled
bearing, nor coefficients that follow the spin speed.  A general bearing is therefore built as

- two spatial tendons ``<bearing>.y``, ``<bearing>.z`` exactly as a plain bearing (shaft site
  to the lever site on the housing), with **zero** stiffness and damping: they measure the
  deflection ``L - lever`` and velocity along y and z and transmit the force;
- two motor actuators ``<bearing>.force.y``, ``<bearing>.force.z`` on those tendons (gain 1,
  unlimited): their ``ctrl`` is the bearing force along the tendon;
- the coefficient table as custom numeric data ``rotormj.bearing.<bearing>``
  (see :func:`encode_table`), so that the saved MJCF carries everything the force needs.

The force ``-k(Omega) (L - lever) - c(Omega) L'`` (2x2 in y, z) is written into ``ctrl`` by a
control callback that MuJoCo calls inside every integrator stage (:mod:`rotormj.sim.bearing_forces`),
with ``Omega`` the spin joint's velocity in that stage.  Without the callback installed the
actuators push nothing: simulate such a model through :func:`rotormj.sim.runup.run_profile`,
:func:`rotormj.sim.linearize.linearize`, or :func:`rotormj.sim.bearing_forces.bearing_forces`.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from rotormj.arrays import readonly_float as _ro

NUMERIC_PREFIX = "rotormj.bearing."
DIRS = ("y", "z")


def needs_callback(bearing) -> bool:
    """True if ``bearing`` cannot be a pair of plain tendon springs (cross-coupled or tabulated)."""
    return bool(bearing.cross_coupled or bearing.speed_dependent)


def encode_table(bearing) -> list[float]:
    """Flat numeric data of a bearing's coefficients:
    ``[hold, ns, speeds_rad_s (ns), k (ns x 4: yy, yz, zy, zz), c (ns x 4)]``; a constant
    bearing is a one-speed table held everywhere."""
    if bearing.speed_dependent:
        sp = np.asarray(bearing.speeds_rad_s, float)
        k = np.asarray(bearing.k_n_per_m, float).reshape(sp.size, 4)
        c = np.asarray(bearing.c_n_s_per_m, float).reshape(sp.size, 4)
        hold = 1.0 if bearing.outside_table == "hold" else 0.0
    else:
        sp = np.zeros(1)
        k = np.asarray(bearing.k_n_per_m, float).reshape(1, 4)
        c = np.asarray(bearing.c_n_s_per_m, float).reshape(1, 4)
        hold = 1.0
    return [hold, float(sp.size), *sp.tolist(), *k.ravel().tolist(), *c.ravel().tolist()]


@dataclass(frozen=True)
class GeneralBearing:
    """A general bearing as found in a compiled model.

    Attributes
    ----------
    name : str
    tendons, actuators : tuple of int
        Ids of ``<name>.y``, ``<name>.z`` and of ``<name>.force.y``, ``<name>.force.z``.
    lever_m : tuple of float
        Rest length of each tendon (deflection = length - lever).
    speeds_rad_s : ndarray (ns,)
    k, c : ndarray (ns, 2, 2)
    hold : bool
        Outside the table: hold the end values (True) or refuse (False; checked before a run).
    """

    name: str
    tendons: tuple
    actuators: tuple
    lever_m: tuple
    speeds_rad_s: np.ndarray
    k: np.ndarray
    c: np.ndarray
    hold: bool

    def coefficients(self, speed_rad_s: float) -> tuple[np.ndarray, np.ndarray]:
        """k, c (2x2) at a speed, end values held (the range is checked by the caller)."""
        sp = self.speeds_rad_s
        w = min(max(float(speed_rad_s), sp[0]), sp[-1])
        if sp.size == 1:
            return self.k[0], self.c[0]
        i = min(max(int(np.searchsorted(sp, w, side="right")) - 1, 0), sp.size - 2)
        t = (w - sp[i]) / (sp[i + 1] - sp[i])
        return (1 - t) * self.k[i] + t * self.k[i + 1], (1 - t) * self.c[i] + t * self.c[i + 1]

    def coefficients_at(self, speeds_rad_s) -> tuple[np.ndarray, np.ndarray]:
        """k, c at many speeds, shape (n, 2, 2) each, end values held."""
        w = np.atleast_1d(np.asarray(speeds_rad_s, float))
        sp = self.speeds_rad_s
        if sp.size == 1:
            return np.broadcast_to(self.k[0], (w.size, 2, 2)), np.broadcast_to(self.c[0], (w.size, 2, 2))
        k = np.stack([np.interp(w, sp, self.k[:, i, j]) for i in range(2) for j in range(2)], axis=-1).reshape(w.size, 2, 2)
        c = np.stack([np.interp(w, sp, self.c[:, i, j]) for i in range(2) for j in range(2)], axis=-1).reshape(w.size, 2, 2)
        return k, c

    def check_speed(self, speed_rad_s: float, tol: float = 1e-9) -> None:
        """Raise CaseError (naming the bearing and the speed) outside a refusing table: the
        case's table does not cover the speed asked for (an input problem, checked before a run)."""
        from rotormj.errors import CaseError

        sp = self.speeds_rad_s
        span = max(sp[-1] - sp[0], sp[-1], 1.0)
        if not self.hold and not (sp[0] - tol * span <= speed_rad_s <= sp[-1] + tol * span):
            raise CaseError(f"bearing {self.name!r}", f"spin speed {speed_rad_s * 30 / np.pi:.6g} rpm is outside its "
                            f"coefficient table ({sp[0] * 30 / np.pi:.6g} to {sp[-1] * 30 / np.pi:.6g} rpm); "
                            'extend speeds_rpm or set outside_table = "hold"')


def add_general_bearing(spec: mujoco.MjSpec, bearing, tendons) -> None:
    """Add the actuators and the coefficient table of a general bearing whose two tendons
    (``tendons`` = the MjsTendon objects for y and z, zero stiffness) are already in ``spec``."""
    for t, d in zip(tendons, DIRS):
        a = spec.add_actuator(name=f"{bearing.name}.force.{d}", target=f"{bearing.name}.{d}")
        a.trntype = mujoco.mjtTrn.mjTRN_TENDON
        a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        a.biastype = mujoco.mjtBias.mjBIAS_NONE
        a.gainprm = [1.0] + [0.0] * 9
        a.ctrllimited = False
        a.forcelimited = False
    spec.add_numeric(name=NUMERIC_PREFIX + bearing.name, data=encode_table(bearing))


def general_bearings(model: mujoco.MjModel) -> tuple[GeneralBearing, ...]:
    """The general bearings of a compiled model (from its ``rotormj.bearing.*`` numerics)."""
    out = []
    for i in range(model.nnumeric):
        num = model.numeric(i)
        if not num.name.startswith(NUMERIC_PREFIX):
            continue
        name = num.name[len(NUMERIC_PREFIX):]
        data = np.asarray(num.data, float)
        hold, ns = bool(data[0]), int(data[1])
        sp = data[2:2 + ns]
        k = data[2 + ns:2 + 5 * ns].reshape(ns, 2, 2)
        c = data[2 + 5 * ns:2 + 9 * ns].reshape(ns, 2, 2)
        tids = tuple(int(model.tendon(f"{name}.{d}").id) for d in DIRS)
        aids = tuple(int(model.actuator(f"{name}.force.{d}").id) for d in DIRS)
        lever = tuple(float(model.tendon_lengthspring[t, 0]) for t in tids)
        out.append(GeneralBearing(name, tids, aids, lever, _ro(sp), _ro(k), _ro(c), hold))
    return tuple(out)
