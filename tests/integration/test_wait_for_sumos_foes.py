"""Where SUMO lets a minor link in and holds it at its internal junction for another minor link,
inside that link's way, the ``safe`` car waits at its line (real libsumo, cologne1 without its
signals, full scale, 300 s); and where a car queued behind one held there would stand beside a
way merging into its exit lane, it waits at its line too.

docs/traffic.md ("What ee87f42, 635c9af and ba9e326 changed", and the link-by-link foes after
it): in `cluster_357187_359543` a turnaround (`23429231#1_1` -> `32324544#0_1`) and a left turn
(`-32038056#3_1` -> the same lane) are both minor links (`m`); the turnaround may enter, and its
internal junction, 5.6 m before their merge point and inside the left turner's way, holds it for
the left turn. Before ``WaitOutside`` counted that internal junction's own foes
(``lane.getInternalFoes``) as holders, the game car on the turnaround waited at its line for the
left turner standing at its own, took priority by the deadlock rule, was held at the internal
junction and hit there: seed 1 at 30% had two game-vehicle collisions, seed 2 one. Seed 0 had
two more (the look's held leader, ``gt_plugin.perception.scene``): a game car followed a
driver SUMO then held at the turnaround's internal junction, queued behind it 11.6 m in,
beside the left turn, and was hit by two of SUMO's drivers turning left.
"""

from __future__ import annotations

from pathlib import Path

from gt_plugin.geometry.junctions import LinkTable
from gt_plugin.sumo.netgeom import NetLanes
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from gt_plugin.traffic import TrafficTask, run_task

J = ":cluster_357187_359543"
TURNAROUND = ("23429231#1_1", (f"{J}_9_0", f"{J}_21_0"), "32324544#0_1")
FROM_LEFT = "-32038056#3_1"  # the left turner's approach lane: a straight, a left, a turnaround
LEFT = (FROM_LEFT, (f"{J}_3_0",), "32324544#0_1")
STRAIGHT = (FROM_LEFT, (f"{J}_1_1",), "-28198821#4_1")


def _config() -> str:
    return str(fetch_resco(default_dest(), ("cologne1",))["cologne1_unsig"])


def test_the_link_table_reads_what_an_internal_junction_waits_for():
    sumo_binary_env()
    world = SumoWorld(Path(_config()), ["--no-warnings", "true"])
    try:
        table = LinkTable(world)
        turn, left, straight = (table.link(*k) for k in (TURNAROUND, LEFT, STRAIGHT))
        assert not turn.major and not left.major  # both `m`: the letters settle nothing
        assert turn.wait_m == turn.wait_m  # the turnaround has an internal junction ...
        lanes, internal = turn.wait_foes
        assert FROM_LEFT in lanes  # ... that waits for what approaches on the left's lane,
        assert not internal.isdisjoint(left.chain)  # on the left turn,
        assert internal.isdisjoint(straight.chain)  # not on the straight from the same lane
        assert not any(left.wait_foes) and not any(straight.wait_foes)  # no wait inside
        assert world.internal_foes(":no_such_lane_0") == ()  # unknown: none, no error
        assert world.link_foes(FROM_LEFT, TURNAROUND[0]) == ()  # no such connection
    finally:
        world.close()


def test_no_game_car_is_hit_where_sumo_holds_it_inside_and_traffic_still_flows():
    cfg = _config()
    for seed in (1, 2):
        own = run_task(TrafficTask(cfg, seed, None, 300.0))
        game = run_task(TrafficTask(cfg, seed, 0.3, 300.0, policy="safe"))
        assert not own["error"] and not game["error"]
        assert int(game["game_vehicles"]) > 20  # the premise: a share that plays
        assert int(game["collisions_game"]) == 0, seed
        # the wait at the line ends (a gridlock would fail both); it costs some throughput:
        # measured 141 of SUMO's 149 arrivals and one stalled on seed 1 (150, none, before)
        assert int(game["arrived"]) >= 0.9 * int(own["arrived"]), seed
        assert int(game["stalled_last_60s"]) <= int(own["stalled_last_60s"]) + 1, seed


def test_no_game_car_queues_behind_a_held_driver_beside_the_merging_left_turn():
    """Seed 0 at 30%: before the look's held leader two game-vehicle collisions there. (Two
    vehicles stand at the end of this run, SUMO's own none, before this rule as after it: a
    wait elsewhere, docs/traffic.md.)"""
    cfg = _config()
    own = run_task(TrafficTask(cfg, 0, None, 300.0))
    game = run_task(TrafficTask(cfg, 0, 0.3, 300.0, policy="safe"))
    assert not own["error"] and not game["error"]
    assert int(game["collisions_game"]) == 0
    assert int(game["arrived"]) >= 0.9 * int(own["arrived"])


def test_the_ways_merging_into_the_turnarounds_exit_are_the_networks_own():
    """Into `32324544#0_1`: the left turn and the straight from `27115123#3_1` (read through
    libsumo), the approach lanes the same as the network file's (read through sumolib)."""
    sumo_binary_env()
    cfg = _config()
    world = SumoWorld(Path(cfg), ["--no-warnings", "true"])
    try:
        table = LinkTable(world)
        turn = table.link(*TURNAROUND)
        got = {(m.from_lane, m.chain, m.to_lane) for m in table.merging(turn)}
        assert got == {LEFT, ("27115123#3_1", (f"{J}_16_1",), "32324544#0_1")}
        net = next(Path(cfg).parent.glob("*.net.xml"))
        assert sorted(world.approach_lanes(J[1:])) == sorted(NetLanes(net).approach_lanes(J[1:]))
        assert world.approach_lanes("no_such_junction") == ()
    finally:
        world.close()
