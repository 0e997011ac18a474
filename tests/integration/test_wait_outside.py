"""``safe``'s wait at the stop line where SUMO would hold a car inside the junction in another
way's zone (real libsumo, cologne3 at full scale, signals kept).

Traced in docs/traffic.md: at 10% game vehicles, seed 3, a game car turning left on a permissive
green into cluster ``2415878664_...`` was held by SUMO's junction model at its internal junction
(12.2 m into ``:..._3_0``) for the oncoming stream, standing across that stream's way, and the
oncoming driver hit it at 13 m/s (SUMO's own drivers collide so at that place).
"""

from __future__ import annotations

from pathlib import Path

from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.paramsets import load_params
from gt_plugin.specs import ShareAssignment
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env


class _Watch:
    """Who waited outside, and SUMO's collisions with a game car in them."""

    def __init__(self) -> None:
        self.waited: set[str] = set()
        self.game_collisions: list[tuple[float, str, str]] = []
        self._games: set[str] = set()

    def step(self, snap: StepSnapshot) -> bool:
        for d in snap.decisions:
            self._games.add(d.vehicle_id)
            if d.decision.note == "wait outside":
                self.waited.add(d.vehicle_id)
        for a, b, _ in snap.collisions:
            if a in self._games or b in self._games:
                self.game_collisions.append((snap.time_s, a, b))
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def test_a_car_sumo_would_hold_in_the_oncoming_way_waits_at_its_stop_line():
    sumo_binary_env()
    cfg: Path = fetch_resco(default_dest(), ("cologne3",))["cologne3"]
    seed = 3
    world = SumoWorld(cfg, ["--seed", str(seed), "--step-length", "0.1",
                            "--collision.check-junctions", "true", "--collision.action", "warn",
                            "--no-warnings", "true"])
    watch = _Watch()
    try:
        begin = world.time_s()
        run_loop(world, LoopOptions(scale=1.0, params=load_params("full-scale"),
                                    end_s=begin + 110.0, policy="safe",
                                    assign=ShareAssignment(seed, 0.1, "nash", None)), [watch])
    finally:
        world.close()
    # the traced car waits at its line for the oncoming stream; before the rule it was hit at
    # t = begin + 102.8 s, standing at the internal junction
    assert watch.game_collisions == []
    assert "173797_427_0" in watch.waited
