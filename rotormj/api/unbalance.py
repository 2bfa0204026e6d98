"""``rotormj unbalance`` as a function: the synchronous unbalance response."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import RPM, CaseLike, CommandResult, PathLike, as_case, check_int, check_labels, peaks, speed_range

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from rotormj.analysis.unbalance import UnbalanceResponse


@dataclass(frozen=True)
class UnbalanceResult(CommandResult):
    """Steady 1x response to the case's unbalances over speed (``rotormj unbalance``).

    Attributes
    ----------
    case, model : str
        Case name and the system analysed.
    rated_speed_rpm : float
        The case's rated speed, rpm.
    response : rotormj.analysis.unbalance.UnbalanceResponse
        Phasors ``Y``, ``Z`` (m), shape (ns, n_stations), on ``speeds_rad_s``.
    plot_path : str or None
        The PNG written by the call (``plot=``), if any.
    """

    case: str
    model: str
    rated_speed_rpm: float
    response: UnbalanceResponse
    plot_path: str | None = None

    @property
    def speeds_rpm(self) -> np.ndarray:
        """Spin speeds, rpm, shape (ns,)."""
        return self.response.speeds_rpm

    @property
    def stations(self) -> tuple:
        return self.response.stations

    @property
    def y_m(self) -> np.ndarray:
        """Complex y displacement phasors, m, shape (ns, n_stations): y(t) = Re(Y e^{j Omega t})."""
        return self.response.Y

    @property
    def z_m(self) -> np.ndarray:
        """Complex z displacement phasors, m, shape (ns, n_stations)."""
        return self.response.Z

    def amplitude_m(self, station: str, direction: str = "y") -> np.ndarray:
        """|response| of one station and direction (``"y"`` or ``"z"``), m, shape (ns,)."""
        y, z = self.response.at(station)
        if direction not in ("y", "z"):
            from rotormj.errors import RotormjError  # noqa: PLC0415

            raise RotormjError(f"direction: expected 'y' or 'z', got {direction!r}")
        return np.abs(y if direction == "y" else z)

    def ellipse(self, station: str):
        """The 1x orbit ellipse of a station over speed (semi-axes m, inclination rad, forward)."""
        return self.response.ellipse(station)

    @property
    def peaks(self) -> dict:
        """Resonance peaks per station and direction: ``{station: {"y": [{"speed_rpm", "amplitude_m"}]}}``."""
        r = self.response
        return {s: {d: peaks(r.speeds_rpm, np.abs(x), "speed_rpm", "amplitude_m") for d, x in zip(("y", "z"), r.at(s))}
                for s in r.stations}

    def plot(self, path: PathLike | None = None) -> "Figure":
        """Bode plot of the first two stations (the CLI's ``--plot``): a matplotlib Figure (amplitude
        and phase axes, a line per station and direction), also written as a PNG at ``path`` if given."""
        from rotormj.plots import save, unbalance_figure  # noqa: PLC0415

        r = self.response
        curves = []
        for s in r.stations[:2]:
            y, z = r.at(s)
            curves += [(f"{s}.y", r.speeds_rpm, y), (f"{s}.z", r.speeds_rpm, z)]
        return save(unbalance_figure(curves, f"{self.case}: unbalance response", rated_speed_rpm=self.rated_speed_rpm),
                    path)

    def _doc(self) -> dict:
        doc = {"case": self.case, "model": self.model, **self.response.to_dict(), "peaks": self.peaks}
        if self.plot_path is not None:
            doc["plot"] = self.plot_path
        return doc


def unbalance(case: CaseLike = None, *, to_rpm: float | None = None, from_rpm: float = 0.0, speeds: int = 1000,
              at: str | Sequence[str] | None = None, plot: PathLike | None = None,
              model: str = "auto", force: bool = False) -> UnbalanceResult:
    """Synchronous unbalance response: amplitude, phase and orbit ellipse per station
    (``rotormj unbalance``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    to_rpm : float, optional
        Highest spin speed, rpm; default :func:`rotormj.case.defaults.top_speed_rpm`: the case's
        ``[runup] stop_rpm``, at least 1.25 x the maximum continuous speed (API 684).
    from_rpm : float, default 0.0
        Lowest spin speed, rpm; the grid starts at ``max(from_rpm, to_rpm / speeds)`` (no 0 rpm).
    speeds : int, default 1000
        Number of equally spaced speeds (>= 2).
    at : str or sequence of str, optional
        Station(s) to report (default: every disk and bearing).
    plot : path, optional
        Also write a Bode plot PNG of the first two stations there.
    model : {"auto", "rotor", "improved", "full"}, default "auto"
        See :func:`rotormj.modal`.

    force : bool, default False
        Overwrite existing output files (``--force``); an input file is never overwritten.
        Every output path is checked before any work (:mod:`rotormj.outputs`).
    Returns
    -------
    UnbalanceResult
        ``to_dict()`` is ``rotormj unbalance --json``.
    """
    from dataclasses import replace  # noqa: PLC0415

    from rotormj.analysis.unbalance import unbalance_response  # noqa: PLC0415
    from rotormj.models import build_system  # noqa: PLC0415

    check_outputs(force=force, files=[("--plot", plot)], inputs=case_inputs(case))
    c = as_case(case)
    defaulted = to_rpm is None
    if defaulted:
        from rotormj.case.defaults import top_speed_rpm  # noqa: PLC0415

        to_rpm = top_speed_rpm(c)
    lo, hi = speed_range(from_rpm, to_rpm, defaulted)
    speeds = check_int("speeds", speeds, 2)
    st = list(check_labels("at", at)) if at is not None else [d.name for d in c.disks] + [b.name for b in c.bearings]
    sys_ = build_system(c, model)
    grid = np.linspace(max(lo, hi / speeds), hi, speeds) * RPM
    res = UnbalanceResult(c.name, sys_.name, c.rated_speed_rpm, unbalance_response(sys_, c.unbalances, grid, st))
    if plot is not None:
        res.plot(plot)
        res = replace(res, plot_path=str(plot))
    return res
