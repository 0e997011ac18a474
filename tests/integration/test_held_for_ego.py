"""Which drivers SUMO holds at their link's internal junction for a car on another link (real
libsumo, ingolstadt21's cluster ``cluster_274083968_...``, signals kept; full scale).

docs/traffic.md ("What e3c01a2 changed"): a left turner of SUMO's (``201963537#1_3`` ->
``-164051413_1``) waits inside the cluster at the internal junction between ``_2_0`` and
``_8_0`` for the straight stream on ``104010354_2`` (``Encounter.other_waits_for_ego``, read by
``safe.held_for_me``); at 30% game vehicles, seed 2, a game car of that stream gave way to two
such drivers until its light turned red."""

from __future__ import annotations

from gt_plugin.geometry.junctions import LinkTable
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

J = ":cluster_274083968_cluster_1200364014_1200364088"
STRAIGHT = ("104010354_2", (f"{J}_6_1",), "124812857#0_3")  # major, no internal junction
LEFT = ("201963537#1_3", (f"{J}_2_0", f"{J}_8_0"), "-164051413_1")  # waits inside


def test_the_left_turner_waits_inside_for_the_straight_stream_and_not_the_other_way_round():
    cfg = fetch_resco(default_dest(), ("ingolstadt21",))["ingolstadt21"]
    sumo_binary_env()
    world = SumoWorld(cfg, ["--no-warnings", "true"])
    try:
        table = LinkTable(world)
        straight, left = table.link(*STRAIGHT), table.link(*LEFT)
        assert left.wait_m > 0 and straight.wait_m != straight.wait_m  # only the turn waits inside
        assert table.waits_for(left, straight)  # the scene's other_waits_for_ego
        assert not table.waits_for(straight, left)
        assert table.conflict(left, straight) is not None  # and their ways cross
    finally:
        world.close()
