"""Cache of support fits, so a second command on the same case does not fit again.

A support given as FRF data (or as a modal model) is turned into chains, or into the
multi-port network (``[support] equivalent = "network"``, the default with transfer FRFs),
by a fit that takes up to seconds; every command that builds the improved model, the MJCF
or a run-up needs that equivalent. Both are stored as JSON (chains in
``support-fit-<key>.json``, networks in ``support-network-<key>.json``), keyed by a SHA-256 of everything it depends on: the
content of every support file (not its name or date), the ``[support]`` settings (source,
nodes, pairs, combine, n_dof, drop_unrealizable, modal or pedestal data), the bearing names
and the fitting code itself (a hash of its source files). Change any of them and the key changes.

Where (first that applies):

1. ``$ROTORMJ_CACHE_DIR``;
2. ``.rotormj-cache/`` beside the case file, when the case came from a writable file;
3. the user cache directory: ``$XDG_CACHE_HOME/rotormj`` or ``~/.cache/rotormj``.

Never inside the installed package. :func:`set_refit` (the CLI's ``--refit``) ignores
stored fits and overwrites them. Within one process fits are also kept in memory, so
choosing a segment count (many model builds) fits at most once.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from rotormj.case.schema import Case

__all__ = ["cache_dir", "cache_key", "load", "store", "load_network", "store_network", "set_refit",
           "FIT_CODE_VERSION"]

#: Bump when the fit's results change for the same input (invalidates stored fits).
FIT_CODE_VERSION = 2

_MEMO: dict = {}
_REFIT = False
_DIGESTS: dict = {}


def set_refit(on: bool = True) -> None:
    """Ignore stored fits (and replace them) for the rest of the process (``--refit``)."""
    global _REFIT
    _REFIT = bool(on)
    if on:
        _MEMO.clear()


def _digest(path: str) -> str:
    p = Path(path)
    st = p.stat()
    k = (str(p.resolve()), st.st_mtime_ns, st.st_size)
    if k not in _DIGESTS:
        from rotormj.supports.sources import file_digest

        _DIGESTS[k] = file_digest(p)
    return _DIGESTS[k]


_CODE: list = []
# the modules whose source keys a stored fit
_FIT_MODULES = ("rotormj.frf.assemble", "rotormj.frf.io", "rotormj.frf.decimate", "rotormj.supports.chains",
                "rotormj.supports.fitting", "rotormj.supports.polefit", "rotormj.supports.mimofit",
                "rotormj.supports.network", "rotormj.supports.equivalent", "rotormj.supports.sources",
                "rotormj.supports.structure", "rotormj.supports.pedestal")


def _code_fingerprint() -> str:
    """SHA-256 of the fitting code's source (so an edited fit never reuses old results).

    The files are found beside this package, not imported: a second command that only reads
    a stored fit should not pay for importing the fitting code (scipy.signal, scipy.stats:
    about 0.5 s CPU).
    """
    if not _CODE:
        root = Path(__file__).resolve().parents[1]          # the rotormj package
        hsh = hashlib.sha256()
        for name in _FIT_MODULES:
            p = root.joinpath(*name.split(".")[1:]).with_suffix(".py")
            try:
                hsh.update(p.read_bytes())
            except OSError:
                hsh.update(name.encode())
        _CODE.append(hsh.hexdigest())
    return _CODE[0]


def _plain(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in sorted(x.items(), key=lambda kv: str(kv[0]))}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    return x


def cache_key(case: Case, **options) -> str | None:
    """Hex key of the case's support fit, or None when the support needs no fit (chains)."""
    from rotormj import __version__

    sp = case.support
    if sp is None or sp.source == "chains":
        return None
    doc = {"fit_code": FIT_CODE_VERSION, "code": _code_fingerprint(), "rotormj": __version__, "source": sp.source, "combine": sp.combine,
           "n_dof": sp.n_dof, "drop_unrealizable": sp.drop_unrealizable, "bearings": [b.name for b in case.bearings],
           "options": _plain(options)}
    if sp.source == "frf":
        doc.update(files=[_digest(f) for f in sp.files], nodes=_plain(sp.nodes), pairs=sp.pairs)
    elif sp.source == "modal":
        doc["modal"] = _plain(sp.modal)
    elif sp.source == "pedestal":
        doc["pedestal"] = _plain(sp.pedestal)
    elif sp.source == "network":
        doc["network"] = _plain(sp.network)
    text = json.dumps(doc, sort_keys=True, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def cache_dir(case: Case) -> Path:
    """Directory of the case's stored fits (module notes); created on first store."""
    env = os.environ.get("ROTORMJ_CACHE_DIR")
    if env:
        return Path(env)
    src = case.source_path
    pkg = Path(__file__).resolve().parents[1]   # the installed rotormj package: never store there
    if src and Path(src).is_file():
        d = Path(src).resolve().parent
        if os.access(d, os.W_OK) and d != pkg and pkg not in d.parents:
            return d / ".rotormj-cache"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "rotormj"


def _path(case: Case, key: str, kind: str = "fit") -> Path:
    return cache_dir(case) / f"support-{kind}-{key[:32]}.json"


def _lookup(case: Case, options: dict, kind: str):
    """``(key, memo hit or None, stored document or None)``. With ``--refit`` only fits made in
    this process count (set_refit clears the memo), so the model builds of one command still
    fit once."""
    key = cache_key(case, **options)
    if key is None:
        return None, None, None
    if key in _MEMO:
        return key, _MEMO[key], None
    if _REFIT:
        return key, None, None
    try:
        doc = json.loads(_path(case, key, kind).read_text())
    except (OSError, ValueError):
        return key, None, None   # absent or damaged: fit again
    return key, None, doc if isinstance(doc, dict) and doc.get("key") == key else None


def _write(p: Path, doc: dict) -> Path | None:
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(doc, indent=1, allow_nan=True))
        os.replace(tmp, p)  # atomic: a concurrent reader sees the old file or the new one
    except OSError:
        return None
    return p


def load(case: Case, **options):
    """The stored :class:`~rotormj.supports.fitting.SupportFit` (chains, errors, dropped modes;
    no plot data) or None."""
    from rotormj.supports.chains import Chain
    from rotormj.supports.fitting import SupportFit

    key, hit, doc = _lookup(case, options, "fit")
    if hit is not None or doc is None:
        return hit
    try:
        chains = {lab: Chain(v["mass_kg"], v["stiffness_n_per_m"], v["damping_n_s_per_m"])
                  for lab, v in doc["chains"].items()}
        fit = SupportFit(chains, doc.get("fit_error_db", {}), doc.get("dropped_modes", []),
                         modes=doc.get("modes", {}), entry_error_db=doc.get("entry_error_db", {}))
    except (KeyError, TypeError, ValueError):
        return None  # from another version: fit again
    _MEMO[key] = fit
    return fit


def store(case: Case, fit, **options) -> Path | None:
    """Store ``fit`` for the case; returns the file, or None when nothing could be written."""
    key = cache_key(case, **options)
    if key is None:
        return None
    _MEMO[key] = fit
    doc = {"key": key, "case": case.name, "support_source": case.support.source,
           "files": list(case.support.files) if case.support.source == "frf" else [],
           "chains": {lab: {"mass_kg": ch.mass_kg.tolist(), "stiffness_n_per_m": ch.stiffness_n_per_m.tolist(),
                            "damping_n_s_per_m": ch.damping_n_s_per_m.tolist()} for lab, ch in fit.chains.items()},
           "fit_error_db": _plain(fit.fit_error_db), "dropped_modes": _plain(fit.dropped_modes),
           "modes": _plain(fit.modes), "entry_error_db": _plain(fit.entry_error_db)}
    return _write(_path(case, key), doc)


# meta entries of a SupportNetwork that are stored (the rest, e.g. the modal fit object, is not)
_NETWORK_META = ("modes", "source", "dropped_modes", "residual_mode_hz", "static_excess_m_per_n", "noise_level")


def load_network(case: Case, **options):
    """The stored :class:`~rotormj.supports.network.NetworkFit` (network, errors per entry,
    dropped and kept modes; no plot data, no modal-fit object in ``network.meta``) or None."""
    from rotormj.supports.network import NetworkError, NetworkFit, SupportNetwork

    key, hit, doc = _lookup(case, options, "network")
    if hit is not None or doc is None:
        return hit
    try:
        n = doc["network"]
        net = SupportNetwork(np.array(n["mass_kg"], float), np.array(n["stiffness_n_per_m"], float),
                             np.array(n["damping_n_s_per_m"], float), tuple(n["dofs"]), tuple(n["ports"]),
                             meta=dict(n.get("meta", {})))
        fit = NetworkFit(net, doc["fit_error_db"], doc.get("dropped_modes", []), doc.get("modes", []))
    except (KeyError, TypeError, ValueError, NetworkError):
        return None
    _MEMO[key] = fit
    return fit


def store_network(case: Case, fit, **options) -> Path | None:
    """Store a :class:`~rotormj.supports.network.NetworkFit` for the case (file or None)."""
    key = cache_key(case, **options)
    if key is None:
        return None
    _MEMO[key] = fit
    net = fit.network
    doc = {"key": key, "case": case.name, "support_source": case.support.source,
           "files": list(case.support.files) if case.support.source == "frf" else [],
           "network": {"mass_kg": net.mass_kg.tolist(), "stiffness_n_per_m": net.stiffness_n_per_m.tolist(),
                       "damping_n_s_per_m": net.damping_n_s_per_m.tolist(), "dofs": list(net.dofs),
                       "ports": list(net.ports),
                       "meta": {k: _plain(net.meta[k]) for k in _NETWORK_META if k in net.meta}},
           "fit_error_db": _plain(fit.fit_error_db), "dropped_modes": _plain(fit.dropped_modes),
           "modes": _plain(fit.modes)}
    return _write(_path(case, key, "network"), doc)
