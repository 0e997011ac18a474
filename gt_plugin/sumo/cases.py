"""Run a scenario case (two vehicles, controller units) on a SUMO network: the batch's sumo stage.

The case is written out as SUMO files (route file with ``gt.*`` parameters, pure-XML obstacles,
a ``.sumocfg``) in a work folder, run through the plugin loop, and measured with the same metric
definitions as the ideal stage (:func:`gt_plugin.metrics.pair_metrics`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Callable, Mapping

from gt_plugin.game import GameParams
from gt_plugin.geometry import Body, footprints_overlap
from gt_plugin.ideal import PairResult
from gt_plugin.metrics import pair_metrics
from gt_plugin.scenario import CaseSpec, VehicleSpec
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.trace import TraceRow
from gt_plugin.sumo.netgeom import NetLanes, place_pair
from gt_plugin.sumo.paths import Path as LanePath
from gt_plugin.sumo.paths import PathError, build_path
from gt_plugin.sumo.world import SumoWorld, VehicleObservation, sumo_binary_env

__all__ = ["SumoCaseSetup", "SHIPPED_NET", "write_case_files", "run_case_in_sumo"]

SHIPPED_NET = Path(__file__).resolve().parents[2] / "sumo_net" / "cross.net.xml"


@dataclass(frozen=True)
class SumoCaseSetup:
    """Where and at what scale a case runs.

    Attributes
    ----------
    net
        The network; the routes must cross at one junction.
    ego_route, obstacle_route
        Edge ids of the two vehicles' routes.
    scale
        SUMO metres per controller metre.
    body_length_m, body_width_m
        Vehicle size in the controller's units (the QCar's 0.4 m x 0.2 m).
    """

    net: Path = SHIPPED_NET
    ego_route: tuple[str, ...] = ("W2C", "C2E")
    obstacle_route: tuple[str, ...] = ("S2C", "C2N")
    scale: float = 10.0
    body_length_m: float = 0.4
    body_width_m: float = 0.2


def _gt_params(spec: VehicleSpec, base: GameParams) -> str:
    """``<param>`` elements for a game vehicle: controller, role, and non-default parameters."""
    p = base.with_overrides(**dict(spec.params)) if spec.params else base
    default = GameParams()
    out = [f'<param key="gt.controller" value="{spec.controller}"/>']
    if spec.role:
        out.append(f'<param key="gt.role" value="{spec.role}"/>')
    for f in fields(GameParams):
        if f.name == "crossing_angle_rad":
            continue  # measured from the network
        value = getattr(p, f.name)
        if value != getattr(default, f.name):
            text = ",".join(repr(a) for a in value) if isinstance(value, tuple) else repr(value)
            out.append(f'<param key="gt.{f.name}" value="{text}"/>')
    return "".join(out)


def write_case_files(case: CaseSpec, folder: Path, setup: SumoCaseSetup = SumoCaseSetup()
                     ) -> Path:
    """Write the route file and ``.sumocfg`` for a case; returns the configuration's path.

    Raises
    ------
    PathError
        If a start distance puts a vehicle off its first lane, or the routes do not cross.
    ValueError
        For an obstacle SUMO's XML cannot express (fast-then-brake to a non-zero speed).
    """
    k = setup.scale
    length, width = setup.body_length_m * k, setup.body_width_m * k
    lanes = NetLanes(setup.net)
    place = place_pair(lanes, setup.ego_route, setup.obstacle_route, case.ego.distance_m * k,
                       case.obstacle.distance_m * k, length, length)
    acts = case.params.actions_mps2
    game_type = (f'<vType id="game" length="{length}" width="{width}" minGap="1" '
                 f'accel="{max(acts) * k}" decel="{-min(acts) * k}" '
                 f'emergencyDecel="{-min(acts) * k}" maxSpeed="{2.0 * k}" sigma="0"/>')
    vehicles = [game_type]
    for vid, spec, pos, edges in (("ego", case.ego, place.depart_pos_a_m, setup.ego_route),
                                  ("obstacle", case.obstacle, place.depart_pos_b_m,
                                   setup.obstacle_route)):
        speed = spec.speed_mps * k
        common = (f'depart="0" departPos="{pos:.4f}" departSpeed="{speed:.4f}" '
                  f'insertionChecks="none"><route edges="{" ".join(edges)}"/>')
        if spec.controller in ("nash", "stackelberg"):
            vehicles.append(f'<vehicle id="{vid}" type="game" {common}'
                            f'{_gt_params(spec, case.params)}</vehicle>')
            continue
        ignore = 'jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100" jmIgnoreJunctionFoeProb="1"'
        decel = (spec.decel_mps2 or 4.5 / k) * k
        vehicles.append(f'<vType id="{vid}_type" length="{length}" width="{width}" minGap="1" '
                        f'accel="2.6" decel="{decel}" maxSpeed="{max(speed, 0.01):.4f}" '
                        f'speedFactor="1" sigma="0" {ignore}/>')
        stop = ""
        if spec.controller == "fast_then_brake":
            if spec.final_speed_mps > 0:
                raise ValueError(f"case {case.id!r}: {vid}: fast_then_brake to "
                                 f"{spec.final_speed_mps} m/s is not expressible in SUMO XML here "
                                 "(only a lasting stop, final_speed_mps = 0)")
            assert spec.brake_distance_m is not None and spec.decel_mps2 is not None
            d_stop = spec.brake_distance_m - spec.speed_mps ** 2 / (2 * spec.decel_mps2)
            s_conf = place.conflict.s_b if vid == "obstacle" else place.conflict.s_a
            front = s_conf - d_stop * k + length / 2
            first = lanes.first_lane(edges[0])
            if not 0 < front <= lanes.lane_length(first):
                raise PathError(f"case {case.id!r}: {vid}'s stop ({d_stop:.3f} m before the "
                                f"conflict) is off its first lane {first!r}")
            stop = f'<stop lane="{first}" endPos="{front:.4f}" duration="100000"/>'
        vehicles.append(f'<vehicle id="{vid}" type="{vid}_type" {common}{stop}</vehicle>')
    folder.mkdir(parents=True, exist_ok=True)
    routes = folder / f"case_{case.id}.rou.xml"
    routes.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<routes>\n    '
                      + "\n    ".join(vehicles) + "\n</routes>\n", encoding="utf-8")
    cfg = folder / f"case_{case.id}.sumocfg"
    cfg.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<configuration>
    <input><net-file value="{setup.net.resolve()}"/><route-files value="{routes.name}"/></input>
    <time><begin value="0"/><end value="{case.duration_s}"/>
        <step-length value="{case.params.dt_s}"/></time>
    <processing><time-to-teleport value="-1"/><collision.check-junctions value="true"/>
        <collision.action value="warn"/></processing>
</configuration>
""", encoding="utf-8")
    return cfg


def run_case_in_sumo(case: CaseSpec, folder: Path, seed: int = 0,
                     setup: SumoCaseSetup = SumoCaseSetup(), latency_skip_s: float = 0.0,
                     clock_ns: Callable[[], int] = time.perf_counter_ns) -> PairResult:
    """Run one case through SUMO and the plugin loop; trace and metrics in controller units.

    The trace has one row per vehicle per step while it is in the simulation, named ``ego`` and
    ``obstacle``; ``distance_m`` is to the pair's conflict point along each path.
    """
    cfg = write_case_files(case, folder, setup)
    k = setup.scale
    lanes = NetLanes(setup.net)
    place = place_pair(lanes, setup.ego_route, setup.obstacle_route, case.ego.distance_m * k,
                       case.obstacle.distance_m * k, setup.body_length_m * k,
                       setup.body_length_m * k)
    paths: dict[str, LanePath] = {
        "ego": build_path(lanes, lanes.first_lane(setup.ego_route[0]), setup.ego_route),
        "obstacle": build_path(lanes, lanes.first_lane(setup.obstacle_route[0]),
                               setup.obstacle_route)}
    s_conf = {"ego": place.conflict.s_a, "obstacle": place.conflict.s_b}
    states: dict[tuple[float, str], tuple[float, float]] = {}
    decided: dict[tuple[float, str], tuple[float, float]] = {}
    min_sep = math.inf
    collision_t = math.nan
    sumo_binary_env()
    world = SumoWorld(cfg, ["--seed", str(seed), "--collision.check-junctions", "true",
                                  "--no-warnings", "true"])

    def on_step(t: float, obs: Mapping[str, VehicleObservation]) -> None:
        nonlocal min_sep, collision_t
        for vid in ("ego", "obstacle"):
            o = obs.get(vid)
            if o is None:
                continue
            off = paths[vid].offset_of(o.lane_id)
            if off is None:
                raise PathError(f"vehicle {vid!r} left its path (lane {o.lane_id!r})")
            d = (s_conf[vid] - (off + o.lane_pos_m - o.length_m / 2)) / k
            states[(t, vid)] = (d, o.speed_mps / k)
        if "ego" in obs and "obstacle" in obs:
            e, b = obs["ego"], obs["obstacle"]
            pe, pb = e.centre_pose(), b.centre_pose()
            min_sep = min(min_sep, math.hypot(pe[0] - pb[0], pe[1] - pb[1]) / k)
            hit = footprints_overlap(pe, Body(e.length_m, e.width_m), pb,
                                     Body(b.length_m, b.width_m))
            if math.isnan(collision_t) and (hit or world.collisions()):
                collision_t = t

    def on_trace(r: TraceRow) -> None:
        if r.controlled:
            decided[(r.time_s, r.vehicle)] = (r.accel_mps2, r.decision_us)

    try:
        run_loop(world, LoopOptions(scale=k, params=GameParams(), end_s=case.duration_s),
                 on_trace=on_trace, clock_ns=clock_ns, on_step=on_step)
    finally:
        world.close()
    rows = []
    for (t, vid), (d, v) in sorted(states.items()):
        accel, dec_us = decided.get((t, vid), (math.nan, math.nan))
        rows.append(TraceRow(t, vid, (t, vid) in decided, d, v, accel, dec_us))
    metrics = pair_metrics(rows, min_sep, collision_t, latency_skip_s)
    return PairResult(tuple(rows), metrics)
