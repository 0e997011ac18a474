"""Run a scenario case on the hil stage: SUMO world, simulated QCar 2 game cars (batch ``--stage hil``).

The case is written as SUMO files by :func:`gt_plugin.sumo.cases.write_case_files` (the same as the
sumo stage: scripted obstacles are SUMO's, in pure XML) and driven by :func:`hil_bridge.loop.run_hil`.
Metrics are computed on the world's 100 Hz grid from the cars' true motion, with the same
definitions as the other stages; timing is per control step after ``latency_skip_s``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Mapping

from gt_plugin.geometry import Body, footprints_overlap
from gt_plugin.ideal import PairResult
from gt_plugin.metrics import pair_metrics, summarise_latency
from gt_plugin.scenario import CaseSpec
from gt_plugin.sumo.cases import SumoCaseSetup, write_case_files
from gt_plugin.sumo.netgeom import NetLanes, place_pair
from gt_plugin.sumo.paths import Path as LanePath
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from gt_plugin.trace import TraceRow
from hil_bridge.loop import HilParams, HilRun, run_hil

__all__ = ["run_case_on_hil", "run_case_on_hil_full"]




def run_case_on_hil_full(case: CaseSpec, folder: Path, seed: int = 0,
                         params: HilParams = HilParams(), latency_skip_s: float = 0.0,
                         setup: SumoCaseSetup = SumoCaseSetup()) -> tuple[PairResult, HilRun]:
    """Run one case on the hil stage; returns the pair result and the loop's report."""
    cfg = write_case_files(case, folder, setup)
    k = params.scale.sumo_m_per_qcar_m
    length, width = setup.body_length_m * k, setup.body_width_m * k
    place = place_pair(NetLanes(setup.net), setup.ego_route, setup.obstacle_route,
                       case.ego.distance_m * k, case.obstacle.distance_m * k, length, length)
    s_conf = {"ego": place.conflict.s_a, "obstacle": place.conflict.s_b}
    body = Body(length, width)
    rows: list[TraceRow] = []
    min_sep = math.inf
    collision_t = math.nan

    def on_sample(t: float, v: Mapping[str, tuple[LanePath, float, float, bool]]) -> None:
        nonlocal min_sep, collision_t
        poses = {}
        for vid in ("ego", "obstacle"):
            if vid in v:
                path, s, speed, controlled = v[vid]
                rows.append(TraceRow(round(t, 9), vid, controlled, (s_conf[vid] - s) / k,
                                     speed / k, math.nan, math.nan))
                poses[vid] = path.pose_at(s)
        if len(poses) == 2:
            pe, pb = poses["ego"], poses["obstacle"]
            min_sep = min(min_sep, math.hypot(pe[0] - pb[0], pe[1] - pb[1]) / k)
            if math.isnan(collision_t) and footprints_overlap(pe, body, pb, body):
                collision_t = t

    sumo_binary_env()
    world = SumoWorld(cfg, ["--seed", str(seed), "--collision.check-junctions", "true",
                                  "--no-warnings", "true"])
    try:
        run = run_hil(world, params, seed, case.duration_s, latency_skip_s, on_sample=on_sample)
    finally:
        world.close()
    metrics = pair_metrics(rows, min_sep, collision_t, latency_skip_s)
    lat = {c.vehicle: c.latency for c in run.cars}
    none = summarise_latency([])
    metrics = replace(metrics, ego_latency=lat.get("ego", none),
                      obstacle_latency=lat.get("obstacle", none))
    return PairResult(tuple(rows), metrics), run


def run_case_on_hil(case: CaseSpec, folder: Path, seed: int = 0, latency_skip_s: float = 0.0,
                    params: HilParams = HilParams()) -> PairResult:
    """Run one case on the hil stage (the batch's entry point)."""
    return run_case_on_hil_full(case, folder, seed, params, latency_skip_s)[0]
