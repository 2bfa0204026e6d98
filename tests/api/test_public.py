"""The public API: names in rotormj.__all__, documented parameters, frozen results, py.typed."""

import dataclasses
import inspect
import re
import subprocess
import sys
from importlib import resources

import pytest

import rotormj

COMMANDS = ("modal", "campbell", "frf", "unbalance", "fit_support", "couple", "compare", "mjcf", "run_up", "review",
            "sweep", "demo")


def test_every_public_name_resolves():
    for name in rotormj.__all__:
        assert getattr(rotormj, name) is not None, name
    for name in (*COMMANDS, "load_case", "with_values"):
        assert name in rotormj.__all__ and inspect.isfunction(getattr(rotormj, name)), name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        rotormj.nope  # noqa: B018


def _documented(doc: str) -> set[str]:
    sec = doc.split("Parameters\n    ----------\n", 1)[1].split("\n    Returns\n", 1)[0]
    names = set()
    for line in sec.splitlines():
        m = re.match(r"^    (\*\*)?([a-z_][a-z0-9_, ]*?)( :|$)", line)
        if m:
            names.update(n.strip() for n in m.group(2).split(","))
    return names


@pytest.mark.parametrize("name", (*COMMANDS, "load_case", "with_values"))
def test_every_parameter_is_documented_with_a_return_type(name):
    f = getattr(rotormj, name)
    doc = inspect.getdoc(f) and f.__doc__
    assert "Parameters" in doc and "Returns" in doc, name
    params = set(inspect.signature(f).parameters)
    missing = params - _documented(doc)
    assert not missing, f"{name}: undocumented {missing}"
    hints = inspect.signature(f).return_annotation
    assert hints is not inspect.Signature.empty, name


def test_help_of_run_up_tells_units_and_defaults():
    doc = rotormj.run_up.__doc__
    for text in ("from_rpm, to_rpm : float", "rpm/s", "duration_s : float, default 2.0", "Dwell duration, s",
                 "record_rate_hz : float", "Hz", "SimulationError"):
        assert text in doc, text
    sig = inspect.signature(rotormj.run_up)
    assert sig.parameters["duration_s"].default == 2.0 and sig.parameters["keep_arrays"].default is True


def test_results_are_frozen_with_read_only_arrays():
    r = rotormj.modal(speed_rpm=[0, 1000], modes=2, model="rotor")
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.case = "x"
    for a in (r.speeds_rpm, r.frequency_hz):
        assert not a.flags.writeable
    for cls in ("ModalResult", "CampbellResult", "FRFResult", "UnbalanceResult", "SupportFitResult", "CompareResult",
                "MJCFResult", "RunUpResult", "ReviewResult", "SweepResult", "DemoResult"):
        assert dataclasses.is_dataclass(getattr(rotormj, cls)) and getattr(rotormj, cls).__dataclass_params__.frozen


def test_command_names_beat_same_named_subpackages():
    # rotormj.frf / .mjcf / .review / .sweep / .demo are subpackages too: whatever is imported
    # first, the package attribute stays the API function (fresh interpreter: import order)
    code = ("import rotormj.frf.io, rotormj.mjcf.generator, rotormj.review.report, rotormj.sweep.run, rotormj.demo\n"
            "import rotormj, inspect\n"
            "assert all(inspect.isfunction(getattr(rotormj, n)) for n in ('frf', 'mjcf', 'review', 'sweep', 'demo'))\n"
            "from rotormj.frf.io import read_frf\n"
            "import sys; assert sys.modules['rotormj.frf'].__name__ == 'rotormj.frf'\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_py_typed_marker_ships():
    assert resources.files("rotormj").joinpath("py.typed").is_file()


def test_errors_are_the_named_exceptions_with_the_cli_messages():
    from click.testing import CliRunner

    from rotormj.cli import cli

    with pytest.raises(rotormj.DOFError) as e:
        rotormj.frf(outputs="impeller.q", lines=10)
    r = CliRunner().invoke(cli, ["frf", "--out", "impeller.q", "--lines", "10", "--json"])
    assert r.exit_code == 2 and f"error: {e.value}" in r.stderr
    from tests.conftest import table4_case_text

    with pytest.raises(rotormj.RotormjError, match="the case's support is already chains"):
        rotormj.fit_support(table4_case_text())
    with pytest.raises(rotormj.RotormjError, match=r"to_rpm \(--to-rpm\): must exceed from_rpm \(--from-rpm\) 3000 rpm, got 2000"):
        rotormj.campbell(from_rpm=3000, to_rpm=2000)
    with pytest.raises(rotormj.RotormjError, match="modes: expected an integer >= 1, got 0"):
        rotormj.modal(modes=0)


def test_the_defaults_in_docs_python_api_are_the_functions():
    import ast
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "python-api.md").read_text()
    checked = 0
    for name, args in re.findall(r"^\| `([a-z_]+)\((.*?)\)` \|", doc, re.M):
        sig = inspect.signature(getattr(rotormj, name))
        for k, v in re.findall(r"([a-z_]+)=([^,]+)", args):
            try:
                value = ast.literal_eval(v.strip())
            except (ValueError, SyntaxError):
                continue
            assert k in sig.parameters, f"{name}: no parameter {k}"
            assert sig.parameters[k].default == value, f"{name}({k}=...): docs say {value!r}"
            checked += 1
    assert checked >= 30
