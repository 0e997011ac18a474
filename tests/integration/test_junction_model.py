"""Game vehicles of ``safe`` inside SUMO's junction model (real libsumo, the shipped network):
their own vType copy, SUMO's right-of-way speed mode, and SUMO told to look away from every
vehicle the game settles; ``paper`` keeps the paper's mode 55 and leaves the types alone."""

from __future__ import annotations

import math

from pathlib import Path

import pytest

from gt_plugin.data import shipped_demo
from gt_plugin.paramsets import load_params
from gt_plugin.specs import ShareAssignment
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.sumo.junction_model import (APPROACH_FREE_MPS, APPROACH_HOLD_M, GAME_TYPE_SUFFIX,
                                           INSIDE_LANE_CHANGE_MODE, JUNCTION_MODE,
                                           committed_to_link)
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SPEED_MODE, SumoWorld, sumo_binary_env


class _Looks:
    """Reads, each step, what SUMO holds for every game vehicle."""

    def __init__(self) -> None:
        import libsumo

        self._v = libsumo.vehicle
        self.seen: dict[str, set[tuple[str, int, str]]] = {}
        self.others: dict[str, str] = {}
        # (inside a junction, committed to the link ahead, mode)
        self.lane_change: dict[str, set[tuple[bool, bool, int]]] = {}

    def _dt(self) -> float:
        import libsumo

        return libsumo.simulation.getDeltaT()

    def step(self, snap: StepSnapshot) -> bool:
        v = self._v
        for d in snap.decisions:
            vid = d.vehicle_id
            self.seen.setdefault(vid, set()).add(
                (v.getTypeID(vid), v.getSpeedMode(vid),
                 v.getParameter(vid, "junctionModel.ignoreTypes")))
            view = d.view  # its front to the next junction's start, from the view's centre
            committed = committed_to_link(view.junction_ahead_m - view.length_m / 2,
                                          view.speed_mps, view.max_decel_mps2, self._dt())
            self.lane_change.setdefault(vid, set()).add(
                (v.getLaneID(vid).startswith(":"), committed, v.getLaneChangeMode(vid)))
        games = {d.vehicle_id for d in snap.decisions}
        for vid in v.getIDList():
            if vid not in games:
                self.others[vid] = v.getTypeID(vid)
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def _run(policy: str, config: Path | None = None, options: LoopOptions | None = None
         ) -> _Looks:
    sumo_binary_env()
    world = SumoWorld(config or shipped_demo(), ["--no-warnings", "true"])
    looks = _Looks()
    try:
        run_loop(world, options or LoopOptions(end_s=8.0, policy=policy), [looks])
    finally:
        world.close()
    return looks


def test_safe_game_vehicles_share_the_junction_model_and_it_ignores_what_the_game_settles():
    looks = _run("safe")
    assert looks.seen, "no game vehicle decided"
    game_types = {t for states in looks.seen.values() for t, _, _ in states}
    assert all(t.endswith(GAME_TYPE_SUFFIX) for t in game_types)
    # the demo's scripted obstacle ignores the rules: the game settles it, SUMO looks away
    ignoring = {t for t in looks.others.values() if t == "constant"}
    assert ignoring, "the demo should hold a rule-ignoring obstacle"
    for vid, states in looks.seen.items():
        final = max(states, key=lambda s: len(s[2]))
        assert all(mode == JUNCTION_MODE for _, mode, _ in states), vid
        ignored = set(final[2].split())
        assert game_types | ignoring <= ignored, (vid, final)
        assert not ignored & {"car"}, "a rule-keeping driver's type must stay a foe"


def test_paper_game_vehicles_keep_the_papers_speed_mode_and_their_types():
    looks = _run("paper")
    assert looks.seen
    for vid, states in looks.seen.items():
        assert all(mode == SPEED_MODE and not t.endswith(GAME_TYPE_SUFFIX) and ign == ""
                   for t, mode, ign in states), (vid, states)
    assert all(mode == SUMO_LANE_CHANGE_MODE for states in looks.lane_change.values()
               for _, _, mode in states)


SUMO_LANE_CHANGE_MODE = 1621  # SUMO's default lane-change mode (the demo's vTypes keep it)


@pytest.mark.parametrize("where", ["demo", "cologne1"])
def test_safe_game_vehicles_change_no_lanes_inside_a_junction_nor_just_before_it(where):
    """Inside a junction, and before one once it could no longer stop short of the stop line
    (``committed_to_link``), a game vehicle changes no lanes; elsewhere its own way. The demo's
    cars are too slow to commit (below ``APPROACH_FREE_MPS``); on cologne1 at full scale, 100%
    game vehicles, they approach its junction at speed."""
    if where == "demo":
        looks = _run("safe")
        expected = {(False, SUMO_LANE_CHANGE_MODE)}
    else:
        cfg = fetch_resco(default_dest(), ("cologne1",))["cologne1"]
        looks = _run("safe", cfg, LoopOptions(scale=1.0, params=load_params("full-scale"),
                                              end_s=25260.0, policy="safe",
                                              assign=ShareAssignment(0, 1.0)))
        expected = {(True, INSIDE_LANE_CHANGE_MODE), (False, SUMO_LANE_CHANGE_MODE)}
    states = set().union(*looks.lane_change.values())
    outside = {(committed, mode) for inside, committed, mode in states if not inside}
    assert {inside for inside, _, _ in states} == {True, False}, "never inside a junction"
    assert {mode for inside, _, mode in states if inside} == {INSIDE_LANE_CHANGE_MODE}
    assert outside == expected



def _speed_factors(policy: str) -> dict[str, float]:
    import libsumo

    sumo_binary_env()
    world = SumoWorld(shipped_demo(), ["--no-warnings", "true"])
    factors: dict[str, float] = {}

    class _F:
        def step(self, snap: StepSnapshot) -> bool:
            for d in snap.decisions:
                factors[d.vehicle_id] = libsumo.vehicle.getSpeedFactor(d.vehicle_id)
            return True

        def cleanup(self, time_s: float) -> None:
            pass

    try:
        run_loop(world, LoopOptions(end_s=3.0, policy=policy), [_F()])
    finally:
        world.close()
    return factors


def test_the_game_type_copy_keeps_each_vehicles_drawn_speed_factor():
    # the demo's game vType draws a speed factor per vehicle (SUMO's default spread): the copy
    # must not draw anew, or a vehicle's desired speed would depend on the policy
    paper, safe = _speed_factors("paper"), _speed_factors("safe")
    assert paper and paper == safe
    assert len(set(paper.values())) > 1  # drawn, not the type's 1.0


def test_a_car_keeps_its_lane_once_it_could_no_longer_stop_short_of_the_stop_line():
    """SUMO changes a car's lane at the end of an approach when a strategic change was blocked
    until then, and the car enters the junction on a link its view did not show (cologne3 at
    100%, seed 5: inside a merge's zone at 12.7 m/s, a collision)."""
    b, dt = 4.5, 0.1
    v = 13.0
    window = v * dt + v * v / (2 * b) + APPROACH_HOLD_M
    assert committed_to_link(window - 0.01, v, b, dt)
    assert not committed_to_link(window + 0.01, v, b, dt)
    assert not committed_to_link(0.0, APPROACH_FREE_MPS - 1e-9, b, dt)  # slow: it may change
    assert committed_to_link(0.0, APPROACH_FREE_MPS, b, dt)
    assert not committed_to_link(math.inf, 30.0, b, dt)  # no junction ahead
