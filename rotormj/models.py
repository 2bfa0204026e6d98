"""Which assembled system a command analyses.

A case without a ``[support]`` is the rotor on rigid ground.  A case with one is analysed
through the improved rotor model (rotor plus equivalent chains), the paper's method; the
full system and impedance coupling are the checks (``rotormj compare``).
"""

from __future__ import annotations

from rotormj.case.schema import Case
from rotormj.errors import RotormjError
from rotormj.rotor.assembly import rotor_system
from rotormj.system import LinearSystem

MODELS = ("auto", "rotor", "improved", "full")


def build_system(case: Case, model: str = "auto", **kw) -> LinearSystem:
    """The LinearSystem for ``model``: ``rotor`` (grounded bearings), ``improved``, ``full``, or ``auto``."""
    if model not in MODELS:
        raise RotormjError(f"--model: expected one of {', '.join(MODELS)}, got {model!r}")
    if model == "rotor" or (model == "auto" and case.support is None):
        return rotor_system(case, **kw)
    if case.support is None:
        raise RotormjError(f"--model {model}: the case has no [support]")
    from rotormj.coupling import improved  # noqa: PLC0415  (later stage of the data flow)

    if model in ("auto", "improved"):
        return improved.improved_system(case, **kw)
    return improved.full_system(case, **kw)
