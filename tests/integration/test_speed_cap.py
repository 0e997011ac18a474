"""``SumoWorld.speed_cap_mps``: the fastest SUMO lets a commanded vehicle drive, which the safe
filter's clear-first test counts on (real libsumo, the shipped demonstration network)."""

from __future__ import annotations

import math

import libsumo

from gt_plugin.data import shipped_demo
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env


def test_sumo_holds_a_vehicle_commanded_faster_to_its_lanes_limit_times_its_speed_factor():
    sumo_binary_env()
    world = SumoWorld(shipped_demo(), ["--no-warnings", "true"])
    try:
        while not world.vehicle_ids():
            world.step()
        vid = world.vehicle_ids()[0]
        world.take_control(vid)
        libsumo.vehicle.setSpeedFactor(vid, 0.5)  # below its type's 8 m/s: the cap must count it
        seen = []
        for _ in range(60):
            lane = world.observe(vid, poses=False).lane_id
            cap = world.speed_cap_mps(vid, [lane])
            world.set_speed(vid, 1000.0)  # far above any limit
            world.step()
            if vid not in world.vehicle_ids():
                break
            if world.observe(vid, poses=False).lane_id == lane:
                seen.append((world.observe(vid, poses=False).speed_mps, cap))
        assert seen
        assert all(v <= cap + 1e-6 for v, cap in seen)
        assert any(math.isclose(v, cap, rel_tol=1e-6) for v, cap in seen)  # it gets there
        assert world.speed_cap_mps(vid, []) == math.inf
    finally:
        world.close()
