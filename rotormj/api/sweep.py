"""``rotormj sweep`` as a function: a parameter study, one row per point."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

import numpy as np

from rotormj.api._common import check_outputs
from rotormj.api._common import CommandResult, PathLike, check_optional_int, slug
from rotormj.errors import RotormjError

if TYPE_CHECKING:
    from rotormj.sweep.run import SweepRun
    from rotormj.sweep.study import Study


@dataclass(frozen=True)
class SweepResult(CommandResult):
    """What a study run did (``rotormj sweep``): the table, its files, counts.

    Attributes
    ----------
    study : str
        Study name.
    run : rotormj.sweep.SweepRun
        ``out_dir``, ``table_path`` (CSV), ``parquet_path``, ``plots``, counts, ``rows``.
    """

    study: str
    run: SweepRun

    @property
    def rows(self) -> list[dict]:
        """One dict per point: point, key, status, error, the parameters, wall_s, the results."""
        return [dict(r) for r in self.run.rows]

    @property
    def table_path(self) -> Path:
        return self.run.table_path

    def columns(self) -> dict[str, np.ndarray]:
        """The table by column: numeric columns as float arrays (missing values NaN), others as object arrays."""
        names: dict[str, None] = {}
        for r in self.run.rows:
            names.update(dict.fromkeys(r))
        out = {}
        for n in names:
            vals = [r.get(n) for r in self.run.rows]
            if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in vals):
                out[n] = np.array([np.nan if v is None else float(v) for v in vals])
            else:
                out[n] = np.array(vals, dtype=object)
        return out

    def to_pandas(self):
        """The table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd  # noqa: PLC0415
        except ImportError:
            raise RotormjError("to_pandas needs pandas (pip install pandas); columns() gives numpy arrays") from None
        return pd.DataFrame(self.rows)

    def plot(self, path: PathLike | None = None) -> dict:
        """The sweep's figures (what ``rotormj sweep`` writes), redrawn by the same function from
        the table and the points' stored curves: ``{"envelope": Figure, "criticals": Figure,
        "critical_speed_map": Figure}`` (those the results allow; the map needs a varied bearing
        stiffness: one line per critical and per value of the other parameters).  With ``path``
        (a directory) each is also written there as ``<key>.png``."""
        import json  # noqa: PLC0415

        from rotormj.plots import save  # noqa: PLC0415
        from rotormj.sweep.results import sweep_figures  # noqa: PLC0415

        out = Path(self.run.out_dir)
        info = json.loads((out / "study.json").read_text()) if (out / "study.json").is_file() else {}
        curves = []
        for r in self.run.rows:   # the table keeps the first 16 hex digits of a point's key
            files = sorted((out / "points").glob(f"{r.get('key')}*.json")) if r.get("key") else []
            if r.get("status") == "ok" and files:
                curves.append(json.loads(files[0].read_text()).get("curves", {}))
        figs = sweep_figures(self.study, [dict(r) for r in self.run.rows], info.get("plot_parameters", []),
                             info.get("rated_speed_rpm"), curves)
        return {k: save(fig, None if path is None else Path(path) / fname) for k, (fname, fig) in figs.items()}

    def _doc(self) -> dict:
        r = self.run
        return {"study": self.study, "out_dir": str(r.out_dir), "table": str(r.table_path),
                "parquet": str(r.parquet_path) if r.parquet_path else None, "plots": [str(p) for p in r.plots],
                "total": r.total, "computed": r.computed, "skipped": r.skipped, "failed": r.failed,
                "interrupted": r.interrupted, "wall_s": r.wall_s, "batched_runups": r.batched_runups,
                "batches": r.batches, "pooled_runups": r.pooled_runups, "engine_notes": list(r.notes),
                "rows": [_finite(row) for row in r.rows]}


def _finite(row: dict) -> dict:
    # JSON has no NaN: a missing or non-finite number is null (the CSV writes it as nan / empty)
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()}


def sweep(study: PathLike | Study, *, workers: int | None = None, scheduler: str | None = None, out: PathLike | None = None,
          retry_failed: bool = False, batch: bool | None = None,
          progress: Callable[[int, int, float | None], None] | None = None,
          messages: Callable[[str], None] | None = None) -> SweepResult:
    """Run a parameter study (docs/sweeps.md): one row per point in ``OUT/results.csv``
    (``rotormj sweep``).

    Parameters
    ----------
    study : path, str or rotormj.sweep.Study
        A study file, study TOML text (a str with a newline), or a loaded study.
    workers : int, optional
        Local worker processes (default: the usable cores; 1 runs in this process).
    scheduler : str, optional
        ``tcp://HOST:8786``: run on this Dask distributed scheduler instead.
    out : path, optional
        Output directory (default ``logs/<study file stem>``, or ``logs/<study name>``).
        Points already computed there are kept (a study resumes).
    retry_failed : bool, default False
        Compute the points that failed last time again.
    batch : bool, optional
        Step the run-ups of points that share a model structure together (``mujoco.rollout``
        on ``workers`` threads, docs/sweeps.md "Batched run-ups"); default: when the study has
        run-ups and more than one worker.  False: one process per point.
    progress : callable(done, total, eta_s), optional
        Called after every point (eta None until known).
    messages : callable(str), optional
        Called with what the engine wants shown: how many run-ups were batched, which went to
        the process pool and why.

    Returns
    -------
    SweepResult
        ``to_dict()`` is ``rotormj sweep --json`` (``wall_s`` is a wall-clock time).

    Raises
    ------
    StudyError
        A malformed study (the message starts with the study-file key).
    KeyboardInterrupt
        With the :class:`~rotormj.sweep.SweepRun` of the points kept as its argument.
    """
    from rotormj.sweep import Study, load_study, loads_study, run_study  # noqa: PLC0415

    workers = check_optional_int("workers", workers, 1)
    if workers and scheduler:
        raise RotormjError("give --workers or --scheduler, not both")
    if isinstance(study, Study):
        st = study
    elif isinstance(study, str) and "\n" in study:
        st = loads_study(study)
    else:
        st = load_study(study)
    if out is None:
        stem = Path(st.source_path).stem if st.source_path and not st.source_path.startswith("<") else slug(st.name)
        out = Path("logs") / stem
    if batch and scheduler:
        raise RotormjError("--batch runs on this machine; it cannot be combined with --scheduler")
    check_outputs(dirs=[("--out", out)], inputs=[study] if isinstance(study, (str, Path)) and "\n" not in str(study) else [])
    r = run_study(st, Path(out), workers=workers, scheduler=scheduler, retry_failed=retry_failed, progress=progress,
                  batch=batch, messages=messages)
    return SweepResult(st.name, r)
