"""A ``safe`` car on a green with priority counts on a game car of its policy turning on a
permissive green that waits inside the junction and can still stop where its give-way stops it
(real libsumo, ingolstadt1 at full scale, signals kept, every vehicle a game vehicle).

Traced in docs/traffic.md: at 100%, seed 0, the through car ``carIn32135:1`` on ``G`` played the
game with two left turners standing inside the junction on ``g`` (one 7 m from the conflict); the
game had it brake from 13.5 m/s to a stop at its line, the turners' give-way held them for it,
and the light turned yellow on the through car: it waited a whole cycle (72.9 s for a trip of
15.8 s in SUMO's own run).
"""

from __future__ import annotations

from pathlib import Path

from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.paramsets import load_params
from gt_plugin.specs import ShareAssignment
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

CAR = "carIn32135:1"


class _Watch:
    """The traced car's speeds from ``t0_s`` on, and the game cars turning on a permissive green
    inside the junction in its view while its own light was green with priority."""

    def __init__(self, t0_s: float) -> None:
        self.t0_s = t0_s
        self.speeds: list[float] = []
        self.turners_inside: set[str] = set()
        self.notes: set[str] = set()

    def step(self, snap: StepSnapshot) -> bool:
        if snap.time_s < self.t0_s - 1e-9:
            return True
        for d in snap.decisions:
            if d.vehicle_id != CAR:
                continue
            self.speeds.append(d.view.speed_mps)
            self.notes.add(d.decision.note)
            for e in d.view.encounters:
                if (e.ego_signal, e.other_signal) == ("G", "g") and e.other_inside \
                        and e.other_is_game:
                    self.turners_inside.add(e.other_id)
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def test_a_through_car_drives_past_turners_that_wait_inside_for_it():
    sumo_binary_env()
    cfg: Path = fetch_resco(default_dest(), ("ingolstadt1",))["ingolstadt1"]
    seed = 0
    world = SumoWorld(cfg, ["--seed", str(seed), "--step-length", "0.1",
                            "--collision.check-junctions", "true", "--collision.action", "warn",
                            "--no-warnings", "true"])
    try:
        begin = world.time_s()
        watch = _Watch(begin + 212.0)
        run_loop(world, LoopOptions(scale=1.0, params=load_params("full-scale"),
                                    end_s=begin + 219.0, policy="safe",
                                    assign=ShareAssignment(seed, 1.0, "nash", None)), [watch])
        lane = world.observe_all([CAR], False)[CAR].lane_id
    finally:
        world.close()
    # the premise: turners inside the junction were in its view on its green
    assert watch.turners_inside
    # it kept its speed through the junction (before: braked to a stop at its line by 218.5 s)
    assert watch.speeds and min(watch.speeds) > 10.0
    assert not lane.startswith(":") and lane != "104010354_1"  # past the junction
