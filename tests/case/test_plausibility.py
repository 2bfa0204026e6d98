"""Unit slips are warned about, with the value and the likely slip (issue 16, item 8)."""

import warnings

import pytest

from rotormj.case.loader import loads_case, reference_case_text, reference_rotor_case_text
from rotormj.errors import PlausibilityWarning


def test_diameter_in_mm_is_warned_with_the_slip():
    text = reference_rotor_case_text().replace("outer_diameter_m = 0.11724", "outer_diameter_m = 117.24")
    with pytest.warns(PlausibilityWarning, match=r"shaft\[4\]\.outer_diameter_m = 117\.24 m .*mm instead of m\? "
                                                  r"\(117\.24 x 0\.001 = 0\.11724\)"):
        loads_case(text)


def test_whole_case_in_mm_and_mpa_is_warned():
    text = (reference_rotor_case_text().replace("density_kg_m3 = 7860.0", "density_kg_m3 = 7.86")
            .replace("youngs_modulus_pa = 1.92e11", "youngs_modulus_pa = 192000.0"))
    with pytest.warns(PlausibilityWarning) as rec:
        loads_case(text)
    msgs = " | ".join(str(w.message) for w in rec)
    assert "g/cm3 instead of kg/m3" in msgs and "MPa (N/mm2) instead of Pa" in msgs


def test_built_in_cases_are_plausible():
    with warnings.catch_warnings():
        warnings.simplefilter("error", PlausibilityWarning)
        loads_case(reference_case_text())
        from rotormj.case.loader import load_case

        load_case("compressor")
