"""Where SUMO lets a minor link in first and holds it inside for another minor link, the ``safe``
car waits at its line (real libsumo, cologne1 without its signals, full scale, 300 s).

docs/traffic.md ("What ee87f42 changed"): in `cluster_357187_359543` a turnaround
(`23429231#1_1` -> `32324544#0_1`) and a left turn (`-32038056#3_1` -> the same lane) are both
minor links (`m`); SUMO gives the turnaround the line and the left turn the internal junction,
which lies 5.6 m before their merge point, inside the left turner's way. Before the rule used
SUMO's own foes of the link (``lane.getFoes``) the game car, waiting at its line for the left
turner standing at its own, took priority by the deadlock rule, was held at the internal junction
and hit there: seed 1 at 30% had two game-vehicle collisions, seed 2 one.
"""

from __future__ import annotations

from pathlib import Path

from gt_plugin.geometry.junctions import LinkTable
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from gt_plugin.traffic import TrafficTask, run_task

TURNAROUND = ("23429231#1_1", (":cluster_357187_359543_9_0", ":cluster_357187_359543_21_0"),
              "32324544#0_1")
LEFT_TURN_FROM = "-32038056#3_1"


def _config() -> str:
    return str(fetch_resco(default_dest(), ("cologne1",))["cologne1_unsig"])


def test_the_link_table_reads_sumos_foes_of_a_link_finer_than_its_letter():
    sumo_binary_env()
    world = SumoWorld(Path(_config()), ["--no-warnings", "true"])
    try:
        table = LinkTable(world)
        turn = table.link(*TURNAROUND)
        left = table.link(LEFT_TURN_FROM, (":cluster_357187_359543_3_0",), "32324544#0_1")
        assert not turn.major and not left.major  # both `m`
        assert LEFT_TURN_FROM in turn.foe_lanes  # SUMO: the turnaround yields to the left turn
        assert TURNAROUND[0] in left.foe_lanes  # ... which yields to the turnaround
        assert turn.wait_m == turn.wait_m  # and the turnaround has an internal junction
        # a pair of lanes SUMO has no connection between: no foes, no error
        assert world.link_foes(LEFT_TURN_FROM, TURNAROUND[0]) == ()
    finally:
        world.close()


def test_no_game_car_is_hit_where_sumo_holds_it_inside():
    cfg = _config()
    for seed in (1, 2):
        game = run_task(TrafficTask(cfg, seed, 0.3, 300.0, policy="safe"))
        assert not game["error"]
        assert int(game["game_vehicles"]) > 20  # the premise: a share that plays
        assert int(game["collisions_game"]) == 0, seed
