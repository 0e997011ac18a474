"""Both loops decide through the one control policy and carry out what it returns (real libsumo)."""

from __future__ import annotations

import math
from pathlib import Path

from gt_plugin.control import Decision, EgoView, Policy
from gt_plugin.data import scenario_path, shipped_demo
from gt_plugin.measure.listener import DecisionSample, StepSnapshot
from gt_plugin.scenario import load_cases
from gt_plugin.stages.hil_loop import run_hil
from gt_plugin.sumo.casefiles import SumoCaseSetup, layout_case, write_case_files
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from hil_bridge import HilParams, LinkParams

HW = {c.id: c for c in load_cases(scenario_path("paper_hardware"))}


class Decisions:
    """A step listener keeping every decision sample."""

    def __init__(self) -> None:
        self.samples: list[DecisionSample] = []
        self.speeds: dict[tuple[float, str], float] = {}

    def step(self, snap: StepSnapshot) -> bool:
        self.samples.extend(snap.decisions)
        for vid, v in snap.vehicles.items():
            self.speeds[(round(snap.time_s, 6), vid)] = v.speed_mps
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def _half_metre_per_s2(self, view: EgoView) -> Decision:
    return Decision(0.5 * view.scale, ("sentinel",), False, math.nan)


def test_the_sumo_loop_applies_what_the_policy_decides(monkeypatch):
    monkeypatch.setattr(Policy, "decide", _half_metre_per_s2)
    sumo_binary_env()
    world = SumoWorld(shipped_demo(), ["--no-warnings", "true"])
    rec = Decisions()
    try:
        run_loop(world, LoopOptions(end_s=2.0), [rec])
    finally:
        world.close()
    games = {d.vehicle_id for d in rec.samples}
    assert games == {"gt_leader", "gt_follower"}
    assert all(d.decision.partners == ("sentinel",) for d in rec.samples)
    t0 = min(d.time_s for d in rec.samples)  # vehicles departing at 0 enter at the first step
    for vid in games:  # 5 m/s^2 in SUMO (0.5 m/s^2 at the QCar's scale), exactly, from rest
        assert math.isclose(rec.speeds[(round(t0 + 1.0, 6), vid)], 5.0, rel_tol=1e-12)


def test_the_hil_loop_applies_what_the_policy_decides(tmp_path: Path, monkeypatch):
    monkeypatch.setattr(Policy, "decide", _half_metre_per_s2)
    case = HW["1A"]  # symmetric: with the paper's policy both would stop
    cfg = write_case_files(case, tmp_path, layout_case(case, SumoCaseSetup()))
    sumo_binary_env()
    world = SumoWorld(cfg, ["--no-warnings", "true"])
    rec = Decisions()
    try:
        run_hil(world, HilParams(), 0, 3.0, listeners=[rec])
    finally:
        world.close()
    assert {d.vehicle_id for d in rec.samples} == {"ego", "obstacle"}
    assert all(d.decision.partners == ("sentinel",) for d in rec.samples)
    assert all(rec.speeds[(2.9, v)] > 5.0 for v in ("ego", "obstacle"))  # both drove on


def test_hil_cars_hold_until_the_first_message_of_a_conflicting_car_arrives(tmp_path: Path):
    case = HW["1A"]
    cfg = write_case_files(case, tmp_path, layout_case(case, SumoCaseSetup()))
    sumo_binary_env()
    world = SumoWorld(cfg, ["--no-warnings", "true"])
    rec = Decisions()
    latency = 0.2
    try:
        run_hil(world, HilParams(link=LinkParams(latency_s=latency)), 0, 1.0, listeners=[rec])
    finally:
        world.close()
    t0 = min(d.time_s for d in rec.samples)  # the first tick; each car ticks every 10 ms
    early = [d for d in rec.samples if d.time_s < t0 + latency - 0.011]
    late = [d for d in rec.samples if d.time_s > t0 + latency + 0.021]
    assert early and all(d.decision.held and d.accel_mps2 == 0.0 for d in early)
    assert late and not any(d.decision.held for d in late)
    assert any(d.accel_mps2 > 0 for d in late)  # then they start towards the junction
