"""``rotormj fit-support --equivalent network`` as a function: the support's multi-port network."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from rotormj.api._common import case_inputs, check_outputs
from rotormj.api._common import CaseLike, CommandResult, PathLike, as_case, read_user_support
from rotormj.case.schema import Case
from rotormj.errors import RotormjError
from rotormj.frf.core import FRF

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class NetworkFitResult(CommandResult):
    """The support's passive network (:mod:`rotormj.supports.network`) with its errors.

    Attributes
    ----------
    case : str
    fit : rotormj.supports.network.NetworkFit
        ``fit.network`` (masses, K, C, DOFs), ``fit.fit_error_db`` per FRF entry
        ``"<out>/<in>"``, ``fit.dropped_modes``, ``fit.modes``.
    base_case : Case
    plot_path, case_file : str or None
    """

    case: str
    fit: object
    base_case: Case
    plot_path: str | None = None
    case_file: str | None = None

    @property
    def network(self):
        return self.fit.network

    @property
    def fit_error_db(self) -> dict:
        return dict(self.fit.fit_error_db)

    @property
    def dropped_modes(self) -> list:
        return list(self.fit.dropped_modes)

    def case_with_network(self) -> Case:
        """The case with ``[support] source = "network"`` holding the network (reads back)."""
        from rotormj.case.schema import SupportSpec  # noqa: PLC0415
        from rotormj.case.writer import case_text  # noqa: PLC0415

        net = self.fit.network
        spec = {"dofs": net.dofs, "ports": net.ports, "mass_kg": tuple(net.mass_kg.tolist()),
                "stiffness_n_per_m": tuple(map(tuple, net.stiffness_n_per_m.tolist())),
                "damping_n_s_per_m": tuple(map(tuple, net.damping_n_s_per_m.tolist()))}
        missing = [f"{b.name}.{d}" for b in self.base_case.bearings for d in ("y", "z") if f"{b.name}.{d}" not in net.ports]
        if missing:
            raise RotormjError(f"write_case: the network has no housing point for {', '.join(missing)}")
        c = replace(self.base_case, support=SupportSpec("network", network=spec, equivalent="network"))
        # over the user's own text: their comments and number spellings stay (rotormj.case.writer.case_text)
        return c.replace(source_text=case_text(c, self.base_case))

    def write_case(self, path: PathLike) -> Path:
        from rotormj.case.writer import write_case  # noqa: PLC0415

        return write_case(self.case_with_network(), path, base=self.base_case)

    def plot(self, path: PathLike | None = None) -> "Figure":
        """Every support FRF entry (upper triangle) against the network's, one axes each with the
        entry's fit error (the CLI's ``--plot``): a matplotlib Figure, also written as a PNG at
        ``path`` if given."""
        from rotormj.plots import network_fit_figure, save  # noqa: PLC0415

        return save(network_fit_figure(self.fit, f"{self.case}: support FRF entries against the network"), path)

    def _doc(self) -> dict:
        from rotormj.supports.network import network_elements  # noqa: PLC0415

        net = self.fit.network
        doc = {"case": self.case, "equivalent": "network",
               "network": {"dofs": list(net.dofs), "ports": list(net.ports), "mass_kg": net.mass_kg.tolist(),
                           "stiffness_n_per_m": net.stiffness_n_per_m.tolist(),
                           "damping_n_s_per_m": net.damping_n_s_per_m.tolist(),
                           "elements": network_elements(net), "modes": list(net.meta.get("modes", []))},
               "fit_error_db": self.fit.fit_error_db, "dropped_modes": self.fit.dropped_modes}
        if self.plot_path is not None:
            doc["plot"] = self.plot_path
        if self.case_file is not None:
            doc["case_file"] = self.case_file
        return doc


def fit_network(case: CaseLike = None, *, frf: PathLike | FRF | None = None, drop_unrealizable: bool | None = None,
                plot: PathLike | None = None, write_case: PathLike | None = None, node_map=None,
                pairs: str | None = None, notes=None, force: bool = False) -> NetworkFitResult:
    """The support's multi-port network (``rotormj fit-support --equivalent network``).

    From the case's ``[support]`` (exact from the modes of a structural or modal support, one
    shared modal fit for FRF data) or from ``frf`` (file(s) or an FRF holding the case's
    bearing DOFs).  ``drop_unrealizable``: drop and name the modes whose residue matrix is not
    positive semi-definite beyond the noise, instead of failing (default: the case's).
    """
    from rotormj.supports.network import fit_support_network  # noqa: PLC0415
    from rotormj.supports.sources import port_labels  # noqa: PLC0415

    files_in = [frf] if isinstance(frf, (str, Path)) else (list(frf) if frf is not None and not isinstance(frf, FRF) else [])
    check_outputs(force=force, files=[("--plot", plot), ("--write-case", write_case)], inputs=case_inputs(case) + files_in)
    c = as_case(case)
    ports = port_labels(c)
    if frf is not None:
        if isinstance(frf, FRF):
            data = frf
        else:
            sd = read_user_support(c, frf, node_map, pairs, notes)
            data = sd.frf
        missing = [p for p in ports if p not in data.outputs or p not in data.inputs]
        if missing:
            raise RotormjError(f"fit-support --equivalent network: the FRF data have no {', '.join(missing)} "
                               f"(the case's bearing DOFs; data: {', '.join(data.outputs)})")
        drop = bool(drop_unrealizable) if drop_unrealizable is not None else (
            bool(c.support.drop_unrealizable) if c.support is not None else False)
        fit = fit_support_network(data.select(ports, ports), ports, drop_unrealizable=drop)
    else:
        if c.support is None:
            raise RotormjError("fit-support: the case has no [support]; give --frf FILE")
        if c.support.source == "chains":
            raise RotormjError('fit-support --equivalent network: a "chains" support has no transfer FRFs '
                               "(use --equivalent chains)")
        from rotormj.supports.equivalent import fit_case_network  # noqa: PLC0415

        fit = fit_case_network(c, drop_unrealizable=drop_unrealizable)
    res = NetworkFitResult(c.name, fit, c)
    if plot is not None:
        res.plot(plot)
        res = replace(res, plot_path=str(plot))
    if write_case is not None:
        res.write_case(write_case)
        res = replace(res, case_file=str(write_case))
    return res
