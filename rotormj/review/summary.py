"""What a log holds: channels, duration, speed range, record rate, and the case and model it came from."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotormj.record import LogData, list_channels
from rotormj.review.signals import RunSignals

CASE_ATTACHMENT = "case.toml"
MODEL_ATTACHMENT = "model.xml"


def case_attachment_name(log: LogData) -> str | None:
    """``case.toml`` if attached, else the first attachment ending in ``.toml``."""
    if CASE_ATTACHMENT in log.attachments:
        return CASE_ATTACHMENT
    for name in log.attachments:
        if name.lower().endswith(".toml"):
            return name
    return None


def model_attachment_name(log: LogData) -> str | None:
    """``model.xml`` if attached, else the first attachment ending in ``.xml`` or ``.mjcf``."""
    if MODEL_ATTACHMENT in log.attachments:
        return MODEL_ATTACHMENT
    for name in log.attachments:
        if name.lower().endswith((".xml", ".mjcf")):
            return name
    return None


def log_case(log: LogData, log_path=None):
    """(Case or None, problem text) from the log's case attachment.

    Logs record ``[support] file`` as an absolute path (:func:`rotormj.case.writer.log_text`).
    An older log's relative path that is not found from the working directory is looked up
    beside the log (``log_path``), where a case and its data are usually kept together.
    """
    name = case_attachment_name(log)
    if name is None:
        return None, "no case attachment (*.toml) in the log"
    from rotormj.case.loader import loads_case
    from rotormj.errors import RotormjError

    try:
        text = log.attachments[name].decode()
        case = loads_case(text, source_path=f"<{name} in log>")
    except (RotormjError, UnicodeDecodeError) as e:
        return None, f"{name}: {e}"
    sp = case.support
    if log_path is not None and sp is not None and sp.source == "frf" and not all(Path(f).is_file() for f in sp.files):
        import tomllib

        from rotormj.case.loader import case_from_dict

        try:
            beside = case_from_dict(tomllib.loads(text), base_dir=Path(log_path).resolve().parent)
        except RotormjError:
            return case, ""
        if all(Path(f).is_file() for f in beside.support.files):
            return beside.replace(source_path=case.source_path, source_text=text), ""
    return case, ""


def rated_speed_rpm(log: LogData, case) -> float | None:
    """The case's rated speed (rpm), else a ``rated_speed_rpm`` metadata value; None if unknown."""
    if case is not None and case.rated_speed_rpm > 0:
        return float(case.rated_speed_rpm)
    for md in log.metadata.values():
        v = md.get("rated_speed_rpm")
        if v is not None:
            try:
                f = float(v)
            except ValueError:
                continue
            if f > 0:
                return f
    return None


def summarize(path, log: LogData, sig: RunSignals, case, case_problem: str) -> dict:
    """The summary section of the review (JSON-ready)."""
    chans = [{"topic": c.topic, "schema": c.schema_name, "encoding": c.message_encoding,
              "messages": c.message_count} for c in list_channels(Path(path))]
    t = log.t_s
    md = {k: dict(v) for k, v in log.metadata.items()}
    model_md = md.get("rotormj", {})
    sp = sig.speed_rpm
    rated = rated_speed_rpm(log, case)
    cname = case_attachment_name(log)
    return {
        "file": str(path),
        "source_topic": log.source,
        "channels": chans,
        "fields": list(log.fields),
        "samples": int(log.n_samples),
        "t_start_s": float(t[0]) if t.size else None,
        "t_end_s": float(t[-1]) if t.size else None,
        "duration_s": float(t[-1] - t[0]) if t.size else 0.0,
        # Samples missing inside the record (e.g. a damaged chunk dropped by --recover): no
        # order-tracking window spans one.
        "gaps_s": [list(g) for g in log.gaps_s],
        "skipped_chunks": [b.to_dict() for b in log.skipped],
        # damaged chunks of channels the review does not read (its numbers do not depend on them)
        "damaged_unread_chunks": [b.to_dict() for b in log.damaged_unread],
        "record_rate_hz": sig.record_rate_hz,
        "speed_min_rpm": float(np.nanmin(sp)),
        "speed_max_rpm": float(np.nanmax(sp)),
        "speed_start_rpm": float(sp[0]),
        "speed_end_rpm": float(sp[-1]),
        "keyphasor_pulses": int(log.keyphasor_t_s.size),
        "phase_reference": sig.angle_source,
        "speed_source": sig.speed_source,
        "stations": list(sig.stations),
        "station_aliases": dict(sig.aliases),
        "case": {
            "name": case.name if case is not None else model_md.get("case"),
            "rated_speed_rpm": rated,
            "attachment": cname,
            "has_support": (case.support is not None) if case is not None else None,
            "support_source": case.support.source if case is not None and case.support is not None else None,
            "problem": case_problem or None,
        },
        "model": {
            "attachment": model_attachment_name(log),
            "segments": model_md.get("segments"),
            "integrator": model_md.get("integrator"),
            "timestep_s": model_md.get("timestep_s"),
            "profile": model_md.get("profile"),
            "rotormj_version": model_md.get("rotormj_version"),
            "mujoco_version": model_md.get("mujoco_version"),
        },
        "metadata": md,
        "attachments": [{"name": k, "bytes": len(v)} for k, v in log.attachments.items()],
        "log_entries": [{"t_s": e.t_s, "level": e.level, "message": e.message} for e in log.errors],
    }
