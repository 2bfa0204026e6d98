"""Spin-speed profiles: piecewise-linear speed (rpm) against time (s)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotormj.errors import SimulationError

RPM = np.pi / 30  # rad/s per rpm


@dataclass(frozen=True)
class SpeedProfile:
    """Piecewise-linear speed profile through the points (``times_s``, ``rpm``).

    ``kind`` and ``description`` only label the run (log metadata).
    """

    times_s: np.ndarray
    rpm: np.ndarray
    kind: str = "table"
    description: str = ""

    def __post_init__(self):
        t = np.array(self.times_s, float)
        r = np.array(self.rpm, float)
        if t.ndim != 1 or t.shape != r.shape or t.size < 2:
            raise SimulationError("speed profile: need at least two (time, rpm) points of equal count")
        if t[0] != 0 or np.any(np.diff(t) <= 0):
            raise SimulationError("speed profile: times must start at 0 s and increase strictly")
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(t))):
            raise SimulationError("speed profile: non-finite values")
        for k, v in (("times_s", t), ("rpm", r)):
            v.setflags(write=False)
            object.__setattr__(self, k, v)
        if not self.description:
            object.__setattr__(self, "description", f"{self.kind}: " + ", ".join(f"({a:g} s, {b:g} rpm)" for a, b in zip(t, r)))

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    @property
    def max_rpm(self) -> float:
        return float(np.max(np.abs(self.rpm)))

    def speed_rpm(self, t) -> np.ndarray:
        return np.interp(t, self.times_s, self.rpm)

    def speed_rad_s(self, t) -> np.ndarray:
        return self.speed_rpm(t) * RPM

    def accel_rad_s2(self, t) -> np.ndarray:
        """Slope of the segment containing t (rad/s^2)."""
        t = np.asarray(t, float)
        slopes = np.diff(self.rpm) / np.diff(self.times_s) * RPM
        i = np.clip(np.searchsorted(self.times_s, t, side="right") - 1, 0, slopes.size - 1)
        return slopes[i]

    # -- constructors ---------------------------------------------------------------------
    @classmethod
    def table(cls, times_s, rpm) -> "SpeedProfile":
        return cls(np.asarray(times_s, float), np.asarray(rpm, float), "table")

    @classmethod
    def ramp(cls, from_rpm: float, to_rpm: float, rate_rpm_per_s: float, dwell_s: float = 0.0) -> "SpeedProfile":
        """Linear run-up (or run-down) at ``rate_rpm_per_s``, then ``dwell_s`` at ``to_rpm``."""
        if not rate_rpm_per_s > 0:
            raise SimulationError(f"ramp: rate_rpm_per_s must be > 0, got {rate_rpm_per_s:g}")
        if from_rpm == to_rpm:
            raise SimulationError("ramp: from_rpm equals to_rpm; use dwell")
        t1 = abs(to_rpm - from_rpm) / rate_rpm_per_s
        t, r = [0.0, t1], [from_rpm, to_rpm]
        if dwell_s > 0:
            t.append(t1 + dwell_s)
            r.append(to_rpm)
        return cls(np.array(t), np.array(r), "run-up" if to_rpm > from_rpm else "run-down",
                   f"ramp {from_rpm:g} -> {to_rpm:g} rpm at {rate_rpm_per_s:g} rpm/s, dwell {dwell_s:g} s")

    @classmethod
    def dwell(cls, rpm: float, duration_s: float) -> "SpeedProfile":
        """Constant speed for ``duration_s`` (the run starts at that speed)."""
        if not duration_s > 0:
            raise SimulationError(f"dwell: duration_s must be > 0, got {duration_s:g}")
        return cls(np.array([0.0, duration_s]), np.array([rpm, rpm]), "dwell", f"dwell {rpm:g} rpm for {duration_s:g} s")

    @classmethod
    def coast_down(cls, from_rpm: float, rate_rpm_per_s: float, to_rpm: float = 0.0) -> "SpeedProfile":
        """Deceleration from ``from_rpm`` to ``to_rpm`` at ``rate_rpm_per_s`` (a controlled
        coast-down: the model has no drag, so the servo sets the deceleration)."""
        p = cls.ramp(from_rpm, to_rpm, rate_rpm_per_s)
        return cls(p.times_s, p.rpm, "coast-down", f"coast-down {from_rpm:g} -> {to_rpm:g} rpm at {rate_rpm_per_s:g} rpm/s")

    @classmethod
    def from_case(cls, case) -> "SpeedProfile":
        """The case's [runup]: start_rpm -> stop_rpm at rate_rpm_per_s, then dwell_s."""
        r = case.runup
        return cls.ramp(r.start_rpm, r.stop_rpm, r.rate_rpm_per_s, r.dwell_s)
