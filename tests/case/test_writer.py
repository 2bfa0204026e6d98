"""The case writer keeps the user's numbers readable (issue 16, item 10)."""

import json

import pytest
from click.testing import CliRunner

from rotormj.case.loader import load_case, loads_case
from rotormj.case.writer import case_to_toml
from rotormj.cli import _expand_multi, cli


def test_numbers_written_as_users_write_them():
    c = load_case("compressor")
    text = case_to_toml(c)
    assert "youngs_modulus_pa = 2.07e11" in text and "207000000000.0" not in text
    assert loads_case(text, source_path=c.source_path) == c      # exact round trip


def test_speed_and_synchronous_exclude_each_other():
    r = CliRunner().invoke(cli, _expand_multi(["frf", "--speed-rpm", "9000", "--synchronous", "--lines", "10"]))
    assert r.exit_code == 2 and "exclude each other" in r.output


def test_rotation_receptance_units():
    r = CliRunner().invoke(cli, _expand_multi(["frf", "--out", "impeller.ry", "--in", "impeller.y", "--lines", "20",
                                               "--model", "rotor"]))
    assert r.exit_code == 0 and "rad/N" in r.output and " m/N" not in r.output
