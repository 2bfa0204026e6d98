"""Every script in examples/ runs (short settings) and prints or writes what it says."""

import csv
import json
import re
import runpy
from pathlib import Path

import numpy as np
import pytest

import rotormj

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run_example(name, argv, capsys):
    main = runpy.run_path(str(EXAMPLES / name), run_name="example")["main"]
    main([str(a) for a in argv])
    return capsys.readouterr().out


def test_every_example_is_tested_and_none_needs_the_cli():
    tested = set(re.findall(r'run_example\("([a-z_]+\.py)"', Path(__file__).read_text()))
    scripts = {p.name for p in EXAMPLES.glob("*.py")}
    assert scripts == tested
    for p in EXAMPLES.glob("*.py"):
        assert "rotormj.cli" not in p.read_text(), p.name  # scripts use the public API only


@pytest.fixture(scope="module")
def table4_file(tmp_path_factory):
    from tests.conftest import table4_case_text

    p = tmp_path_factory.mktemp("case") / "t4.toml"
    p.write_text(table4_case_text(beta_s=3e-4))
    return p


def test_bearing_stiffness_study(tmp_path, capsys):
    out = run_example("bearing_stiffness_study.py", ["--factors", "0.5", "1", "2", "--speeds", "12",
                                                     "--csv", tmp_path / "t.csv"], capsys)
    lines = out.splitlines()
    head = lines[0].split()
    rows = [dict(zip(head, map(float, ln.split()))) for ln in lines[1:4]]
    assert [r["k_factor"] for r in rows] == [0.5, 1.0, 2.0]
    # stiffer bearings, higher first critical (Rayleigh)
    crit = [r["crit1_rpm"] for r in rows]
    assert crit[0] < crit[1] < crit[2]
    # the k = 1 row is the unmodified case: the CLI's Campbell on the built-in case, no with_values
    from click.testing import CliRunner

    from rotormj.cli import cli

    doc = json.loads(CliRunner().invoke(cli, ["campbell", "--speeds", "12", "--modes", "6", "--json"]).stdout)
    assert crit[1] == pytest.approx(doc["critical_speeds_rpm"][0], rel=1e-5)  # printed with 6 digits
    assert rows[1]["crit2_rpm"] == pytest.approx(doc["critical_speeds_rpm"][1], rel=1e-5)
    # and the response at rated is the CLI's unbalance on the unmodified case at 1800 rpm
    doc = json.loads(CliRunner().invoke(cli, ["unbalance", "--from-rpm", "900", "--to-rpm", "1800", "--speeds", "2",
                                              "--at", "impeller", "--json"]).stdout)
    assert rows[1]["impeller_y_at_rated_um"] == pytest.approx(doc["stations"]["impeller"]["y_amplitude_m"][-1] * 1e6,
                                                              rel=1e-5)
    with open(tmp_path / "t.csv") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == 3 and float(table[1]["crit1_rpm"]) == pytest.approx(crit[1], rel=1e-5)


@pytest.fixture(scope="module")
def profile_run(table4_file, tmp_path_factory):
    log = tmp_path_factory.mktemp("run") / "p.mcap"
    return log


def test_custom_speed_profile(table4_file, profile_run, capsys):
    out = run_example("custom_speed_profile.py", [table4_file, "--segments", "12", "--start-rpm", "1500",
                                                  "--rate-rpm-per-s", "6000", "--dwell-s", "0.6", "--settle-s", "0.3",
                                                  "-o", profile_run], capsys)
    assert out.startswith(f"completed: {profile_run}")
    assert "dwell at 1800 rpm" in out and "speed 1800.00-1800.00 rpm" in out
    diffs = [float(x) for x in re.findall(r"difference ([+-][\d.]+) %", out)]
    assert len(diffs) == 2
    # the dwell settles to the FE steady state: the MJCF hinge chain without shear sits 2.1 %
    # below the FE model with shear at 1800 rpm (FE with vs without shear, this case), and 12
    # segments lose another 0.9 % (20 segments: 0.1 %), measured; 4 % holds both
    assert all(abs(d) < 4.0 for d in diffs), out
    log = rotormj.read_log(profile_run)
    np.testing.assert_allclose(log.t_s[-1], (1800 - 1500) / 6000 + 0.6 + (2160 - 1800) / 6000, rtol=1e-3)


def test_own_support_frf_from_uff(tmp_path, capsys):
    from rotormj.frf.io import write_uff
    from rotormj.supports.sources import support_frf

    case = rotormj.load_case(None)
    write_uff(support_frf(case, np.linspace(2, 300, 150)), tmp_path / "s.uff", {1: "ib", 2: "ob"})
    out = run_example("own_support_frf.py", [tmp_path / "s.uff", "--uff-nodes", "1=ib", "2=ob", "--lines", "300",
                                             "--write-case", tmp_path / "own.toml"], capsys)
    assert "150 lines 2-300 Hz, DOFs ib.y, ob.y, ib.z, ob.z" in out
    # coupled with the file's FRFs = coupled with the case's own (exact) pedestal support
    exact = rotormj.couple(case, outputs=["impeller.y", "impeller.z"], inputs=["impeller.y", "impeller.z"], lines=300)
    for d in ("impeller.y", "impeller.z"):
        m = re.search(rf"{d}: resonances coupled ([\d., ]+) Hz; improved model ([\d., ]+) Hz", out)
        coupled = [float(x) for x in m.group(1).split(",")]
        improved = [float(x) for x in m.group(2).split(",")]
        ref = [p["frequency_hz"] for p in exact.peaks(d, d)]
        np.testing.assert_allclose(coupled, ref, atol=1.0)  # 1 Hz lines; the file has 2 Hz lines
        np.testing.assert_allclose(improved, coupled, atol=1.0)
        # the improved model (fitted chains) against the coupled FRF: the chains' fit errors at
        # the bearings are 0.2-1 dB (5 dB at ob.y's anti-resonance); at the impeller 0.25 dB measured
        diff = float(re.search(rf"{d}: improved vs coupled \|H\| max difference ([\d.]+) dB", out).group(1))
        assert diff < 1.0
    own = rotormj.load_case(tmp_path / "own.toml")
    assert own.support.source == "chains" and {c.label for c in own.support.chains} == {"ib.y", "ob.y", "ib.z", "ob.z"}


def test_read_runup_log(table4_file, tmp_path, capsys):
    run = rotormj.run_up(table4_file, from_rpm=1000, to_rpm=1300, rate_rpm_per_s=3000, segments=6,
                         output=tmp_path / "r.mcap")
    out = run_example("read_runup_log.py", [tmp_path / "r.mcap", "--npz", tmp_path / "a.npz", "--plot",
                                            tmp_path / "a.png"], capsys)
    log = rotormj.read_log(tmp_path / "r.mcap")
    assert f"{log.n_samples} samples" in out and log.n_samples == run.t_s.size
    assert f"case: {rotormj.load_case(table4_file).name}" in out
    arrays = np.load(tmp_path / "a.npz")
    np.testing.assert_array_equal(arrays["t_s"], log.t_s)
    for name in log.fields:
        np.testing.assert_array_equal(arrays[name], log[name])
    np.testing.assert_array_equal(arrays["impeller.y"], run.signal("impeller.y"))
    amp = float(re.search(r"impeller: max \|y\| ([\d.]+) um", out).group(1))
    assert amp == pytest.approx(np.abs(log["impeller.y"]).max() * 1e6, abs=1e-3)
    assert (tmp_path / "a.png").stat().st_size > 5_000
    try:
        import pandas  # noqa: F401

        assert f"DataFrame: {log.n_samples} rows" in out
    except ImportError:
        assert "pandas is not installed: numpy arrays only" in out


def test_readme_python_section_shows_the_first_example():
    text = (EXAMPLES.parent / "README.md").read_text()
    sec = text[text.index("## Python"):]
    sec = sec[:sec.index("\n## ", 1)]
    assert "examples/bearing_stiffness_study.py" in sec
    code = re.search(r"```python\n(.*?)```", sec, re.S).group(1)
    compile(code, "README.md", "exec")
    for name in set(re.findall(r"rotormj\.([a-z_]+)\(", code)):
        assert name in rotormj.__all__, name
    # the snippet's calls are the example's
    example = (EXAMPLES / "bearing_stiffness_study.py").read_text()
    for call in ("rotormj.with_values(", "rotormj.campbell(", "rotormj.unbalance(", "separation_margin_pct("):
        assert call in code and call in example
