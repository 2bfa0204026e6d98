"""DOF labels of the assembled system: station names always win over internal mesh labels."""

import numpy as np
import pytest

from rotormj.case.loader import loads_case, reference_case_text, reference_rotor_case_text
from rotormj.coupling.paths import coupled_receptance
from rotormj.errors import CaseError, DOFError
from rotormj.frf.core import FRF
from rotormj.rotor.assembly import rotor_system
from rotormj.rotor.mesh import mesh_case
from rotormj.supports.sources import support_frf

# Bearings named like the stations a UFF file yields (node k -> "n<k>"), the natural choice
# after reading one (issue 16, item 1).
RENAME = {"ib": "n1", "ob": "n2"}


def _renamed(text: str) -> str:
    for a, b in RENAME.items():
        text = text.replace(f'name = "{a}"', f'name = "{b}"')
    return text


def _relabel(labels):
    return tuple(RENAME.get(lab.split(".")[0], lab.split(".")[0]) + lab[lab.index("."):] for lab in labels)


def test_bearing_names_like_mesh_nodes_couple_like_any_other_name():
    """Renaming the bearings cannot change the physics: the coupled impeller receptance with
    bearings "n1", "n2" equals the one with "ib", "ob" (same support FRF, relabelled), to
    round-off.  Before the fix "n1" addressed shaft node 1 (x = 0.047 m) and the coupled
    resonances moved by a factor of 10."""
    text = reference_case_text()
    a, b = loads_case(text), loads_case(_renamed(text))
    f = np.linspace(5.0, 300.0, 120)
    sa = support_frf(a, f)
    sb = FRF(sa.freq_hz, sa.h, _relabel(sa.outputs), _relabel(sa.inputs))
    outs = ["impeller.y", "impeller.z", "ib.housing.y"]
    ha = coupled_receptance(a, f, outs, ["impeller.y"], support=sa).h
    hb = coupled_receptance(b, f, ["impeller.y", "impeller.z", "n1.housing.y"], ["impeller.y"], support=sb).h
    np.testing.assert_allclose(hb, ha, rtol=1e-9, atol=1e-12 * np.abs(ha).max())


def test_station_label_addresses_the_station_node():
    case = loads_case(_renamed(reference_rotor_case_text()))
    s = rotor_system(case)
    mesh = mesh_case(case)
    for name in RENAME.values():
        j = mesh.station_node[name]
        assert s.index(f"{name}.y")[0] == 4 * j
        np.testing.assert_allclose(s.node_x_m[j], case.named_positions()[name])


def test_mesh_node_labels_are_not_user_names():
    """``n5.y`` is not a station of the pump: an error, not shaft node 5; ``x=<m>.<dir>`` stays."""
    case = loads_case(reference_rotor_case_text())
    s = rotor_system(case)
    with pytest.raises(DOFError, match="unknown DOF 'n5.y'"):
        s.index("n5.y")
    assert s.index("x=0.85.z")[0] == s.index("impeller.z")[0]


def test_station_names_cannot_contain_dots():
    """A station "ib.housing" would make "ib.housing.y" mean two DOFs."""
    text = reference_rotor_case_text().replace('name = "impeller"', 'name = "ib.housing"')
    with pytest.raises(CaseError, match=r"disk\[0\]\.name"):
        loads_case(text)
