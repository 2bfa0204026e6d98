"""Onset speed of instability: where the least-damped mode's damping ratio crosses zero.

Cross-coupled bearing stiffness (k_yz = -k_zy > 0, fluid-film bearings, seals) feeds energy
into forward whirl; once it outgrows the damping the least-damped forward mode's damping ratio
crosses zero and free vibration grows (the threshold speed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from rotormj.analysis.modal import modal_analysis
from rotormj.system import LinearSystem
from rotormj.arrays import readonly as _ro

# Damping ratios within this of zero are neutral (an undamped rotor's eigenvalues carry
# round-off of ~1e-12 in their real parts): neither stable nor unstable.
NEUTRAL_ZETA = 1e-8


@dataclass(frozen=True)
class StabilityResult:
    """The least-damped mode over speed and the onset of instability.

    Attributes
    ----------
    speeds_rad_s : ndarray, shape (ns,)
    min_damping_ratio : ndarray, shape (ns,)
        Damping ratio of the least-damped mode at each speed (negative: unstable).
    frequency_hz : ndarray, shape (ns,)
        Its damped natural frequency.
    onset_speed_rad_s : float or None
        First speed where the least-damped mode's damping ratio crosses zero (refined); None if
        the whole range is stable or neutral (|zeta| < NEUTRAL_ZETA, an undamped rotor), or
        unstable from its start (see ``unstable_at_start``).
    onset_frequency_hz : float or None
        Whirl frequency of the mode going unstable there.
    onset_whirl : str or None
    unstable_at_start : bool
    """

    speeds_rad_s: np.ndarray
    min_damping_ratio: np.ndarray
    frequency_hz: np.ndarray
    onset_speed_rad_s: float | None
    onset_frequency_hz: float | None
    onset_whirl: str | None
    unstable_at_start: bool

    @property
    def onset_speed_rpm(self) -> float | None:
        return None if self.onset_speed_rad_s is None else self.onset_speed_rad_s * 30 / np.pi

    def to_dict(self) -> dict:
        return {"speeds_rpm": (self.speeds_rad_s * 30 / np.pi).tolist(), "min_damping_ratio": self.min_damping_ratio.tolist(),
                "frequency_hz": self.frequency_hz.tolist(), "onset_speed_rpm": self.onset_speed_rpm,
                "onset_frequency_hz": self.onset_frequency_hz, "onset_whirl": self.onset_whirl,
                "unstable_at_start": self.unstable_at_start}


def least_damped(system: LinearSystem, speed_rad_s: float, n_modes: int = 12):
    """(damping ratio, frequency Hz, whirl) of the least-damped of the lowest ``n_modes`` modes."""
    r = modal_analysis(system, speed_rad_s, n_modes=n_modes)
    i = int(np.argmin(r.damping_ratio))
    return float(r.damping_ratio[i]), float(r.frequency_hz[i]), r.whirl[i]


def stability(system: LinearSystem, speeds_rad_s: np.ndarray, n_modes: int = 12, xtol_rad_s: float = 1e-6) -> StabilityResult:
    """Least-damped mode over ``speeds_rad_s`` and the onset speed of instability.

    The onset is bracketed on the grid and refined by Brent's method on the damping ratio of
    the least-damped mode (continuous in speed), to ``xtol_rad_s``.
    """
    speeds = np.asarray(speeds_rad_s, dtype=float)
    z, f = np.empty(speeds.size), np.empty(speeds.size)
    for k, w in enumerate(speeds):
        z[k], f[k], _ = least_damped(system, w, n_modes)
    onset = fo = whirl = None
    start = bool(z[0] < -NEUTRAL_ZETA)
    for k in range(speeds.size - 1):
        if z[k] >= -NEUTRAL_ZETA and z[k + 1] < -NEUTRAL_ZETA:
            if z[k] <= 0:
                onset = float(speeds[k])
            else:
                onset = float(brentq(lambda w: least_damped(system, w, n_modes)[0], speeds[k], speeds[k + 1], xtol=xtol_rad_s))
            _, fo, whirl = least_damped(system, onset, n_modes)
            break
    return StabilityResult(_ro(speeds), _ro(z), _ro(f), onset, fo, whirl, start)
