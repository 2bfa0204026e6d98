"""``rotormj review`` as a function: what a recorded run-up shows."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

import numpy as np

from rotormj.api._common import check_outputs
from rotormj.api._common import CommandResult, PathLike, check_number
from rotormj.errors import RotormjError

if TYPE_CHECKING:
    from rotormj.record.recover import RecoveryReport
    from rotormj.review.report import Review


@dataclass(frozen=True)
class ReviewResult(CommandResult):
    """The review of one log (``rotormj review``).

    Attributes
    ----------
    review : rotormj.review.Review
        Summary, order track (``review.track.get("impeller", "y", 1)``: complex 1x phasors, m),
        critical speeds (API 684), orbits, spectrogram, prediction, plots.
    recovery : rotormj.record.RecoveryReport or None
        With ``recover=``: what the repair kept and lost (samples, chunks_kept, damaged, gaps_s).
    extracted : Mapping or None
        With ``extract_case=``: what :func:`rotormj.review.extract_case` wrote.
    """

    review: Review
    recovery: RecoveryReport | None = None
    recover_paths: tuple | None = None
    extracted: Mapping | None = None

    @property
    def recovered(self) -> dict | None:
        """With ``recover=``: the document's ``recovered`` entry (input, output and the report)."""
        if self.recovery is None or self.recover_paths is None:
            return None
        src, dst = self.recover_paths
        return {"input": str(src), "output": str(dst), **self.recovery.to_dict()}

    @property
    def summary(self) -> Mapping:
        """File, samples, duration_s, record_rate_hz, speed range (rpm), case, stations."""
        return self.review.summary

    @property
    def criticals(self) -> tuple:
        """Critical speeds found (``Critical``: station, direction, speed_rpm, amplitude_m, AF, margin)."""
        return self.review.criticals

    @property
    def speed_rpm(self) -> np.ndarray:
        """Mean speed of each order-tracking window, rpm, shape (nw,)."""
        return self.review.track.speed_rpm

    def order(self, station: str, direction: str = "y", order: int = 1) -> np.ndarray:
        """Complex order phasors of one station and direction over :attr:`speed_rpm`, m."""
        return self.review.track.get(station, direction, order)

    @property
    def plots(self) -> dict:
        """Plot name -> PNG path (with ``plot_dir``)."""
        return dict(self.review.plots)

    def plot(self, path: PathLike | None = None) -> dict:
        """The review's figures (what ``plot_dir`` / ``--plot-dir`` writes, drawn by the same
        function): ``{"bode.<station>": Figure, "polar.<station>": Figure, "orbits.<rpm>": Figure,
        "spectrogram": Figure}`` (Bode: amplitude and phase axes; orbits: one axes per station).
        With ``path`` (a directory) each is also written there under the CLI's file name."""
        from pathlib import Path  # noqa: PLC0415

        from rotormj.plots import save  # noqa: PLC0415
        from rotormj.review.plots import review_figures  # noqa: PLC0415

        figs = review_figures(self.review)
        return {k: save(fig, None if path is None else Path(path) / fname) for k, (fname, fig) in figs.items()}

    def _doc(self) -> dict:
        doc = self.review.to_dict()
        if self.recovered is not None:
            doc["recovered"] = dict(self.recovered)
        if self.extracted is not None:
            doc["extracted"] = dict(self.extracted)
        return doc


def review(log: PathLike | None = None, *, plot_dir: PathLike | None = None, orbit_rpm: float | Sequence[float] = (),
           predict: bool = False, extract_case: PathLike | None = None, recover: PathLike | None = None,
           output: PathLike | None = None, progress: Callable[[int, int], None] | None = None,
           force: bool = False, **options: Any) -> ReviewResult:
    """Review a run-up log (MCAP): order tracking, critical speeds (API 684), orbits,
    spectrogram (``rotormj review``).

    Parameters
    ----------
    log : path, optional
        The MCAP log (channels in docs/mcap-channels.md); default ``output`` with ``recover``.
    plot_dir : path, optional
        Write the PNG plots there.
    orbit_rpm : float or sequence of float, default ()
        Speed(s), rpm, for orbits (filtered 1x and raw).
    predict : bool, default False
        Overlay the synchronous prediction (coupled FRFs) for the log's case, with differences in %.
    extract_case : path, optional
        Write the case TOML attached to the log there.
    recover : path, optional
        Repair this killed recording first, into ``output``; ``log`` defaults to ``output``.
    output : path, optional
        The repaired file of ``recover``.
    progress : callable(done, total), optional
        Called after each stage.
    force : bool, default False
        Overwrite existing output files (``--force``); an input file is never overwritten.
        Every output path is checked before any work (:mod:`rotormj.outputs`).
    **options
        Passed to :func:`rotormj.review.review_log` (``stations``, ``revs_per_window``, ...).

    Returns
    -------
    ReviewResult
        ``to_dict()`` is ``rotormj review --json``.

    Raises
    ------
    RecordError, ReviewError
        Unreadable log, missing channels, an orbit speed outside the run, ``predict`` without
        a case attachment.
    """
    from rotormj.review import extract_case as _extract, review_log  # noqa: PLC0415

    if recover is not None and output is None:
        raise RotormjError("--recover BROKEN.mcap needs -o FIXED.mcap")
    check_outputs(force=force, files=[("-o", output), ("--extract-case", extract_case)], dirs=[("--plot-dir", plot_dir)],
                  inputs=[log, recover])
    given = [orbit_rpm] if isinstance(orbit_rpm, (int, float, np.integer, np.floating)) else list(orbit_rpm)
    rpms = tuple(check_number("orbit_rpm", r, minimum=0.0, open_min=True) for r in given)
    rep = None
    if recover is not None:
        if output is None:
            raise RotormjError("--recover BROKEN.mcap needs -o FIXED.mcap")
        from rotormj.record import recover as _recover  # noqa: PLC0415

        rep = _recover(recover, output)
        log = log or output
    elif output is not None:
        raise RotormjError("-o is the output of --recover")
    if not log:
        raise RotormjError("give a LOG file (or --recover BROKEN.mcap -o FIXED.mcap)")
    extracted = _extract(log, extract_case) if extract_case is not None else None
    r = review_log(log, plot_dir=plot_dir, orbit_rpm=rpms, predict=predict, progress=progress, **options)
    return ReviewResult(r, rep, (str(recover), str(output)) if rep is not None else None,
                        MappingProxyType(dict(extracted)) if extracted is not None else None)
