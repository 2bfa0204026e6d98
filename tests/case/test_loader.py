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


def test_simulation_shear_switch():
    """`[simulation] shear` (issue 11): default true, false builds the chain without shear; a
    non-boolean is refused naming the key; the writer keeps it."""
    base = reference_rotor_case_text()
    assert loads_case(base).simulation.shear is True
    off = loads_case(base + "\n[simulation]\nshear = false\n")
    assert off.simulation.shear is False
    assert loads_case(case_to_toml(off)).simulation.shear is False
    with pytest.raises(CaseError, match=r"simulation\.shear: expected true or false, got 'no'"):
        loads_case(base + "\n[simulation]\nshear = \"no\"\n")


# ----------------------------------------------------------------------------- bearing tables
def _table_case(bearing_lines: str) -> str:
    """The reference rotor with its in-board bearing replaced by ``bearing_lines``."""
    t = reference_rotor_case_text()
    i = t.index("[[bearing]]")
    j = t.index("[[bearing]]", i + 1)
    return t[:i] + "[[bearing]]\nname = \"ib\"\nposition_m = 0.25\n" + bearing_lines + "\n" + t[j:]


def test_bearing_table_parses_to_si_and_interpolates_linearly():
    c = loads_case(_table_case("speeds_rpm = [0.0, 3000.0, 6000.0]\nk_yy_n_per_m = [1.0e8, 1.2e8, 1.8e8]\n"
                               "k_zz_n_per_m = 2e8\nk_yz_n_per_m = [0.0, 1e7, 4e7]\nc_zy_n_s_per_m = [-10.0, -20.0, -30.0]\n"))
    b = c.bearings[0]
    assert b.speed_dependent and b.cross_coupled and b.outside_table == "error"
    np.testing.assert_allclose(b.speeds_rad_s, np.array([0.0, 3000.0, 6000.0]) * np.pi / 30, rtol=1e-15)
    # 4500 rpm is half way between the 2nd and 3rd table speeds
    k, cm = b.coefficients(4500 * np.pi / 30)
    np.testing.assert_allclose(k, [[1.5e8, 2.5e7], [0.0, 2e8]], rtol=1e-12)
    np.testing.assert_allclose(cm, [[0.0, 0.0], [-25.0, 0.0]], rtol=1e-12)
    # table ends exactly
    np.testing.assert_allclose(b.coefficients(0.0)[0], [[1e8, 0], [0, 2e8]])
    np.testing.assert_allclose(b.coefficients(6000 * np.pi / 30)[0], [[1.8e8, 4e7], [0, 2e8]], rtol=1e-12)
    with pytest.raises(CaseError, match=r"bearing 'ib'.*6500 rpm.*outside its coefficient table \(0 to 6000 rpm\)"):
        b.coefficients(6500 * np.pi / 30)


def test_bearing_table_hold_keeps_end_values():
    c = loads_case(_table_case('speeds_rpm = [1000.0, 2000.0]\nk_yy_n_per_m = [1e8, 2e8]\nk_zz_n_per_m = 2e8\noutside_table = "hold"\n'))
    b = c.bearings[0]
    assert b.coefficients(0.0)[0][0, 0] == 1e8 and b.coefficients(1e4)[0][0, 0] == 2e8


@pytest.mark.parametrize("lines, match", [
    ("speeds_rpm = [0.0, 1.0, 2.0, 3.0]\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8\nk_yz_n_per_m = [1.0, 2.0, 3.0]",
     r"bearing\[0\]\.k_yz_n_per_m: expected 4 values to match speeds_rpm, got 3"),
    ("speeds_rpm = [0.0, 2.0, 2.0]\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8",
     r"bearing\[0\]\.speeds_rpm: speeds must be strictly increasing, got 2 then 2 rpm"),
    ("speeds_rpm = [-1.0, 2.0]\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8", r"bearing\[0\]\.speeds_rpm\[0\]: must be >= 0"),
    ("k_yy_n_per_m = [1e8, 2e8]\nk_zz_n_per_m = 1e8", r"bearing\[0\]\.k_yy_n_per_m: a list of values needs speeds_rpm"),
    ("speeds_rpm = [0.0, 2.0]\nk_yy_n_per_m = [1e8, -2e8]\nk_zz_n_per_m = 1e8", r"bearing\[0\]\.k_yy_n_per_m\[1\]: must be > 0"),
    ("speeds_rpm = [0.0, 2.0]\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8\nc_zz_n_s_per_m = [1.0, -2.0]",
     r"bearing\[0\]\.c_zz_n_s_per_m\[1\]: must be >= 0"),
    ('speeds_rpm = [0.0, 2.0]\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8\noutside_table = "extrapolate"',
     r"bearing\[0\]\.outside_table: expected \"error\" or \"hold\""),
    ('k_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8\noutside_table = "hold"', r"bearing\[0\]\.outside_table: only applies to a coefficient table"),
    ("speeds_rpm = [0.0, 2.0]\nk_yy_n_per_m = 1e8\nk_zz_n_per_m = 1e8\nk_yz_n_per_m = [1.0, 'a']",
     r"bearing\[0\]\.k_yz_n_per_m\[1\]: expected a finite number"),
])
def test_bearing_table_errors_name_the_key(lines, match):
    with pytest.raises(CaseError, match=match):
        loads_case(_table_case(lines))


_coef = st.floats(1e6, 1e9, allow_nan=False)


@settings(max_examples=25, deadline=None)
# speeds in 0.1 rpm steps: distinct rpm values stay distinct in rad/s (5e-324 rpm did not)
@given(speeds=st.lists(st.integers(0, 200000).map(lambda i: i / 10), min_size=1, max_size=6, unique=True),
       data=st.data(), hold=st.booleans())
def test_round_trip_bearing_tables(speeds, data, hold):
    speeds = sorted(speeds)
    ns = len(speeds)
    lines = f"speeds_rpm = {speeds!r}\n"
    for key in ("k_yy_n_per_m", "k_yz_n_per_m", "k_zy_n_per_m", "k_zz_n_per_m",
                "c_yy_n_s_per_m", "c_yz_n_s_per_m", "c_zy_n_s_per_m", "c_zz_n_s_per_m"):
        kind = data.draw(st.sampled_from(["list", "scalar", "absent"] if key[2] != key[3] else ["list", "scalar"]))
        if kind == "list":
            lines += f"{key} = {data.draw(st.lists(_coef, min_size=ns, max_size=ns))!r}\n"
        elif kind == "scalar":
            lines += f"{key} = {data.draw(_coef)!r}\n"
    if hold:
        lines += 'outside_table = "hold"\n'
    c = loads_case(_table_case(lines))
    c2 = loads_case(case_to_toml(c))
    assert c2 == c
    np.testing.assert_array_equal(c2.bearings[0].speeds_rpm, speeds)
