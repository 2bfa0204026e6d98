"""What the review needs from a log: time, speed, spin angle and the y/z signals per station.

Field names are resolved leniently so that logs written by other tools can be reviewed
(docs/mcap-channels.md): ``impeller.y`` or its protobuf spelling ``impeller_y``; speed from
``speed_rpm``, else ``speed_rad_s``, else the derivative of the angle; the spin angle from
``spin_angle_rad``, else the ``keyphasor`` events (angle 2 pi k at the k-th pulse, a cubic spline
in between), else the integral of the speed (phase reference then arbitrary).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from rotormj.errors import RotormjError
from rotormj.record import LogData
from rotormj.arrays import readonly_float as _ro

RPM = np.pi / 30.0
SPEED_FIELDS_RPM = ("speed_rpm",)
SPEED_FIELDS_RAD_S = ("speed_rad_s",)
ANGLE_FIELDS = ("spin_angle_rad",)
# Channels ending in these are not station displacements.
_NOT_STATIONS = ("speed_rpm", "speed_rad_s", "speed_target_rpm", "spin_angle_rad")


class ReviewError(RotormjError, ValueError):
    """A log that cannot be reviewed (names the missing channel or field)."""


@dataclass(frozen=True)
class RunSignals:
    """The signals of a run as the review uses them (SI).

    Attributes
    ----------
    t_s, speed_rpm, angle_rad : ndarray (n,)
        Time, spin speed and unwrapped spin angle (increasing) of the kept samples.
    stations : tuple of str
        Stations with both a ``.y`` and a ``.z`` displacement.
    y_m, z_m : Mapping station -> ndarray (n,)
        Lateral displacements, m.
    angle_source : str
        ``"spin_angle_rad"``, ``"keyphasor"`` or ``"speed"`` (phase reference arbitrary).
    speed_source : str
        The field the speed came from, or ``"angle"``.
    record_rate_hz : float
        Median sample rate.
    aliases : Mapping str -> str
        Stations of the log not reviewed because they are another station under a second name
        (same shaft position in the case, or identical records), and the name kept.
    """

    t_s: np.ndarray
    speed_rpm: np.ndarray
    angle_rad: np.ndarray
    stations: tuple
    y_m: Mapping[str, np.ndarray]
    z_m: Mapping[str, np.ndarray]
    angle_source: str
    speed_source: str
    record_rate_hz: float
    aliases: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "aliases", MappingProxyType(dict(self.aliases)))
        for k in ("t_s", "speed_rpm", "angle_rad"):
            object.__setattr__(self, k, _ro(getattr(self, k)))
        for k in ("y_m", "z_m"):
            object.__setattr__(self, k, MappingProxyType({s: _ro(v) for s, v in getattr(self, k).items()}))
        n = self.t_s.shape
        for a in (self.speed_rpm, self.angle_rad, *self.y_m.values(), *self.z_m.values()):
            if a.shape != n:
                raise ReviewError(f"RunSignals: array of shape {a.shape}, expected {n}")


def _field(log: LogData, names: Sequence[str]) -> tuple[str, np.ndarray] | None:
    for n in names:
        for cand in (n, n.replace(".", "_")):
            if cand in log.fields:
                return cand, log.fields[cand]
    return None


def housing_name(station: str) -> str:
    """``<bearing>.housing`` for the old spelling ``<bearing>.support`` (an alias on input)."""
    return station[: -len(".support")] + ".housing" if station.endswith(".support") else station


def find_stations(fields: Sequence[str]) -> list[tuple[str, str, str]]:
    """(station, y field, z field) for every station with both displacements, in field order.

    ``a.b.y``/``a.b.z`` gives station ``a.b``; protobuf-style ``a_b_y``/``a_b_z`` gives ``a_b``
    when no dotted form exists.
    """
    fs = set(fields)
    out, seen = [], set()
    # logs before issue 16 named a bearing's outer end <bearing>.support.<d>; it is
    # <bearing>.housing.<d> everywhere now (frf, couple, MJCF sites, logs): one name in the review
    for f in fields:
        if f in _NOT_STATIONS:
            continue
        # protobuf spelling (a_b_y) only for names without dots: ib.force_y is no station
        for sep in (".",) if "." in f else (".", "_"):
            if f.endswith(sep + "y"):
                st = f[: -2]
                fz = st + sep + "z"
                if fz in fs and st not in seen and st:
                    if sep == "_" and (st.replace("_", ".") in seen):
                        continue
                    seen.add(st)
                    name = housing_name(st)
                    if name != st and name in seen:
                        continue
                    seen.add(name)
                    out.append((name, f, fz))
                break
    return out


def run_signals(log: LogData, stations: Sequence[str] | None = None, case=None) -> RunSignals:
    """Resolve speed, spin angle and station signals of a log.

    ``case`` (the log's case, optional) tells which stations share a shaft position: those are
    reviewed once, under the disk's (or bearing's) name (`RunSignals.aliases`).

    Raises
    ------
    ReviewError
        If the log has no samples, no station with y and z, or neither a spin angle, a
        keyphasor nor a speed.
    """
    t = np.asarray(log.t_s, float)
    if t.size < 16:
        raise ReviewError(f"log has {t.size} samples: too few to review")
    found = find_stations(list(log.fields))
    if stations:
        want = [housing_name(s) for s in stations]
        by = {s: (s, fy, fz) for s, fy, fz in found}
        missing = [s for s in want if s not in by]
        if missing:
            raise ReviewError(f"station(s) {', '.join(missing)} not in the log (has {', '.join(by) or 'none'})")
        found = [by[s] for s in want]
    if not found:
        raise ReviewError("the log has no station displacements <station>.y and <station>.z "
                          f"(fields: {', '.join(log.fields)}); see docs/mcap-channels.md")
    keep = np.ones(t.size, bool)
    sp_rpm = _field(log, SPEED_FIELDS_RPM)
    sp_rad = _field(log, SPEED_FIELDS_RAD_S)
    ang = _field(log, ANGLE_FIELDS)
    if ang is not None:
        angle = np.asarray(ang[1], float)
        angle_source = "spin_angle_rad"
    elif log.keyphasor_t_s.size >= 4:
        from scipy.interpolate import CubicSpline

        kp = np.unique(np.asarray(log.keyphasor_t_s, float))
        spline = CubicSpline(kp, 2 * np.pi * np.arange(kp.size))
        keep = (t >= kp[0]) & (t <= kp[-1])
        angle = np.full(t.size, np.nan)
        angle[keep] = spline(t[keep])
        angle_source = "keyphasor"
    elif sp_rad is not None or sp_rpm is not None:
        w = np.asarray(sp_rad[1], float) if sp_rad is not None else np.asarray(sp_rpm[1], float) * RPM
        angle = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
        angle_source = "speed"
    else:
        raise ReviewError("the log has neither spin_angle_rad, keyphasor events nor a speed "
                          "(speed_rpm or speed_rad_s): no phase reference; see docs/mcap-channels.md")
    if sp_rpm is not None:
        speed, speed_source = np.asarray(sp_rpm[1], float), sp_rpm[0]
    elif sp_rad is not None:
        speed, speed_source = np.asarray(sp_rad[1], float) / RPM, sp_rad[0]
    else:
        speed = np.full(t.size, np.nan)
        speed[keep] = np.gradient(angle[keep], t[keep]) / RPM
        speed_source = "angle"
    if np.nanmean(np.diff(angle[keep])) < 0:  # spin about -x: track against the spin
        angle = -angle
        speed = np.abs(speed)
    dt = np.diff(t)
    rate = float(1.0 / np.median(dt[dt > 0])) if np.any(dt > 0) else float("nan")
    found, aliases = _physical_stations(log, found, case, explicit=bool(stations))
    return RunSignals(
        t_s=t[keep], speed_rpm=speed[keep], angle_rad=angle[keep],
        stations=tuple(s for s, _, _ in found),
        y_m={s: np.asarray(log.fields[fy])[keep] for s, fy, _ in found},
        z_m={s: np.asarray(log.fields[fz])[keep] for s, _, fz in found},
        angle_source=angle_source, speed_source=speed_source, record_rate_hz=rate, aliases=aliases,
    )


# Which name a physical station keeps when several name it: disks, then bearings, then the
# [[station]] outputs, then unbalances (an unbalance sits on a disk in most cases).
_KIND_RANK = {"disk": 0, "bearing": 1, "station": 2, "unbalance": 3}


def _physical_stations(log: LogData, found, case, explicit: bool):
    """Drop stations that are another one under a second name: one entry per physical station.

    Two stations are one when the case puts them at the same shaft position (a disk and the
    unbalance on it), or, without a case, when their y and z records are identical.  Returns the
    kept ``found`` entries and ``{alias: kept name}``.  Stations asked for explicitly are kept.
    """
    if explicit or len(found) < 2:
        return found, {}
    where = {}
    if case is not None:
        for kind, items in (("disk", case.disks), ("bearing", case.bearings), ("station", case.stations),
                            ("unbalance", case.unbalances)):
            for it in items:
                where.setdefault(it.name, (round(float(it.position_m), 9), _KIND_RANK[kind]))
    kept, aliases = [], {}
    for st, fy, fz in sorted(found, key=lambda f: where.get(f[0], (0, 0))[1]):
        twin = None
        for k, ky, kz in kept:
            if st in where and k in where:
                same = where[st][0] == where[k][0]
            else:
                same = np.array_equal(log.fields[fy], log.fields[ky]) and np.array_equal(log.fields[fz], log.fields[kz])
            if same:
                twin = k
                break
        if twin is None:
            kept.append((st, fy, fz))
        else:
            aliases[st] = twin
    order = {f[0]: i for i, f in enumerate(found)}
    kept.sort(key=lambda f: order[f[0]])
    return kept, aliases
