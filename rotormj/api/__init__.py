"""The scripting API: one function per CLI command, returning frozen results.

Each function takes the command's options as keyword arguments of the same name (dashes as
underscores; ``--out`` / ``--in`` of ``frf`` and ``couple`` are ``outputs`` / ``inputs``) and
returns a result whose ``to_dict()`` is exactly the command's ``--json`` document: the CLI
calls these functions, so scripts and the command line cannot drift apart.  Errors are the
:mod:`rotormj.errors` exceptions with the messages the CLI prints.
"""

from rotormj.api._common import CaseLike, CommandResult
from rotormj.api.campbell import CampbellResult, campbell
from rotormj.api.case import load_case, with_values
from rotormj.api.compare import CompareResult, compare
from rotormj.api.demo import DemoResult, demo
from rotormj.api.fit_support import SupportFitResult, fit_support
from rotormj.api.frf import FRFResult, couple, frf
from rotormj.api.mjcf import MJCFResult, mjcf
from rotormj.api.modal import ModalResult, modal
from rotormj.api.review import ReviewResult, review
from rotormj.api.run_up import RunUpResult, run_up, speed_profile
from rotormj.api.sweep import SweepResult, sweep
from rotormj.api.unbalance import UnbalanceResult, unbalance

__all__ = [
    "load_case", "with_values", "modal", "campbell", "frf", "unbalance", "fit_support", "couple", "compare", "mjcf",
    "run_up", "speed_profile", "review", "sweep", "demo",
    "ModalResult", "CampbellResult", "FRFResult", "UnbalanceResult", "SupportFitResult", "CompareResult",
    "MJCFResult", "RunUpResult", "ReviewResult", "SweepResult", "DemoResult", "CommandResult", "CaseLike",
]
