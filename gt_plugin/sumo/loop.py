"""The per-step plugin loop: observe every vehicle, decide for the game-controlled ones, command.

Rules (documented in docs/sumo.md):

- A game vehicle plays a pairwise game with every vehicle whose path crosses its own at a junction
  ahead, as long as neither has cleared that conflict point (centre past it by half its own length
  plus half the other's width). Each pair is solved with the game vehicle as ego, at the crossing
  angle measured from the lane shapes. With several such vehicles it takes the **most cautious**
  (lowest) of the pairwise accelerations.
- With no conflict it keeps tracking its desired speed with the game's own-cost optimum
  (:func:`gt_plugin.game.free_action`); it stays under plugin control until it leaves.
- Commands are exact: speed mode 0 and ``setSpeed(v + a dt)``, with the vType's accel/decel enforced
  here. SUMO's car-following is off for game vehicles (speed mode 0), so they do not brake for a
  slower leader on their own lane.
- States cross the SUMO/controller boundary through one scale factor (SUMO metres per controller
  metre; time unchanged), so the controller works in the paper's QCar units.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Collection, Mapping

from gt_plugin.controllers import Controller
from gt_plugin.game import GameParams, VehicleState, free_action, warm_up
from gt_plugin.geometry import Body, footprints_overlap
from gt_plugin.metrics import summarise_latency
from gt_plugin.sumo.paths import ConflictCache, Path, PathError, build_path
from gt_plugin.sumo.specs import GameSpec, SpecError, parse_spec
from gt_plugin.sumo.world import SumoWorld, VehicleObservation
from gt_plugin.trace import TraceRow

__all__ = ["LoopOptions", "VehicleSummary", "run_loop", "SUMMARY_COLUMNS"]

SUMMARY_COLUMNS = ("config", "vehicle", "controller", "role", "min_distance_m", "avg_speed_mps",
                   "decisions", "decision_mean_us", "decision_p95_us", "decision_max_us",
                   "collision", "crossed_first", "clear_time_s", "sim_end_s")
# States enter the controller rounded to 1 nm (1 nm/s): lane arithmetic leaves residues of ~1e-14 m
# (95.8 + 5.8 - 91.6 != 10 exactly) that are not physical but would break the model's exact ties,
# such as the symmetric deadlock of the paper's case 1A. 1 nm is far below any sensor's resolution.
_RESOLUTION_DIGITS = 9


@dataclass(frozen=True)
class LoopOptions:
    """How the loop runs.

    Attributes
    ----------
    scale
        SUMO metres per controller metre (10 for the QCar's 1/10 scale); time is not scaled.
    params
        Base game parameters, which each vehicle's ``gt.*`` overrides start from.
    end_s
        Stop at this simulation time [s]; ``None``: the configuration's end, else until every
        vehicle has left.
    """

    scale: float = 10.0
    params: GameParams = field(default_factory=GameParams)
    end_s: float | None = None


@dataclass(frozen=True)
class VehicleSummary:
    """One game vehicle's results (controller scale), a row of ``--output``."""

    vehicle: str
    controller: str
    role: str
    min_distance_m: float
    avg_speed_mps: float
    decisions: int
    decision_mean_us: float
    decision_p95_us: float
    decision_max_us: float
    collision: bool
    crossed_first: str
    clear_time_s: float
    sim_end_s: float


@dataclass
class _Record:
    """Mutable accumulator of one game vehicle while it is in the simulation."""

    spec: GameSpec
    controllers: dict[float, Controller] = field(default_factory=dict)
    min_dist_m: float = math.inf
    speed_sum: float = 0.0
    steps: int = 0
    decision_us: list[float] = field(default_factory=list)
    collision: bool = False
    partner: str | None = None
    conflict_at: tuple[str, float] | None = None  # (lane, position) where it meets the partner
    crossed: dict[str, float] = field(default_factory=dict)


def run_loop(world: SumoWorld, options: LoopOptions,
             on_trace: Callable[[TraceRow], None] | None = None,
             on_done: Callable[[VehicleSummary], None] | None = None,
             clock_ns: Callable[[], int] = time.perf_counter_ns,
             on_step: Callable[[float, Mapping[str, VehicleObservation]], None] | None = None,
             ) -> list[VehicleSummary]:
    """Run the simulation to its end (or ``options.end_s``) with the game controllers in the loop.

    Parameters
    ----------
    world
        A started simulation.
    options
        Scale, base parameters, end time.
    on_trace
        Called with every vehicle's state each step.
    on_done
        Called with a game vehicle's summary when it leaves (or at the end).
    clock_ns
        Times each decision.
    on_step
        Called each step with the time and every vehicle's observation, before the decisions.

    Raises
    ------
    SpecError
        A departing vehicle's ``gt.*`` parameters are bad, or its ``dt_s`` is not the step length.
    PathError
        A vehicle's route cannot be followed through the lanes.
    """
    dt = world.step_length_s()
    scale = options.scale
    end_s = options.end_s
    if end_s is None and world.end_time_s() > 0:
        end_s = world.end_time_s()  # the configuration's <end>: libsumo itself steps past it
    warm_up(options.params)
    records: dict[str, _Record] = {}
    paths: dict[str, Path | None] = {}  # None: a background vehicle whose route we cannot follow
    conflicts = ConflictCache()
    summaries: list[VehicleSummary] = []

    def finish(vid: str, t: float) -> None:
        rec = records.pop(vid)
        s = _summarise(vid, rec, dt, t)
        summaries.append(s)
        if on_done:
            on_done(s)

    while True:
        t = world.time_s()
        present = world.vehicle_ids()
        present_set = set(present)
        for vid in [v for v in records if v not in present_set]:
            finish(vid, t)  # arrived, removed or teleported away: its record is complete
        for vid in [v for v in paths if v not in present_set]:
            del paths[vid]
            conflicts.forget(vid)
        for vid in world.departed_ids():
            if vid in present_set and vid not in records:
                _register(world, vid, options.params, dt, records)
        if end_s is not None and t >= end_s - 1e-9:
            break
        if not present and world.min_expected() == 0:
            break
        obs = world.observe_all(present)
        if on_step:
            on_step(t, obs)
        for vid, o in obs.items():
            p = paths.get(vid)
            if p is None or p.offset_of(o.lane_id) is None:
                try:
                    paths[vid] = build_path(world, o.lane_id, world.route_ahead(vid))
                except PathError:
                    if vid in records:
                        raise  # a game vehicle must be able to follow its route
                    paths[vid] = None  # SUMO drives it; it just cannot be a game partner now
        for collider, victim, _ in world.collisions():
            for v in (collider, victim):
                if v in records:
                    records[v].collision = True
        bg_dist: dict[str, float] = {}
        poses = {vid: (o.centre_pose(), Body(o.length_m, o.width_m)) for vid, o in obs.items()}
        for gid, rec in records.items():
            _control(world, gid, rec, obs, poses, paths, conflicts, scale, dt, t, clock_ns,
                     on_trace, bg_dist, records.keys())
        if on_trace:
            for vid, o in obs.items():
                if vid not in records:
                    on_trace(TraceRow(t, vid, False, bg_dist.get(vid, math.nan),
                                         o.speed_mps / scale, o.accel_mps2 / scale, math.nan))
        world.step()
    for vid in list(records):
        finish(vid, world.time_s())
    return summaries


def _register(world: SumoWorld, vid: str, base: GameParams, dt: float,
              records: dict[str, _Record]) -> None:
    spec = parse_spec(lambda k: world.parameter(vid, k), f"vehicle {vid!r}", base)
    if spec is None:
        return
    if abs(spec.params.dt_s - dt) > 1e-9:
        raise SpecError(f"vehicle {vid!r}: the controller's dt_s {spec.params.dt_s} s differs from "
                        f"SUMO's step length {dt} s; set --step-length {spec.params.dt_s} "
                        "(or gt.dt_s to the step length)")
    world.take_control(vid)
    records[vid] = _Record(spec)


def _control(world: SumoWorld, gid: str, rec: _Record, obs: dict[str, VehicleObservation],
             poses: dict[str, tuple[tuple[float, float, float], Body]],
             paths: dict[str, Path | None], conflicts: ConflictCache,
             scale: float, dt: float, t: float, clock_ns: Callable[[], int],
             on_trace: Callable[[TraceRow], None] | None, bg_dist: dict[str, float],
             game_ids: Collection[str]) -> None:
    me = obs[gid]
    my_path = paths[gid]
    s_me = _centre_s(my_path, me)
    ego = VehicleState(0.0, round(me.speed_mps / scale, _RESOLUTION_DIGITS))
    accel = math.inf
    nearest = math.inf
    elapsed_ns = 0
    my_pose, my_body = poses[gid]
    cx, cy, _ = my_pose
    for oid, other in obs.items():
        if oid == gid:
            continue
        other_pose, other_body = poses[oid]
        ox, oy, _ = other_pose
        if footprints_overlap(my_pose, my_body, other_pose, other_body):
            rec.collision = True
        other_path = paths.get(oid)
        if other_path is None:
            continue
        c = conflicts.get(gid, my_path, oid, other_path)
        if c is None:
            continue
        d_me = c.s_a - s_me
        d_other = c.s_b - _centre_s(other_path, other)
        cleared = d_me < -(me.length_m + other.width_m) / 2 or \
            d_other < -(other.length_m + me.width_m) / 2
        if rec.partner is None and not cleared:
            rec.partner = oid  # the first vehicle it plays with: crossing order is about this pair
            rec.conflict_at = my_path.lane_at(c.s_a)  # survives a rebuilt path
        if rec.partner == oid:
            _note_crossing(rec, gid, oid, d_me, d_other, t)
        if cleared:
            continue  # one of them has cleared this conflict point: no game
        rec.min_dist_m = min(rec.min_dist_m, math.hypot(cx - ox, cy - oy) / scale)
        ctrl = rec.spec.controller_at(c.angle_rad, rec.controllers)
        t0 = clock_ns()
        a = ctrl.decide(VehicleState(round(d_me / scale, _RESOLUTION_DIGITS), ego.speed_mps),
                        VehicleState(round(d_other / scale, _RESOLUTION_DIGITS),
                                     round(other.speed_mps / scale, _RESOLUTION_DIGITS)))
        elapsed_ns += clock_ns() - t0
        accel = min(accel, a)
        nearest = min(nearest, d_me / scale)
        if oid not in game_ids:
            bg_dist[oid] = min(bg_dist.get(oid, math.inf), d_other / scale)
    if rec.conflict_at is not None and gid not in rec.crossed:
        off = my_path.offset_of(rec.conflict_at[0])
        if off is None or s_me > off + rec.conflict_at[1]:
            rec.crossed[gid] = t  # also when the partner has gone (or the lane is behind it)
    if accel == math.inf:
        t0 = clock_ns()
        accel = free_action(VehicleState(0.0, ego.speed_mps), rec.spec.params)
        elapsed_ns += clock_ns() - t0
    max_acc, max_dec = world.limits(gid)
    a_sumo = min(max(accel * scale, -max_dec), max_acc)
    v_new = max(me.speed_mps + a_sumo * dt, 0.0)
    world.set_speed(gid, v_new)
    decision_us = elapsed_ns / 1000.0
    rec.decision_us.append(decision_us)
    rec.speed_sum += me.speed_mps / scale
    rec.steps += 1
    if on_trace:
        on_trace(TraceRow(t, gid, True, nearest if nearest < math.inf else math.nan,
                             me.speed_mps / scale, (v_new - me.speed_mps) / dt / scale,
                             decision_us))


def _centre_s(path: Path, o: VehicleObservation) -> float:
    off = path.offset_of(o.lane_id)
    if off is None:  # not on its known path (only between a lane change and the rebuild)
        raise PathError(f"vehicle {o.vehicle_id!r} is on lane {o.lane_id!r}, off its path")
    return off + o.lane_pos_m - o.length_m / 2


def _note_crossing(rec: _Record, gid: str, oid: str, d_me: float, d_other: float,
                   t: float) -> None:
    if d_me < 0 and gid not in rec.crossed:
        rec.crossed[gid] = t
    if d_other < 0 and oid not in rec.crossed:
        rec.crossed[oid] = t


def _summarise(vid: str, rec: _Record, dt: float, t_end: float) -> VehicleSummary:
    lat = summarise_latency(rec.decision_us)
    if rec.crossed:
        first_t = min(rec.crossed.values())
        firsts = sorted(v for v, tt in rec.crossed.items() if tt == first_t)
        crossed_first = "+".join(firsts)
    else:
        crossed_first = "none"
    return VehicleSummary(
        vehicle=vid, controller=rec.spec.controller, role=rec.spec.role,
        min_distance_m=rec.min_dist_m if rec.min_dist_m < math.inf else math.nan,
        avg_speed_mps=rec.speed_sum / rec.steps if rec.steps else math.nan,
        decisions=lat.decisions, decision_mean_us=lat.mean_us, decision_p95_us=lat.p95_us,
        decision_max_us=lat.max_us, collision=rec.collision, crossed_first=crossed_first,
        clear_time_s=rec.crossed.get(vid, math.nan), sim_end_s=t_end)
