"""Defaults that come from the case, not from the reference pump (issue 16).

- the output station of ``frf`` / ``couple``: the first disk (else the first unbalance,
  user station or bearing);
- the top of the speed range of ``campbell``, ``unbalance``, ``compare`` and the default
  run-up: the case's ``[runup] stop_rpm`` when given, else 1.25 x the maximum continuous
  speed, the range in which API 684 asks for every critical speed to be identified;
- the maximum continuous speed: ``[case] max_continuous_speed_rpm``, else the rated speed.
"""

from __future__ import annotations

from rotormj.case.schema import Case
from rotormj.errors import CaseError

# API 684 (and API 610/617): critical speeds up to 1.25 x the maximum continuous speed matter.
API684_SPEED_FACTOR = 1.25
# Top speed when the case gives neither a rated speed nor [runup] stop_rpm.
FALLBACK_TOP_RPM = 6000.0


def max_continuous_speed_rpm(case: Case) -> float:
    """``[case] max_continuous_speed_rpm``, else the rated speed (rpm; 0 if neither is given)."""
    return float(case.max_continuous_speed_rpm or case.rated_speed_rpm or 0.0)


def api684_top_rpm(case: Case) -> float:
    """1.25 x the maximum continuous speed (rpm), or :data:`FALLBACK_TOP_RPM` without one."""
    mcs = max_continuous_speed_rpm(case)
    return API684_SPEED_FACTOR * mcs if mcs > 0 else FALLBACK_TOP_RPM


def top_speed_rpm(case: Case) -> float:
    """Top of the default speed range: the run-up's stop speed and at least 1.25 x MCS."""
    return max(case.runup.stop_rpm, api684_top_rpm(case))


def default_station(case: Case) -> str:
    """The station ``frf`` and ``couple`` report by default: the first disk, else the first
    unbalance, user station or bearing."""
    for group in (case.disks, case.unbalances, case.stations, case.bearings):
        if group:
            return group[0].name
    raise CaseError("disk", "the case has no disk, unbalance, station or bearing to report at; give --out")
