"""The seed paper's claims on the reference pump (section 4.1, Figures 5-7).

The paper's NASTRAN support is not available; its stand-ins are the built-in pedestal FE
model (tuned to the published first resonances) and the published Table 4 chains.
"""

import numpy as np
import pytest

from rotormj.analysis.frf import receptance
from rotormj.coupling.improved import full_system
from rotormj.coupling.paths import resonance_peaks
from rotormj.rotor.assembly import rotor_system

F = np.linspace(0.25, 300.0, 1200)  # 0.25 Hz lines: peaks resolved to < 0.1 %


@pytest.fixture(params=["pedestal", "table4"])
def supported(request, pedestal_case, table4_case):
    return pedestal_case if request.param == "pedestal" else table4_case


def _peaks(system, dof):
    h = receptance(system, F, [dof], [dof]).h[:, 0, 0]
    return h, [p["frequency_hz"] for p in resonance_peaks(F, h)]


def test_vertical_hardly_affected(supported):
    # "the response of the vertical direction is not nearly affected by the support dynamics
    # over a range from 0 to 300 Hz".  Measure: the resonances in 0-300 Hz at the impeller
    # (same count, first shifted by < 2 %; measured -1.3 % pedestal, -1.2 % Table 4) and the
    # RMS level difference over the band (< 3 dB; measured 1.8 and 1.6 dB).
    hr, pr = _peaks(rotor_system(supported), "impeller.z")
    hf, pf = _peaks(full_system(supported), "impeller.z")
    assert len(pf) == len(pr) == 1
    assert abs(pf[0] / pr[0] - 1) < 0.02
    e = 20 * np.log10(np.abs(hf) / np.abs(hr))
    assert np.sqrt(np.mean(e**2)) < 3.0


def test_horizontal_first_resonance_drops_and_new_ones_appear(supported):
    # "the resonances of the rotor are reduced and additional natural frequencies may be
    # introduced ... the more so the closer the support resonances are to the rotor's": the
    # horizontal support resonance (101.7 Hz) sits next to the rotor's 99.2 Hz.
    _, pr = _peaks(rotor_system(supported), "impeller.y")
    _, pf = _peaks(full_system(supported), "impeller.y")
    assert pf[0] < 0.92 * pr[0]  # measured 85.5 Hz (pedestal), 87.6 Hz (Table 4) vs 99.2 Hz
    assert len(pf) >= len(pr) + 1
    # an added resonance near the support's first (101.7 Hz), within +/- 20 %
    assert any(0.8 * 101.7 < f < 1.2 * 101.7 for f in pf[1:])


def test_support_effect_larger_horizontally(supported):
    # the asymmetric support changes y far more than z (Figure 6)
    hr_y, _ = _peaks(rotor_system(supported), "impeller.y")
    hf_y, _ = _peaks(full_system(supported), "impeller.y")
    hr_z, _ = _peaks(rotor_system(supported), "impeller.z")
    hf_z, _ = _peaks(full_system(supported), "impeller.z")
    rms = lambda a, b: np.sqrt(np.mean((20 * np.log10(np.abs(a) / np.abs(b))) ** 2))  # noqa: E731
    assert rms(hf_y, hr_y) > 2 * rms(hf_z, hr_z)
