"""Errors: a script gets the same named exception (rotormj.errors) with the same message the
CLI prints (issue 18).  Every check below used to live in rotormj/cli.py only (the output
overwrite rule, the reversed speed range, options that need another option), so the API gave
another message or none; each pair runs the command line and the API function on the same
input and compares the CLI's one ``error:`` line with ``str(exception)``."""

import pytest
from click.testing import CliRunner

import rotormj
from rotormj.cli import _expand_multi, cli
from rotormj.outputs import OutputError


def cli_error(*args) -> str:
    r = CliRunner().invoke(cli, _expand_multi([str(a) for a in args]))
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("error: ")]
    assert len(lines) == 1, r.stderr
    return lines[0].removeprefix("error: ")


def api_error(fn, *args, **kw) -> rotormj.RotormjError:
    with pytest.raises(rotormj.RotormjError) as e:
        fn(*args, **kw)
    return e.value


@pytest.fixture()
def existing(tmp_path):
    p = tmp_path / "exists.out"
    p.write_text("keep me")
    return p


def _pairs(existing, tmp_path):
    case = tmp_path / "case.toml"
    case.write_text(rotormj.load_case().source_text)
    log = tmp_path / "log.mcap"   # never opened: the output check comes first
    log.write_bytes(b"\x89MCAP0\r\n")
    e = existing
    return {
        # reversed speed ranges: the API's check, not only the CLI's
        "campbell reversed": (["campbell", "--from-rpm", "6000", "--to-rpm", "100"],
                              lambda: rotormj.campbell(from_rpm=6000, to_rpm=100)),
        "unbalance reversed": (["unbalance", "--from-rpm", "6000", "--to-rpm", "100"],
                               lambda: rotormj.unbalance(from_rpm=6000, to_rpm=100)),
        "campbell above default top": (["campbell", "--from-rpm", "90000"], lambda: rotormj.campbell(from_rpm=90000)),
        # existing outputs without --force / force=True
        "campbell --plot": (["campbell", "--plot", e], lambda: rotormj.campbell(plot=e)),
        "frf --csv": (["frf", "--csv", e], lambda: rotormj.frf(csv=e)),
        "frf --plot": (["frf", "--plot", e], lambda: rotormj.frf(plot=e)),
        "unbalance --plot": (["unbalance", "--plot", e], lambda: rotormj.unbalance(plot=e)),
        "couple --csv": (["couple", "--csv", e], lambda: rotormj.couple(csv=e)),
        "fit-support --write-case": (["fit-support", "--write-case", e], lambda: rotormj.fit_support(write_case=e)),
        "fit-support --plot-entries": (["fit-support", "--plot-entries", e, "--equivalent", "chains"],
                                       lambda: rotormj.fit_support(plot_entries=e, equivalent="chains")),
        "mjcf -o": (["mjcf", "-o", e], lambda: rotormj.mjcf(output=e)),
        "run-up -o": (["run-up", "-o", e], lambda: rotormj.run_up(output=e)),
        "review --extract-case": (["review", log, "--extract-case", e], lambda: rotormj.review(log, extract_case=e)),
        "review -o": (["review", "--recover", log, "-o", e], lambda: rotormj.review(recover=log, output=e)),
        # the input is never an output, force or not
        "fit-support over its case": (["fit-support", case, "--write-case", case, "--force"],
                                      lambda: rotormj.fit_support(case, write_case=case, force=True)),
        "review over its log": (["review", log, "--extract-case", log, "--force"],
                                lambda: rotormj.review(log, extract_case=log, force=True)),
        # output directories that are files
        "compare --plot-dir": (["compare", "--plot-dir", e], lambda: rotormj.compare(plot_dir=e)),
        "demo --out": (["demo", "--out", e], lambda: rotormj.demo(out=e)),
        # options that need another one
        "review --recover without -o": (["review", "--recover", log], lambda: rotormj.review(recover=log)),
        "fit-support --node-map without --frf": (["fit-support", "--node-map", "1=ib"],
                                                 lambda: rotormj.fit_support(node_map="1=ib")),
        "couple --pairs without --support-frf": (["couple", "--pairs", "strict"], lambda: rotormj.couple(pairs="strict")),
        "frf --synchronous with a speed": (["frf", "--speed-rpm", "9000", "--synchronous"],
                                           lambda: rotormj.frf(speed_rpm=9000, synchronous=True)),
    }


def test_cli_and_api_give_the_same_error(existing, tmp_path):
    pairs = _pairs(existing, tmp_path)
    for name, (args, call) in pairs.items():
        err = api_error(call)
        assert cli_error(*args) == str(err), name
        if "exists;" in str(err):
            assert isinstance(err, OutputError) and str(existing) in str(err) and "force=True" in str(err), name
    assert existing.read_text() == "keep me"


def test_reversed_range_message_names_both_speeds():
    err = api_error(rotormj.unbalance, from_rpm=6000, to_rpm=100)
    assert str(err) == "to_rpm (--to-rpm): must exceed from_rpm (--from-rpm) 6000 rpm, got 100"


def test_force_overwrites_in_both(existing, tmp_path):
    # force=True / --force replace the file (the rule is the same, not only the refusal)
    r = CliRunner().invoke(cli, ["frf", "--lines", "20", "--csv", str(existing), "--force"])
    assert r.exit_code == 0, r.output
    assert existing.read_text().startswith(("freq", "#"))
    existing.write_text("again")
    rotormj.frf(lines=20, csv=existing, force=True)
    assert existing.read_text() != "again"
    with pytest.raises(rotormj.RotormjError, match="force: expected True or False"):
        rotormj.frf(lines=20, csv=existing, force="yes")
