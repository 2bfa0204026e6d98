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
