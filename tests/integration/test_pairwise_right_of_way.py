"""Right of way between two minor links, from SUMO's own foes of each (real libsumo, arterial4x4
at its junction ``nt3``, signals discarded and kept; full scale).

docs/traffic.md ("What the pairwise right of way changed"): at ``nt3`` the major road's left
turn (``nt2_nt3_1`` -> ``nt3_nt7_0``, a minor link: it yields to the oncoming stream) has right of
way over both side roads (``np3_nt3_0``, ``nt7_nt3_0``), whose links are minor too. With only
the letters the game car turning there played its game with the side-road drivers waiting for
it, stopped at its line for them and then went: the turning stream crawled, the side roads got
no gap, and at 30% game vehicles (seed 0) the run reached 61 of SUMO's own 72 arrivals.
"""

from __future__ import annotations

from pathlib import Path

from gt_plugin.geometry.junctions import LinkTable
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from gt_plugin.traffic import TrafficTask, run_task

TURN = ("nt2_nt3_1", (":nt3_11_0", ":nt3_13_0"), "nt3_nt7_0")  # the major road's left turn
ONCOMING = ("nt4_nt3_0", (":nt3_4_0",), "nt3_nt2_0")  # the oncoming straight (major)
SIDE_LEFT = ("np3_nt3_0", (":nt3_8_0",), "nt3_nt2_1")  # the side road's left turn
OTHER_SIDE = ("nt7_nt3_0", (":nt3_2_0",), "nt3_nt4_1")  # the opposite side road's left turn


STRAIGHT = ("-32038056#3_0", (":cluster_357187_359543_1_0",), "-28198821#4_0")  # cologne1
U_TURN = ("27115123#3_1", (":cluster_357187_359543_19_0",), "32038051#0_1")  # beside a major one


def _configs() -> dict[str, Path]:
    return fetch_resco(default_dest(), ("arterial4x4", "cologne1"))


def _table(cfg: Path, *keys: tuple) -> tuple[SumoWorld, LinkTable, list]:
    sumo_binary_env()
    world = SumoWorld(cfg, ["--no-warnings", "true"])
    table = LinkTable(world)
    return world, table, [table.link(*k) for k in keys]


def test_the_major_roads_left_turn_has_right_of_way_over_both_side_roads():
    world, table, (turn, oncoming, side, other) = _table(
        _configs()["arterial4x4_unsig"], TURN, ONCOMING, SIDE_LEFT, OTHER_SIDE)
    try:
        assert not (turn.major or side.major or other.major) and oncoming.major
        assert table.gives_way(side, turn) and not table.gives_way(turn, side)
        assert table.gives_way(other, turn) and not table.gives_way(turn, other)
        assert table.gives_way(turn, oncoming) and not table.gives_way(oncoming, turn)
        # the two side roads' left turns, each among the other's foes: the pair stays open
        assert "nt7_nt3_0" in side.foes and "np3_nt3_0" in other.foes
        assert not table.gives_way(side, other) and not table.gives_way(other, side)
    finally:
        world.close()


def test_under_the_lights_the_foes_settle_nothing():
    world, table, (turn, side) = _table(_configs()["arterial4x4"], TURN, SIDE_LEFT)
    try:
        assert turn.signalised and side.signalised
        assert side.foes  # SUMO states them (for when both are green) ...
        assert not table.gives_way(side, turn) and not table.gives_way(turn, side)  # ... unused
    finally:
        world.close()


def test_a_link_that_yields_to_another_of_the_foes_lane_does_not_yield_to_one_sumo_does_not_cross():
    """In cologne1's cluster the straight from ``-32038056#3_0`` names ``27115123#3_1`` among its
    foes for that lane's major straight; the U-turn from the same lane SUMO neither crosses with
    it nor orders against it, so the straight does not give way to it (the review of 288a69a:
    a game car making the U-turn counted on such a driver of SUMO's yielding)."""
    world, table, (straight, u_turn) = _table(_configs()["cologne1_unsig"], STRAIGHT, U_TURN)
    try:
        assert "27115123#3_1" in straight.foes and not (straight.major or u_turn.major)
        assert not table.gives_way(straight, u_turn) and not table.gives_way(u_turn, straight)
    finally:
        world.close()


def test_side_roads_get_their_gaps_when_the_turning_game_cars_keep_their_right_of_way():
    cfg = str(_configs()["arterial4x4_unsig"])
    own = run_task(TrafficTask(cfg, 0, None, 300.0))
    game = run_task(TrafficTask(cfg, 0, 0.3, 300.0, policy="safe"))
    assert not own["error"] and not game["error"]
    assert int(game["game_vehicles"]) > 30  # the premise: the streams carry game cars
    assert int(game["collisions_game"]) == 0
    assert int(game["arrived"]) >= 0.95 * int(own["arrived"])
    assert int(game["stalled_last_60s"]) <= int(own["stalled_last_60s"])
