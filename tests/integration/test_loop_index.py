"""The loop's junction index skips each vehicle's passages already left, kept from the step
before: the index and the passages ahead are the ones the whole path gives, whichever way the
vehicle's place moves (forward as in SUMO, or back, which SUMO never does); and it holds only the
junctions a game vehicle reaches, each with the occupants the whole index gives it, on hand-made
paths (no simulation)."""

from __future__ import annotations

import random

from gt_plugin.game import GameParams
from gt_plugin.geometry import Path
from gt_plugin.geometry.junctions import JunctionIndex, Link, Passage
from gt_plugin.geometry.passage_table import PassageTable
from gt_plugin.sumo.loop import _index, _Read, _Track

LENGTH_M = 5.0
CHAIN_M = 15.0
PATH = Path(("L",), (("L", 0.0),), (2000.0,), (((0.0, 0.0), (2000.0, 0.0)),))
PASSAGES = tuple(Passage(Link(k, f"J{k % 3}", f"a{k}", (f":J{k % 3}_{k}_0",), f"b{k}", CHAIN_M,
                              True, False), 100.0 + 60.0 * k) for k in range(12))


def _step(table: PassageTable, tracks: dict[str, _Track], ahead: dict[str, tuple[Passage, ...]],
          vehicles: dict[str, tuple[str, float, float]], games: set[str], params: GameParams
          ) -> tuple[_Read, JunctionIndex]:
    """The loop's index of ``vehicles`` (id: lane, front's place on it, speed) on their tracks,
    their rows made as the loop makes them when a vehicle is first seen."""
    for vid, (lane, _, _) in vehicles.items():
        if vid not in table:
            table.set_passages(vid, tracks[vid].passages, vid in games)
        table.set_offset(vid, tracks[vid].offsets[lane])
    ids = tuple(vehicles)
    return _index(table, tracks, ahead, ids, dict(zip(ids, range(len(ids)))),
                  [vehicles[v][0] for v in ids],
                  [vehicles[v][1] for v in ids], [vehicles[v][2] for v in ids],
                  [(LENGTH_M, 1.8, 0.0, 0.0)] * len(ids), params, 1.0)


def _here(read: _Read, vid: str) -> tuple[float, float]:
    """The vehicle's place and reach [m] in the step's columns."""
    i = read.at[vid]
    return read.s_m[i], read.reach_m[i]


def _naive(s: float, reach: float) -> tuple[JunctionIndex, tuple[Passage, ...]]:
    """Every passage of the path looked at, as the index is defined."""
    index = JunctionIndex()
    for pas in PASSAGES:
        if pas.s_start_m - s > reach:
            break
        if pas.s_end_m + LENGTH_M >= s:
            index.add("v", pas, pas.s_start_m - s)
    return index, tuple(p for p in PASSAGES if p.s_end_m + LENGTH_M >= s)


def test_the_index_and_the_passages_ahead_are_the_whole_paths_at_every_step():
    rng = random.Random(3)
    params = GameParams()
    track = _Track(PATH, PASSAGES)
    ahead = {"v": PASSAGES}
    table = PassageTable(rows=1, width=2)  # grown on the way
    s = 0.0
    for step in range(600):
        back = -70.0 if step % 97 == 96 else 0.0  # behind a passage it had left
        s = max(s + back + rng.choice([0.0, 0.4, 1.3, 4.0, 25.0]), -LENGTH_M)
        speed = rng.choice([0.0, 3.0, 13.9])
        lane_pos = s + LENGTH_M / 2  # the centre's place is the front less half the length
        read, index = _step(table, {"v": track}, ahead, {"v": ("L", lane_pos, speed)}, {"v"},
                            params)
        here = _here(read, "v")
        want_index, want_ahead = _naive(*here)
        assert abs(here[0] - s) < 1e-9
        for j in ("J0", "J1", "J2"):
            assert index.at(j) == want_index.at(j), (step, s, j)
        assert ahead["v"] == want_ahead, (step, s)
    assert table.first_of("v") > 0  # it did skip


def test_only_the_junctions_a_game_vehicle_reaches_are_indexed_with_all_their_occupants():
    """Vehicles at random places on their own copies of the path (one lane each), a random few
    of them game vehicles: every junction a game vehicle reaches has the occupants (and their
    order) of the index of everyone; the others are not indexed."""
    rng = random.Random(9)
    params = GameParams()
    for _ in range(200):
        n = rng.randint(1, 8)
        ids = [f"v{k}" for k in range(n)]
        lanes = {vid: f"L{k % 3}" for k, vid in enumerate(ids)}
        paths = {ln: Path((ln,), ((ln, 0.0),), (2000.0,), (((0.0, 0.0), (2000.0, 0.0)),))
                 for ln in set(lanes.values())}
        obs = {vid: (lanes[vid], rng.uniform(0.0, 800.0), rng.choice([0.0, 3.0, 13.9]))
               for vid in ids}
        games = {vid for vid in ids if rng.random() < 0.3}

        def tracks() -> dict[str, _Track]:
            return {vid: _Track(paths[lanes[vid]], PASSAGES) for vid in ids}

        read, index = _step(PassageTable(), tracks(), {}, obs, games, params)
        _, everyone = _step(PassageTable(), tracks(), {}, obs, set(ids), params)
        here = {g: _here(read, g) for g in games}
        reached = {pas.link.junction for g in games for pas in PASSAGES
                   if here[g][0] <= pas.s_end_m + LENGTH_M
                   and pas.s_start_m - here[g][0] <= here[g][1]}
        for j in ("J0", "J1", "J2"):
            assert index.at(j) == (everyone.at(j) if j in reached else ()), (j, obs, games)
