"""Critical speeds from a run-up: peaks of the 1x amplitude, amplification factor, separation margin.

Formulas (API 684, 2nd ed., 2005, "Tutorial on the API standard paragraphs covering rotor
dynamics", in the form it shares with API 617, 7th ed., lateral analysis):

- Amplification factor by the half-power bandwidth method, read off the 1x amplitude-speed
  (Bode) curve:  AF = N_c / (N_2 - N_1), N_c the speed of the peak, N_1 < N_c < N_2 the speeds
  where the amplitude is peak / sqrt(2).
- AF < 2.5: the response is critically damped; no separation margin is required.
- AF >= 2.5, critical below the operating speed:
      SM_required = min(16, 17 (1 - 1 / (AF - 1.5))) %
- AF >= 2.5, critical above the operating speed:
      SM_required = min(26, 10 + 17 (1 - 1 / (AF - 1.5))) %
- Actual separation margin from the operating speed N_op (here the case's rated speed, used for
  both the minimum and the maximum continuous speed): 100 (N_op - N_c) / N_op below it,
  100 (N_c - N_op) / N_op above it.

API 610 (pumps) words its lateral-analysis margins differently (it asks for 20 % above / 10 %
below the operating range for AF >= 2.5 on wet criticals, with its own exemptions); that rule is
not applied here.  The peak speed is interpolated by a least-squares parabola in the amplitude
over the points within 3 % of the maximum (at least 3), the half-power speeds by linear
interpolation between the tracked points.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from rotormj.api684 import (AF_CRITICALLY_DAMPED, half_power, parabolic_peak,  # noqa: F401
                            required_margin_pct, separation_margin_pct)

VERDICT_NO_MARGIN = "no margin required (AF < 2.5)"
VERDICT_MET = "margin met"
VERDICT_NOT_MET = "margin NOT met"
VERDICT_NO_AF = "AF not determined (half-power point outside the run)"
VERDICT_NO_RATED = "no rated speed: margin not assessed"
STANDARD = "API 684 (API 617 form)"
MIN_PROMINENCE = 0.10    # of the peak height: smaller bumps are not criticals
MIN_HEIGHT = 0.05        # of the channel's largest 1x amplitude


@dataclass(frozen=True)
class Critical:
    """A critical speed seen in the 1x amplitude of one channel.

    ``n1_rpm``/``n2_rpm``/``amplification_factor`` are ``nan`` when a half-power point lies
    outside the run; ``separation_margin_pct``/``required_margin_pct`` are ``nan`` without a
    rated speed.
    """

    station: str
    direction: str
    speed_rpm: float
    amplitude_m: float
    phase_deg: float
    n1_rpm: float
    n2_rpm: float
    half_power_amplitude_m: float
    amplification_factor: float
    rated_speed_rpm: float
    position: str                # "below" or "above" the rated speed
    separation_margin_pct: float
    required_margin_pct: float
    verdict: str

    def to_dict(self) -> dict:
        return asdict(self)


def find_criticals(speed_rpm, x1, station: str, direction: str, rated_speed_rpm: float | None = None) -> list[Critical]:
    """Critical speeds of one channel from its 1x phasors against speed.

    The samples are sorted by speed (a run-up or a coast-down; for a run with dwells the
    repeated speeds are averaged in order).  A critical is a local maximum of the amplitude with
    a prominence of at least 10 % of its height and a height of at least 5 % of the channel's
    maximum.
    """
    from scipy.signal import find_peaks

    sp = np.asarray(speed_rpm, float)
    x1 = np.asarray(x1, complex)
    good = np.isfinite(sp) & np.isfinite(x1)
    sp, x1 = sp[good], x1[good]
    if sp.size < 5:
        return []
    order = np.argsort(sp, kind="stable")
    sp, x1 = sp[order], x1[order]
    amp = np.abs(x1)
    top = float(amp.max())
    if not top > 0:
        return []
    # find_peaks never takes a maximum at the edge of the run as a peak
    k, props = find_peaks(amp, prominence=0.0, height=MIN_HEIGHT * top)
    rated = float(rated_speed_rpm) if rated_speed_rpm and rated_speed_rpm > 0 else float("nan")
    out = []
    for i, prom in zip(k, props["prominences"]):
        if prom < MIN_PROMINENCE * amp[i]:
            continue
        nc, ac, n1, n2, af = half_power(sp, amp, int(i))
        level = ac / np.sqrt(2.0)
        below = bool(np.isfinite(rated) and nc < rated)
        sm = separation_margin_pct(nc, rated) if np.isfinite(rated) else float("nan")
        req = required_margin_pct(af, below) if np.isfinite(rated) else float("nan")
        if np.isfinite(af) and af < AF_CRITICALLY_DAMPED:
            verdict = VERDICT_NO_MARGIN
        elif not np.isfinite(af):
            verdict = VERDICT_NO_AF
        elif not np.isfinite(rated):
            verdict = VERDICT_NO_RATED
        else:
            verdict = VERDICT_MET if sm >= req else VERDICT_NOT_MET
        ph = float(np.degrees(np.angle(np.interp(nc, sp, x1.real) + 1j * np.interp(nc, sp, x1.imag))))
        out.append(Critical(station, direction, float(nc), float(ac), ph, n1, n2, float(level), float(af),
                            rated, "below" if below else "above", float(sm), float(req), verdict))
    return out
