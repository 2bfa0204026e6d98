"""Acceptance 2: an overhung rotor on a bearing frame whose housings are coupled, the support
given as FRF data only (a CSV of the 4x4 receptance, y-z cross terms included).

References: impedance coupling with the same file (exact for FRF data), and the directly
assembled rotor + frame FE model (the frame's matrices are known here, not to the case).  The
frame has in-phase (72.8, 89.0 Hz) and anti-phase (169.8, 185.3 Hz) modes in the band; the
chains (eq. 12) lose the anti-phase ones and are shown to miss by far."""

import numpy as np
import pytest

from rotormj.analysis.frf import receptance
from rotormj.analysis.modal import modal_analysis
from rotormj.case.loader import load_case
from rotormj.coupling.improved import improved_system, structure_system
from rotormj.coupling.paths import coupled_receptance, resonance_peaks
from rotormj.rotor.assembly import rotor_system
from rotormj.supports.equivalent import fit_case_network
from rotormj.supports.fitting import fit_case_support
from rotormj.supports.frame import bearing_frame_support, write_overhung_frame_case

RATED_RAD_S = 3000 * np.pi / 30


@pytest.fixture(scope="module")
def frame(tmp_path_factory):
    # 600 lines to 600 Hz keep the chains' fit (beside, for contrast) cheap; the network's own
    # fit from 2000 noisy lines is acceptance 4 (tests/supports/test_mimofit.py)
    case = load_case(write_overhung_frame_case(tmp_path_factory.mktemp("frame"), lines=600, top_hz=600.0))
    net = fit_case_network(case)
    chains = fit_case_support(case, drop_unrealizable=True)
    return case, net, chains


def test_network_keeps_every_frame_mode(frame):
    case, net, chains = frame
    assert all(m["frequency_hz"] is None for m in net.dropped_modes)   # no mode dropped
    kept = np.array([m["frequency_hz"] for m in net.modes])
    for f0 in (72.83, 89.02, 169.76, 185.29):   # the frame's modes in 0-300 Hz (its FE model)
        assert np.min(np.abs(kept / f0 - 1)) < 1e-3, f0
    # the chains cannot carry the anti-phase modes: they are dropped there
    assert any(abs(m["frequency_hz"] - 169.76) < 1 for m in chains.dropped_modes)
    # every FRF entry, transfer and y-z cross terms included, within 0.3 dB
    assert "de.y/pe.z" in net.fit_error_db
    for k, v in net.fit_error_db.items():
        assert v["max"] < 0.3, (k, v)


def _full(case):
    s = structure_system(bearing_frame_support())
    return rotor_system(case, attached=s, housings={b.name: (f"{b.name}.housing.y", f"{b.name}.housing.z")
                                                    for b in case.bearings})


@pytest.mark.parametrize("speed", [0.0, RATED_RAD_S], ids=["rest", "rated"])
def test_impeller_receptance_and_natural_frequencies(frame, speed):
    """At rest and at the rated speed: resonances within 0.1 % of impedance coupling and the
    impeller receptance within 0.2 dB (measured 0.05 dB, < 0.02 %); the chains' errors (tens of
    dB, resonances 10-30 % off) are computed beside and must be far worse."""
    case, net, chains = frame
    # on the file's own lines (1 Hz): coupling then uses the data as given, not interpolated
    f = np.arange(1.0, 301.0)
    d = ["impeller.y", "impeller.z"]
    hc = coupled_receptance(case, f, d, d, speed_rad_s=speed).h
    hn = receptance(improved_system(case, chains=net.network), f, d, d, speed_rad_s=speed).h
    hch = receptance(improved_system(case, chains=chains.chains), f, d, d, speed_rad_s=speed).h
    for k in range(2):
        e_net = np.max(np.abs(20 * np.log10(np.abs(hn[:, k, k]) / np.abs(hc[:, k, k]))))
        e_ch = np.max(np.abs(20 * np.log10(np.abs(hch[:, k, k]) / np.abs(hc[:, k, k]))))
        assert e_net < 0.2, (d[k], e_net)
        assert e_ch > 10 * e_net, (d[k], e_ch)
        pc, pn = resonance_peaks(f, hc[:, k, k]), resonance_peaks(f, hn[:, k, k])
        assert len(pc) == len(pn) >= 2
        for a, b in zip(pc, pn):
            assert abs(b["frequency_hz"] / a["frequency_hz"] - 1) < 1e-3, (d[k], a, b)


def test_natural_frequencies_against_the_assembled_system(frame):
    """Eigenvalues of rotor + network against rotor + frame FE (an independent reference):
    every mode below 300 Hz within 0.1 %, at rest and at the rated speed."""
    case, net, _ = frame
    for w in (0.0, RATED_RAD_S):
        ff = modal_analysis(_full(case), w).frequency_hz
        fn = modal_analysis(improved_system(case, chains=net.network), w).frequency_hz
        ref = ff[ff < 300]
        assert ref.size >= 6
        np.testing.assert_allclose(fn[:ref.size], ref, rtol=1e-3)
