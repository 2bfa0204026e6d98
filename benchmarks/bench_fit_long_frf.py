"""fit-support on long FRFs: the line selection (rotormj.frf.decimate.fit_lines) against
fitting every line, in the same run, and the whole CLI on 200,001 lines.

    python benchmarks/bench_fit_long_frf.py [N_COMPARE] [N_CLI]

The data: the Table 4 y chain of the seed paper (natural frequencies 101.7 ... 704.3 Hz) with
dampers c = 2e-5 k, 0.5 % complex noise, 0.5-800 Hz, at the driving point ib.y.
"""

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rotormj.frf.core import FRF
from rotormj.frf.io import write_csv
from rotormj.supports.chains import Chain, chain_receptance
from rotormj.supports.fitting import fit_support_chains

M_KG = np.array([36.0, 311.0, 793.0, 868.0, 3650.0, 16760.0])
K_N_PER_M = np.array([6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10])


def data(n):
    f = np.linspace(0.5, 800.0, n)
    h = chain_receptance(Chain(M_KG, K_N_PER_M, 2e-5 * K_N_PER_M), f)
    rng = np.random.default_rng(0)
    h = h * (1 + 0.005 * (rng.normal(size=n) + 1j * rng.normal(size=n)))
    return FRF(f, h[:, None, None], ("ib.y",), ("ib.y",))


def fit(frf, max_lines):
    t0 = time.perf_counter()
    r = fit_support_chains(frf, ["ib"], "driving", drop_unrealizable=True, max_lines=max_lines,
                           ports={"y": ["ib.y"], "z": []})
    return time.perf_counter() - t0, r


def main():
    n_cmp = int(sys.argv[1]) if len(sys.argv) > 1 else 8001
    n_cli = int(sys.argv[2]) if len(sys.argv) > 2 else 200_001
    frf = data(n_cmp)
    t_all, r_all = fit(frf, 10**9)
    t_sel, r_sel = fit(frf, None)
    print(f"{n_cmp} lines: every line {t_all:.1f} s, selected lines {t_sel:.1f} s, ratio {t_all / t_sel:.1f}x; "
          f"fit error (0-300 Hz) max {r_all.fit_error_db['ib.y']['max']:.3f} dB vs {r_sel.fit_error_db['ib.y']['max']:.3f} dB")
    from click.testing import CliRunner

    from rotormj.cli import cli

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "long.csv"
        write_csv(data(n_cli), p)
        t0 = time.perf_counter()
        r = CliRunner().invoke(cli, ["fit-support", "--frf", str(p), "--combine", "driving", "--drop-unrealizable",
                                     "--json"])
        t = time.perf_counter() - t0
        assert r.exit_code == 0, r.output
    print(f"rotormj fit-support --frf ({n_cli} lines CSV) --combine driving: {t:.1f} s (read + fit + errors)")


if __name__ == "__main__":
    main()
