"""A SUMO driver that turns left waits inside the junction, at its link's internal junction, for
the oncoming stream (real libsumo, the shipped crossing): a ``safe`` game vehicle on that stream
knows it will and drives on, rather than stop at its stop line for a driver that waits for it."""

from __future__ import annotations

import math

from gt_plugin.geometry.junctions import LinkTable
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.paramsets import load_params
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.netgeom import NetLanes
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from tests.integration.helpers import SHIPPED_NET, write_case

CAR = ('<vType id="car" length="4" width="2" minGap="2.5" accel="2.6" decel="4.5" maxSpeed="8" '
       'speedFactor="1" sigma="0"/>')
# the left turner reaches its wait point just as the game vehicle, at 8 m/s, is 13 m from the
# point where their paths cross (found by running it: the first step the game meets it inside)
VEHICLES = [
    '<vehicle id="left" type="car" depart="0" departPos="60" departSpeed="max">'
    '<route edges="W2C C2N"/></vehicle>',
    '<vehicle id="game" type="car" depart="0" departPos="50" departSpeed="max">'
    '<route edges="E2C C2W"/><param key="gt.controller" value="nash"/></vehicle>',
]


def test_a_left_turn_with_an_internal_junction_holds_its_wait_point():
    table = LinkTable(NetLanes(SHIPPED_NET))
    left = table.link("W2C_0", (":C_11_0", ":C_13_0"), "C2N_0")
    straight = table.link("W2C_0", (":C_10_0",), "C2E_0")
    assert not left.major and straight.major
    assert math.isclose(left.wait_m, 1.29)  # the first internal lane's length in the net file
    assert math.isnan(straight.wait_m)


class _Watch:
    def __init__(self) -> None:
        import libsumo

        self._v = libsumo.vehicle
        self.game_speeds: list[float] = []
        self.left_lanes: dict[float, tuple[str, float]] = {}
        self.partners: set[str] = set()
        self.waits: list[float] = []
        self.collisions: list[tuple[str, str, str]] = []

    def step(self, snap: StepSnapshot) -> bool:
        self.collisions.extend(snap.collisions)
        for d in snap.decisions:
            self.game_speeds.append(d.view.speed_mps)
            self.partners.update(d.decision.partners)
            self.waits += [e.other_wait_m for e in d.view.encounters if e.other_id == "left"]
        if "left" in snap.vehicles:
            self.left_lanes[snap.time_s] = (self._v.getLaneID("left"), self._v.getSpeed("left"))
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def _run(tmp_path, policy: str) -> _Watch:
    sumo_binary_env()
    cfg = write_case(tmp_path, SHIPPED_NET, VEHICLES, types=(CAR,), end=20.0)
    world = SumoWorld(cfg, ["--no-warnings", "true"])
    watch = _Watch()
    try:
        run_loop(world, LoopOptions(scale=1.0, params=load_params("full-scale"), end_s=20.0,
                                    policy=policy), [watch])
    finally:
        world.close()
    return watch


def test_safe_drives_past_a_driver_that_waits_for_it_inside_the_junction(tmp_path):
    w = _run(tmp_path, "safe")
    assert not w.collisions
    # SUMO holds the left turner at the end of its first internal lane, standing
    assert any(lane == ":C_11_0" and v < 0.1 for lane, v in w.left_lanes.values())
    assert any(math.isfinite(x) for x in w.waits), "the view never placed its wait point"
    # the game vehicle knew it would wait: never a partner, and no stop for it (the paper's rules
    # and the filter without this knowledge brake it to a standstill at its stop line)
    assert "left" not in w.partners
    assert min(w.game_speeds) > 4.0
