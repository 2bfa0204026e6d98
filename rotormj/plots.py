"""Matplotlib figures (Agg backend; PNG files).  Units at the edge: rpm, Hz, um, dB, degrees."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path) -> Path:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(p, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return p


def plot_campbell(result, path, rated_speed_rpm: float | None = None, title: str = "") -> Path:
    """Campbell diagram: tracked branches (solid forward, dashed backward), 1x line, criticals."""
    fig, ax = plt.subplots(figsize=(8, 5.5))
    rpm = result.speeds_rpm
    short = {"forward": "fwd", "backward": "bwd", "planar": "planar"}
    for b in range(result.frequency_hz.shape[1]):
        f = result.frequency_hz[:, b]
        w = [ws[b] for ws in result.whirl]
        # the whirl of a branch can change along the range: solid where forward, dashed where
        # not, and the legend lists the changes with the speed where they happen
        states, k0 = [], 0
        for k in range(1, len(w) + 1):
            if k == len(w) or w[k] != w[k0]:
                seg = slice(k0, min(k + 1, len(w)))
                ax.plot(rpm[seg], f[seg], "-" if w[k0] == "forward" else "--", color=f"C{b % 10}",
                        label=None if states else "_")
                states.append((w[k0], rpm[k0]))
                k0 = k
        text = short[states[0][0]] + "".join(f" > {short[s_]} from {r:.0f} rpm" for s_, r in states[1:])
        ax.plot([], [], "-" if states[0][0] == "forward" else "--", color=f"C{b % 10}", label=f"mode {b} ({text})")
    ax.plot(rpm, rpm / 60, "k-", lw=1.2, label="1x")
    for c in result.critical_speeds:
        ax.plot(c.speed_rpm, c.frequency_hz, "ko", mfc="none", ms=8)
        ax.annotate(f"{c.speed_rpm:.0f} rpm", (c.speed_rpm, c.frequency_hz), textcoords="offset points",
                    xytext=(5, -12), fontsize=8)
    if rated_speed_rpm:
        ax.axvline(rated_speed_rpm, color="grey", ls=":", label=f"rated {rated_speed_rpm:.0f} rpm")
    ax.set_xlabel("spin speed (rpm)")
    ax.set_ylabel("natural frequency (Hz)")
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0, max(np.nanmax(result.frequency_hz) * 1.05, rpm[-1] / 60 * 1.05))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    ax.set_title(title or "Campbell diagram")
    return _save(fig, path)


def plot_frfs(curves: Sequence[tuple[str, np.ndarray, np.ndarray]], path, title: str = "", style=None) -> Path:
    """Magnitude (dB re 1 m/N) and phase of several FRFs: ``curves`` = [(label, freq_hz, h)]."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for i, (label, f, h) in enumerate(curves):
        ls = (style or {}).get(label, "-" if i == 0 else "--")
        with np.errstate(divide="ignore"):
            a1.plot(f, 20 * np.log10(np.abs(h)), ls, label=label, lw=1.2)
        a2.plot(f, np.degrees(np.angle(h)), ls, lw=1.0)
    a1.set_ylabel("|H| (dB re 1 m/N)")
    a2.set_ylabel("phase (deg)")
    a2.set_xlabel("frequency (Hz)")
    a2.set_yticks([-180, -90, 0, 90, 180])
    for a in (a1, a2):
        a.grid(alpha=0.3)
    a1.legend(fontsize=8)
    a1.set_title(title)
    return _save(fig, path)


def plot_unbalance(curves: Sequence[tuple[str, np.ndarray, np.ndarray]], path, title: str = "",
                   criticals_rpm: Sequence[float] = (), rated_speed_rpm: float | None = None) -> Path:
    """Bode plot of unbalance responses: ``curves`` = [(label, speed_rpm, complex amplitude m)]."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for i, (label, rpm, x) in enumerate(curves):
        ls = "-" if i % 2 == 0 else "--"
        a1.semilogy(rpm, np.abs(x) * 1e6, ls, label=label, lw=1.2)
        a2.plot(rpm, np.degrees(np.angle(x)), ls, lw=1.0)
    for c in criticals_rpm:
        for a in (a1, a2):
            a.axvline(c, color="k", ls=":", lw=0.8)
    if rated_speed_rpm:
        a1.axvline(rated_speed_rpm, color="grey", ls="-.", lw=0.8, label=f"rated {rated_speed_rpm:.0f} rpm")
    top = max((np.nanmax(np.abs(x)) for _, _, x in curves), default=0.0) * 1e6
    if top > 0:
        a1.set_ylim(bottom=top * 1e-3)   # 60 dB below the largest: not down to 1e-6 um at 0 rpm
    a1.set_ylabel("amplitude (um, 0-peak)")
    a2.set_ylabel("phase (deg)")
    a2.set_xlabel("spin speed (rpm)")
    a2.set_yticks([-180, -90, 0, 90, 180])
    for a in (a1, a2):
        a.grid(alpha=0.3, which="both")
    a1.legend(fontsize=8)
    a1.set_title(title)
    return _save(fig, path)


def plot_support_fit(fit, path, title: str = "") -> Path:
    """Every entry of the support's FRF matrix beside the chains (the paper's Figure 3, whole).

    One panel per bearing direction: the driving point and transfer receptances, the combined
    FRF the chain is fitted to (eq. 12) and the chain; dotted lines mark the support modes the
    chain does not carry (``fit.dropped_modes``), so a mode with zero residue in the combined
    FRF is visible where it is.  ``fit`` is a :class:`rotormj.supports.fitting.SupportFit`.
    """
    labels = list(fit.data)
    bearings = list(dict.fromkeys(lab.rsplit(".", 1)[0] for lab in labels))
    dirs = [d for d in ("y", "z") if any(lab.endswith("." + d) for lab in labels)]
    fig, axes = plt.subplots(len(bearings), len(dirs), figsize=(6.5 * len(dirs), 3.2 * len(bearings)),
                             squeeze=False, sharex=True)
    for r, b in enumerate(bearings):
        for c, d in enumerate(dirs):
            ax, lab = axes[r, c], f"{b}.{d}"
            if lab not in fit.data:
                ax.set_visible(False)
                continue
            with np.errstate(divide="ignore"):
                for (o, i), (f, h) in fit.entries.items():
                    if o == lab:
                        kind = "driving point" if i == lab else "transfer"
                        ax.plot(f, 20 * np.log10(np.abs(h)), "-" if i == lab else ":", lw=1.0,
                                color="C0" if i == lab else "C1", label=f"support {o} / {i} ({kind})")
                f, h, hf = fit.data[lab]
                ax.plot(f, 20 * np.log10(np.abs(h)), "-", lw=1.6, color="k", alpha=0.6, label="combined (eq. 12, fitted)")
                ax.plot(f, 20 * np.log10(np.abs(hf)), "--", lw=1.4, color="C3", label="chain")
            for m in fit.dropped_modes:
                if m["dof"] == lab and np.isfinite(m["frequency_hz"]):
                    ax.axvline(m["frequency_hz"], color="C3", ls=":", lw=0.9)
                    ax.annotate(f"not carried\n{m['frequency_hz']:.1f} Hz", (m["frequency_hz"], 0.02),
                                xycoords=("data", "axes fraction"), fontsize=7, color="C3", ha="left")
            ax.set_title(lab, fontsize=9)
            ax.grid(alpha=0.3)
            ax.set_ylabel("|H| (dB re 1 m/N)")
            ax.legend(fontsize=6, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("frequency (Hz)")
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def plot_entry_fits(fit, path, title: str = "") -> Path:
    """One panel per support FRF entry: |H| of the data against its modal fit, with the fit error.

    ``fit.entry_fits`` (from :func:`rotormj.supports.fitting.entry_fits`): ``"o/i"`` ->
    (freq_hz, h, h_model); the panel title carries ``fit.entry_error_db``.
    """
    items = list(fit.entry_fits.items())
    if not items:
        from rotormj.errors import RotormjError

        raise RotormjError("plot_entry_fits: no FRF entries were fitted")
    ncol = min(4, len(items))
    nrow = -(-len(items) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol, 2.6 * nrow), squeeze=False, sharex=True)
    for ax, (name, (f, h, hm)) in zip(axes.flat, items):
        e = fit.entry_error_db.get(name, {})
        ax.semilogy(f, np.abs(h), "-", lw=0.9, color="C0", label="data")
        ax.semilogy(f, np.abs(hm), "--", lw=1.1, color="C3", label="modal fit")
        ax.set_title(f"{name}: max {e.get('max', float('nan')):.2f} dB, rms {e.get('rms', float('nan')):.2f} dB",
                     fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    for ax in list(axes.flat)[len(items):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("frequency (Hz)")
    for ax in axes[:, 0]:
        ax.set_ylabel("|H| (m/N)")
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)
