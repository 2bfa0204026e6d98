"""One modal fit shared by all ports: acceptance 4 (1 % noise on 2000 lines) on the pedestal's
FRF matrix, and modes no passive network can carry (named, or an error)."""

import numpy as np
import pytest

from rotormj.errors import FitError
from rotormj.frf.core import FRF
from rotormj.supports.network import fit_support_network, network_fit_errors, network_receptance
from rotormj.supports.sources import support_structure
from rotormj.supports.structure import structure_modes, structure_receptance


@pytest.fixture(scope="module")
def noisy_pedestal(pedestal_case):
    s = support_structure(pedestal_case)
    f = np.linspace(0.4, 800, 2000)
    H = structure_receptance(s, f)
    rng = np.random.default_rng(7)
    noise = 0.01 * (rng.standard_normal(H.h.shape) + 1j * rng.standard_normal(H.h.shape)) / np.sqrt(2)
    return s, H, FRF(f, H.h * (1 + noise), H.outputs, H.inputs)


def test_network_from_noisy_frf_data(noisy_pedestal):
    """Acceptance 4: 1 % complex proportional noise on 2000 lines (0.4-800 Hz).  Natural
    frequencies of the network's modes within 0.5 % of the pedestal FE model's (measured
    <= 0.12 %, the weak 179.6 Hz mode), every FRF entry within 1 dB of the noise-free FRF over
    0-300 Hz away from anti-resonances (measured 0.11 dB)."""
    s, H, data = noisy_pedestal
    nf = fit_support_network(data)
    fr, phi = structure_modes(s)
    pp = phi[s.index(list(s.ports))]
    seen = np.max(np.abs(pp), axis=0) > 1e-6 * np.abs(pp).max()
    true = fr[seen & (fr < 360)]                 # 101.7 ... 340.6 Hz, anti-phase ones included
    got = np.array([m["frequency_hz"] for m in nf.modes])
    assert true.size == 6
    for f0 in true:
        assert np.min(np.abs(got / f0 - 1)) < 5e-3, (f0, got)
    f = np.linspace(0.4, 300, 750)
    e = network_fit_errors(f, structure_receptance(s, f).h, network_receptance(nf.network, f).h, s.ports)
    assert len(e) == 6
    for k, v in e.items():
        assert v["max"] < 1.0, (k, v)
    assert nf.network.meta["noise_level"] == pytest.approx(0.01, rel=0.2)   # the noise is recognised


def _indefinite_data(lines=400):
    """Two ports, modes at 60 Hz (PSD residue) and 140 Hz with residue diag(+1, -1) e-2/kg: a
    mode that drives one port in phase and the other in anti-phase with a negative driving
    point residue, which no passive structure has."""
    f = np.linspace(1, 300, lines)
    w = 2 * np.pi * f
    A1 = 1e-2 * np.array([[1.0, 0.6], [0.6, 0.36]])
    A2 = 1e-2 * np.array([[0.5, 0.0], [0.0, -0.4]])
    h = np.zeros((f.size, 2, 2), complex)
    for fr, A in ((60.0, A1), (140.0, A2)):
        wr = 2 * np.pi * fr
        h += A[None] / (wr**2 - w**2 + 2j * 0.02 * wr * w)[:, None, None]
    h += 1e-10 * np.eye(2)[None]
    return FRF(f, h, ("a.y", "b.y"), ("a.y", "b.y"))


def test_unrealizable_mode_is_named_or_an_error():
    d = _indefinite_data()
    with pytest.raises(FitError, match=r"mode at 140\.0\d Hz: residue matrix not positive semi-definite.*drop-unrealizable"):
        fit_support_network(d)
    nf = fit_support_network(d, drop_unrealizable=True)
    assert [round(m["frequency_hz"], 1) for m in nf.dropped_modes] == [140.0]
    assert "no passive network" in nf.dropped_modes[0]["reason"]
    assert [round(m["frequency_hz"], 1) for m in nf.modes] == [60.0]
