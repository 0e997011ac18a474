"""The Table I / Table II metrics of one two-vehicle run, computed from its sampled states.

Pure (numpy). Shared by every stage so that ideal, sumo and hil figures mean the same thing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

import numpy as np

if TYPE_CHECKING:
    from gt_plugin.measure.trace import TraceRow

__all__ = ["REST_SPEED_MPS", "PairMetrics", "LatencySummary", "summarise_latency", "crossing_time",
           "classify", "pair_metrics"]

# Below this a vehicle is at rest: Euler steps of 0.05 m/s leave float residues such as 1.4e-17.
REST_SPEED_MPS = 1e-6


@dataclass(frozen=True)
class LatencySummary:
    """Decision times of one vehicle [us]; NaN where it took no (timed) decision."""

    decisions: int
    mean_us: float
    p95_us: float
    max_us: float


@dataclass(frozen=True)
class PairMetrics:
    """What one run measured.

    Attributes
    ----------
    min_distance_m
        Smallest Euclidean distance between the two centres over the sampled run.
    ego_avg_speed_mps, obstacle_avg_speed_mps
        Mean speed over the run (distance travelled / duration under Euler steps).
    ego_latency, obstacle_latency
        Decision times of each vehicle (NaN figures for a scripted vehicle).
    collision
        Whether the bodies overlapped at any sample (or the simulator reported a collision).
    collision_time_s
        First sample of overlap, NaN if none.
    ego_clear_time_s, obstacle_clear_time_s
        When the centre first passed the conflict point (distance < 0); NaN if never.
    outcome
        ``collision``, else ``ego_first`` / ``obstacle_first`` by crossing order,
        ``simultaneous`` for a crossing in the same sample, ``deadlock`` if neither crossed.
    """

    min_distance_m: float
    ego_avg_speed_mps: float
    obstacle_avg_speed_mps: float
    ego_latency: LatencySummary
    obstacle_latency: LatencySummary
    collision: bool
    collision_time_s: float
    ego_clear_time_s: float
    obstacle_clear_time_s: float
    outcome: str


def summarise_latency(decision_us: Sequence[float]) -> LatencySummary:
    """Count, mean, p95 and max of the finite decision times given."""
    arr = np.asarray([x for x in decision_us if math.isfinite(x)], dtype=float)
    if arr.size == 0:
        nan = float("nan")
        return LatencySummary(0, nan, nan, nan)
    return LatencySummary(int(arr.size), float(arr.mean()), float(np.percentile(arr, 95)),
                          float(arr.max()))


def crossing_time(times_s: Sequence[float], distances_m: Sequence[float]) -> float:
    """First sample time at which the distance is below zero; NaN if it never is."""
    for t, d in zip(times_s, distances_m):
        if d < 0.0:
            return float(t)
    return float("nan")


def classify(collision: bool, ego_clear_s: float, obstacle_clear_s: float) -> str:
    """The outcome label of a run (see :class:`PairMetrics`)."""
    if collision:
        return "collision"
    e, o = math.isfinite(ego_clear_s), math.isfinite(obstacle_clear_s)
    if not e and not o:
        return "deadlock"
    if e and o and ego_clear_s == obstacle_clear_s:
        return "simultaneous"
    if e and (not o or ego_clear_s < obstacle_clear_s):
        return "ego_first"
    return "obstacle_first"


def pair_metrics(trace: Sequence["TraceRow"], min_distance_m: float, collision_time_s: float,
                 latency_skip_s: float = 0.0) -> PairMetrics:
    """The metrics of a two-vehicle run from its trace (vehicles named ``ego`` and ``obstacle``).

    Parameters
    ----------
    trace
        Rows in time order; ``distance_m`` is to the pair's conflict point.
    min_distance_m
        Smallest centre-to-centre distance over the run (the stage measures it in its geometry).
    collision_time_s
        First sample at which the bodies overlapped (or the simulator reported a collision); NaN if
        none.
    latency_skip_s
        Decisions before this time are left out of the latency figures (the paper drops 2 s).
    """
    per: dict[str, tuple[list[float], list[float], list[float]]] = {
        "ego": ([], [], []), "obstacle": ([], [], [])}
    for r in trace:
        times, dists, lat = per[r.vehicle]
        times.append(r.time_s)
        dists.append(r.distance_m)
        if r.time_s >= latency_skip_s - 1e-9 and math.isfinite(r.decision_us):
            lat.append(r.decision_us)

    def avg_speed(times: list[float], dists: list[float]) -> float:
        span = times[-1] - times[0] if times else 0.0
        return (dists[0] - dists[-1]) / span if span > 0 else float("nan")

    ego_clear = crossing_time(per["ego"][0], per["ego"][1])
    obs_clear = crossing_time(per["obstacle"][0], per["obstacle"][1])
    collided = not math.isnan(collision_time_s)
    return PairMetrics(
        min_distance_m=min_distance_m,
        ego_avg_speed_mps=avg_speed(per["ego"][0], per["ego"][1]),
        obstacle_avg_speed_mps=avg_speed(per["obstacle"][0], per["obstacle"][1]),
        ego_latency=summarise_latency(per["ego"][2]),
        obstacle_latency=summarise_latency(per["obstacle"][2]),
        collision=collided,
        collision_time_s=collision_time_s,
        ego_clear_time_s=ego_clear,
        obstacle_clear_time_s=obs_clear,
        outcome=classify(collided, ego_clear, obs_clear),
    )
