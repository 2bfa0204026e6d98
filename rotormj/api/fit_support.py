"""``rotormj fit-support`` as a function: equivalent spring-mass chains of the support."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import CaseLike, CommandResult, PathLike, as_case, check_choice, check_optional_int, read_user_support
from rotormj.case.schema import Case
from rotormj.errors import RotormjError
from rotormj.frf.core import FRF

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from rotormj.api.fit_network import NetworkFitResult
    from rotormj.supports.fitting import SupportFit


@dataclass(frozen=True)
class SupportFitResult(CommandResult):
    """Chains per bearing and direction (eqs. 12, 25-28; ``rotormj fit-support``).

    Attributes
    ----------
    case : str
        Case name.
    fit : rotormj.supports.fitting.SupportFit
        ``fit.chains[label]`` (``"ib.y"``) has ``mass_kg``, ``stiffness_n_per_m``,
        ``damping_n_s_per_m`` (arrays, ground side last); ``fit.data[label]`` the
        (freq_hz, support FRF, chain FRF) compared.
    base_case : Case
        The case the chains were fitted for.
    plot_path, case_file : str or None
        Files written by the call (``plot=``, ``write_case=``), if any.
    """

    case: str
    fit: SupportFit
    base_case: Case
    plot_path: str | None = None
    case_file: str | None = None
    data: Any = None   # rotormj.frf.assemble.SupportData of measured files, if any
    entries_plot_path: str | None = None

    @property
    def chains(self) -> dict:
        """Label (``"ib.y"``) -> chain (``mass_kg``, ``stiffness_n_per_m``, ``damping_n_s_per_m``)."""
        return dict(self.fit.chains)

    @property
    def fit_error_db(self) -> dict:
        """Label -> ``{"max": dB, "rms": dB, ...}`` of the chain FRF against the support's."""
        return dict(self.fit.fit_error_db)

    @property
    def dropped_modes(self) -> list:
        """Modes no chain can represent (dropped with ``drop_unrealizable``): dof, frequency_hz, reason."""
        return list(self.fit.dropped_modes)

    def case_with_chains(self) -> Case:
        """The case with ``[support] source = "chains"`` holding the fitted chains."""
        from rotormj.case.schema import ChainSpec, SupportSpec  # noqa: PLC0415
        from rotormj.case.writer import case_text  # noqa: PLC0415

        specs = tuple(ChainSpec(lab, ch.mass_kg, ch.stiffness_n_per_m, ch.damping_n_s_per_m)
                      for lab, ch in self.fit.chains.items())
        missing = [p for p in (f"{b.name}.{d}" for b in self.base_case.bearings for d in ("y", "z"))
                   if p not in self.fit.chains]
        if missing:
            raise RotormjError(f"write_case: no chain for the case's {', '.join(missing)} (fitted: "
                               f"{', '.join(self.fit.chains)}); a bearing direction without a chain would float")
        c = replace(self.base_case, support=SupportSpec("chains", chains=specs))
        # over the user's own text: their comments and number spellings stay (rotormj.case.writer.case_text)
        return c.replace(source_text=case_text(c, self.base_case))

    def write_case(self, path: PathLike) -> Path:
        """Write :meth:`case_with_chains` as TOML (the CLI's ``--write-case``)."""
        from rotormj.case.writer import write_case  # noqa: PLC0415

        return write_case(self.case_with_chains(), path, base=self.base_case)

    def plot(self, path: PathLike | None = None) -> "Figure":
        """Every support FRF entry beside the combined FRF and the chain, modes not carried marked
        (the paper's Figure 3, whole; the CLI's ``--plot``): a matplotlib Figure with one axes per
        bearing direction, also written as a PNG at ``path`` if given."""
        from rotormj.plots import save, support_fit_figure  # noqa: PLC0415

        return save(support_fit_figure(self.fit, f"{self.case}: support FRFs and equivalent chains (eq. 12)"), path)

    def plot_entries(self, path: PathLike | None = None) -> "Figure":
        """One axes per support FRF entry, the data against its modal fit (the CLI's
        ``--plot-entries``): a matplotlib Figure, also written as a PNG at ``path`` if given.

        Raises RotormjError for a support with a structural model (its chains come from its
        exact modes: no entry was fitted)."""
        from rotormj.plots import entry_fits_figure, save  # noqa: PLC0415

        return save(entry_fits_figure(self.fit, f"{self.case}: support FRF entries against their modal fit"), path)

    def _doc(self) -> dict:
        fit = self.fit
        doc = {"case": self.case,
               "chains": {lab: {"mass_kg": ch.mass_kg.tolist(), "stiffness_n_per_m": ch.stiffness_n_per_m.tolist(),
                                "damping_n_s_per_m": ch.damping_n_s_per_m.tolist()} for lab, ch in fit.chains.items()},
               "fit_error_db": fit.fit_error_db, "dropped_modes": fit.dropped_modes,
               "modes": fit.modes, "entry_fit_error_db": fit.entry_error_db}
        if self.entries_plot_path is not None:
            doc["entries_plot"] = self.entries_plot_path
        if self.data is not None:
            doc["data"] = self.data.summary()
        if self.plot_path is not None:
            doc["plot"] = self.plot_path
        if self.case_file is not None:
            doc["case_file"] = self.case_file
        return doc


def _frf_has_transfer(frf, c: Case, node_map, pairs) -> bool:
    """Whether FRF data hold the case's bearing DOFs with a nonzero transfer term between them
    (the network's default); data at other stations or driving points only: the chains."""
    import numpy as np  # noqa: PLC0415

    from rotormj.supports.sources import port_labels  # noqa: PLC0415

    if isinstance(frf, FRF):
        data = frf
    else:
        data = read_user_support(c, frf, node_map, pairs).frf
    ports = port_labels(c)
    if any(p not in data.outputs or p not in data.inputs for p in ports):
        return False
    h = np.abs(data.select(ports, ports).h)
    return bool(np.any(h * (1 - np.eye(len(ports)))[None] > 0))


def fit_support(case: CaseLike = None, *, frf: PathLike | FRF | None = None, dof: int | None = None,
                combine: str | None = None, drop_unrealizable: bool | None = None, plot: PathLike | None = None,
                write_case: PathLike | None = None, node_map=None, pairs: str | None = None,
                notes=None, plot_entries: PathLike | None = None, progress=None,
                equivalent: str | None = None, force: bool = False) -> "SupportFitResult | NetworkFitResult":
    """Equivalent spring-mass chains of the support, per bearing and direction
    (eqs. 12, 25-28; ``rotormj fit-support``).

    Parameters
    ----------
    case : Case, path, TOML text, dict or None
        See :func:`rotormj.load_case`; None is the built-in reference pump.
    frf : path, list of paths or FRF, optional
        Support FRF file(s) (CSV, UFF58, npz; several are merged, e.g. one per driving point)
        or an :class:`~rotormj.frf.FRF`; default: the case's ``[support]``. One chain per
        y/z driving point the data hold (the case's bearings if the data name them), with or
        without a case; a single driving-point FRF gives a single chain. A 0 Hz line is dropped.
    node_map : dict[int, str] or str, optional
        For files: node number -> station (``{11: "ib"}`` or ``"11=ib,12=ob"``); default the
        case's ``[support] nodes``.
    pairs : {"fill", "strict"}, optional
        For files: unmeasured pairs (:mod:`rotormj.frf.assemble`); default the case's, else "fill".
    notes : callable(str), optional
        Receives what was done to the files' pairs (filled, skipped, averaged).
    plot_entries : path, optional
        Also write one panel per FRF entry, data against its modal fit (shared poles of its
        direction, residues per entry), with the entry's fit error.
    progress : callable(done, total), optional
        Called before and after each chain fit (long FRFs are fitted on at most about
        2000 lines, every peak at full resolution: :func:`rotormj.frf.decimate.fit_lines`).
    dof : int, optional
        Chain size (default: one DOF per identified mode, plus one for the out-of-band residual).
    combine : {"coupled", "driving"}, optional
        Eq. 12: coupled = H_driving + H_transfer (m = 1), driving = H_driving (m = 0);
        default from the case (``coupled`` with ``frf``).
    drop_unrealizable : bool, optional
        Drop (and report) modes no chain can represent instead of failing; default from the
        case's ``[support] drop_unrealizable`` (False with ``frf``).
    plot : path, optional
        Also write the support vs chain FRFs (Figure 3) as a PNG there.
    write_case : path, optional
        Also write the case with ``[support] source = "chains"`` holding the fitted chains.

    equivalent : {"network", "chains"}, optional
        ``network``: the multi-port network (:func:`rotormj.api.fit_network.fit_network`,
        returns a ``NetworkFitResult``); ``chains``: the paper's chains.  Default: ``network``
        with ``frf`` data or where the case's support has transfer FRFs, ``chains`` for a
        ``chains`` support (as ``[support] equivalent``).

    force : bool, default False
        Overwrite existing output files (``--force``); an input file is never overwritten.
        Every output path is checked before any work (:mod:`rotormj.outputs`).
    Returns
    -------
    SupportFitResult or NetworkFitResult
        ``to_dict()`` is ``rotormj fit-support --json``.

    Raises
    ------
    FitError
        Data no chain can represent (names the mode and its frequency).
    RotormjError
        No ``[support]`` and no ``frf``, or a support that is already chains.
    """
    from rotormj.supports.fitting import fit_case_support, fit_support_chains, fit_support_data  # noqa: PLC0415

    files_in = [frf] if isinstance(frf, (str, Path)) else (list(frf) if frf is not None and not isinstance(frf, FRF) else [])
    check_outputs(force=force, files=[("--plot", plot), ("--plot-entries", plot_entries), ("--write-case", write_case)],
                  inputs=case_inputs(case) + files_in)
    if frf is None and (node_map or pairs):
        raise RotormjError("fit-support: --node-map and --pairs apply to --frf files (or set [support] nodes / pairs "
                           "in the case)")
    if equivalent is not None:
        check_choice("equivalent", equivalent, ("network", "chains"))
    else:
        c0 = as_case(case)
        if dof is not None or combine is not None:
            equivalent = "chains"   # chain options given: the chains are meant
        elif frf is not None:
            equivalent = "network" if _frf_has_transfer(frf, c0, node_map, pairs) else "chains"
        elif c0.support is not None and c0.support.source != "chains":
            from rotormj.supports.equivalent import equivalent_kind  # noqa: PLC0415

            equivalent = equivalent_kind(c0)
        else:
            equivalent = "chains"
    if equivalent == "network":
        if plot_entries is not None:
            raise RotormjError("fit-support: plot_entries (--plot-entries) shows the chains' modal fits; with the "
                               "network, plot (--plot) shows every support FRF entry against the network")
        if dof is not None or combine is not None:
            raise RotormjError("fit-support: dof and combine apply to the chains (equivalent = \"chains\")")
        from rotormj.api.fit_network import fit_network  # noqa: PLC0415

        return fit_network(case, frf=frf, drop_unrealizable=drop_unrealizable, plot=plot, write_case=write_case,
                           node_map=node_map, pairs=pairs, notes=notes, force=force)
    dof = check_optional_int("dof", dof, 1)
    if combine is not None:
        check_choice("combine", combine, ("coupled", "driving"))
    c = as_case(case)
    if write_case is not None and case is None and frf is not None:
        raise RotormjError("fit-support --frf FILE --write-case: give the CASE the chains belong to")
    sd = None
    if isinstance(frf, FRF):
        keep = frf.freq_hz > 0  # a 0 Hz line carries no modal information
        data = FRF(frf.freq_hz[keep], frf.h[keep], frf.outputs, frf.inputs)
        fit = fit_support_chains(data, [b.name for b in c.bearings], combine or "coupled", dof, bool(drop_unrealizable),
                                 progress=progress)
    elif frf is not None:
        sd = read_user_support(c, frf, node_map, pairs, notes)
        # the bearings are the case's; without a case, the file's own stations (not the pump's)
        fit = fit_support_data(sd, [b.name for b in c.bearings] if case is not None else None, combine or "coupled", dof,
                               bool(drop_unrealizable), progress=progress)
    else:
        if c.support is None:
            raise RotormjError("fit-support: the case has no [support]; give --frf FILE")
        if c.support.source == "chains":
            raise RotormjError('fit-support: the case\'s support is already chains (source = "chains")')
        # a stored fit has no plot data: fit afresh when a plot is asked for
        fit = fit_case_support(c, n_dof=dof, combine=combine, drop_unrealizable=drop_unrealizable,
                               use_cache=plot is None and plot_entries is None,  # stored fits have no plot data
                               progress=progress)
    if sd is None and c.support is not None and c.support.source == "frf":
        from rotormj.supports.sources import support_data  # noqa: PLC0415

        sd = support_data(c)
    res = SupportFitResult(c.name, fit, c, data=sd)
    if plot is not None:
        res.plot(plot)
        res = replace(res, plot_path=str(plot))
    if plot_entries is not None:
        res.plot_entries(plot_entries)
        res = replace(res, entries_plot_path=str(plot_entries))
    if write_case is not None:
        res.write_case(write_case)
        res = replace(res, case_file=str(write_case))
    return res
