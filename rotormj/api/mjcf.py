"""``rotormj mjcf`` as a function: the MuJoCo model of a case as an MJCF file."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rotormj.api._common import CaseLike, CommandResult, PathLike, as_case, check_optional_int, slug


@dataclass(frozen=True)
class MJCFResult(CommandResult):
    """The MJCF written (``rotormj mjcf``); the counts are of the compiled model.

    Attributes
    ----------
    case : str
    path : str
        The MJCF file.
    nbody, njnt, nq, ntendon, segments : int
        Bodies, joints, generalised coordinates, tendons (one per bearing direction), shaft
        segments of the compiled model.
    """

    case: str
    path: str
    nbody: int
    njnt: int
    nq: int
    ntendon: int
    segments: int

    def model(self):
        """The compiled ``mujoco.MjModel`` (read from the file again)."""
        import mujoco  # noqa: PLC0415

        return mujoco.MjModel.from_xml_path(self.path)

    def _doc(self) -> dict:
        return {"case": self.case, "mjcf": self.path, "nbody": self.nbody, "njnt": self.njnt, "nq": self.nq,
                "ntendon": self.ntendon, "segments": self.segments}


def mjcf(case: CaseLike = None, *, segments: int | None = None, output: PathLike | None = None,
         gravity: bool | None = None) -> MJCFResult:
    """Write the MuJoCo model (flexible-joint shaft on the support chains) as MJCF (``rotormj mjcf``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    segments : int, optional
        Shaft segments (>= 2; default ``[simulation] segments``, else automatic).
    output : path, optional
        The MJCF file (default ``mjcf/<case name>.xml`` under the current directory).
    gravity : bool, optional
        Override ``[simulation] gravity``.

    Returns
    -------
    MJCFResult
        ``to_dict()`` is ``rotormj mjcf --json``.
    """
    import mujoco  # noqa: PLC0415

    from rotormj.mjcf.generator import write_mjcf  # noqa: PLC0415

    segments = check_optional_int("segments", segments, 2)
    c = as_case(case)
    path = Path(output) if output is not None else Path("mjcf") / (slug(c.name) + ".xml")
    write_mjcf(c, path, segments=segments, gravity=gravity)
    m = mujoco.MjModel.from_xml_path(str(path))
    return MJCFResult(c.name, str(path), m.nbody, m.njnt, m.nq, m.ntendon,
                      sum(1 for i in range(m.nbody) if m.body(i).name.startswith("seg")))
