"""rotormj.review.plots: the layout properties the readers stumbled on, checked on the drawn
figure's bounding boxes (no image comparison)."""
from types import SimpleNamespace

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

from rotormj.review.plots import bode_figure, label_points, orbits_figure
from tests.review.test_review import synthetic_review  # noqa: F401  (session fixture)
from tests.review.test_review import synthetic  # noqa: F401


def _renderer(fig):
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def test_bode_critical_table_covers_no_curve_and_every_peak_is_inside(synthetic_review):
    rv = synthetic_review
    assert rv.criticals
    fig = bode_figure(rv.track, "rotor", rv.criticals, None, rv.rated_speed_rpm)
    r = _renderer(fig)
    a1, a2 = fig.axes
    table = [t for ax in fig.axes for t in ax.texts if t.get_text().startswith("critical speeds")]
    assert len(table) == 1
    box = table[0].get_window_extent(r)
    assert not box.overlaps(a1.get_window_extent(r)) and not box.overlaps(a2.get_window_extent(r))
    top = max(np.nanmax(np.abs(rv.track.get("rotor", d, 1))) for d in ("y", "z")) * 1e6
    assert a1.get_ylim()[1] >= 1.1 * top


def _orbit(station, rpm=3000.0):
    th = np.linspace(0, 2 * np.pi, 64)
    y, z = 50e-6 * np.cos(th), 10e-6 * np.sin(th)
    return SimpleNamespace(station=station, requested_rpm=rpm, speed_rpm=rpm, whirl="forward",
                           semi_major_m=50e-6, semi_minor_m=10e-6, filtered_y_m=y, filtered_z_m=z,
                           raw_y_m=y, raw_z_m=z)


def test_orbit_grid_titles_clear_the_row_above():
    """Two rows of three-line titles (with a critical named): no title overlaps the x axis
    label or tick labels of the panel above it (they did with the old suptitle layout)."""
    crit = [SimpleNamespace(speed_rpm=3050.0, n1_rpm=2900.0, n2_rpm=3100.0, whirl="backward")]
    fig = orbits_figure([_orbit(f"s{i}") for i in range(6)], "orbits", crit)
    r = _renderer(fig)
    axes = np.array(fig.axes).reshape(2, 3)
    for c in range(3):
        upper, lower = axes[0, c], axes[1, c]
        title = lower.title.get_window_extent(r)
        assert lower.title.get_text().count("\n") == 2
        above = upper.get_tightbbox(r)   # axes + tick labels + x label
        assert title.y1 <= above.y0 + 1.0, (c, title, above)


def test_polar_labels_spread_along_the_curve():
    """A phasor that sits near the origin for most of the run (low speed) then sweeps a circle:
    labels at equal indices piled up at the origin; along the curve they are spread."""
    n = 500
    s = np.linspace(0, 1, n) ** 4   # slow start
    z = 100 * s * np.exp(-1j * 2 * np.pi * s)
    k = label_points(z, n=8)
    pts = z[k]
    gaps = [abs(a - b) for i, a in enumerate(pts) for b in pts[i + 1:]]
    assert len(k) >= 6 and min(gaps) >= 0.06 * np.ptp(z.real)
    old = z[np.linspace(0, n - 1, 6).astype(int)]
    assert sum(abs(old) < 5) >= 3   # what the equal-index choice did
