"""The per-step plugin loop: observe every vehicle, ask the policy for each game vehicle, command.

Each SUMO step:

1. every vehicle is observed (lane, position, speed, pose; type sizes once) and its path through
   the lanes is built once (rebuilt after a lane change);
2. for each game vehicle the loop describes what it knows, an :class:`~gt_plugin.control.EgoView`:
   every vehicle whose path crosses its own inside a junction ahead (the conflict point's distance
   along each path, speeds, the crossing angle from the lane shapes), in SUMO units with the scale
   to the controller's; the one control policy (:mod:`gt_plugin.control.policy`) turns it into an
   acceleration;
3. the command is exact: speed mode 0 and ``setSpeed(v + a dt)`` (the policy has applied the vType's
   accel / decel). SUMO's car-following is off for game vehicles, so they do not brake for a
   slower leader on their own lane;
4. step listeners (:mod:`gt_plugin.measure.listener`) get the step's snapshot.

The controller works in the paper's QCar units: states cross the boundary through one scale factor
(SUMO metres per controller metre; time unchanged), inside the policy.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable

from gt_plugin.control import EgoView, Encounter, VehiclePolicy, make_policy
from gt_plugin.game import GameParams, warm_up
from gt_plugin.geometry import ConflictCache, Path, PathError, build_path, centre_s
from gt_plugin.measure.listener import (DecisionSample, StepListener, StepSnapshot,
                                        VehicleSample, cleanup, notify)
from gt_plugin.specs import GameSpec, check_step, parse_spec
from gt_plugin.sumo.world import SumoWorld, VehicleObservation

__all__ = ["LoopOptions", "run_loop"]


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
    policy
        The control policy of every game vehicle (see ``gt_plugin.control.POLICIES``).
    """

    scale: float = 10.0
    params: GameParams = field(default_factory=GameParams)
    end_s: float | None = None
    policy: str = "paper"


@dataclass
class _Game:
    """A game vehicle while it is in the simulation."""

    spec: GameSpec
    policy: VehiclePolicy


def run_loop(world: SumoWorld, options: LoopOptions, listeners: Iterable[StepListener] = (),
             clock_ns: Callable[[], int] = time.perf_counter_ns) -> float:
    """Run the simulation to its end (or ``options.end_s``) with the game controllers in the loop.

    Parameters
    ----------
    world
        A started simulation.
    options
        Scale, base parameters, end time, policy.
    listeners
        Step listeners, called after every step's commands with its snapshot, and at the end.
    clock_ns
        Times each decision.

    Returns
    -------
    float
        The simulation time at which the loop stopped [s].

    Raises
    ------
    SpecError
        A departing vehicle's ``gt.*`` parameters are bad, or its ``dt_s`` is not the step length.
    PathError
        A game vehicle's route cannot be followed through the lanes.
    """
    dt = world.step_length_s()
    scale = options.scale
    end_s = options.end_s
    if end_s is None and world.end_time_s() > 0:
        end_s = world.end_time_s()  # the configuration's <end>: libsumo itself steps past it
    warm_up(options.params)
    active = list(listeners)
    games: dict[str, _Game] = {}
    paths: dict[str, Path | None] = {}  # None: a background vehicle whose route we cannot follow
    conflicts = ConflictCache()

    while True:
        t = world.time_s()
        present = world.vehicle_ids()
        present_set = set(present)
        for vid in [v for v in games if v not in present_set]:
            del games[vid]  # arrived, removed or teleported away
        for vid in [v for v in paths if v not in present_set]:
            del paths[vid]
            conflicts.forget(vid)
        for vid in world.departed_ids():
            if vid in present_set and vid not in games:
                _register(world, vid, options, dt, games)
        if end_s is not None and t >= end_s - 1e-9:
            break
        if not present and world.min_expected() == 0:
            break
        obs = world.observe_all(present)
        for vid, o in obs.items():
            p = paths.get(vid)
            if p is None or p.offset_of(o.lane_id) is None:
                try:
                    paths[vid] = build_path(world, o.lane_id, world.route_ahead(vid))
                except PathError:
                    if vid in games:
                        raise  # a game vehicle must be able to follow its route
                    paths[vid] = None  # SUMO drives it; it just cannot be a game partner now
        decisions: list[DecisionSample] = []
        for gid, g in games.items():
            me = obs[gid]
            view = _view(world, gid, obs, paths, conflicts, scale)
            t0 = clock_ns()
            d = g.policy.decide(view)
            decision_us = (clock_ns() - t0) / 1000.0
            v_new = max(me.speed_mps + d.accel_mps2 * dt, 0.0)
            world.set_speed(gid, v_new)
            decisions.append(DecisionSample(gid, t, g.spec.controller, g.spec.role, view, d,
                                            (v_new - me.speed_mps) / dt, decision_us))
        if active:
            notify(active, StepSnapshot(t, scale, _samples(obs, paths, games),
                                        tuple(decisions), tuple(world.collisions())))
        world.step()
    t_end = world.time_s()
    cleanup(active, t_end)
    return t_end


def _register(world: SumoWorld, vid: str, options: LoopOptions, dt: float,
              games: dict[str, _Game]) -> None:
    spec = parse_spec(lambda k: world.parameter(vid, k), f"vehicle {vid!r}", options.params)
    if spec is None:
        return
    check_step(spec, dt, f"vehicle {vid!r}")
    world.take_control(vid)
    games[vid] = _Game(spec, make_policy(options.policy, spec.build()))


def _view(world: SumoWorld, gid: str, obs: dict[str, VehicleObservation],
          paths: dict[str, Path | None], conflicts: ConflictCache, scale: float) -> EgoView:
    """What game vehicle ``gid`` knows: every vehicle whose path crosses its own (SUMO units)."""
    me = obs[gid]
    my_path = paths[gid]
    assert my_path is not None  # a game vehicle's path always builds, or the loop raised
    s_me = centre_s(my_path, gid, me.lane_id, me.lane_pos_m, me.length_m)
    encounters = []
    for oid, other in obs.items():
        if oid == gid:
            continue
        other_path = paths.get(oid)
        if other_path is None:
            continue
        c = conflicts.get(gid, my_path, oid, other_path)
        if c is None:
            continue
        s_other = centre_s(other_path, oid, other.lane_id, other.lane_pos_m, other.length_m)
        encounters.append(Encounter(oid, c.s_a - s_me, c.s_b - s_other, other.speed_mps,
                                    c.angle_rad, other.length_m, other.width_m))
    max_acc, max_dec = world.limits(gid)
    return EgoView(gid, me.speed_mps, me.length_m, me.width_m, scale, max_acc, max_dec,
                   tuple(encounters))


def _samples(obs: dict[str, VehicleObservation], paths: dict[str, Path | None],
             games: dict[str, _Game]) -> dict[str, VehicleSample]:
    out = {}
    for vid, o in obs.items():
        p = paths.get(vid)
        s = centre_s(p, vid, o.lane_id, o.lane_pos_m, o.length_m) if p is not None else math.nan
        out[vid] = VehicleSample(vid, vid in games, o.centre_pose(), o.length_m, o.width_m,
                                 o.speed_mps, o.accel_mps2, p, s, o.lane_id, o.lane_pos_m)
    return out
