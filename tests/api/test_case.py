"""rotormj.load_case (file, text, dict) and rotormj.with_values (the sweeps' parameter paths)."""

import tomllib

import numpy as np
import pytest

import rotormj
from rotormj.case.loader import load_case as load_file, loads_case, reference_case_text


def test_load_case_file_text_dict_agree(tmp_path):
    text = reference_case_text()
    f = tmp_path / "pump.toml"
    f.write_text(text)
    ref = load_file(None)
    for src in (None, f, str(f), text, tomllib.loads(text)):
        c = rotormj.load_case(src)
        assert c == ref, type(src)
        # every loaded case carries TOML text (a run-up attaches it to its log)
        assert loads_case(c.source_text) == ref


def test_load_case_errors_name_the_key(tmp_path):
    with pytest.raises(rotormj.CaseError, match=r"case file '.*nope.toml' not found"):
        rotormj.load_case(tmp_path / "nope.toml")
    bad = tomllib.loads(reference_case_text())
    bad["bearing"][0]["k_yy_n_per_mm"] = 1.0
    with pytest.raises(rotormj.CaseError, match=r"bearing\[0\]\.k_yy_n_per_mm: unknown key; did you mean 'k_yy_n_per_m'"):
        rotormj.load_case(bad)
    with pytest.raises(rotormj.CaseError, match="not valid TOML"):
        rotormj.load_case("[case\nname = 1")
    with pytest.raises(rotormj.CaseError, match="expected a case file path, TOML text, a dict or a Case, got int"):
        rotormj.load_case(3)


def test_with_values_equals_editing_the_toml():
    # independent path: the same change made by editing the case file's text
    text = reference_case_text()
    name_ib = tomllib.loads(text)["bearing"][0]["name"]
    edited = text.replace("k_yy_n_per_m = 2.76e8", "k_yy_n_per_m = 123456789.0", 1)  # the first [[bearing]]
    assert edited != text
    expect = loads_case(edited)
    got = rotormj.with_values(None, {f"bearing[{name_ib}].k_yy_n_per_m": 123456789.0})
    assert got == expect and got != load_file(None)
    # numpy scalars are accepted as values
    assert rotormj.with_values(None, {"bearing[0].k_yy_n_per_m": np.float64(123456789.0)}) == expect


def test_with_values_scale_every_bearing_and_leaves_the_base_alone():
    base = rotormj.load_case(None)
    got = rotormj.with_values(base, scale={"bearing[*].k_zz_n_per_m": 0.5})
    for b0, b1 in zip(base.bearings, got.bearings):
        np.testing.assert_allclose(b1.k_n_per_m[1, 1], 0.5 * b0.k_n_per_m[1, 1], rtol=1e-15)
        np.testing.assert_array_equal(b1.k_n_per_m[0, 0], b0.k_n_per_m[0, 0])
    assert base == load_file(None)  # the base case is unchanged
    # values and scale combine: set, then scale
    both = rotormj.with_values(base, {"bearing[0].k_zz_n_per_m": 1e8}, scale={"bearing[0].k_zz_n_per_m": 3.0})
    assert both.bearings[0].k_n_per_m[1, 1] == pytest.approx(3e8, rel=1e-15)


def test_with_values_changes_the_physics():
    # stiffer bearings raise the first mode (Rayleigh: more stiffness, same mass); the shaft is
    # the softer spring here, so 4x bearing stiffness moves 99.2 Hz by only ~2.5 %
    base = rotormj.modal(modes=1, model="rotor").frequency_hz[0, 0]
    stiff = rotormj.with_values(None, scale={"bearing[*].k_yy_n_per_m": 4.0, "bearing[*].k_zz_n_per_m": 4.0})
    assert rotormj.modal(stiff, modes=1, model="rotor").frequency_hz[0, 0] > base * 1.01


def test_with_values_errors_name_the_path():
    with pytest.raises(rotormj.CaseError, match=r"bearing\[ix\]\.k_yy_n_per_m: no bearing named 'ix'; did you mean 'ib'"):
        rotormj.with_values(None, {"bearing[ix].k_yy_n_per_m": 1e8})
    with pytest.raises(rotormj.CaseError, match=r"bearing\[0\]\.k_yy_n_per_mm: unknown key; did you mean 'k_yy_n_per_m'"):
        rotormj.with_values(None, {"bearing[0].k_yy_n_per_mm": 1e8})
    with pytest.raises(rotormj.CaseError, match=r"bearing\[0\]\.k_yy_n_per_m: must be > 0"):
        rotormj.with_values(None, {"bearing[0].k_yy_n_per_m": -1e8})
    with pytest.raises(rotormj.CaseError, match=r"disk\[9\]\.mass_kg: .*index out of range"):
        rotormj.with_values(None, {"disk[9].mass_kg": 1.0})
    with pytest.raises(rotormj.CaseError, match="scale factor: expected a finite number"):
        rotormj.with_values(None, scale={"disk[0].mass_kg": float("nan")})


from hypothesis import given, settings
from hypothesis import strategies as st

_BASE = rotormj.load_case(None)
_PATHS = {"bearing[ib].k_zz_n_per_m": lambda c: c.bearings[0].k_n_per_m[1, 1],
          "bearing[ob].k_yy_n_per_m": lambda c: c.bearings[1].k_n_per_m[0, 0],
          "disk[impeller].polar_inertia_kg_m2": lambda c: c.disks[0].polar_inertia_kg_m2,
          "disk[0].mass_kg": lambda c: c.disks[0].mass_kg,
          "unbalance[0].magnitude_kg_m": lambda c: c.unbalances[0].magnitude_kg_m}


@settings(max_examples=25, deadline=None)
@given(path=st.sampled_from(sorted(_PATHS)), factor=st.floats(0.01, 100.0))
def test_scaling_is_setting_the_scaled_value(path, factor):
    get = _PATHS[path]
    scaled = rotormj.with_values(_BASE, scale={path: factor})
    assert scaled == rotormj.with_values(_BASE, {path: get(_BASE) * factor})
    assert get(scaled) == pytest.approx(get(_BASE) * factor, rel=1e-15)
    # a changed case survives its own TOML (what a run-up attaches to its log)
    assert loads_case(scaled.source_text) == scaled


def test_a_key_the_case_file_leaves_out_can_be_set_not_scaled():
    # as in a study: the built-in file gives no bearing damping, so there is nothing to scale
    with pytest.raises(rotormj.CaseError, match=r"bearing\[ob\]\.c_yy_n_s_per_m: .*nothing to scale"):
        rotormj.with_values(None, scale={"bearing[ob].c_yy_n_s_per_m": 2.0})
    c = rotormj.with_values(None, {"bearing[ob].c_yy_n_s_per_m": 1500.0})
    assert c.bearings[1].c_n_s_per_m[0, 0] == 1500.0


def test_a_replaced_case_is_edited_as_it_is_not_as_its_stale_text():
    base = rotormj.load_case(None)
    renamed = base.replace(name="other pump")  # source_text still says the old name
    got = rotormj.with_values(renamed, {"disk[0].mass_kg": 60.0})
    assert got.name == "other pump" and got.disks[0].mass_kg == 60.0


def test_relative_support_file_still_resolves_after_a_change(tmp_path, monkeypatch):
    from rotormj.case.loader import reference_rotor_case_text
    from rotormj.frf.io import write_csv
    from rotormj.supports.sources import support_frf

    d = tmp_path / "cases"
    d.mkdir()
    write_csv(support_frf(load_file(None), np.linspace(1, 300, 300)), d / "support.csv")
    (d / "pump.toml").write_text(reference_rotor_case_text() + '\n[support]\nsource = "frf"\nfile = "support.csv"\n')
    monkeypatch.chdir(tmp_path)  # elsewhere than the case file
    c = rotormj.with_values(d / "pump.toml", {"disk[0].mass_kg": 60.0})
    assert c.support.frf_file == str(d / "support.csv") and c.disks[0].mass_kg == 60.0
