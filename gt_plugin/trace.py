"""The per-step trace every stage writes: one row per vehicle per sample (controller units)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TRACE_COLUMNS", "TraceRow"]

TRACE_COLUMNS = ("time_s", "vehicle", "controlled", "distance_m", "speed_mps", "accel_mps2",
                 "decision_us")


@dataclass(frozen=True)
class TraceRow:
    """One vehicle at one sample: the state at ``time_s`` and the action chosen there."""

    time_s: float
    vehicle: str
    controlled: bool
    distance_m: float
    speed_mps: float
    accel_mps2: float
    decision_us: float
