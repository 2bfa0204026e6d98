"""Study files: parameter syntax, point generation, errors, point keys, robustness."""

import json

import numpy as np
import pytest

from rotormj.sweep import StudyError, load_study, loads_study, parse_path, run_study
from rotormj.sweep.results import read_table

LINEAR = '[run]\nanalyses = ["campbell", "unbalance"]\nto_rpm = 8000\nspeeds = 60\n'


def test_parse_path():
    assert parse_path("bearing[ib].k_yy_n_per_m") == [("bearing", "ib"), ("k_yy_n_per_m", None)]
    assert parse_path('support.chains."ib.y".stiffness_n_per_m') == [("support", None), ("chains", None), ("ib.y", None),
                                                                      ("stiffness_n_per_m", None)]
    assert parse_path("unbalance[0].phase_deg") == [("unbalance", "0"), ("phase_deg", None)]
    with pytest.raises(StudyError, match="cannot parse"):
        parse_path("bearing[ib]..k")


def test_grid_of_deterministic_crossed_with_zipped_draws():
    s = loads_study("""
[study]
seed = 7
[vary]
"bearing[ib].k_yy_n_per_m" = {scale = [0.5, 1, 2]}
"bearing[ob].k_zz_n_per_m" = {values = [1e8, 2e8]}
"unbalance[0].phase_deg" = {uniform = [0, 360], samples = 4}
"unbalance[0].magnitude_kg_m" = {normal = [7e-4, 1e-5], samples = 4}
""")
    pts = s.points()
    assert len(pts) == 3 * 2 * 4
    # grid: the last deterministic parameter fastest; the draws zipped (same 4 at every grid point)
    assert [p.params["bearing[ib].k_yy_n_per_m"] for p in pts[:8]] == [0.5] * 8
    assert [p.params["bearing[ob].k_zz_n_per_m"] for p in pts[:8]] == [1e8] * 4 + [2e8] * 4
    ph = [p.params["unbalance[0].phase_deg"] for p in pts]
    assert ph[:4] == ph[4:8] and len(set(ph[:4])) == 4 and all(0 <= x < 360 for x in ph)
    # scale multiplies the base value (2.76e8, reference case)
    assert pts[0].applied["bearing[0].k_yy_n_per_m"] == pytest.approx(1.38e8)
    # the same seed gives the same draws; another seed others
    again = loads_study("""
[study]
seed = 7
[vary]
"unbalance[0].phase_deg" = {uniform = [0, 360], samples = 4}
""")
    assert [p.params["unbalance[0].phase_deg"] for p in again.points()] == ph[:4]  # per-parameter streams
    other = loads_study('[study]\nseed = 8\n[vary]\n"unbalance[0].phase_deg" = {uniform = [0, 360], samples = 4}\n')
    assert [p.params["unbalance[0].phase_deg"] for p in other.points()] != ph[:4]


def test_ranges_zip_wildcards_and_chains():
    s = loads_study("""
[study]
combine = "zip"
[vary]
"bearing[*].k_yy_n_per_m" = {logrange = [1e7, 1e9, 3], with = ["bearing[*].k_zz_n_per_m"]}
"disk[impeller].mass_kg" = {range = [50, 60, 3]}
""")
    pts = s.points()
    assert len(pts) == 3
    assert pts[1].applied == {"bearing[0].k_yy_n_per_m": pytest.approx(1e8), "bearing[1].k_yy_n_per_m": pytest.approx(1e8),
                              "bearing[0].k_zz_n_per_m": pytest.approx(1e8), "bearing[1].k_zz_n_per_m": pytest.approx(1e8),
                              "disk[0].mass_kg": 55.0}
    assert len(loads_study("").points()) == 1  # an empty study: one point, the base case


def test_support_chain_scaling(tmp_path):
    from tests.conftest import table4_case_text

    (tmp_path / "t4.toml").write_text(table4_case_text())
    (tmp_path / "study.toml").write_text('[study]\ncase = "t4.toml"\n[vary]\n'
                                         '"support.chains.\\"ib.y\\".stiffness_n_per_m" = {scale = [0.5, 2]}\n')
    s = load_study(tmp_path / "study.toml")
    pts = s.points()
    assert pts[0].applied['support.chains."ib.y".stiffness_n_per_m'] == pytest.approx([3.12e8, 3.115e8, 1.035e9, 6.15e8, 4.82e9, 2.34e10])
    assert "stiffness_n_per_m = [1.248e9" in pts[1].case_toml  # the writer keeps 1.248e9 (issue 16)


@pytest.mark.parametrize("body, match", [
    ('"bearing[ib].k_yyy_n_per_m" = {scale = [2]}', r"bearing\[ib\].k_yyy_n_per_m.*did you mean 'k_yy_n_per_m'"),
    ('"bearing[ix].k_yy_n_per_m" = {scale = [2]}', r"no bearing named 'ix'; did you mean 'ib'"),
    ('"bearings[ib].k_yy_n_per_m" = {scale = [2]}', r"no 'bearings'; did you mean 'bearing'"),
    ('"unbalance[3].phase_deg" = {values = [1]}', "index out of range"),
    ('"unbalance[0].phase_deg" = {uniform = [0, 360]}', "samples"),
    ('"unbalance[0].phase_deg" = {uniform = [0, 360], samples = 3}\n"disk[0].mass_kg" = {normal = [50, 1], samples = 4}', "same samples"),
    ('"unbalance[0].phase_deg" = {scales = [1]}', "did you mean 'scale'"),
    ('"bearing[ib].c_yy_n_s_per_m" = {scale = [2]}', "nothing to scale"),
])
def test_bad_parameters_name_the_key(body, match):
    with pytest.raises(StudyError, match=match) as ei:
        loads_study("[vary]\n" + body)
    assert str(ei.value).startswith("vary")


def test_bare_key_hint_and_unknown_run_keys():
    with pytest.raises(StudyError, match=r"\[vary\] table"):
        loads_study('[bearing.ib]\nk = 1\n')
    with pytest.raises(StudyError, match=r"not valid TOML.*\[vary\] table"):
        loads_study('bearing[ib].k_yy_n_per_m = {scale = [1, 2]}\n')
    with pytest.raises(StudyError, match="did you mean 'campbell'"):
        loads_study('[run]\nanalyses = ["campbel"]\n')
    with pytest.raises(StudyError, match="run.to_rmp: unknown key; did you mean 'to_rpm'"):
        loads_study('[run]\nto_rmp = 1\n')


def test_new_optional_key_is_allowed():
    s = loads_study('[vary]\n"bearing[*].c_yy_n_s_per_m" = {values = [0, 1e3]}\n')
    assert "c_yy_n_s_per_m = 1000.0" in s.points()[1].case_toml


def test_keys_are_stable_and_depend_on_case_and_options():
    a = loads_study('[vary]\n"bearing[ib].k_yy_n_per_m" = {scale = [1, 2]}\n' + LINEAR).points()
    b = loads_study('[vary]\n"bearing[ib].k_yy_n_per_m" = {values = [2.76e8, 5.52e8]}\n' + LINEAR).points()
    assert [p.key for p in a] == [p.key for p in b]  # same cases, same key (independent of how they were named)
    c = loads_study('[vary]\n"bearing[ib].k_yy_n_per_m" = {scale = [1, 2]}\n' + LINEAR.replace("60", "61")).points()
    assert a[0].key != c[0].key


def test_failed_point_is_recorded_and_resume_skips_done(tmp_path):
    study = loads_study('[vary]\n"bearing[ib].k_yy_n_per_m" = {values = [-1.0, 2e8, 3e8]}\n' + LINEAR)
    seen = []
    r = run_study(study, tmp_path, workers=1, plots=False, progress=lambda d, t, e: seen.append((d, t)))
    assert (r.computed, r.failed, r.skipped) == (3, 1, 0)
    assert seen[0] == (0, 3) and seen[-1] == (3, 3)
    rows = read_table(r.table_path)
    assert rows[0]["status"] == "failed" and "bearing[0].k_yy_n_per_m: must be > 0" in rows[0]["error"]
    assert rows[1]["status"] == "ok" and float(rows[1]["crit1_rpm"]) > 0
    assert len(list((tmp_path / "points").glob("*.json"))) == 3
    first = r.table_path.read_text()
    r2 = run_study(study, tmp_path, workers=1, plots=False)
    assert (r2.computed, r2.skipped) == (0, 3)
    assert r2.table_path.read_text() == first
    # a study interrupted half-way: the points already on disk are skipped
    bigger = loads_study('[vary]\n"bearing[ib].k_yy_n_per_m" = {values = [-1.0, 2e8, 3e8, 4e8]}\n' + LINEAR)
    r3 = run_study(bigger, tmp_path, workers=1, plots=False)
    assert (r3.computed, r3.skipped) == (1, 3)


def test_interrupt_keeps_finished_points(tmp_path):
    study = loads_study('[vary]\n"bearing[ib].k_yy_n_per_m" = {scale = [1, 2, 3, 4]}\n' + LINEAR)

    def cb(done, total, eta):
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as ei:
        run_study(study, tmp_path, workers=1, progress=cb)
    run = ei.value.args[0]
    assert run.interrupted and len(read_table(run.table_path)) == 2
    r = run_study(study, tmp_path, workers=1, plots=False)
    assert (r.computed, r.skipped) == (2, 2)


def test_api684_rules():
    from rotormj.sweep import api684_amplitude_limit_um, api684_required_margin_pct

    # the review's rule (one implementation, rotormj.api684): API 684 / API 617 form
    from rotormj.review import required_margin_pct

    assert api684_required_margin_pct is required_margin_pct
    assert api684_required_margin_pct(2.0, False) == 0.0
    assert api684_required_margin_pct(3.0, False) == pytest.approx(10 + 17 * (1 - 1 / 1.5))
    assert api684_required_margin_pct(3.0, True) == pytest.approx(17 * (1 - 1 / 1.5))
    assert api684_required_margin_pct(5.0, False) == pytest.approx(10 + 17 * (1 - 1 / 3.5))
    assert api684_required_margin_pct(5.0, True) == pytest.approx(17 * (1 - 1 / 3.5))
    assert api684_required_margin_pct(float("inf"), True) == 16.0 and api684_required_margin_pct(float("inf"), False) == 26.0
    assert api684_amplitude_limit_um(12000) == pytest.approx(25.4) and api684_amplitude_limit_um(1800) == 25.4
    assert api684_amplitude_limit_um(48000) == pytest.approx(12.7)


def test_half_power_af_of_a_single_dof_resonance():
    """|H| of a 1-DOF oscillator with zeta = 0.05: AF = 1 / (2 zeta) = 10 (to O(zeta^2))."""
    from rotormj.sweep.run import half_power_af

    z = 0.05
    r = np.linspace(0.5, 1.5, 4001)
    amp = 1 / np.sqrt((1 - r**2) ** 2 + (2 * z * r) ** 2)
    assert half_power_af(r * 1000, amp, int(np.argmax(amp))) == pytest.approx(10.0, rel=0.01)
    assert np.isnan(half_power_af(r[:2100] * 1000, amp[:2100] * 0 + np.r_[amp[:2100]], 2099))
