"""``rotormj frf`` and ``rotormj couple`` as functions: receptances between DOFs."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import (
    RPM, CaseLike, CommandResult, PathLike, as_case, check_int, check_labels, check_number, freq_grid, peaks,
    read_user_support,
)
from rotormj.errors import FRFError, RotormjError
from rotormj.frf.core import FRF

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class FRFResult(CommandResult):
    """Receptances between DOFs (``rotormj frf`` / ``rotormj couple``).

    Attributes
    ----------
    case, model : str
        Case name and the system (``"impedance coupling"`` for :func:`rotormj.couple`).
    speed_rpm : float or "synchronous"
        Spin speed, rpm, or ``"synchronous"`` (spin speed = excitation frequency).
    frf : rotormj.frf.FRF
        ``frf.h[nf, n_out, n_in]``, m/N (rad/N, m/(N m) for rotations), on ``frf.freq_hz``.
    title : str
        Plot title.
    csv_path, plot_path : str or None
        Files written by the call (``csv=``, ``plot=``), if any.
    """

    case: str
    model: str
    speed_rpm: float | str
    frf: FRF
    title: str = ""
    csv_path: str | None = None
    plot_path: str | None = None

    @property
    def freq_hz(self) -> np.ndarray:
        """Frequencies, Hz, shape (nf,)."""
        return self.frf.freq_hz

    @property
    def h_m_per_n(self) -> np.ndarray:
        """Complex receptance, shape (nf, n_out, n_in), m/N (rad/N for rotation DOFs)."""
        return self.frf.h

    @property
    def outputs(self) -> tuple:
        return self.frf.outputs

    @property
    def inputs(self) -> tuple:
        return self.frf.inputs

    def values(self, output: str, input: str) -> np.ndarray:
        """Complex receptance of one DOF pair, shape (nf,)."""
        return self.frf.values(output, input)

    def peaks(self, output: str, input: str) -> list[dict]:
        """Resonance peaks of |h| of one pair: ``[{"frequency_hz", "magnitude_m_per_n"}]``."""
        return peaks(self.frf.freq_hz, np.abs(self.values(output, input)), "frequency_hz", "magnitude_m_per_n")

    def plot(self, path: PathLike | None = None) -> "Figure":
        """Magnitude (dB re 1 m/N) and phase of every output/input pair (the CLI's ``--plot``): a
        matplotlib Figure (two axes, a line per pair), also written as a PNG at ``path`` if given."""
        from rotormj.plots import frf_figure, save  # noqa: PLC0415

        r = self.frf
        return save(frf_figure([(f"{o} / {n}", r.freq_hz, r.values(o, n)) for o in r.outputs for n in r.inputs],
                               self.title), path)

    def to_csv(self, path: PathLike) -> Path:
        """Write the FRF as CSV (the CLI's ``--csv``, readable by ``--support-frf``)."""
        from rotormj.frf.io import write_csv  # noqa: PLC0415

        write_csv(self.frf, path)
        return Path(path)

    def _doc(self) -> dict:
        f = self.frf
        pairs = []
        for i, o in enumerate(f.outputs):
            for j, n in enumerate(f.inputs):
                h = f.h[:, i, j]
                pairs.append({"output": o, "input": n, "real": h.real.tolist(), "imag": h.imag.tolist(),
                              "magnitude_m_per_n": np.abs(h).tolist(), "phase_deg": np.degrees(np.angle(h)).tolist(),
                              "peaks": peaks(f.freq_hz, np.abs(h), "frequency_hz", "magnitude_m_per_n")})
        doc = {"case": self.case, "model": self.model, "freq_hz": f.freq_hz.tolist(), "speed_rpm": self.speed_rpm,
               "pairs": pairs}
        if self.csv_path is not None:
            doc["csv"] = self.csv_path
        if self.plot_path is not None:
            doc["plot"] = self.plot_path
        return doc


def _finish(res: FRFResult, csv, plot) -> FRFResult:
    from dataclasses import replace  # noqa: PLC0415

    if csv is not None:
        res.to_csv(csv)
        res = replace(res, csv_path=str(csv))
    if plot is not None:
        res.plot(plot)
        res = replace(res, plot_path=str(plot))
    return res


def _labels(c, outputs, inputs):
    """The DOF labels, ``<first disk>.y`` where not given (not the reference pump's impeller)."""
    from rotormj.case.defaults import default_station  # noqa: PLC0415

    here = None if outputs is not None and inputs is not None else f"{default_station(c)}.y"
    return (_housing_alias(c, check_labels("outputs", outputs if outputs is not None else here)),
            _housing_alias(c, check_labels("inputs", inputs if inputs is not None else here)))


def _housing_alias(c, labels: tuple[str, ...]) -> tuple[str, ...]:
    """``<bearing>.support.<d>`` (the name older logs used) is ``<bearing>.housing.<d>``, the
    bearing's outer end: accepted on input so that scripts written for the logs' name work."""
    bearings = {b.name for b in c.bearings}
    out = []
    for lab in labels:
        parts = lab.split(".")
        if len(parts) == 3 and parts[1] == "support" and parts[0] in bearings:
            lab = f"{parts[0]}.housing.{parts[2]}"
        out.append(lab)
    return tuple(out)


def _grid(to_hz, lines, speed_rpm, synchronous):
    to_hz = check_number("to_hz", to_hz, minimum=0.0, open_min=True)
    lines = check_int("lines", lines, 2)
    speed = check_number("speed_rpm", speed_rpm)
    if not isinstance(synchronous, bool):
        raise RotormjError(f"synchronous: expected True or False, got {synchronous!r}")
    if synchronous and speed:
        raise RotormjError(f"--speed-rpm {speed:g} and --synchronous exclude each other: synchronous means the spin "
                           "speed follows the excitation frequency")
    return freq_grid(to_hz, lines), speed


def frf(case: CaseLike = None, *, outputs: str | Sequence[str] | None = None,
        inputs: str | Sequence[str] | None = None, to_hz: float = 300.0, lines: int = 1000,
        speed_rpm: float = 0.0, synchronous: bool = False, plot: PathLike | None = None, csv: PathLike | None = None,
        model: str = "auto", force: bool = False) -> FRFResult:
    """Receptance between DOFs of the assembled system (``rotormj frf``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    outputs, inputs : str or sequence of str, optional
        Default ``<first disk>.y`` (:func:`rotormj.case.defaults.default_station`).  DOF labels ``<station>.<y|z|ry|rz>`` or ``x=<m>.<dir>`` (the CLI's ``--out`` / ``--in``).
    to_hz : float, default 300.0
        Highest frequency, Hz.
    lines : int, default 1000
        Frequency lines, equally spaced from ``to_hz / lines`` to ``to_hz`` (no 0 Hz line).
    speed_rpm : float, default 0.0
        Rotor spin speed, rpm (gyroscopic coupling).
    synchronous : bool, default False
        Spin speed equal to the excitation frequency (ignores ``speed_rpm``).
    plot, csv : path, optional
        Also write a Bode plot PNG / the FRF as CSV there.
    model : {"auto", "rotor", "improved", "full"}, default "auto"
        See :func:`rotormj.modal`.

    force : bool, default False
        Overwrite existing output files (``--force``); an input file is never overwritten.
        Every output path is checked before any work (:mod:`rotormj.outputs`).
    Returns
    -------
    FRFResult
        ``to_dict()`` is ``rotormj frf --json``.

    Raises
    ------
    DOFError
        An unknown DOF label (the message lists the known ones).
    """
    from rotormj.analysis.frf import receptance  # noqa: PLC0415
    from rotormj.models import build_system  # noqa: PLC0415

    check_outputs(force=force, files=[("--plot", plot), ("--csv", csv)], inputs=case_inputs(case))
    freq, speed = _grid(to_hz, lines, speed_rpm, synchronous)
    c = as_case(case)
    outs, ins = _labels(c, outputs, inputs)
    sys_ = build_system(c, model, sparse=None)   # a large mesh is assembled sparse (rotormj.analysis.sparse)
    r = receptance(sys_, freq, list(outs), list(ins), speed_rad_s=speed * RPM, synchronous=synchronous)
    title = f"{c.name}: receptance at {'synchronous speed' if synchronous else f'{speed:g} rpm'}"
    return _finish(FRFResult(c.name, sys_.name, "synchronous" if synchronous else speed, r, title), csv, plot)


def couple(case: CaseLike = None, *, outputs: str | Sequence[str] | None = None,
           inputs: str | Sequence[str] | None = None, to_hz: float = 300.0, lines: int = 1000,
           speed_rpm: float = 0.0, synchronous: bool = False,
           support_frf: PathLike | Sequence[PathLike] | FRF | None = None,
           plot: PathLike | None = None, csv: PathLike | None = None, node_map=None, pairs: str | None = None,
           notes=None, force: bool = False) -> FRFResult:
    """Impedance coupling of the rotor with the support's FRFs (eq. 24; ``rotormj couple``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    outputs, inputs, to_hz, lines, speed_rpm, synchronous, plot, csv
        As for :func:`rotormj.frf`; ``<bearing>.housing.<y|z>`` is the support's motion.
    support_frf : path or FRF, optional
        Support receptance at ``<bearing>.<y|z>`` (a CSV, UFF58 or npz file, or an
        :class:`~rotormj.frf.FRF`) instead of the case's ``[support]``; interpolated onto the
        frequency lines, which must lie inside its band. Several files (a list) are merged
        (:func:`rotormj.frf.assemble.read_support_frf`).
    node_map : dict[int, str] or str, optional
        For files: node number -> station (``{11: "ib"}`` or ``"11=ib,12=ob"``); default the
        case's ``[support] nodes``.
    pairs : {"fill", "strict"}, optional
        For files: unmeasured pairs (default the case's ``[support] pairs``, else "fill").
    notes : callable(str), optional
        Receives what was done to the files' pairs (filled, skipped, averaged).

    force : bool, default False
        Overwrite existing output files (``--force``); an input file is never overwritten.
        Every output path is checked before any work (:mod:`rotormj.outputs`).
    Returns
    -------
    FRFResult
        ``to_dict()`` is ``rotormj couple --json``.
    """
    from rotormj.coupling.paths import coupled_receptance  # noqa: PLC0415

    files_in = [support_frf] if isinstance(support_frf, (str, Path)) else (
        list(support_frf) if support_frf is not None and not isinstance(support_frf, FRF) else [])
    check_outputs(force=force, files=[("--plot", plot), ("--csv", csv)], inputs=case_inputs(case) + files_in)
    if support_frf is None and (node_map or pairs):
        raise RotormjError("couple: --node-map and --pairs apply to --support-frf files (or set [support] nodes / "
                           "pairs in the case)")
    freq, speed = _grid(to_hz, lines, speed_rpm, synchronous)
    c = as_case(case)
    outs, ins = _labels(c, outputs, inputs)
    sup = None
    if support_frf is not None:
        from rotormj.supports.sources import port_labels  # noqa: PLC0415

        data = support_frf
        ports = port_labels(c)
        if not isinstance(data, FRF):
            files = [data] if isinstance(data, (str, Path)) else list(data)
            sd = read_user_support(c, files, node_map, pairs, notes)
            data = sd.require(ports, "couple: support_frf")
            # the lines start inside the data (a file from 0.5 Hz), as for the case's own files
            freq = freq_grid(float(freq[-1]), freq.size, float(data.freq_hz[0]))
            try:
                sup = data.select(ports, ports).interpolate(freq)
            except FRFError as e:
                msg = str(e).removeprefix("interpolate: ")
                if not any(str(x) in msg for x in files):
                    msg = f"{', '.join(str(x) for x in files)}: {msg}"
                raise FRFError(msg) from None
        else:
            freq = freq_grid(float(freq[-1]), freq.size, float(data.freq_hz[0]))
            sup = data.select(ports, ports).interpolate(freq)
    else:
        from rotormj.supports.sources import support_low_hz  # noqa: PLC0415

        freq = freq_grid(float(freq[-1]), freq.size, support_low_hz(c))
    r = coupled_receptance(c, freq, list(outs), list(ins), speed_rad_s=speed * RPM, synchronous=synchronous, support=sup)
    return _finish(FRFResult(c.name, "impedance coupling", "synchronous" if synchronous else speed, r,
                             f"{c.name}: coupled receptance"), csv, plot)
