"""``rotormj demo`` as a function: the whole method on a case, into plots and a report."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import TYPE_CHECKING, Callable

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import CaseLike, CommandResult, PathLike, as_case
if TYPE_CHECKING:
    from rotormj.demo import DemoResult as _DemoRun

#: Keys of the demo document that are wall-clock measurements (differ run to run).
TIMING_KEYS = ("timings_s",)


@dataclass(frozen=True)
class DemoResult(CommandResult):
    """The demo's stages and the checks between them (``rotormj demo``).

    Attributes
    ----------
    result : rotormj.demo.DemoResult
        ``out_dir``, ``stages`` (JSON-ready, per stage), ``checks`` (name, value, bound, unit,
        ok), ``plots`` (name -> PNG relative to ``out_dir``), ``timings_s``.
    """

    result: _DemoRun

    @property
    def out_dir(self) -> Path:
        """Where the PNGs, ``summary.json`` and ``report.md`` are."""
        return Path(self.result.out_dir)

    @property
    def report(self) -> Path:
        return self.out_dir / "report.md"

    @property
    def checks(self) -> list[dict]:
        """Each check between stages: name, value, bound, unit, ok, detail."""
        return [c.as_dict() for c in self.result.checks]

    @property
    def ok(self) -> bool:
        """Every check holds."""
        return all(c.ok for c in self.result.checks)

    @property
    def stages(self) -> dict:
        return self.result.stages

    def plot(self, path: PathLike | None = None) -> dict:
        """Every figure the demo wrote (Figures 2, 3, 5, 6, 7, the Campbell diagram, the review's
        Bode, polar, orbit and spectrogram plots), redrawn by the same functions from the run's
        results: ``{key: Figure}`` with the keys of ``plots`` (the review's all, as
        ``review_<key>``).  With ``path`` (a directory) each is also written there under the
        demo's file name."""
        from rotormj.demo import demo_figures  # noqa: PLC0415
        from rotormj.plots import save  # noqa: PLC0415

        figs = demo_figures(self.result)
        return {k: save(fig, None if path is None else Path(path) / fname) for k, (fname, fig) in figs.items()}

    def _doc(self) -> dict:
        return self.result.to_dict()


def demo(case: CaseLike = None, *, out: PathLike = "logs/demo", quick: bool = False,
         progress: Callable[[str, int, int], None] | None = None,
         messages: Callable[..., None] | None = None) -> DemoResult:
    """The whole method on a case (default: the reference pump on its pedestal support)
    (``rotormj demo``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    out : path, default "logs/demo"
        Output directory (PNGs, ``summary.json``, ``report.md``); the MJCF goes to ``mjcf/``.
    quick : bool, default False
        Coarser model and faster ramp (under a minute).
    progress : callable(stage_name, done, total), optional
        Called as stages advance.
    messages : callable(text), optional
        Called with each stage's one-line message (rich markup); the library never prints.

    Returns
    -------
    DemoResult
        ``to_dict()`` is ``rotormj demo --json`` (``timings_s`` are wall-clock times).
    """
    from rotormj.demo import run_demo  # noqa: PLC0415

    check_outputs(dirs=[("--out", out)], inputs=case_inputs(case))
    console = SimpleNamespace(print=messages) if messages is not None else None
    c = as_case(case)
    return DemoResult(run_demo(c, Path(out), quick=bool(quick), console=console, stage_progress=progress))
