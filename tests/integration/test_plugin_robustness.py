"""Collisions are never hidden; vehicles may leave mid-game; same inputs give the same trace."""

from __future__ import annotations

import csv

from gt_plugin.measure.fleet import FleetRecorder
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.netgeom import NetLanes, place_pair
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from tests.integration.helpers import (CONSTANT_TYPE, GAME_TYPE, SHIPPED_CFG, SHIPPED_NET,
                                       by_vehicle, game_vehicle, run_cli, write_case)


def _placed(a: str = "W2C C2E", b: str = "S2C C2N"):
    return place_pair(NetLanes(SHIPPED_NET), a.split(), b.split(), 10.0, 10.0, 4.0, 4.0)


def test_a_collision_is_reported(tmp_path):
    # an ego that does not care about collisions, at the obstacle's speed and distance: co-crossing
    p = _placed()
    ego = game_vehicle("ego", "W2C C2E", p.depart_pos_a_m, "nash", speed=4.0,
                       extra='<param key="gt.theta_collision" value="1e-9"/>')
    obstacle = (f'<vehicle id="obstacle" type="constant" depart="0" '
                f'departPos="{p.depart_pos_b_m:.3f}" departSpeed="4" insertionChecks="none">'
                '<route edges="S2C C2N"/></vehicle>')
    cfg = write_case(tmp_path, SHIPPED_NET, [ego, obstacle], (GAME_TYPE, CONSTANT_TYPE), end=10)
    r = run_cli(cfg, output=tmp_path / "o.csv")
    assert r.code == 0, r.stderr
    (row,) = r.rows
    assert row["collision"] == "1"
    assert float(row["min_distance_m"]) < 0.1
    assert "YES" in r.stdout


def test_partner_removed_mid_game_is_handled(tmp_path):
    p = _placed()
    vehicles = [game_vehicle("ego", "W2C C2E", p.depart_pos_a_m, "nash"),
                game_vehicle("other", "S2C C2N", p.depart_pos_b_m, "nash")]
    cfg = write_case(tmp_path, SHIPPED_NET, vehicles, end=20)
    sumo_binary_env()
    world = SumoWorld(cfg)
    import libsumo

    removed = []

    class RemoveAtThree:  # a step listener that takes the partner out of the simulation
        def step(self, snap: StepSnapshot) -> bool:
            if snap.time_s >= 3.0 and "other" in snap.vehicles and not removed:
                libsumo.vehicle.remove("other")
                removed.append(snap.time_s)
            return True

        def cleanup(self, time_s: float) -> None:
            pass

    fleet = FleetRecorder()
    try:
        run_loop(world, LoopOptions(), [fleet, RemoveAtThree()])
    finally:
        world.close()
    summaries = {s.vehicle: s for s in fleet.summaries}
    assert removed and set(summaries) == {"ego", "other"}
    assert summaries["other"].sim_end_s < 4.0
    # without its partner the (symmetric, deadlocked) ego goes
    assert summaries["ego"].clear_time_s > 3.0 and not summaries["ego"].collision


def test_same_inputs_same_trace_except_wall_time(tmp_path):
    traces = []
    for k in range(2):
        t = tmp_path / f"t{k}.csv"
        r = run_cli(SHIPPED_CFG, "--trace", str(t), "--seed", "7")
        assert r.code == 0, r.stderr
        with open(t, newline="") as f:
            traces.append([row[:-1] for row in csv.reader(f)])  # decision_us is wall time
    assert traces[0] == traces[1] and len(traces[0]) > 500


def test_extra_sumo_options_pass_through(tmp_path):
    fcd = tmp_path / "fcd.xml"
    r = run_cli(SHIPPED_CFG, "--end", "5", "--", "--fcd-output", str(fcd))
    assert r.code == 0, r.stderr
    assert "gt_leader" in fcd.read_text()
    assert "5.0 s simulated" in r.stdout


def test_output_is_never_appended_to(tmp_path):
    """One convention for every output (docs/batch.md): a second run onto the same --output is
    refused, the file kept; --overwrite replaces it with the new run's rows alone."""
    out = tmp_path / "o.csv"
    assert run_cli(SHIPPED_CFG, "--end", "3", output=out).code == 0
    first = out.read_text()
    again = run_cli(SHIPPED_CFG, "--end", "3", output=out)
    assert again.code == 2 and "--overwrite" in again.stderr and out.read_text() == first
    rows = by_vehicle(run_cli(SHIPPED_CFG, "--end", "3", "--overwrite", output=out).rows)
    lines = out.read_text().splitlines()
    assert len(lines) == 1 + 2 and lines[0].startswith("config,vehicle,controller")
    assert set(rows) == {"gt_leader", "gt_follower"}
