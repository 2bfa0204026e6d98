"""The built-in example cases ship complete (package data) and differ where it matters."""

import numpy as np

from rotormj.case.loader import BUILTIN_CASES, builtin_case_path, load_case
from rotormj.supports.sources import support_frf


def test_compressor_case_is_what_it_claims():
    c = load_case("compressor")
    assert builtin_case_path("compressor").with_name("compressor_support.uff").is_file()
    # hollow section, overhung disks outside the bearing span, cross-coupled tables
    assert any(s.inner_diameter_m > 0 for s in c.shaft)
    x_b = sorted(b.position_m for b in c.bearings)
    assert any(d.position_m < x_b[0] for d in c.disks) and any(d.position_m > x_b[-1] for d in c.disks)
    assert all(b.speed_dependent and b.cross_coupled for b in c.bearings)
    # the UFF file's numbered nodes 11, 12 are the bearings by the case's node map
    assert c.support.source == "frf" and c.support.nodes == {11: "de", 12: "nde"}
    h = support_frf(c, np.array([10.0, 50.0]))
    assert h.outputs == ("de.y", "nde.y", "de.z", "nde.z") and np.all(np.abs(h.h[:, 0, 0]) > 0)
    assert c.runup.stop_rpm == 1.25 * c.max_continuous_speed_rpm


def test_builtin_names_load():
    for name in BUILTIN_CASES:
        assert load_case(name).name
