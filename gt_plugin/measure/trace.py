"""The file formats every stage writes: the per-step trace and the batch's result rows, and the
one trace writer and number format.

Light on purpose (no numpy, no simulator) so that ``analysis`` can read the column lists from here.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Iterable

__all__ = ["TRACE_COLUMNS", "RESULT_COLUMNS", "BATCH_PROVENANCE", "SUMMARY_COLUMNS",
           "RUN_PROVENANCE", "TRAFFIC_PROVENANCE", "TraceRow", "fmt", "TraceWriter",
           "write_trace"]


def fmt(x: object, digits: int = 10) -> str:
    """A value as the result files write it: floats with ``digits`` significant digits ('nan'
    for NaN), booleans as 1 / 0, anything else as its string."""
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, float):
        return "nan" if math.isnan(x) else format(x, f".{digits}g")
    return str(x)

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
# What made a batch's file, the same on every row after the columns above (docs/batch.md): the
# matrix (its file's stem and a digest of its bytes), the base parameters (name or file, digest of
# their values), the hil stage's noise factor and latency (empty on other stages), the batch's
# --seed, --trials, --only and --no-timing, and the version of gt-sumo. --resume checks them.
BATCH_PROVENANCE = ("matrix", "matrix_sha256", "params", "params_sha256", "noise", "latency_ms",
                    "batch_seed", "trials", "only", "no_timing", "version")

# One row per game vehicle of a run (gt_plugin.run --output); units are the controller's.
SUMMARY_COLUMNS = ("config", "vehicle", "controller", "role", "min_distance_m", "avg_speed_mps",
                   "decisions", "decision_mean_us", "decision_p95_us", "decision_max_us",
                   "collision", "crossed_first", "clear_time_s", "sim_end_s", "max_standstill_s",
                   "stalled_s", "stalled_at_end")
# What made a run's --output, the same on every row after the columns above (docs/sumo.md): the
# stage (sumo: gt_plugin.run; hil: hil_bridge.run), the policy of vehicles without gt.policy, the
# base parameters, the scale, the seed (empty: the configuration's), --share, --end, the hil
# stage's sensing options (empty for sumo), SUMO's own options and the version of gt-sumo.
RUN_PROVENANCE = ("stage", "default_policy", "params", "params_sha256", "scale", "seed",
                  "share", "end_s", "noise", "latency_ms", "jitter_ms", "realtime", "sumo_args",
                  "version")
# What made a traffic file, the same on every row after gt_plugin.traffic's own columns: a
# digest of the configuration file (the network column names it; a digest, not a path, so the
# same run gives the same bytes on every machine), the digest of the parameter set, the command's
# shares and seeds, the simulated span, the scale, SUMO's own options and the version of gt-sumo.
TRAFFIC_PROVENANCE = ("config_sha256", "params_sha256", "shares", "seeds", "duration_s", "scale",
                      "sumo_args", "version")


class TraceWriter:
    """Trace rows to an open text file, the header first; ``timing`` False leaves the decision
    time empty (byte-identical reruns)."""

    def __init__(self, f: IO[str], timing: bool = True) -> None:
        self._w = csv.writer(f)
        self._timing = timing
        self._w.writerow(TRACE_COLUMNS)

    def row(self, r: TraceRow) -> None:
        self._w.writerow([fmt(r.time_s), r.vehicle, fmt(r.controlled), fmt(r.distance_m),
                          fmt(r.speed_mps), fmt(r.accel_mps2),
                          fmt(r.decision_us) if self._timing else ""])


def write_trace(path: Path, rows: Iterable[TraceRow], timing: bool = True) -> None:
    """A whole trace to ``path`` (its folder made), written to a temporary file and renamed: an
    interrupted writer never leaves half a trace."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = TraceWriter(f, timing)
        for r in rows:
            w.row(r)
    os.replace(tmp, path)
