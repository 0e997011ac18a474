"""The ideal stage: two vehicles in the controller's own kinematic model (the paper's MATLAB stage).

Each vehicle runs its own controller with itself as ego, from the true current states, and both
move by the model's Euler update ``v <- max(v + u dt, 0); d <- d - v dt``. No noise, no lag.

With the ``paper`` policy the pair plays its game at every step from start to end, as the paper's
simulation does (there is no network, so no vehicle ever leaves the game): the controllers are
called directly, which is what Table I measures. With any other policy each game vehicle decides
through that policy (:mod:`gt_plugin.control`) from an :class:`~gt_plugin.control.EgoView` of the
two straight paths (in full-scale units, 10 metres per QCar metre, as the SUMO stage gives them),
exactly as the SUMO and hil loops do.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, ClassVar

from gt_plugin.control import Controller, Partner
from gt_plugin.game import VehicleState
from gt_plugin.geometry import QCAR2_BODY, Body, pose
from gt_plugin.measure.recorder import PAIR_NAMES, PairRecorder, PairResult
from gt_plugin.perception import (PAIR_KNOWS, EgoKnowledge, GameVehicle, PairScene, Sighting,
                                  register_game_vehicle, view_of)
from gt_plugin.scenario import CaseSpec, build_controller
from gt_plugin.specs import GameSpec

__all__ = ["IdealStage", "simulate_pair", "pair_knowledge", "WORLD_SCALE"]


def simulate_pair(ego: Controller, obstacle: Controller, ego_init: VehicleState,
                  obstacle_init: VehicleState, duration_s: float, dt_s: float = 0.1,
                  crossing_angle_rad: float = math.pi / 2, body: Body = QCAR2_BODY,
                  latency_skip_s: float = 0.0,
                  clock_ns: Callable[[], int] = time.perf_counter_ns,
                  policy: str = "paper") -> PairResult:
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
    policy
        ``paper``: the controllers are called directly every step. Otherwise each game vehicle
        is registered with the policy of that name and decides from its view of the pair.

    Returns
    -------
    PairResult
        ``trace`` has one row per vehicle per sample (``steps + 1`` samples; the last sample has
        no action) and ``metrics`` the Table I figures.
    """
    steps = int(round(duration_s / dt_s))
    states = [ego_init, obstacle_init]
    ctrls = (ego, obstacle)
    angles = (0.0, crossing_angle_rad)
    rec = PairRecorder(body, body)
    games: list[GameVehicle | None] = [
        register_game_vehicle(PAIR_NAMES[i], GameSpec(c.name, c.role or "-", c.params, policy),
                              dt_s, WORLD_SCALE)
        if policy != "paper" and c.is_game and c.params is not None else None
        for i, c in enumerate(ctrls)]
    for k in range(steps + 1):
        t = round(k * dt_s, 9)
        rec.poses(t, pose(states[0].distance_m, angles[0]), pose(states[1].distance_m, angles[1]))
        if k == steps:
            for i in (0, 1):
                rec.vehicle(t, PAIR_NAMES[i], ctrls[i].is_game, states[i].distance_m,
                            states[i].speed_mps)
            break
        accels = [0.0, 0.0]
        for i in (0, 1):
            me, other = states[i], states[1 - i]
            g = games[i]
            t0 = clock_ns()
            if g is None:
                accels[i] = float(ctrls[i].decide(me, (Partner(me.distance_m, other,
                                                               crossing_angle_rad),)))
            else:
                scene, ego_k = pair_knowledge(PAIR_NAMES[i], PAIR_NAMES[1 - i], me, other,
                                              crossing_angle_rad, body, ctrls[1 - i],
                                              games[1 - i])
                view = view_of(scene, ego_k, WORLD_SCALE, t)
                accels[i] = g.policy.decide(view).accel_mps2 / WORLD_SCALE
            elapsed_us = (clock_ns() - t0) / 1000.0 if ctrls[i].is_game else math.nan
            rec.vehicle(t, PAIR_NAMES[i], ctrls[i].is_game, me.distance_m, me.speed_mps,
                        accels[i], elapsed_us)
        new = []
        for i in (0, 1):
            v = max(states[i].speed_mps + accels[i] * dt_s, 0.0)
            new.append(VehicleState(states[i].distance_m - v * dt_s, v))
        states = new
    return rec.result(latency_skip_s)


WORLD_SCALE = 10.0  # the policy sees the pair as the SUMO stage does: full-scale metres, 1:10


def pair_knowledge(me_id: str, other_id: str, me: VehicleState, other: VehicleState | None,
                   angle: float, body: Body, other_ctrl: Controller,
                   other_game: GameVehicle | None, age_s: float = 0.0,
                   bounds: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0),
                   braking: tuple[float, float] = (0.0, math.inf)
                   ) -> tuple[PairScene, EgoKnowledge]:
    """What one of a pair knows (its state and the other's, as given: the true ones in the
    kinematic model; the qlabs stage gives its estimates, their bounds and age), in the full-scale
    world units the SUMO and hil stages give the policy (``WORLD_SCALE`` metres per QCar metre),
    so that its world-unit thresholds mean the same on every stage.

    ``other`` None: the ego has no state of it yet (qlabs: no message has arrived); ``bounds``:
    (own position, own speed, other's position, other's speed) [QCar units]; ``braking``: its
    drivetrain's (delay [s], deceleration [world m/s^2])."""
    k = WORLD_SCALE
    if other is None:
        seen = Sighting(other_id, False, math.nan, math.nan, body.length_m * k,
                        body.width_m * k, is_game=other_ctrl.is_game)
        d_other = math.nan
    else:
        role, pol = other_game.declared if other_game is not None else ("", "")
        seen = Sighting(other_id, True, math.nan, other.speed_mps * k, body.length_m * k,
                        body.width_m * k, "", other_ctrl.is_game, False, role, pol, age_s,
                        bounds[2] * k, bounds[3] * k)
        d_other = other.distance_m * k
    scene = PairScene(PAIR_KNOWS, {me_id: 0.0, other_id: angle},
                      {me_id: me.distance_m * k, other_id: d_other}, {other_id: seen})
    ego = EgoKnowledge(me_id, math.nan, me.speed_mps * k, body.length_m * k, body.width_m * k,
                       position_bound_m=bounds[0] * k, speed_bound_mps=bounds[1] * k,
                       brake_delay_s=braking[0], brake_decel_mps2=braking[1])
    return scene, ego


@dataclass(frozen=True)
class IdealStage:
    """The ideal stage of the batch (deterministic; the seed is not used).

    Attributes
    ----------
    policy
        The control policy of the game vehicles (``paper``: the controllers called directly).
    """

    policy: str = "paper"
    name: ClassVar[str] = "ideal"

    def run_case(self, case: CaseSpec, seed: int, latency_skip_s: float = 0.0) -> PairResult:
        """One trial of ``case`` in the kinematic model."""
        p = case.params
        return simulate_pair(build_controller(case.ego, p), build_controller(case.obstacle, p),
                             case.ego.initial_state, case.obstacle.initial_state, case.duration_s,
                             p.dt_s, p.crossing_angle_rad, latency_skip_s=latency_skip_s,
                             policy=self.policy)
