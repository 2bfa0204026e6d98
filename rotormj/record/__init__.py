"""rotormj.record: MCAP logs of simulated run-ups (Foxglove-compatible).

`Recorder` writes them, `read_log` reads them back into numpy, `recover` repairs a recording
that was killed, and `graceful_signals` turns SIGTERM/Ctrl-C into a clean finish.
"""

from .reader import ChannelInfo, Event, LogData, LogEntry, list_channels, read_log
from .recover import RecoveryReport, recover
from .schema import RecordError, StateLayout, proto_safe_name
from .writer import Recorder, SignalFlag, graceful_signals

__all__ = [
    "Recorder",
    "graceful_signals",
    "SignalFlag",
    "read_log",
    "list_channels",
    "LogData",
    "Event",
    "LogEntry",
    "ChannelInfo",
    "recover",
    "RecoveryReport",
    "RecordError",
    "StateLayout",
    "proto_safe_name",
]
