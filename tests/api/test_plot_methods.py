"""Every result whose CLI command draws a plot has plot(): it returns matplotlib Figures with the
axes and lines of that plot (drawn by the function the CLI uses) and writes them when given a path."""
import numpy as np
import pytest
from matplotlib.figure import Figure

import rotormj
from tests.review.test_review import synthetic_log


def _data_lines(ax):
    return [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) > 2]   # not the axvline/axhline marks


def test_campbell_frf_unbalance_plot(tmp_path):
    cb = rotormj.campbell(speeds=6, modes=4, to_rpm=3000)
    fig = cb.plot(tmp_path / "c.png")
    assert isinstance(fig, Figure) and (tmp_path / "c.png").stat().st_size > 5000
    ax = fig.axes[0]
    assert ax.get_xlabel() == "spin speed (rpm)"
    assert len(_data_lines(ax)) >= cb.frequency_hz.shape[1] + 1   # every branch run and the 1x line
    fr = rotormj.frf(lines=50, outputs=["impeller.y", "impeller.z"], inputs="impeller.y")
    fig = fr.plot()
    assert len(fig.axes) == 2 and len(_data_lines(fig.axes[0])) == 2
    un = rotormj.unbalance(speeds=40)
    fig = un.plot()
    assert len(fig.axes) == 2 and len(_data_lines(fig.axes[0])) == 4   # two stations x y, z
    assert fig.axes[0].get_yscale() == "log"


def test_fit_support_plots():
    res = rotormj.fit_support("compressor", equivalent="chains", plot_entries=None)
    fig = res.plot()
    assert len(fig.axes) == 4   # de.y, de.z, nde.y, nde.z
    # a structural support's chains are exact (no entry fitted): a clear error, not an empty figure
    with pytest.raises(rotormj.RotormjError, match="structural model"):
        rotormj.fit_support(equivalent="chains").plot_entries()
    net = rotormj.fit_support("compressor", equivalent="network")
    fig = net.plot()
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert len(shown) == len(net.fit_error_db) and all(len(_data_lines(ax)) == 2 for ax in shown)


def test_compare_plot_is_the_plot_dir_set(tmp_path):
    res = rotormj.compare(lines=60, to_rpm=2000, plot_dir=tmp_path / "cli")
    figs = res.plot(tmp_path / "api")
    assert set(figs) == set(res.plots)
    assert sorted(p.name for p in (tmp_path / "api").iterdir()) == sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert all(isinstance(f, Figure) and len(f.axes) == 2 for f in figs.values())
    # the demo redraws its compare figures (and the others) through the same function
    from rotormj.api.demo import DemoResult
    from rotormj.demo import DemoResult as DemoRun

    run = DemoRun(tmp_path / "demo", figure_data={"compare": dict(res.figure_data)})
    demo_figs = DemoResult(run).plot(tmp_path / "demo")
    assert set(demo_figs) == set(figs)
    assert sorted(p.name for p in (tmp_path / "demo").iterdir()) == sorted(p.name for p in (tmp_path / "cli").iterdir())


def test_review_plot_is_the_plot_dir_set(tmp_path):
    log = synthetic_log(tmp_path / "sdof.mcap")
    res = rotormj.review(log, orbit_rpm=3000, plot_dir=tmp_path / "cli")
    figs = res.plot()
    assert set(figs) == set(res.plots) == {"bode.rotor", "polar.rotor", "orbits.3000", "spectrogram"}
    assert len(figs["bode.rotor"].axes) == 2 and len(_data_lines(figs["bode.rotor"].axes[0])) >= 2


def test_sweep_plot(tmp_path):
    (tmp_path / "s.toml").write_text('[study]\nname = "k"\n[vary]\n'
                                     '"bearing[*].k_yy_n_per_m" = {scale = [0.5, 1, 2], with = ["bearing[*].k_zz_n_per_m"]}\n'
                                     '[run]\nanalyses = ["campbell"]\nto_rpm = 7000\n')
    res = rotormj.sweep(tmp_path / "s.toml", out=tmp_path / "out", workers=1)
    figs = res.plot(tmp_path / "again")
    assert set(figs) == {"criticals", "critical_speed_map"}
    assert (tmp_path / "again" / "critical_speed_map.png").is_file()
    assert len(_data_lines(figs["critical_speed_map"].axes[0])) >= 1
