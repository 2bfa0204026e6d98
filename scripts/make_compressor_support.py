"""Write rotormj/case/data/compressor_support.uff: the support FRFs of the built-in compressor.

The compressor's skid, as its FE program would export it: receptance at the top of the two
bearing pedestals, UFF dataset 58 with the FE model's node numbers (11 = drive-end pedestal,
12 = non-drive-end pedestal; direction codes 2 = y horizontal, 3 = z vertical), a SI
dataset 164, 0.5-800 Hz in 1200 lines.

The model (chosen, not measured): per direction two pedestal masses on their own springs,
joined through the baseplate by a coupling spring; the pedestals differ (the drive-end one
is heavier and stiffer), so the rocking mode is not purely anti-phase.  2 % modal damping.
Receptance by the exact modal sum.  Run: ``python scripts/make_compressor_support.py``.
"""

from pathlib import Path

import numpy as np

from rotormj.frf.core import FRF
from rotormj.frf.io import write_uff

# (pedestal masses kg, pedestal springs N/m, baseplate coupling spring N/m) per direction
MODEL = {
    "y": ((400.0, 380.0), (1.45e8, 1.3e8), 2.6e8),
    "z": ((420.0, 360.0), (6.0e8, 4.8e8), 4.0e8),
}
ZETA = 0.02
NODES = {11: "n11", 12: "n12"}   # written as plain node numbers 11 and 12


def receptance(freq_hz: np.ndarray) -> FRF:
    labels = [f"{NODES[n]}.{d}" for d in ("y", "z") for n in NODES]
    h = np.zeros((freq_hz.size, 4, 4), complex)
    w = 2 * np.pi * freq_hz
    for k, d in enumerate(("y", "z")):
        (m1, m2), (k1, k2), kc = MODEL[d]
        M = np.diag([m1, m2])
        K = np.array([[k1 + kc, -kc], [-kc, k2 + kc]])
        lam, V = np.linalg.eigh(np.linalg.solve(np.sqrt(M), np.linalg.solve(np.sqrt(M), K).T))
        phi = np.linalg.solve(np.sqrt(M), V)          # mass-normalised
        wn = np.sqrt(lam)
        den = wn[None] ** 2 - w[:, None] ** 2 + 2j * ZETA * wn[None] * w[:, None]
        block = np.einsum("im,fm,jm->fij", phi, 1 / den, phi)
        i = slice(2 * k, 2 * k + 2)
        h[:, i, i] = block
    return FRF(freq_hz, h, tuple(labels), tuple(labels), "receptance", {"source": "compressor skid model"})


def main():
    import tempfile

    out = Path(__file__).resolve().parents[1] / "rotormj" / "case" / "data" / "compressor_support.uff"
    frf = receptance(np.linspace(0.5, 800.0, 1200))
    # the pairs of each direction only (no y-z cross terms), as an FE export of a skid would
    # give: y records, then z records, in one file
    text = []
    with tempfile.TemporaryDirectory() as tmp:
        for d, sl in (("y", slice(0, 2)), ("z", slice(2, 4))):
            sub = FRF(frf.freq_hz, frf.h[:, sl, sl], frf.outputs[sl], frf.inputs[sl], "receptance", frf.meta)
            write_uff(sub, Path(tmp) / f"{d}.uff", {n: s for n, s in NODES.items()})
            text.append((Path(tmp) / f"{d}.uff").read_text())
    out.write_text("".join(text))
    for d in ("y", "z"):
        (m1, m2), (k1, k2), kc = MODEL[d]
        K = np.array([[k1 + kc, -kc], [-kc, k2 + kc]])
        f = np.sqrt(np.linalg.eigvals(np.linalg.solve(np.diag([m1, m2]), K)).real) / (2 * np.pi)
        print(d, "support modes (Hz):", np.sort(f).round(1))
    print("wrote", out, out.stat().st_size, "bytes")


if __name__ == "__main__":
    main()
