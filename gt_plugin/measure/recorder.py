"""The one recorder of a two-vehicle run's metrics, fed by every stage.

Every stage hands it the same things: each vehicle's distance to the pair's conflict point and its
speed (and, for a decision, the action and its time), and the two footprints' poses. From them it
measures the separation (centre to centre), the footprint overlap and the crossing order, the same
way for the ideal, sumo and hil stages.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gt_plugin.geometry import Body, footprints_overlap
from gt_plugin.measure.metrics import PairMetrics, pair_metrics
from gt_plugin.measure.trace import TraceRow

__all__ = ["PairResult", "PairRecorder", "PAIR_NAMES"]

PAIR_NAMES = ("ego", "obstacle")


@dataclass(frozen=True)
class PairResult:
    """A run's per-step trace and its metrics."""

    trace: tuple[TraceRow, ...]
    metrics: PairMetrics


class PairRecorder:
    """Accumulates the samples of an ``ego`` / ``obstacle`` run.

    Parameters
    ----------
    ego_body, obstacle_body
        Footprints in the units of the poses given to :meth:`poses`.
    scale
        Pose units per controller metre: separations are reported in controller metres.
    """

    def __init__(self, ego_body: Body, obstacle_body: Body, scale: float = 1.0) -> None:
        self._bodies = (ego_body, obstacle_body)
        self._scale = scale
        self._rows: list[TraceRow] = []
        self._min_sep = math.inf
        self._collision_t = math.nan

    def vehicle(self, time_s: float, vehicle: str, controlled: bool, distance_m: float,
                speed_mps: float, accel_mps2: float = math.nan,
                decision_us: float = math.nan) -> None:
        """One vehicle at one sample (controller units; the action chosen there, if any)."""
        self._rows.append(TraceRow(time_s, vehicle, controlled, distance_m, speed_mps, accel_mps2,
                                   decision_us))

    def poses(self, time_s: float, ego: tuple[float, float, float],
              obstacle: tuple[float, float, float], reported_collision: bool = False) -> None:
        """Both footprints at one sample; ``reported_collision``: the simulator saw one."""
        self._min_sep = min(self._min_sep,
                            math.hypot(ego[0] - obstacle[0], ego[1] - obstacle[1]) / self._scale)
        if math.isnan(self._collision_t) and (
                reported_collision or footprints_overlap(ego, self._bodies[0], obstacle,
                                                         self._bodies[1])):
            self._collision_t = time_s

    def result(self, latency_skip_s: float = 0.0) -> PairResult:
        """The trace in sample order and the metrics (latency after ``latency_skip_s``)."""
        rows = tuple(self._rows)
        return PairResult(rows, pair_metrics(rows, self._min_sep, self._collision_t,
                                             latency_skip_s))
