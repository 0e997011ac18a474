"""The ideal stage: two vehicles in the controller's own kinematic model (the paper's MATLAB stage).

Each vehicle runs its own controller with itself as ego, from the true current states, and both
move by the model's Euler update ``v <- max(v + u dt, 0); d <- d - v dt``. No noise, no lag.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

from gt_plugin.controllers import Controller
from gt_plugin.game import VehicleState
from gt_plugin.game.model import separation_m
from gt_plugin.geometry import QCAR2_BODY, Body, footprints_overlap, pose
from gt_plugin.metrics import PairMetrics, pair_metrics
from gt_plugin.trace import TRACE_COLUMNS, TraceRow

__all__ = ["TraceRow", "PairResult", "simulate_pair", "TRACE_COLUMNS"]

@dataclass(frozen=True)
class PairResult:
    """A run's per-step trace and its metrics."""

    trace: tuple[TraceRow, ...]
    metrics: PairMetrics


def simulate_pair(ego: Controller, obstacle: Controller, ego_init: VehicleState,
                  obstacle_init: VehicleState, duration_s: float, dt_s: float = 0.1,
                  crossing_angle_rad: float = math.pi / 2, body: Body = QCAR2_BODY,
                  latency_skip_s: float = 0.0,
                  clock_ns: Callable[[], int] = time.perf_counter_ns) -> PairResult:
    """Run two vehicles through one intersection in the kinematic model.

    Parameters
    ----------
    ego, obstacle
        Their controllers; each decides with itself as ego.
    ego_init, obstacle_init
        Initial states (distance to the conflict point [m], speed [m/s]).
    duration_s
        Simulated time [s]; ``round(duration_s / dt_s)`` steps.
    dt_s
        Step [s]: the game's dt, so that prediction and motion are the same model.
    crossing_angle_rad
        Angle between the two paths (the obstacle approaches at this angle to the ego).
    body
        Footprint of both vehicles for the collision check.
    latency_skip_s
        Decisions before this time are left out of the latency figures.
    clock_ns
        The clock that times each decision (inject a fake one for byte-identical traces).

    Returns
    -------
    PairResult
        ``trace`` has one row per vehicle per sample (``steps + 1`` samples; the last sample has
        no action) and ``metrics`` the Table I figures.
    """
    steps = int(round(duration_s / dt_s))
    cos_a = math.cos(crossing_angle_rad)
    states = [ego_init, obstacle_init]
    ctrls = (ego, obstacle)
    names = ("ego", "obstacle")
    angles = (0.0, crossing_angle_rad)
    rows: list[TraceRow] = []
    min_sep = math.inf
    collision_t = math.nan
    for k in range(steps + 1):
        t = round(k * dt_s, 9)
        d1, d2 = states[0].distance_m, states[1].distance_m
        min_sep = min(min_sep, separation_m(d1, d2, cos_a))
        if math.isnan(collision_t) and footprints_overlap(pose(d1, angles[0]), body,
                                                          pose(d2, angles[1]), body):
            collision_t = t
        if k == steps:
            for i in (0, 1):
                rows.append(TraceRow(t, names[i], ctrls[i].is_game, states[i].distance_m,
                                     states[i].speed_mps, math.nan, math.nan))
            break
        accels = [0.0, 0.0]
        for i in (0, 1):
            me, other = states[i], states[1 - i]
            t0 = clock_ns()
            accels[i] = float(ctrls[i].decide(me, other))
            elapsed_us = (clock_ns() - t0) / 1000.0 if ctrls[i].is_game else math.nan
            rows.append(TraceRow(t, names[i], ctrls[i].is_game, me.distance_m, me.speed_mps,
                                 accels[i], elapsed_us))
        new = []
        for i in (0, 1):
            v = max(states[i].speed_mps + accels[i] * dt_s, 0.0)
            new.append(VehicleState(states[i].distance_m - v * dt_s, v))
        states = new
    metrics = pair_metrics(rows, min_sep, collision_t, latency_skip_s)
    return PairResult(tuple(rows), metrics)
