"""``rotormj modal`` as a function: damped natural frequencies, damping and whirl."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from rotormj.api._common import RPM, CaseLike, CommandResult, as_case, check_int, check_number
from rotormj.arrays import readonly


@dataclass(frozen=True)
class ModalResult(CommandResult):
    """Modes at each spin speed (``rotormj modal``).

    Attributes
    ----------
    case : str
        Case name.
    model : str
        The assembled system analysed (``"rotor"``, ``"improved"``, ``"full"``).
    speeds_rpm : ndarray, shape (ns,)
        Spin speeds, rpm.
    per_speed : tuple of rotormj.analysis.modal.ModalResult
        The modes of each speed, with eigenvalues and mode shapes.
    dof_labels : tuple of str
        Labels of the mode-shape rows (``"impeller.y"``, ...).
    """

    case: str
    model: str
    speeds_rpm: np.ndarray
    per_speed: tuple
    dof_labels: tuple

    def __post_init__(self):
        object.__setattr__(self, "speeds_rpm", readonly(self.speeds_rpm, float))
        object.__setattr__(self, "per_speed", tuple(self.per_speed))
        object.__setattr__(self, "dof_labels", tuple(self.dof_labels))

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped natural frequencies, Hz, shape (ns, n_modes), ascending per speed."""
        return readonly(np.array([r.frequency_hz for r in self.per_speed], float))

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratios, shape (ns, n_modes)."""
        return readonly(np.array([r.damping_ratio for r in self.per_speed], float))

    @property
    def log_dec(self) -> np.ndarray:
        """Logarithmic decrements, shape (ns, n_modes)."""
        return readonly(np.array([r.log_dec for r in self.per_speed], float))

    @property
    def whirl(self) -> tuple:
        """``"forward"``, ``"backward"`` or ``"planar"`` per speed and mode."""
        return tuple(tuple(r.whirl) for r in self.per_speed)

    def _doc(self) -> dict:
        return {"case": self.case, "model": self.model, "speeds_rpm": self.speeds_rpm.tolist(),
                "modes": [r.as_dicts() for r in self.per_speed]}


def modal(case: CaseLike = None, *, speed_rpm: float | Sequence[float] = 0.0, modes: int = 8,
          model: str = "auto") -> ModalResult:
    """Damped natural frequencies, damping and whirl at spin speeds (``rotormj modal``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    speed_rpm : float or sequence of float, default 0.0
        Spin speed(s), rpm.
    modes : int, default 8
        Modes per speed, lowest first.
    model : {"auto", "rotor", "improved", "full"}, default "auto"
        rotor: grounded bearings; improved: rotor + support chains; full: rotor + support FE
        model; auto: improved if the case has a ``[support]``, else rotor.

    Returns
    -------
    ModalResult
        ``to_dict()`` is ``rotormj modal --json``.
    """
    from rotormj.analysis.modal import modal_analysis  # noqa: PLC0415
    from rotormj.models import build_system  # noqa: PLC0415

    given = [speed_rpm] if isinstance(speed_rpm, (int, float, np.integer, np.floating)) else list(speed_rpm)
    speeds = [check_number("speed_rpm", s) for s in given] or [0.0]
    modes = check_int("modes", modes, 1)
    c = as_case(case)
    sys_ = build_system(c, model, sparse=None)   # a large mesh is assembled sparse (rotormj.analysis.sparse)
    results = [modal_analysis(sys_, s * RPM, n_modes=modes) for s in speeds]
    return ModalResult(c.name, sys_.name, np.array(speeds), tuple(results), tuple(sys_.labels))
