"""The improved rotor model (rotor + equivalent chains) and the full system (rotor + support FE)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import CaseError
from rotormj.rotor.assembly import rotor_system
from rotormj.supports.chains import Chain, chain_matrices
from rotormj.system import LinearSystem


def chains_system(chains: Mapping[str, Chain]) -> LinearSystem:
    """Block-diagonal system of independent chains.

    Chain ``"ib.y"`` with N masses gets DOFs ``ib.chain1.y`` (m1, at the bearing) ..
    ``ib.chainN.y``; alias ``ib.housing.y`` -> ``ib.chain1.y``.
    """
    labels, blocks = [], []
    aliases = {}
    for lab, ch in chains.items():
        b, d = lab.rsplit(".", 1)
        M, C, K = chain_matrices(ch)
        blocks.append((M, C, K))
        labels += [f"{b}.chain{i + 1}.{d}" for i in range(ch.mass_kg.size)]
        aliases[f"{b}.housing.{d}"] = f"{b}.chain1.{d}"
    n = len(labels)
    Mt, Ct, Kt = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    s = 0
    for M, C, K in blocks:
        k = M.shape[0]
        Mt[s:s + k, s:s + k], Ct[s:s + k, s:s + k], Kt[s:s + k, s:s + k] = M, C, K
        s += k
    return LinearSystem(Mt, Ct, np.zeros((n, n)), Kt, tuple(labels), aliases, name="support chains")


def network_system(net, prefix: str = "net.") -> LinearSystem:
    """A :class:`~rotormj.supports.network.SupportNetwork` as a LinearSystem.

    DOFs ``net.<port>`` (``net.ib.y`` ...) and ``net.q1`` ...; aliases ``<b>.housing.<d>``
    -> ``net.<b>.<d>``.
    """
    from rotormj.supports.network import network_matrices

    M, C, K = network_matrices(net)
    labels = tuple(prefix + d for d in net.dofs)
    aliases = {}
    for p in net.ports:
        b, d = p.rsplit(".", 1)
        aliases[f"{b}.housing.{d}"] = prefix + p
    n = len(labels)
    return LinearSystem(M, C, np.zeros((n, n)), K, labels, aliases, name="support network")


def improved_system(case: Case, chains=None, **kw) -> LinearSystem:
    """Rotor FE plus the support's equivalent attached at the bearings' outer ends.

    ``chains``: a mapping label -> :class:`Chain` (y and z separately, the paper's eq. 25-28)
    or a :class:`~rotormj.supports.network.SupportNetwork` (every mode at every bearing).
    Default: the case's equivalent (:func:`rotormj.supports.equivalent.support_equivalent`,
    ``[support] equivalent``).
    """
    from rotormj.supports.network import SupportNetwork

    if chains is None:
        from rotormj.supports.equivalent import support_equivalent

        chains = support_equivalent(case)
    if isinstance(chains, SupportNetwork):
        missing = [f"{b.name}.{d}" for b in case.bearings for d in ("y", "z") if f"{b.name}.{d}" not in chains.ports]
        if missing:
            raise CaseError("support.network", f"no housing point for {', '.join(missing)}")
        sup = network_system(chains)
        housings = {b.name: (f"net.{b.name}.y", f"net.{b.name}.z") for b in case.bearings}
        return rotor_system(case, attached=sup, housings=housings, name=f"{case.name}: improved model (network)", **kw)
    missing = [f"{b.name}.{d}" for b in case.bearings for d in ("y", "z") if f"{b.name}.{d}" not in chains]
    if missing:
        raise CaseError("support.chains", f"no chain for {', '.join(missing)}")
    sup = chains_system(chains)
    housings = {b.name: (f"{b.name}.chain1.y", f"{b.name}.chain1.z") for b in case.bearings}
    return rotor_system(case, attached=sup, housings=housings, name=f"{case.name}: improved model", **kw)


def structure_system(structure, prefix: str = "support.") -> LinearSystem:
    """A StructureModel as a LinearSystem; labels prefixed, ports aliased ``<b>.housing.<d>``."""
    labels = tuple(prefix + lab for lab in structure.dof_labels)
    aliases = {}
    for p in structure.ports:
        b, d = p.rsplit(".", 1)
        aliases[f"{b}.housing.{d}"] = prefix + p
    n = len(labels)
    return LinearSystem(structure.M, structure.C, np.zeros((n, n)), structure.K, labels, aliases, name="support FE model")


def full_system(case: Case, **kw) -> LinearSystem:
    """Rotor FE plus the complete support model assembled directly: the ground truth.

    For ``source = "chains"`` the chains are the support, so the full system is the improved
    model.  FRF-only supports have no full system.
    """
    from rotormj.supports.sources import support_structure

    if case.support is None:
        raise CaseError("support", "the case has no [support]: the full system is the rotor on ground")
    if case.support.source == "chains":
        return improved_system(case, **kw)
    st = support_structure(case)
    if st is None:
        raise CaseError("support.source", f"a {case.support.source!r} support has no structural model: no full system "
                        "(use impedance coupling, which needs only the FRFs)")
    sup = structure_system(st)
    housings = {b.name: (f"{b.name}.housing.y", f"{b.name}.housing.z") for b in case.bearings}
    return rotor_system(case, attached=sup, housings=housings, name=f"{case.name}: full system", **kw)
