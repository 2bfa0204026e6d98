"""The synchronous prediction beside a tracked log (rotormj.review.predict)."""

import numpy as np

from rotormj.case.loader import load_reference_case
from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.review.orders import OrderTrack
from rotormj.review.predict import predict_synchronous


def _track(speed_rpm):
    nw = speed_rpm.size
    ph = {(s, d, 1): np.full(nw, 1e-6 + 0j) for s in ("impeller",) for d in ("y", "z")}
    return OrderTrack(np.arange(nw, dtype=float), speed_rpm, (1,), 8, 4, ("impeller",), ph)


def test_prediction_on_a_coast_down_and_repeated_speeds():
    """Issue 16, item 5: a log whose speed decreases (a coast-down, a downward ramp) or
    repeats (a dwell) failed with "frequencies must be strictly increasing".  The prediction
    at each window must be the coupled response at that window's speed, whatever the order."""
    case = load_reference_case()
    speeds = np.array([2400.0, 2100.0, 1800.0, 1800.0, 1500.0, 1200.0])
    p = predict_synchronous(case, _track(speeds))
    np.testing.assert_array_equal(p.speed_rpm, speeds)
    ref = coupled_unbalance_response(case, np.sort(np.unique(speeds)) * np.pi / 30, ["impeller"])
    y, z = ref.at("impeller")
    order = np.searchsorted(np.unique(speeds), speeds)
    np.testing.assert_allclose(p.predicted[("impeller", "y")], y[order], rtol=1e-12)
    np.testing.assert_allclose(p.predicted[("impeller", "z")], z[order], rtol=1e-12)
