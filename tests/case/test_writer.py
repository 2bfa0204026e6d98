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


USER_LINES = """# my pump, as I keep it: comments and number spellings must survive --write-case
[case]
name = "user pump"   # the name I use
rated_speed_rpm = 1.78e3
"""


def _user_case(tmp_path):
    """The reference pump's file with the user's own comments and spellings added."""
    from rotormj.case.loader import builtin_case_path

    text = builtin_case_path("reference_pump").read_text()
    body = text.split("[materials", 1)[1]
    assert "youngs_modulus_pa = 1.92e11 " in body
    body = body.replace("youngs_modulus_pa = 1.92e11 ", "youngs_modulus_pa = 1.920e11  # steel, as I spell it ")
    p = tmp_path / "pump.toml"
    p.write_text(USER_LINES + "\n[materials" + body)
    return p


@pytest.mark.parametrize("equivalent", ["chains", "network"])
def test_write_case_keeps_the_users_comments_and_numbers(tmp_path, equivalent):
    """Issue 16 item 10: --write-case dropped comments and rewrote numbers (2.07e11 as
    207000000000.0).  Every line outside the replaced [support] stays as written, and the file
    loads to the case with the fitted equivalent."""
    import rotormj

    src = _user_case(tmp_path)
    out = tmp_path / "out.toml"
    r = CliRunner().invoke(cli, ["fit-support", str(src), "--equivalent", equivalent, "--write-case", str(out)])
    assert r.exit_code == 0, r.output
    before, after = src.read_text(), out.read_text()
    assert "1.920e11  # steel, as I spell it" in after and "rated_speed_rpm = 1.78e3" in after
    head = before.split("\n[support]", 1)
    tail_before = head[1].split("\n[", 1)[1] if "\n[" in head[1] else ""
    assert after.startswith(head[0])                               # everything before [support], byte for byte
    assert after.rstrip().endswith(tail_before.rstrip())           # and everything after its tables
    fit = rotormj.fit_support(src, equivalent=equivalent)
    want = fit.case_with_chains() if equivalent == "chains" else fit.case_with_network()
    assert load_case(out) == want
    assert load_case(out).support.source == equivalent


def test_case_text_falls_back_to_the_canonical_text_without_a_source():
    from rotormj.case.writer import case_text

    c = load_case("compressor").replace(source_text=None)
    assert case_text(c) == case_to_toml(c)


def test_log_text_records_support_files_absolute(tmp_path, monkeypatch):
    """Issue 16: a log recorded `[support] file` relative to the case, so review --predict
    from another directory could not find it.  The attached text names it absolutely, keeps
    the user's comments, and loads to the same case from anywhere."""
    from rotormj.case.writer import log_text
    from rotormj.supports.frame import write_overhung_frame_case

    case_dir = tmp_path / "cases"
    p = write_overhung_frame_case(case_dir, lines=50, top_hz=400.0)
    p.write_text("# the frame, my comment\n" + p.read_text())
    monkeypatch.chdir(tmp_path)
    c = load_case("cases/" + p.name)              # a relative case path: relative support path too
    text = log_text(c)
    assert "# the frame, my comment" in text
    monkeypatch.chdir(case_dir.parent.parent)
    again = loads_case(text, source_path="<case.toml in log>")
    assert again.support.files == (str((case_dir / "frame_frf.csv").resolve()),)
    assert again.replace(support=c.support) == c
