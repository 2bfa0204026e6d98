"""rotormj.run_up: speed profiles, kept samples, and what an interrupt or a divergence leaves."""

import numpy as np
import pytest

import rotormj


@pytest.fixture(scope="module")
def case():
    from tests.conftest import table4_case_text

    return rotormj.load_case(table4_case_text(beta_s=3e-4))


def test_speed_profile_follows_the_options(case):
    r = case.runup
    assert rotormj.speed_profile(case).duration_s == pytest.approx((r.stop_rpm - r.start_rpm) / r.rate_rpm_per_s
                                                                     + r.dwell_s)
    p = rotormj.speed_profile(case, dwell_rpm=1800, duration_s=0.5)
    np.testing.assert_array_equal(p.rpm, [1800, 1800])
    np.testing.assert_array_equal(p.times_s, [0, 0.5])
    p = rotormj.speed_profile(case, coast_down=True, from_rpm=500, to_rpm=2500, rate_rpm_per_s=1000)
    np.testing.assert_array_equal(p.rpm, [2500, 500])
    with pytest.raises(rotormj.RotormjError, match="rate_rpm_per_s: expected a number > 0, got 0"):
        rotormj.speed_profile(case, rate_rpm_per_s=0)


def test_an_interrupt_leaves_a_complete_log_and_says_so(case, tmp_path):
    calls = []

    def progress(t_s, rpm, frac):
        calls.append(t_s)
        raise KeyboardInterrupt  # as Ctrl-C during the first block

    with pytest.raises(KeyboardInterrupt) as e:
        rotormj.run_up(case, from_rpm=1000, to_rpm=1300, rate_rpm_per_s=3000, segments=6, output=tmp_path / "i.mcap",
                       progress=progress)
    res = e.value.result
    assert res.status == "interrupted" and res.to_dict()["status"] == "interrupted"
    log = rotormj.read_log(tmp_path / "i.mcap")  # indexed and readable: the recorder finished the file
    assert 0 < log.n_samples < 1000 and log.t_s[-1] <= calls[0] + 1e-9


def test_a_divergence_raises_with_the_result_the_cli_prints(case, tmp_path):
    import json

    from click.testing import CliRunner

    from rotormj.api.run_up import TIMING_KEYS
    from rotormj.cli import cli

    # an RK4 step 30x the stable one (1e-4 s here): the run blows up within a few steps
    opts = dict(from_rpm=1000, to_rpm=1300, rate_rpm_per_s=3000, segments=6, timestep_s=3e-3, record_rate_hz=1 / 3e-3)
    with pytest.raises(rotormj.SimulationError, match="simulation diverged") as e:
        # keep_arrays=False as the CLI: a diverged run's duration_s then counts steps, not samples
        rotormj.run_up(case, output=tmp_path / "a.mcap", keep_arrays=False, **opts)
    api = e.value.result.to_dict()
    assert api["status"] == "diverged" and "diverged" in api["error"]
    f = tmp_path / "c.toml"
    f.write_text(case.source_text)
    r = CliRunner().invoke(cli, ["run-up", str(f), "--from-rpm", "1000", "--to-rpm", "1300", "--rate-rpm-per-s", "3000",
                                 "--segments", "6", "--timestep-s", "3e-3", "--record-rate-hz", str(1 / 3e-3),
                                 "-o", str(tmp_path / "c.mcap"), "--json"])
    assert r.exit_code == 1
    doc = json.loads(r.stdout)
    for d in (api, doc):
        for k in (*TIMING_KEYS, "log"):
            d.pop(k, None)
    assert doc == api
