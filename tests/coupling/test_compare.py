"""``compare`` shows only comparisons between two different paths (issue 16, item 7)."""

from rotormj.coupling.compare import compare_paths
from tests.supports.test_fitting import symmetric_support_case


def test_chains_support_has_no_improved_vs_full_check(table4_case):
    """For a chains support the rotor on its chains is both the full system and the improved
    model: "improved vs full" would compare a system with itself (5e-11 % on issue 16's case)."""
    out = compare_paths(table4_case, lines=60, to_rpm=3000.0, elements_per_shaft=12)
    assert out["reference"] == "full" and out["paths"]["improved"] is None
    for d in out["frf"].values():
        assert "improved" not in d["paths"] and d["paths"]["coupled"]["max_rel_error"] < 1e-8


def test_frf_support_has_no_coupled_vs_itself_plot(tmp_path):
    out = compare_paths(symmetric_support_case(), lines=60, to_rpm=3000.0, plot_dir=tmp_path, elements_per_shaft=12)
    assert out["reference"] == "coupled" and out["paths"]["full"] is None
    assert not list(tmp_path.glob("figure5_*")) and len(list(tmp_path.glob("figure6_improved_vs_coupled_*"))) == 2
