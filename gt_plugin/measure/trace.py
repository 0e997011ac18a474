"""The file formats every stage writes: the per-step trace and the batch's result rows.

Light on purpose (no numpy, no simulator) so that ``analysis`` can read the column lists from here.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TRACE_COLUMNS", "RESULT_COLUMNS", "SUMMARY_COLUMNS", "TraceRow"]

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


# One row per trial of a batch (gt_plugin.batch); units are the controller's.
RESULT_COLUMNS = ("scenario", "stage", "policy", "trial", "seed", "ego_controller", "ego_role",
                  "obstacle_controller", "obstacle_role", "min_distance_m", "ego_avg_speed_mps",
                  "decision_mean_us", "decision_p95_us", "decision_wcet_us", "collision",
                  "outcome", "expected_outcome", "matches_paper", "ego_clear_time_s",
                  "obstacle_clear_time_s", "error")

# One row per game vehicle of a run (gt_plugin.run --output); units are the controller's.
SUMMARY_COLUMNS = ("config", "vehicle", "controller", "role", "min_distance_m", "avg_speed_mps",
                   "decisions", "decision_mean_us", "decision_p95_us", "decision_max_us",
                   "collision", "crossed_first", "clear_time_s", "sim_end_s", "max_standstill_s")
