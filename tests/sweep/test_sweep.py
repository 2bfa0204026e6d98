"""Sweeps end to end: the same table from every engine, the critical speed map against the
FE model computed directly, and run-ups with their MCAP logs."""

import tomllib

import numpy as np
import pytest
import scipy.linalg as sl

from rotormj.analysis.campbell import synchronous_roots
from rotormj.case.loader import case_from_dict, reference_case_text, reference_rotor_case_text
from rotormj.rotor.assembly import rotor_system
from rotormj.sweep import loads_study, run_study
from rotormj.sweep.results import read_table

RPM = np.pi / 30

ENGINE_STUDY = """
[study]
name = "engines"
seed = 11
[vary]
"bearing[ib].k_yy_n_per_m" = {scale = [0.5, 2]}
"bearing[*].c_yy_n_s_per_m" = {values = [2e3]}
"unbalance[0].phase_deg" = {uniform = [0, 360], samples = 2}
[run]
analyses = ["modal", "campbell", "unbalance"]
to_rpm = 8000
speeds = 80
modes = 4
"""

# columns that measure the machine, not the result
_TIMING = ("wall_s", "runup_wall_s")


def _table(path):
    return [{k: v for k, v in r.items() if k not in _TIMING} for r in read_table(path)]


@pytest.fixture(scope="module")
def serial_table(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    r = run_study(loads_study(ENGINE_STUDY), out, workers=1)
    assert r.computed == 4 and r.failed == 0
    assert {p.name for p in r.plots} == {"envelope.png", "criticals.png", "critical_speed_map.png"}
    return _table(r.table_path)


def test_process_pool_gives_the_same_table(serial_table, tmp_path):
    r = run_study(loads_study(ENGINE_STUDY), tmp_path, workers=2, plots=False)
    assert r.computed == 4
    assert _table(r.table_path) == serial_table


def test_dask_local_cluster_gives_the_same_table(serial_table, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        r = run_study(loads_study(ENGINE_STUDY), tmp_path, client=client, plots=False)
        assert r.computed == 4
        assert _table(r.table_path) == serial_table
        # through the scheduler address, as `rotormj sweep --scheduler tcp://...` does: all done already
        r2 = run_study(loads_study(ENGINE_STUDY), tmp_path, scheduler=cluster.scheduler_address, plots=False)
        assert (r2.computed, r2.skipped) == (0, 4)


def _pinned_roots(case, max_rad_s):
    """Synchronous roots of the rotor with the bearing stations pinned (y = z = 0), solved
    directly: K v = w^2 (M - j G) v on the free-free FE model without the pinned DOFs."""
    s = rotor_system(case, bearings=False)
    idx = {lab: i for i, lab in enumerate(s.labels)}
    pin = {idx[s.aliases.get(f"{b.name}.{d}", f"{b.name}.{d}")] for b in case.bearings for d in "yz"}
    keep = [i for i in range(s.n) if i not in pin]
    K, M, G = (X[np.ix_(keep, keep)] for X in (s.K, s.M, s.G))
    w2 = sl.eigvals(K, M - 1j * G)
    w2 = w2[(np.abs(w2.imag) < 1e-8 * np.abs(w2)) & (w2.real > 0)].real
    w = np.sort(np.sqrt(w2))
    return w[w <= max_rad_s]


def test_bearing_stiffness_sweep_reproduces_the_critical_speed_map(tmp_path):
    """Both bearings, y and z together, 1e5 .. 1e10 N/m (one point per decade: the 1e7 .. 1e10
    range of the map plus two soft decades to reach the rigid-body limit).  Each point's
    critical speeds must equal rotor_system + synchronous_roots computed here directly
    (1e-9: the same arithmetic), and the map's ends their limits:
    - soft: the lowest critical -> the bounce mode sqrt(2 k / m_total) (0.5 %: at 1e5 N/m the
      bearings are 500x softer than the shaft, whose flexibility lowers it by ~0.3 %);
    - stiff: the lowest criticals -> those of the shaft pinned at the bearings (0.2 %: at
      1e10 N/m the bearings are 200x stiffer than the shaft, 0.12 % measured)."""
    # the map is of the rotor on its bearings (grounded), not on the built-in pedestal support
    (tmp_path / "rotor.toml").write_text(reference_rotor_case_text())
    study = loads_study("""
[study]
name = "critical speed map"
case = "rotor.toml"
[vary]
"bearing[*].k_yy_n_per_m" = {logrange = [1e5, 1e10, 6], with = ["bearing[*].k_zz_n_per_m"]}
[run]
analyses = ["campbell"]
to_rpm = 30000
criticals = 3
""", base_dir=tmp_path)
    r = run_study(study, tmp_path / "out", workers=1)
    rows = read_table(r.table_path)
    assert len(rows) == 6 and all(x["status"] == "ok" for x in rows)
    assert (tmp_path / "out" / "critical_speed_map.png").stat().st_size > 10_000
    base = tomllib.loads(reference_rotor_case_text())
    ks = np.geomspace(1e5, 1e10, 6)
    for k, row in zip(ks, rows):
        assert float(row["bearing[*].k_yy_n_per_m"]) == pytest.approx(k, rel=1e-12)
        for b in base["bearing"]:
            b["k_yy_n_per_m"] = b["k_zz_n_per_m"] = float(k)
        direct = synchronous_roots(rotor_system(case_from_dict(base)), 30000 * RPM) / RPM
        got = [float(row[f"crit{i + 1}_rpm"]) for i in range(3) if row[f"crit{i + 1}_rpm"]]
        np.testing.assert_allclose(got, direct[:3], rtol=1e-9)
    # soft limit: total mass from the geometry (shaft sections + disk)
    case = case_from_dict(tomllib.loads(reference_rotor_case_text()))
    m_total = sum(s.material.density_kg_m3 * s.area_m2 * s.length_m for s in case.shaft) + sum(d.mass_kg for d in case.disks)
    bounce_rpm = np.sqrt(2 * 1e5 / m_total) / RPM
    assert float(rows[0]["crit1_rpm"]) == pytest.approx(bounce_rpm, rel=5e-3)
    pinned_rpm = _pinned_roots(case, 30000 * RPM) / RPM
    stiff = [float(rows[-1][f"crit{i + 1}_rpm"]) for i in range(2)]
    np.testing.assert_allclose(stiff, pinned_rpm[:2], rtol=2e-3)
    # the map rises monotonically from the soft to the stiff end
    c1 = [float(x["crit1_rpm"]) for x in rows]
    assert np.all(np.diff(c1) > 0)


def test_runup_points_write_mcap_logs_and_a_diverged_point_is_recorded(tmp_path):
    """Short coarse run-ups (6 segments, 0 -> 3000 rpm at 30000 rpm/s): one MCAP per point;
    a point with a too large RK4 step diverges, is recorded with its error, the sweep goes on."""
    from rotormj.record import read_log

    study = loads_study("""
[vary]
"bearing[*].k_yy_n_per_m" = {scale = [1, 2], with = ["bearing[*].k_zz_n_per_m"]}
"bearing[ib].c_yy_n_s_per_m" = {values = [1e3]}
[run]
analyses = ["runup"]
[run.runup]
stop_rpm = 3000
rate_rpm_per_s = 30000
segments = 6
record_rate_hz = 2000
""")
    r = run_study(study, tmp_path, workers=1, plots=False)
    rows = read_table(r.table_path)
    assert [x["status"] for x in rows] == ["ok", "ok"]
    for x in rows:
        log = read_log(tmp_path / x["log"])
        assert log.t_s.size == 200
        assert 0 < float(x["runup_peak_impeller_um"]) < 100
    bad = loads_study("""
[run]
analyses = ["runup"]
[run.runup]
stop_rpm = 3000
rate_rpm_per_s = 30000
segments = 6
record_rate_hz = 2500
timestep_s = 4e-4
""")
    r2 = run_study(bad, tmp_path / "bad", workers=1, plots=False)
    row = read_table(r2.table_path)[0]
    assert row["status"] == "failed" and "diverged" in row["error"]


def test_coupling_analysis_agrees_with_the_improved_model(tmp_path):
    """Reference pump on given chains: the improved model (rotor + the chains) and impedance
    coupling (rotor FRF + the chains' FRF) are the same system, so their peaks agree."""
    from tests.conftest import table4_case_text

    (tmp_path / "t4.toml").write_text(table4_case_text(beta_s=1e-5))
    (tmp_path / "s.toml").write_text('[study]\ncase = "t4.toml"\n[run]\nanalyses = ["unbalance", "coupling"]\n'
                                     'to_rpm = 6000\nspeeds = 40\nstations = ["impeller", "ob"]\n')
    from rotormj.sweep import load_study

    r = run_study(load_study(tmp_path / "s.toml"), tmp_path / "out", workers=1, plots=False)
    row = read_table(r.table_path)[0]
    assert row["status"] == "ok"
    for s in ("impeller", "ob"):
        assert float(row[f"coupled_peak_{s}_um"]) == pytest.approx(float(row[f"peak_{s}_um"]), rel=1e-6)
