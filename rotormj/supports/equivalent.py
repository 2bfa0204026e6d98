"""The support's equivalent in the improved model and in MuJoCo: network or chains.

``[support] equivalent = "network"`` (:mod:`rotormj.supports.network`: every support mode at
every bearing, driving and transfer) or ``"chains"`` (the paper's eq. 12 chains,
:mod:`rotormj.supports.fitting`).  Default: ``"network"`` for every source with transfer FRFs
(``pedestal``, ``modal``, ``frf``, ``network``), ``"chains"`` for ``source = "chains"``.
"""

from __future__ import annotations

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import CaseError
from rotormj.supports.network import (NetworkFit, SupportNetwork, fit_support_network, network_fit_errors,
                                      network_from_modal, network_from_structure, network_receptance)

EQUIVALENTS = ("network", "chains")
# lines of the support's own FRF the network is checked against (0-300 Hz, as the chains)
_CHECK_LINES = 1500


def equivalent_kind(case: Case, override: str | None = None) -> str:
    """``"network"`` or ``"chains"``: ``override``, else ``[support] equivalent``, else the default."""
    if case.support is None:
        raise CaseError("support", "the case has no [support]")
    kind = override or case.support.equivalent
    if kind is None:
        kind = "chains" if case.support.source == "chains" or not _has_transfer(case) else "network"
    if kind not in EQUIVALENTS:
        raise CaseError("support.equivalent", f"expected 'network' or 'chains', got {kind!r}")
    if kind == "network" and case.support.source == "chains":
        raise CaseError("support.equivalent", 'a "chains" support has no transfer FRFs: its equivalent is its chains')
    return kind


def _has_transfer(case: Case) -> bool:
    """Whether the support's FRF has transfer terms between bearings (files: measured ones)."""
    if case.support.source != "frf":
        return True
    from rotormj.supports.sources import support_data

    sd = support_data(case)
    labels = list(sd.frf.outputs)
    ports = [p for p in _ports(case) if p in labels]
    idx = [labels.index(p) for p in ports]
    m = np.asarray(sd.measured)[np.ix_(idx, idx)]
    return bool(np.any(m & ~np.eye(len(idx), dtype=bool)))


def _ports(case: Case) -> list[str]:
    from rotormj.supports.sources import port_labels

    return port_labels(case)


def case_network_from_spec(case: Case) -> SupportNetwork:
    """The network written in the case (``source = "network"``)."""
    n = case.support.network
    m = np.asarray(n["mass_kg"], float)
    K = np.asarray(n["stiffness_n_per_m"], float)
    C = np.asarray(n["damping_n_s_per_m"], float)
    from rotormj.supports.network import NetworkError

    try:
        return SupportNetwork(m, K, C, n["dofs"], n["ports"], meta={"source": "[support.network]"})
    except NetworkError as e:
        raise CaseError("support.network", str(e)) from None


def fit_case_network(case: Case, drop_unrealizable: bool | None = None, *, use_cache: bool = False) -> NetworkFit:
    """The network of the case's support with its errors per FRF entry (0-300 Hz).

    ``pedestal``: exact from the structural model's modes; ``modal``: from ``[support.modal]``;
    ``frf``: one modal fit shared by all ports of the file's FRF matrix; ``network``: as given.

    Every network of a ``pedestal``, ``modal`` or ``frf`` support is stored
    (:mod:`rotormj.supports.cache`, keyed by the support files' content, the ``[support]``
    settings, ``drop_unrealizable`` and the fitting code); with ``use_cache=True`` a stored one
    is returned instead of fitting, without its plot data (``NetworkFit.data`` empty, no
    ``"fit"`` in ``network.meta``). :func:`support_equivalent` (every model build) uses it.
    """
    spec = case.support
    if spec is None:
        raise CaseError("support", "the case has no [support]")
    if drop_unrealizable is None:
        drop_unrealizable = spec.drop_unrealizable
    if spec.source in ("chains", "network"):
        return _fit_case_network(case, bool(drop_unrealizable))
    from rotormj.supports import cache

    opts = {"equivalent": "network", "drop_unrealizable": bool(drop_unrealizable)}
    if use_cache:
        hit = cache.load_network(case, **opts)
        if hit is not None:
            return hit
    fit = _fit_case_network(case, bool(drop_unrealizable))
    cache.store_network(case, fit, **opts)
    return fit


def _fit_case_network(case: Case, drop_unrealizable: bool) -> NetworkFit:
    spec = case.support
    ports = _ports(case)
    src = spec.source
    if src == "chains":
        raise CaseError("support.equivalent", 'a "chains" support has no transfer FRFs: its equivalent is its chains')
    if src == "frf":
        from rotormj.supports.sources import support_data, support_frf

        f = np.asarray(support_data(case).frf.freq_hz)
        f = f[f > 0]
        frf = support_frf(case, f)
        from rotormj.errors import FitError

        try:
            return fit_support_network(frf, ports, drop_unrealizable=drop_unrealizable)
        except FitError as e:
            raise FitError(f"support.file {spec.frf_file}: {e}") from None
    if src == "pedestal":
        from rotormj.supports.sources import support_structure

        net = network_from_structure(support_structure(case), ports)
    elif src == "modal":
        net = network_from_modal(spec.modal, ports)
    elif src == "network":
        net = case_network_from_spec(case)
    else:  # pragma: no cover
        raise CaseError("support.source", f"{src!r} not handled")
    from rotormj.supports.sources import support_frf

    f = np.linspace(300.0 / _CHECK_LINES, 300.0, _CHECK_LINES)
    h = support_frf(case, f).h
    hn = network_receptance(net, f, ports, ports).h
    modes = [m for m in net.meta.get("modes", []) if m.get("kind") == "mode"]
    zt = float(np.median([m["damping_ratio"] for m in modes])) if modes else 0.02
    return NetworkFit(net, network_fit_errors(f, h, hn, ports, 300.0, zt), list(net.meta.get("dropped_modes", [])),
                      modes, {"freq_hz": f, "h_data": h, "h_network": hn})


def support_equivalent(case: Case, kind: str | None = None):
    """The case's support equivalent: a :class:`SupportNetwork` or a dict of chains (label -> Chain)."""
    if equivalent_kind(case, kind) == "network":
        cache = case.__dict__.get("_network_cache")
        if cache is None:
            cache = fit_case_network(case, use_cache=True).network
            # a Case is immutable: the fitted network is a pure function of it
            object.__setattr__(case, "_network_cache", cache)
        return cache
    from rotormj.supports.fitting import support_chains

    return support_chains(case)
