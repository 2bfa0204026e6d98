"""Case files: the reference case, every validation error, TOML round trip."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotormj.case.loader import load_case, load_reference_case, loads_case, reference_case_text, reference_rotor_case_text
from rotormj.case.writer import case_to_toml
from rotormj.errors import CaseError
from tests.conftest import table4_case_text


def test_reference_case_matches_shared_readme():
    c = load_reference_case()
    assert c.name == "16x14-16 double-suction pump"
    assert c.rated_speed_rpm == 1800.0
    assert c.length_m == pytest.approx(1.56)
    assert [b.name for b in c.bearings] == ["ib", "ob"]
    assert c.bearings[0].k_n_per_m[0, 0] == 2.76e8 and c.bearings[1].k_n_per_m[1, 1] == 5.03e8
    d = c.disks[0]
    assert (d.mass_kg, d.polar_inertia_kg_m2, d.diametral_inertia_kg_m2, d.position_m) == (53.9, 0.968, 0.750, 0.85)
    assert c.materials["steel"].youngs_modulus_pa == 1.92e11
    assert c.unbalances[0].magnitude_kg_m == 7.1e-4
    assert c.support.source == "pedestal" and c.support.combine == "coupled"  # issue 3: the default support


def _bad(old: str, new: str) -> str:
    text = reference_case_text()
    assert old in text, old
    return text.replace(old, new, 1)


@pytest.mark.parametrize("old,new,match", [
    ("outer_diameter_m = 0.11724", "outer_diameter_m = -0.1", r"shaft\[4\]\.outer_diameter_m: must be > 0, got -0\.1"),
    ("outer_diameter_m = 0.080", "outer_diamter_m = 0.080", r"shaft\[0\]\.outer_diamter_m: unknown key; did you mean 'outer_diameter_m'\?"),
    ('material = "steel"', 'material = "steal"', r"shaft\[0\]\.material: no material 'steal'; did you mean 'steel'\?"),
    ("position_m = 0.85                        # (C)\nmass_kg", "position_m = 1.9\nmass_kg", r"disk\[0\]\.position_m: 1\.9 m is outside the shaft \(0 to 1\.56 m\)"),
    ("position_m = 1.45", "position_m = 0.25", r"bearing\[1\]\.position_m: two bearings at one place"),
    ('name = "ob"', 'name = "ib"', r"bearing\[1\]\.name: duplicate name 'ib'"),
    ("mass_kg = 53.9", 'mass_kg = "heavy"', r"disk\[0\]\.mass_kg: expected a number, got str"),
    ("mass_kg = 53.9", "mass_kg = -53.9", r"disk\[0\]\.mass_kg: must be > 0"),
    ("rated_speed_rpm = 1800.0", "rated_speed = 1800.0", r"case\.rated_speed: unknown key; did you mean 'rated_speed_rpm'\?"),
    ("poisson_ratio = 0.3", "poisson_ratio = 0.7", r"materials\.steel\.poisson_ratio: must be in \(-1, 0\.5\)"),
    ("k_yy_n_per_m = 2.76e8", "k_yy_n_per_m = nan", r"bearing\[0\]\.k_yy_n_per_m: must be finite"),
    ("[[disk]]", "[disk]", r"disk: use \[\[disk\]\]"),
])
def test_errors_name_the_key(old, new, match):
    with pytest.raises(CaseError, match=match):
        loads_case(_bad(old, new))


def test_missing_required_and_bad_toml(tmp_path):
    with pytest.raises(CaseError, match=r"shaft: required key is missing"):
        loads_case('[case]\nname = "x"\n[materials.s]\ndensity_kg_m3 = 1.0\nyoungs_modulus_pa = 1.0\npoisson_ratio = 0.3\n')
    with pytest.raises(CaseError, match="not valid TOML"):
        loads_case("[case\nname=1")
    with pytest.raises(CaseError, match="not found"):
        load_case(tmp_path / "nope.toml")


def test_support_errors():
    base = reference_rotor_case_text()
    with pytest.raises(CaseError, match=r"support\.source: expected one of chains, modal, frf, pedestal, network, got 'chain'; did you mean 'chains'\?"):
        loads_case(base + '[support]\nsource = "chain"\n')
    t = table4_case_text()
    with pytest.raises(CaseError, match=r'support\.chains\."ib\.y"\.stiffness_n_per_m: expected 6 values'):
        loads_case(t.replace("stiffness_n_per_m = [624000000.0, ", "stiffness_n_per_m = [", 1))
    with pytest.raises(CaseError, match=r'support\.chains\."ib\.y"\.mass_kg\[0\]: must be > 0, got -36'):
        loads_case(t.replace("mass_kg = [36.0", "mass_kg = [-36.0", 1))
    with pytest.raises(CaseError, match=r"missing chains for ob\.z"):
        cut = t[: t.index('[support.chains."ob.z"]')]
        loads_case(cut)
    with pytest.raises(CaseError, match=r"no bearing direction 'ib\.x'"):
        loads_case(t.replace('[support.chains."ib.y"]', '[support.chains."ib.x"]', 1))


def test_round_trip_reference_and_table4():
    for text in (reference_case_text(), reference_rotor_case_text(), table4_case_text(beta_s=1e-5)):
        c = loads_case(text)
        assert loads_case(case_to_toml(c)) == c


@settings(max_examples=25, deadline=None)
@given(n=st.integers(1, 5), seed=st.integers(0, 2**31 - 1), phase=st.floats(-720, 720))
def test_round_trip_random_cases(n, seed, phase):
    rng = np.random.default_rng(seed)
    text = "[case]\nname = 'rnd'\nrated_speed_rpm = 1000.0\n[materials.m]\ndensity_kg_m3 = 7000.0\nyoungs_modulus_pa = 2e11\nshear_modulus_pa = 8e10\n"
    length = 0.0
    for i in range(n):
        L = float(rng.uniform(0.01, 1))
        text += f"[[shaft]]\nlength_m = {L!r}\nouter_diameter_m = {float(rng.uniform(0.02, 0.3))!r}\nmaterial = 'm'\nname = 's{i}'\n"
        length += L
    text += f"[[bearing]]\nname = 'a'\nposition_m = {length * 0.1!r}\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 2e8\nk_yz_n_per_m = -3e6\nc_zz_n_s_per_m = 5e3\n"
    text += f"[[unbalance]]\nposition_m = {length * 0.5!r}\nmagnitude_kg_m = 1e-4\nphase_deg = {phase!r}\n"
    c = loads_case(text)
    c2 = loads_case(case_to_toml(c))
    assert c2 == c
    assert math.isclose(c2.unbalances[0].phase_rad, math.radians(phase), rel_tol=1e-15, abs_tol=1e-15)
