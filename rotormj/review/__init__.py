"""rotormj.review: what a recorded run-up shows.

`review_log` reads an MCAP log (ours or any with the channels of docs/mcap-channels.md) and
returns a `Review`: summary, 1x/2x order tracking per station, critical speeds with the API 684
amplification factor and separation margin, orbits at chosen speeds, a spectrogram, and on
request the synchronous prediction from the coupled FRFs; `extract_case` writes the case the
log came from.  Recovery of a killed recording is `rotormj.record.recover`.
"""

from rotormj.review.critical import Critical, find_criticals, parabolic_peak, required_margin_pct
from rotormj.review.orders import OrderTrack, order_track, track_orders
from rotormj.review.predict import Prediction, predict_synchronous
from rotormj.review.report import FORMULAS, Review, extract_case, review_log
from rotormj.review.signals import ReviewError, RunSignals, find_stations, run_signals
from rotormj.review.spectrum import Orbit, Spectrogram, orbits_at, spectrogram

__all__ = [
    "review_log", "extract_case", "Review", "ReviewError", "FORMULAS",
    "OrderTrack", "order_track", "track_orders", "Critical", "find_criticals", "parabolic_peak",
    "required_margin_pct", "Prediction", "predict_synchronous", "RunSignals", "run_signals",
    "find_stations", "Orbit", "Spectrogram", "orbits_at", "spectrogram",
]
