"""The loop's compiled index against the Python loop it replaced, at every step of real traffic
(real libsumo, cologne1 with its signals, 30% game vehicles, 120 s, ``--policy safe``): each
vehicle's place and reach, and every junction's occupants in order, as the Python index (kept in
``tests/unit/geometry/test_passage_table.py``) gives them from the same step's reads and the
loop's own tracks. Besides the kernel, this checks the read loop: a vehicle's track and its
lane's offset are looked at only when its lane changed, so a stale offset would show here as a
place the Python index, which looks its lane up afresh, does not give."""

from __future__ import annotations

import math

import pytest

import gt_plugin.sumo.loop as loop
from gt_plugin.geometry.junctions import JunctionIndex
from gt_plugin.paramsets import load_params
from gt_plugin.specs import ShareAssignment
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from tests.unit.geometry.test_passage_table import _reference, _Vehicle


def test_the_compiled_index_is_the_python_one_at_every_step_of_real_traffic(monkeypatch):
    cfg = fetch_resco(default_dest(), ("cologne1",))["cologne1"]
    compiled = loop._index
    firsts: dict[str, tuple[object, _Vehicle]] = {}  # the reference's own memory of each track
    counts = {"steps": 0, "placed": 0, "occupants": 0, "lane_changes": 0}
    lanes_seen: dict[str, str] = {}

    def both(table, tracks, ahead, ids, at, lanes, lane_pos_m, speeds, sizes, p, scale):
        read, index = compiled(table, tracks, ahead, ids, at, lanes, lane_pos_m, speeds, sizes,
                               p, scale)
        rows = []
        for i, vid in enumerate(ids):
            tr = tracks[vid]
            mem = firsts.get(vid)
            if mem is None or mem[0] is not tr:  # a new track: none of its passages left
                mem = firsts[vid] = (tr, _Vehicle(None, tr.passages, False))
            v = mem[1]
            v.offset = tr.offsets[lanes[i]] if tr.offsets is not None else None
            v.game = table.game[table.row(vid)]
            rows.append((v, lane_pos_m[i], sizes[i][0], speeds[i]))
            if lanes_seen.get(vid, lanes[i]) != lanes[i]:
                counts["lane_changes"] += 1
            lanes_seen[vid] = lanes[i]
        s, reach, _, entries = _reference(rows, p.horizon_steps * p.dt_s,
                                          p.interaction_range_m() * scale)
        for i, vid in enumerate(ids):
            if math.isnan(s[i]):
                assert math.isnan(read.s_m[i]), (vid, read.s_m[i])
            else:
                assert (read.s_m[i], read.reach_m[i]) == (s[i], reach[i]), vid
                counts["placed"] += 1
        want = JunctionIndex()
        for i, m, to_start in entries:
            want.add(ids[i], tracks[ids[i]].passages[m], to_start)
        junctions = {p.link.junction for vid in ids for p in tracks[vid].passages}
        for j in junctions:
            assert index.at(j) == want.at(j), j
            counts["occupants"] += len(want.at(j))
        counts["steps"] += 1
        return read, index

    monkeypatch.setattr(loop, "_index", both)
    sumo_binary_env()
    world = SumoWorld(cfg, ["--seed", "1", "--no-warnings", "true"])
    try:
        options = loop.LoopOptions(scale=1.0, params=load_params("full-scale"),
                                   end_s=world.time_s() + 120.0, policy="safe",
                                   assign=ShareAssignment(1, 0.3))
        loop.run_loop(world, options)
    finally:
        world.close()
    assert counts["steps"] == pytest.approx(1200, abs=2)
    # the premises: vehicles were placed, junctions had occupants, lanes changed on the way
    assert counts["placed"] > 10_000 and counts["occupants"] > 1_000
    assert counts["lane_changes"] > 50, counts
