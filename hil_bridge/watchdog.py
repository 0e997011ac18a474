"""The car's watchdog: bad sensor values, stale data, missed deadlines, controller exceptions.

On any fault the car commands zero throttle for that control step and the run records the fault.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

__all__ = ["WatchdogParams", "Fault", "FAULT_KINDS", "check_sensors", "check_age",
           "check_deadline"]

FAULT_KINDS = ("sensor_invalid", "stale_data", "missed_deadline", "controller_exception")


@dataclass(frozen=True)
class WatchdogParams:
    """Limits of the watchdog.

    Attributes
    ----------
    max_age_s
        The other car's state may be at most this old [s] (0.25: five times the default latency).
    deadline_s
        A control step's computation must end within this [s]: the 100 Hz period.
    enforce_deadline
        Act on a missed deadline (zero throttle). On by default in ``--realtime`` runs; off in the
        default as-fast-as-possible runs, where the deadline is judged by wall time that has no
        bearing on the simulated car and would make a seeded run depend on the machine's load
        (overruns are still recorded).
    """

    max_age_s: float = 0.25
    deadline_s: float = 0.01
    enforce_deadline: bool = False


@dataclass(frozen=True)
class Fault:
    """One watchdog event."""

    time_s: float
    vehicle: str
    kind: str
    detail: str
    acted: bool = True


def check_sensors(values: Iterable[float]) -> str | None:
    """A reason if any reading is NaN or infinite."""
    for v in values:
        if not math.isfinite(v):
            return f"non-finite reading {v!r}"
    return None


def check_age(age_s: float, params: WatchdogParams) -> str | None:
    """A reason if the newest peer data is older than allowed."""
    if age_s > params.max_age_s:
        return f"peer state {age_s * 1000:.0f} ms old (limit {params.max_age_s * 1000:.0f} ms)"
    return None


def check_deadline(compute_s: float, params: WatchdogParams) -> str | None:
    """A reason if a control step's computation overran the deadline."""
    if compute_s > params.deadline_s:
        return f"control step took {compute_s * 1000:.2f} ms (deadline {params.deadline_s * 1000:.0f} ms)"
    return None
