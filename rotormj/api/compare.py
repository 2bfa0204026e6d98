"""``rotormj compare`` as a function: full system, impedance coupling and improved model."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Callable, Mapping

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import CaseLike, CommandResult, PathLike, as_case, check_int, check_number
from rotormj.errors import RotormjError


@dataclass(frozen=True)
class CompareResult(CommandResult):
    """The paths compared at the first disk (``rotormj compare``).

    Attributes
    ----------
    case : str
        Case name.
    document : Mapping
        The comparison, JSON-ready: ``reference`` (``"full"`` or ``"coupled"``), ``frf`` (per
        DOF: each path's resonances ``peaks``, ``max_abs_error_db``, ``rms_error_db``,
        ``max_rel_error`` against the reference), ``unbalance``, ``support_fit``, ``plots``.
    """

    case: str
    document: Mapping
    figure_data: Mapping | None = field(default=None, repr=False, compare=False)   # compare_figures' inputs

    def __post_init__(self):
        object.__setattr__(self, "document", MappingProxyType(dict(self.document)))

    @property
    def reference(self) -> str:
        """The path the others are compared against: ``"full"`` or ``"coupled"``."""
        return self.document["reference"]

    def errors(self) -> list[dict]:
        """One row per DOF and path: dof, path, resonances_hz, max_abs_error_db, rms_error_db, max_rel_error."""
        rows = []
        for dof, d in self.document["frf"].items():
            for name, p in d["paths"].items():
                rows.append({"dof": dof, "path": name, "resonances_hz": [q["frequency_hz"] for q in p["peaks"]],
                             "max_abs_error_db": p["max_abs_error_db"], "rms_error_db": p["rms_error_db"],
                             "max_rel_error": p["max_rel_error"]})
        return rows

    @property
    def plots(self) -> dict:
        """Figure name -> PNG path (with ``plot_dir``)."""
        return dict(self.document.get("plots", {}))

    def plot(self, path: PathLike | None = None) -> dict:
        """The paper's Figures 3, 5, 6, 7 for this case (what ``plot_dir`` / ``--plot-dir`` writes,
        drawn by the same function): ``{"figure3_y": Figure, ..., "figure7": Figure}`` (FRFs:
        magnitude and phase axes, a line per path; Figure 5 only with a full system).  With
        ``path`` (a directory) each is also written there under the CLI's file name."""
        from pathlib import Path  # noqa: PLC0415

        from rotormj.coupling.compare import compare_figures  # noqa: PLC0415
        from rotormj.plots import save  # noqa: PLC0415

        if self.figure_data is None:
            raise RotormjError("compare: this result holds no curves to plot (made without rotormj.compare)")
        figs = compare_figures(**self.figure_data)
        return {k: save(fig, None if path is None else Path(path) / fname) for k, (fname, fig) in figs.items()}

    def _doc(self) -> dict:
        return dict(self.document)


def compare(case: CaseLike = None, *, plot_dir: PathLike | None = None, to_hz: float = 300.0, to_rpm: float | None = None,
            lines: int = 1200, progress: Callable[[int, int], None] | None = None) -> CompareResult:
    """Full system, impedance coupling and the improved model side by side (``rotormj compare``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; it needs a ``[support]``.
    plot_dir : path, optional
        Write the paper's Figures 3, 5, 6, 7 there.
    to_hz : float, default 300.0
        Highest FRF frequency, Hz.
    to_rpm : float, default 6000.0
        Highest unbalance-response speed, rpm.
    lines : int, default 1200
        Frequency lines (>= 10).
    progress : callable(done, total), optional
        Called after each stage.

    Returns
    -------
    CompareResult
        ``to_dict()`` is ``rotormj compare --json``.
    """
    from rotormj.coupling.compare import compare_paths  # noqa: PLC0415

    check_outputs(dirs=[("--plot-dir", plot_dir)], inputs=case_inputs(case))
    to_hz = check_number("to_hz", to_hz, minimum=0.0, open_min=True)
    if to_rpm is not None:
        to_rpm = check_number("to_rpm", to_rpm, minimum=0.0, open_min=True)
    lines = check_int("lines", lines, 10)
    c = as_case(case)
    if c.support is None:
        raise RotormjError("compare: the case has no [support]; nothing to compare")
    data: dict = {}
    res = compare_paths(c, to_hz=to_hz, to_rpm=to_rpm, lines=lines, plot_dir=plot_dir, progress=progress,
                        figure_data=data)
    return CompareResult(c.name, res, MappingProxyType(data))
