"""Stored support fits: keyed by file content and fit options, beside the case or in the user
cache, never refitted by a second command, --refit forces it (rotormj.supports.cache)."""

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import rotormj
import rotormj.supports.cache as cache
import rotormj.supports.fitting as fitting
from rotormj.case.loader import load_case, reference_rotor_case_text
from rotormj.cli import cli
from rotormj.frf.core import FRF
from rotormj.frf.io import write_csv
from rotormj.supports.chains import Chain, chain_receptance

CHAINS = {"ib.y": Chain([30.0, 300.0], [6e8, 2e9]), "ob.y": Chain([40.0, 350.0], [7e8, 2.5e9]),
          "ib.z": Chain([50.0, 500.0], [1.4e9, 7e9]), "ob.z": Chain([60.0, 600.0], [1.5e9, 8e9])}


def support_file(path, scale=1.0):
    """A 4-port support that is two-mass chains at each bearing direction (no cross terms)."""
    f = np.linspace(2.0, 1000.0, 300)
    labels = tuple(CHAINS)
    h = np.zeros((f.size, 4, 4), complex)
    for k, lab in enumerate(labels):
        ch = CHAINS[lab]
        h[:, k, k] = chain_receptance(ch.with_damping(np.array(ch.stiffness_n_per_m) * 2e-5), f) * scale
    write_csv(FRF(f, h, labels, labels), path)
    return path


def case_file(tmp_path):
    support_file(tmp_path / "support.csv")
    p = tmp_path / "pump.toml"
    p.write_text(reference_rotor_case_text() + '\n[support]\nsource = "frf"\nfile = "support.csv"\ncombine = "driving"\n'
                 'equivalent = "chains"\n')
    return p


@pytest.fixture
def counting(monkeypatch):
    calls = []
    real = fitting._fit_case_support

    def wrapped(*a, **k):
        calls.append(1)
        return real(*a, **k)

    monkeypatch.setattr(fitting, "_fit_case_support", wrapped)
    cache._MEMO.clear()
    yield calls
    cache.set_refit(False)


def test_second_command_uses_the_stored_fit_and_refit_forces_one(tmp_path, monkeypatch, counting):
    monkeypatch.delenv("ROTORMJ_CACHE_DIR")
    p = case_file(tmp_path)
    r1 = CliRunner().invoke(cli, ["modal", str(p), "--json", "--modes", "4"], catch_exceptions=False)
    assert r1.exit_code == 0, r1.output
    assert len(counting) == 1
    stored = list((tmp_path / ".rotormj-cache").glob("support-fit-*.json"))   # lives with the case
    assert len(stored) == 1
    cache._MEMO.clear()                                                       # a new process
    r2 = CliRunner().invoke(cli, ["modal", str(p), "--json", "--modes", "4"], catch_exceptions=False)
    assert len(counting) == 1 and json.loads(r2.stdout) == json.loads(r1.stdout)
    r3 = CliRunner().invoke(cli, ["modal", str(p), "--json", "--modes", "4", "--refit"], catch_exceptions=False)
    assert r3.exit_code == 0 and len(counting) == 2
    # the chains the stored fit returns are the ones fitted (exact data: the chains themselves)
    c = load_case(p)
    got = fitting.support_chains(c)
    for lab, ch in CHAINS.items():
        np.testing.assert_allclose(got[lab].mass_kg, ch.mass_kg, rtol=1e-6)


def test_key_follows_content_and_options_not_names(tmp_path, monkeypatch, counting):
    monkeypatch.setenv("ROTORMJ_CACHE_DIR", str(tmp_path / "c"))
    p = case_file(tmp_path)
    c = load_case(p)
    k0 = cache.cache_key(c, combine="driving")
    assert cache.cache_key(c, combine="coupled") != k0
    support_file(tmp_path / "support.csv", scale=1.01)       # same name, other content
    assert cache.cache_key(load_case(p), combine="driving") != k0
    support_file(tmp_path / "support.csv")                    # content back: key back
    assert cache.cache_key(load_case(p), combine="driving") == k0
    fitting.support_chains(c)
    fitting.support_chains(c)
    assert len(counting) == 1 and list((tmp_path / "c").glob("*.json"))


def test_built_in_case_goes_to_the_user_cache_not_the_package(tmp_path, monkeypatch):
    monkeypatch.delenv("ROTORMJ_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    from rotormj.case.loader import load_reference_case

    d = cache.cache_dir(load_reference_case())
    assert d == tmp_path / "xdg" / "rotormj"
    assert Path(rotormj.__file__).parent not in d.parents


def test_model_builds_fit_once_per_process(tmp_path, monkeypatch, counting):
    """What choosing a segment count does (one model build per candidate N): one fit in all."""
    import importlib

    monkeypatch.setenv("ROTORMJ_CACHE_DIR", str(tmp_path / "c"))
    gen = importlib.import_module("rotormj.mjcf.generator")
    c = load_case(case_file(tmp_path))
    for n in (6, 7, 8):
        gen.build_spec(c, n, unbalance=False, visual=False).compile()
    assert len(counting) == 1


def test_case_files_inside_the_package_store_in_the_user_cache(tmp_path, monkeypatch):
    """The built-in cases' TOML files live in the package: their fits must not land there."""
    from rotormj.case.loader import loads_case

    monkeypatch.delenv("ROTORMJ_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    pkg_case = Path(rotormj.__file__).parent / "case" / "data" / "reference_pump.toml"
    c = loads_case(pkg_case.read_text(), source_path=str(pkg_case))
    assert cache.cache_dir(c) == tmp_path / "xdg" / "rotormj"


# ------------------------------------------------------------------ the multi-port network
@pytest.fixture
def counting_network(monkeypatch):
    import rotormj.supports.equivalent as equivalent

    calls = []
    real = equivalent._fit_case_network

    def wrapped(*a, **k):
        calls.append(1)
        return real(*a, **k)

    monkeypatch.setattr(equivalent, "_fit_case_network", wrapped)
    cache._MEMO.clear()
    yield calls
    cache.set_refit(False)


def frame_case(tmp_path):
    """The overhung rotor on the coupled bearing frame, support as a 4x4 FRF file (transfer
    terms: the equivalent defaults to the network)."""
    from rotormj.supports.frame import write_overhung_frame_case

    return write_overhung_frame_case(tmp_path, lines=400, top_hz=600.0)


def test_network_second_command_uses_the_stored_network_and_refit_forces_one(tmp_path, monkeypatch,
                                                                             counting_network):
    from rotormj.supports.equivalent import equivalent_kind, fit_case_network, support_equivalent

    monkeypatch.delenv("ROTORMJ_CACHE_DIR")
    p = frame_case(tmp_path)
    assert equivalent_kind(load_case(p)) == "network"
    r1 = CliRunner().invoke(cli, ["modal", str(p), "--json", "--modes", "4"], catch_exceptions=False)
    assert r1.exit_code == 0, r1.output
    assert len(counting_network) == 1
    assert len(list((tmp_path / ".rotormj-cache").glob("support-network-*.json"))) == 1
    cache._MEMO.clear()                                                       # a new process
    r2 = CliRunner().invoke(cli, ["modal", str(p), "--json", "--modes", "4"], catch_exceptions=False)
    assert len(counting_network) == 1 and json.loads(r2.stdout) == json.loads(r1.stdout)
    r3 = CliRunner().invoke(cli, ["modal", str(p), "--json", "--modes", "4", "--refit"], catch_exceptions=False)
    assert r3.exit_code == 0 and len(counting_network) == 2
    cache.set_refit(False)
    # the stored network is the fitted one, to the last bit (JSON floats round-trip), with
    # its errors and dropped modes
    cache._MEMO.clear()
    fresh = fit_case_network(load_case(p))                  # fits (and stores again)
    cache._MEMO.clear()
    stored = support_equivalent(load_case(p))
    assert len(counting_network) == 3
    assert stored == fresh.network
    hit = cache.load_network(load_case(p), equivalent="network", drop_unrealizable=False)
    assert hit.fit_error_db == json.loads(json.dumps(fresh.fit_error_db))
    assert hit.network.meta["modes"] == fresh.network.meta["modes"]


def test_network_key_follows_content_and_is_not_the_chains_key(tmp_path, monkeypatch, counting_network):
    monkeypatch.setenv("ROTORMJ_CACHE_DIR", str(tmp_path / "c"))
    p = frame_case(tmp_path)
    c = load_case(p)
    k0 = cache.cache_key(c, equivalent="network", drop_unrealizable=False)
    assert k0 != cache.cache_key(c, n_dof=None, combine="coupled", drop_unrealizable=False)
    assert cache.cache_key(c, equivalent="network", drop_unrealizable=True) != k0
    csv = tmp_path / "frame_frf.csv"
    text = csv.read_text()
    csv.write_text(text.replace("e-0", "1e-0", 1))                          # one value changed
    assert cache.cache_key(load_case(p), equivalent="network", drop_unrealizable=False) != k0
    csv.write_text(text)
    assert cache.cache_key(load_case(p), equivalent="network", drop_unrealizable=False) == k0


def test_network_model_builds_fit_once(tmp_path, monkeypatch, counting_network):
    """Choosing a segment count builds one model per candidate N, each from a freshly loaded
    case here (no per-object memo): one network fit in all, and none once it is stored."""
    import importlib

    monkeypatch.setenv("ROTORMJ_CACHE_DIR", str(tmp_path / "c"))
    gen = importlib.import_module("rotormj.mjcf.generator")
    p = frame_case(tmp_path)
    for n in (10, 11, 12):
        gen.build_spec(load_case(p), n, unbalance=False, visual=False).compile()
    assert len(counting_network) == 1
    cache._MEMO.clear()
    for n in (10, 11):
        gen.build_spec(load_case(p), n, unbalance=False, visual=False).compile()
    assert len(counting_network) == 1
