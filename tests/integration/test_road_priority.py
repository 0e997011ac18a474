"""Every vehicle a ``safe`` game vehicle on a priority junction: the minor road waits at its line
for the major one, as SUMO's drivers do, and the major road's game no longer waits for a minor car
that stands there (real libsumo, ingolstadt1 without its signals, full scale, 300 s).

docs/traffic.md ("What 1c5666d and 6c3d34b changed"): before this rule the game settled major
against minor alone, and this run (seed 0) reached 103 of SUMO's own 130 arrivals on the same
demand (0.79; 0.83 over the survey's three seeds).
"""

from __future__ import annotations

from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.traffic import TrafficTask, run_task


def test_a_priority_junction_of_game_cars_keeps_sumos_throughput():
    cfg = str(fetch_resco(default_dest(), ("ingolstadt1",))["ingolstadt1_unsig"])
    own = run_task(TrafficTask(cfg, 0, None, 300.0))
    game = run_task(TrafficTask(cfg, 0, 1.0, 300.0, policy="safe"))
    assert not own["error"] and not game["error"]
    assert int(game["game_vehicles"]) > 100  # the premise: every vehicle plays
    assert int(game["collisions_game"]) == 0
    assert int(game["arrived"]) >= 0.97 * int(own["arrived"])
    assert int(game["stalled_last_60s"]) <= int(own["stalled_last_60s"])
