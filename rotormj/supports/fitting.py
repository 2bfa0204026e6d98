"""Equivalent chains of a case's support: given, or fitted to its FRFs (eq. 12 and 25-28)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rotormj.case.schema import Case
from rotormj.errors import CaseError
from rotormj.frf.core import FRF
from rotormj.supports.chains import Chain
from rotormj.supports.sources import case_chains, combined_frf, support_frf

# Band and resolution the chains of a non-chain support are fitted on: far enough above the
# 0-300 Hz band of interest that the chains' out-of-band modes carry the residual.
FIT_BAND_HZ = (1.0, 800.0)
FIT_LINES = 2000


@dataclass(frozen=True)
class SupportFit:
    """Chains fitted to every bearing direction, with their errors."""

    chains: dict
    fit_error_db: dict
    dropped_modes: list
    data: dict = field(default_factory=dict, repr=False)   # label -> (freq_hz, h_target, h_fit)


def fit_support_chains(frf: FRF, bearings: list[str], combine: str = "coupled", n_dof: int | None = None,
                       drop_unrealizable: bool = False) -> SupportFit:
    """Fit one chain per bearing and direction to the support FRF (eq. 12 with m = 1 or 0)."""
    from rotormj.supports.chains import chain_receptance
    from rotormj.supports.polefit import fit_chain

    chains, errs, dropped, data = {}, {}, [], {}
    for d in ("y", "z"):
        for lab, h in combined_frf(frf, bearings, d, combine).items():
            r = fit_chain(frf.freq_hz, h, n_dof=n_dof, drop_unrealizable=drop_unrealizable, label=lab)
            chains[lab] = r.chain
            errs[lab] = r.fit_error_db
            dropped += [{"dof": lab, **m} for m in r.dropped_modes]
            data[lab] = (np.array(frf.freq_hz), h, chain_receptance(r.chain, frf.freq_hz))
    return SupportFit(chains, errs, dropped, data)


def support_chains(case: Case, **kw) -> dict[str, Chain]:
    """The case's chains (``source = "chains"``) or chains fitted to its support FRFs."""
    if case.support is None:
        raise CaseError("support", "the case has no [support]")
    if case.support.source == "chains":
        return case_chains(case)
    return fit_case_support(case, **kw).chains


def fit_case_support(case: Case, n_dof: int | None = None, combine: str | None = None,
                     drop_unrealizable: bool = False) -> SupportFit:
    """Fit chains to the case's support FRF over :data:`FIT_BAND_HZ`."""
    spec = case.support
    freq = np.linspace(*FIT_BAND_HZ, FIT_LINES)
    if spec.source == "frf":
        from rotormj.frf.io import read_frf

        data = read_frf(spec.frf_file)
        freq = data.freq_hz[data.freq_hz > 0]
    frf = support_frf(case, freq)
    return fit_support_chains(frf, [b.name for b in case.bearings], combine or spec.combine,
                              n_dof if n_dof is not None else spec.n_dof, drop_unrealizable)
