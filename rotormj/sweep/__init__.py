"""rotormj.sweep: parameter studies over a case (``rotormj sweep STUDY.toml``).

:func:`load_study` / :func:`loads_study` read a study file, :func:`run_study` runs its points
on a local process pool or a Dask cluster and writes the table and plots (docs/sweeps.md).
"""

from .run import SweepRun, api684_amplitude_limit_um, api684_required_margin_pct, default_workers, evaluate_point, run_study
from .results import read_table
from .study import Parameter, Point, RunOptions, Study, StudyError, load_study, loads_study, parse_path

__all__ = ["load_study", "loads_study", "run_study", "SweepRun", "Study", "Parameter", "Point", "RunOptions", "StudyError",
           "parse_path", "read_table", "evaluate_point", "default_workers", "api684_required_margin_pct",
           "api684_amplitude_limit_um"]
