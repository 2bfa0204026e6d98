"""The FE reference the MuJoCo model is checked against: the rotor FE, with shear exactly when
the MuJoCo shaft carries it (``[simulation] shear``, default true), plus the same support
chains, assembled."""

from __future__ import annotations

from rotormj.case.schema import Case, ProportionalDamping
from rotormj.mjcf.generator import resolve_chains
from rotormj.rotor.assembly import rotor_system
from rotormj.supports.chains import Chain
from rotormj.system import LinearSystem


def as_chains(chains) -> dict:
    """label -> :class:`~rotormj.supports.chains.Chain` from Chain or ChainSpec objects (a
    :class:`~rotormj.supports.network.SupportNetwork` passes through)."""
    from rotormj.mjcf.network import is_network

    if is_network(chains):
        return chains
    return {lab: ch if isinstance(ch, Chain) else Chain(ch.mass_kg, ch.stiffness_n_per_m, ch.damping_n_s_per_m)
            for lab, ch in chains.items()}


def fe_system(case: Case, chains=None, *, shear: bool | None = None, elements_per_shaft: int = 40) -> LinearSystem:
    """Rotor FE on the case's chains (or ``chains``), or grounded; Timoshenko (shear) unless
    ``shear`` or ``[simulation] shear`` says False.

    Without the case's ``[damping]``: the MuJoCo model carries no shaft damping
    (:func:`rotormj.mjcf.generator.check_shaft_damping`).
    """
    shear = case.simulation.shear if shear is None else bool(shear)
    if case.damping != ProportionalDamping():
        case = case.replace(damping=ProportionalDamping())
    ch = resolve_chains(case, chains)
    if not ch:
        return rotor_system(case, shear=shear, elements_per_shaft=elements_per_shaft)
    from rotormj.coupling.improved import improved_system

    return improved_system(case, as_chains(ch), shear=shear, elements_per_shaft=elements_per_shaft)
