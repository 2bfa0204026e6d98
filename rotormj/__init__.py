"""rotormj: rotor vibration analysis on flexible support structures.

The scripting API (one function per CLI command; results whose ``to_dict()`` is the
command's ``--json`` document)::

    import rotormj
    case = rotormj.load_case("pump.toml")             # or None: the built-in reference pump
    stiff = rotormj.with_values(case, {"bearing[ib].k_yy_n_per_m": 2e8})
    c = rotormj.campbell(stiff, to_rpm=6000)
    c.critical_speeds_rpm                             # ndarray, rpm

Errors are :mod:`rotormj.errors` exceptions (subclasses of ``RotormjError``).
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

# public name -> module that defines it (imported on first use: ``rotormj --version`` and the
# CLI's start stay fast, and numpy/scipy/mujoco load only when a script needs them)
_API = {
    "load_case": "rotormj.api.case", "with_values": "rotormj.api.case",
    "modal": "rotormj.api.modal", "ModalResult": "rotormj.api.modal",
    "campbell": "rotormj.api.campbell", "CampbellResult": "rotormj.api.campbell",
    "frf": "rotormj.api.frf", "couple": "rotormj.api.frf", "FRFResult": "rotormj.api.frf",
    "unbalance": "rotormj.api.unbalance", "UnbalanceResult": "rotormj.api.unbalance",
    "fit_support": "rotormj.api.fit_support", "SupportFitResult": "rotormj.api.fit_support",
    "compare": "rotormj.api.compare", "CompareResult": "rotormj.api.compare",
    "mjcf": "rotormj.api.mjcf", "MJCFResult": "rotormj.api.mjcf",
    "run_up": "rotormj.api.run_up", "speed_profile": "rotormj.api.run_up", "RunUpResult": "rotormj.api.run_up",
    "review": "rotormj.api.review", "ReviewResult": "rotormj.api.review",
    "sweep": "rotormj.api.sweep", "SweepResult": "rotormj.api.sweep",
    "demo": "rotormj.api.demo", "DemoResult": "rotormj.api.demo",
    "CommandResult": "rotormj.api._common",
    "Case": "rotormj.case.schema",
    "FRF": "rotormj.frf.core", "read_frf": "rotormj.frf.io",
    "SpeedProfile": "rotormj.sim.profile",
    "read_log": "rotormj.record.reader", "LogData": "rotormj.record.reader",
    "load_study": "rotormj.sweep.study", "Study": "rotormj.sweep.study",
    "RotormjError": "rotormj.errors", "CaseError": "rotormj.errors", "FRFError": "rotormj.errors",
    "DOFError": "rotormj.errors", "FitError": "rotormj.errors", "SimulationError": "rotormj.errors",
}
__all__ = ["__version__", *_API]

# Five commands share their names with subpackages (rotormj.frf, .mjcf, .review, .sweep, .demo).
# Importing a subpackage binds it as an attribute of this package, which would hide the
# function; so on this package ``rotormj.frf`` stays the function.  The subpackages are
# still imported as usual (``from rotormj.frf.io import read_frf``, ``import rotormj.review``
# for sys.modules): only the attribute ``rotormj.<name>`` is the API function.
_SHADOWED = {"frf", "mjcf", "review", "sweep", "demo"}


class _Package(types.ModuleType):
    def __setattr__(self, name: str, value: Any) -> None:
        if name in _SHADOWED and isinstance(value, types.ModuleType) and value.__name__ == f"{__name__}.{name}":
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str) -> Any:
    mod = _API.get(name)
    if mod is None:
        raise AttributeError(f"module 'rotormj' has no attribute {name!r}")
    value = getattr(importlib.import_module(mod), name)
    types.ModuleType.__setattr__(sys.modules[__name__], name, value)
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))


if TYPE_CHECKING:  # static checkers (py.typed) see the real names
    from rotormj.api._common import CommandResult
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
    from rotormj.case.schema import Case
    from rotormj.errors import CaseError, DOFError, FitError, FRFError, RotormjError, SimulationError
    from rotormj.frf.core import FRF
    from rotormj.frf.io import read_frf
    from rotormj.record.reader import LogData, read_log
    from rotormj.sim.profile import SpeedProfile
    from rotormj.sweep.study import Study, load_study
