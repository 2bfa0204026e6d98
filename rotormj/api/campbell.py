"""``rotormj campbell`` as a function: tracked modes over speed and the 1x critical speeds."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from typing import TYPE_CHECKING

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import RPM, CaseLike, CommandResult, PathLike, as_case, check_int, speed_range

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from rotormj.analysis.campbell import CampbellResult as CampbellDiagram


@dataclass(frozen=True)
class CampbellResult(CommandResult):
    """A Campbell diagram (``rotormj campbell``).

    Attributes
    ----------
    case, model : str
        Case name and the system analysed.
    rated_speed_rpm : float
        The case's rated speed, rpm (drawn on the plot).
    diagram : rotormj.analysis.campbell.CampbellResult
        Tracked branches and critical speeds.
    plot_path : str or None
        The PNG written by the call (``plot=``), if any.
    """

    case: str
    model: str
    rated_speed_rpm: float
    diagram: CampbellDiagram
    plot_path: str | None = None

    @property
    def speeds_rpm(self) -> np.ndarray:
        """Spin speeds, rpm, shape (ns,)."""
        return self.diagram.speeds_rpm

    @property
    def frequency_hz(self) -> np.ndarray:
        """Branch frequencies, Hz, shape (ns, n_branches)."""
        return self.diagram.frequency_hz

    @property
    def damping_ratio(self) -> np.ndarray:
        """Branch damping ratios, shape (ns, n_branches)."""
        return self.diagram.damping_ratio

    @property
    def whirl(self) -> tuple:
        """Whirl direction per speed and branch."""
        return self.diagram.whirl

    @property
    def critical_speeds(self) -> tuple:
        """1x crossings (``CriticalSpeed``: speed_rpm, frequency_hz, branch, whirl, damping_ratio)."""
        return self.diagram.critical_speeds

    @property
    def critical_speeds_rpm(self) -> np.ndarray:
        """The 1x critical speeds, rpm, ascending."""
        return np.array([c.speed_rpm for c in self.diagram.critical_speeds], float)

    def plot(self, path: PathLike | None = None) -> "Figure":
        """The Campbell diagram (the CLI's ``--plot``): a matplotlib Figure, also written as a
        PNG at ``path`` if given. One axes: a line per branch run, the 1x line, the criticals."""
        from rotormj.plots import campbell_figure, save  # noqa: PLC0415

        return save(campbell_figure(self.diagram, self.rated_speed_rpm, f"{self.case}: Campbell diagram"), path)

    def _doc(self) -> dict:
        doc = {"case": self.case, "model": self.model, **self.diagram.to_dict()}
        if self.plot_path is not None:
            doc["plot"] = self.plot_path
        return doc


def campbell(case: CaseLike = None, *, to_rpm: float | None = None, from_rpm: float = 0.0, speeds: int = 50,
             modes: int = 8, plot: PathLike | None = None, model: str = "auto",
             progress: Callable[[int, int], None] | None = None, force: bool = False) -> CampbellResult:
    """Campbell diagram with tracked modes and 1x critical speeds (``rotormj campbell``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    to_rpm : float, optional
        Highest spin speed, rpm; default :func:`rotormj.case.defaults.top_speed_rpm`: the case's
        ``[runup] stop_rpm``, at least 1.25 x the maximum continuous speed (API 684).
    from_rpm : float, default 0.0
        Lowest spin speed, rpm.
    speeds : int, default 50
        Number of equally spaced speeds (>= 2).
    modes : int, default 8
        Branches to track.
    plot : path, optional
        Also write the diagram as a PNG there.
    model : {"auto", "rotor", "improved", "full"}, default "auto"
        See :func:`rotormj.modal`.
    progress : callable(done, total), optional
        Called after each speed.

    force : bool, default False
        Overwrite existing output files (``--force``); an input file is never overwritten.
        Every output path is checked before any work (:mod:`rotormj.outputs`).
    Returns
    -------
    CampbellResult
        ``to_dict()`` is ``rotormj campbell --json``.
    """
    from rotormj.analysis.campbell import campbell as run  # noqa: PLC0415
    from rotormj.models import build_system  # noqa: PLC0415

    check_outputs(force=force, files=[("--plot", plot)], inputs=case_inputs(case))
    c = as_case(case)
    defaulted = to_rpm is None
    if defaulted:
        from rotormj.case.defaults import top_speed_rpm  # noqa: PLC0415

        to_rpm = top_speed_rpm(c)
    lo, hi = speed_range(from_rpm, to_rpm, defaulted)
    speeds = check_int("speeds", speeds, 2)
    modes = check_int("modes", modes, 1)
    sys_ = build_system(c, model)
    r = run(sys_, np.linspace(lo, hi, speeds) * RPM, n_modes=modes, progress=progress)
    res = CampbellResult(c.name, sys_.name, c.rated_speed_rpm, r)
    if plot is not None:
        res.plot(plot)
        res = CampbellResult(c.name, sys_.name, c.rated_speed_rpm, r, str(plot))
    return res
