"""The compiled index step (``PassageTable.place_and_reach``) against the Python loop it
replaced, kept here as the reference: the same places, reaches and passages left, bit for bit,
and the same junction index (every junction's occupants, in order) from the entries it keeps,
over random fleets stepped forward and back on random passages that share junctions and
approach lanes, rows reused and the arrays grown on the way."""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from gt_plugin.geometry.junctions import JunctionIndex, Link, Passage
from gt_plugin.geometry.passage_table import PassageTable


@dataclass
class _Vehicle:
    """A vehicle as the Python loop held it: its offset (None: no path), passages and the first
    it had not left."""

    offset: float | None
    passages: tuple[Passage, ...]
    game: bool
    first: int = 0


def _reference(vehicles: list[tuple[_Vehicle, float, float, float]], horizon_s: float,
               fixed: float) -> tuple[list[float], list[float], list[int],
                                      list[tuple[int, int, float]]]:
    """The loop's ``_index`` before it was compiled (at f8e91e8), on (vehicle, lane position,
    length, speed): its statements in its order."""
    s_out: list[float] = []
    reach_out: list[float] = []
    moved: list[int] = []
    reaching: list[tuple[int, tuple[Passage, ...], int, float, float]] = []
    wanted: set[str] = set()
    for i, (v, lane_pos, length, speed) in enumerate(vehicles):
        off = v.offset
        if off is None:
            s_out.append(math.nan)
            reach_out.append(math.nan)
            continue
        s = off + lane_pos - length / 2
        reach = speed * horizon_s + fixed + length
        s_out.append(s)
        reach_out.append(reach)
        passes = v.passages
        k = first = v.first
        while k > 0 and passes[k - 1].s_start_m + passes[k - 1].link.length_m + length >= s:
            k -= 1
        while k < len(passes) and passes[k].s_start_m + passes[k].link.length_m + length < s:
            k += 1
        if k != first:
            v.first = k
            moved.append(i)
        if k == len(passes) or passes[k].s_start_m - s > reach:
            continue
        reaching.append((i, passes, k, s, reach))
        if v.game:
            for n in range(k, len(passes)):
                pas = passes[n]
                if pas.s_start_m - s > reach:
                    break
                wanted.add(pas.link.junction)
    entries: list[tuple[int, int, float]] = []
    if wanted:
        for i, passes, k, s, reach in reaching:
            for n in range(k, len(passes)):
                pas = passes[n]
                to_start = pas.s_start_m - s
                if to_start > reach:
                    break
                if pas.link.junction in wanted:
                    entries.append((i, n, to_start))
    return s_out, reach_out, moved, entries


def _draw(rng: random.Random, lo: float, hi: float, grid: bool) -> float:
    """A uniform draw, or on a half-metre grid (ties, places exactly at a chain's start or end,
    bounds met exactly: the comparisons' edges)."""
    x = rng.uniform(lo, hi)
    return round(x * 2) / 2 if grid else x


def _passages(rng: random.Random, key: list[int], grid: bool) -> tuple[Passage, ...]:
    out = []
    s = _draw(rng, -20.0, 60.0, grid)
    for _ in range(rng.randint(0, 12)):
        chain = rng.choice([0.0, _draw(rng, 3.0, 40.0, grid)])
        j = f"J{rng.randrange(9)}"
        key[0] += 1
        lane = f"{j}a{rng.randrange(3)}"  # few approach lanes a junction: queues on them
        out.append(Passage(Link(key[0], j, lane, (f":{j}_0_0",), "b", chain, True, False), s))
        s += chain + rng.choice([0.0, _draw(rng, 1.0, 200.0, grid)])
    return tuple(out)


def _indexed(ids: tuple[str, ...], fleet: dict[str, _Vehicle],
             entries: list[tuple[int, int, float]]) -> JunctionIndex:
    index = JunctionIndex()
    for i, m, to_start in entries:
        index.add(ids[i], fleet[ids[i]].passages[m], to_start)
    return index


def _same(a: list[float], b: list[float]) -> bool:
    return len(a) == len(b) and all(x == y or (x != x and y != y) for x, y in zip(a, b))


def test_the_compiled_step_is_the_python_loop_bit_for_bit():
    rng = random.Random(11)
    key = [0]
    kept = given = ties = edges = 0
    for fleet_no in range(120):
        grid = fleet_no % 2 == 1
        table = PassageTable(rows=2, width=2)  # small: the rows and columns must grow
        fleet: dict[str, _Vehicle] = {}
        places: dict[str, float] = {}
        for step in range(40):
            for vid in [v for v in fleet if rng.random() < 0.1]:
                del fleet[vid]  # left: its row goes to a newcomer
                table.drop(vid)
            for _ in range(rng.randint(0, 4)):
                vid = f"v{rng.randrange(10 ** 6)}"
                if vid in fleet:
                    continue
                v = fleet[vid] = _Vehicle(rng.choice([None, _draw(rng, -50.0, 400.0, grid)]),
                                          _passages(rng, key, grid), rng.random() < 0.4)
                places[vid] = _draw(rng, 0.0, 300.0, grid)
                table.set_passages(vid, v.passages, v.game)
                table.set_offset(vid, math.nan if v.offset is None else v.offset)
            for vid, v in fleet.items():
                if rng.random() < 0.03:  # a new path (a lane change off it): the row rewritten
                    v.passages, v.first = _passages(rng, key, grid), 0
                    v.offset = rng.choice([None, _draw(rng, -50.0, 400.0, grid)])
                    table.set_passages(vid, v.passages, v.game)
                    table.set_offset(vid, math.nan if v.offset is None else v.offset)
                elif rng.random() < 0.05 and v.offset is not None:
                    v.offset += rng.choice([-100.0, 35.5, 120.25])  # a new lane on its path
                    table.set_offset(vid, v.offset)
                places[vid] += rng.choice([0.0, 0.3, 1.7, 13.9, -40.0])  # back too
            ids = tuple(fleet)
            rows = [(fleet[v], places[v], rng.choice([4.0, 5.0, 12.0] if grid else [4.3, 5.0, 12.0]),
                     rng.choice([0.0, 2.0, 4.5] if grid else
                                [0.0, 1e-13, 2.7, 13.9, rng.uniform(0.0, 30.0)])) for v in ids]
            horizon_s, fixed = rng.choice([(2.0, 0.0), (3.1, 7.25), (0.7, 40.0)])
            got = table.place_and_reach(ids, [r[1] for r in rows], [r[2] for r in rows],
                                        [r[3] for r in rows], horizon_s, fixed)
            want = _reference(rows, horizon_s, fixed)
            assert _same(got[0], want[0]) and _same(got[1], want[1]), step
            assert got[2] == want[2], step
            index, reference = _indexed(ids, fleet, got[3]), _indexed(ids, fleet, want[3])
            for j in range(9):
                assert index.at(f"J{j}") == reference.at(f"J{j}"), (step, j)
            assert set(got[3]) <= set(want[3])
            kept += len(got[3])
            given += len(want[3])
            starts = [(fleet[ids[i]].passages[m].link.from_lane, t) for i, m, t in want[3]
                      if t > 0]
            ties += len(starts) - len(set(starts))
            edges += sum(t == 0 for _, _, t in want[3])
            for vid in ids:
                assert table.first_of(vid) == fleet[vid].first
            assert all(type(x) is float for x in got[0] + got[1] + [e[2] for e in got[3]])
    assert key[0] > 1000  # the fleets had passages
    assert 0 < kept < given  # queues were there, and only their fronts were kept
    assert ties > 0 and edges > 0  # the grid's fleets drew tied approachers and exact edges


def test_of_a_queue_the_nearest_are_kept_where_its_first_stood():
    """Approachers of one junction on lanes x and y, in the world's order x far, y, x near, x
    tied with it, and one inside: the entries are y's place taken by x's nearest two (where x's
    first stood), then y, then the one inside; the index keeps the tie's lower id."""
    j = "J"
    x = Link(0, j, "x", (":J_0_0",), "b", 10.0, True, False)
    y = Link(1, j, "y", (":J_1_0",), "c", 10.0, True, False)
    table = PassageTable()
    fleet = {"far": (x, 50.0), "y1": (y, 20.0), "near2": (x, 10.0), "near1": (x, 10.0),
             "in": (y, -3.0)}
    for vid, (link, _) in fleet.items():
        table.set_passages(vid, (Passage(link, 100.0),), vid == "y1")
        table.set_offset(vid, 0.0)
    ids = tuple(fleet)
    s, _, _, entries = table.place_and_reach(ids, [100.0 - d + 2.5 for _, d in fleet.values()],
                                             [5.0] * 5, [20.0] * 5, 3.0, 0.0)
    assert entries == [(2, 0, 10.0), (3, 0, 10.0), (1, 0, 20.0), (4, 0, -3.0)]
    index = JunctionIndex()
    for i, _, to_start in entries:
        index.add(ids[i], Passage(fleet[ids[i]][0], 100.0), to_start)
    assert [o.vehicle_id for o in index.at(j)] == ["in", "near1", "y1"]


def test_only_a_game_vehicles_junctions_are_indexed():
    """Two vehicles queued at the same junction: nothing is indexed until one of them plays (the
    one behind, here), then the front one."""
    link = Link(0, "J", "a", (":J_0_0",), "b", 10.0, True, False)
    for game in (False, True):
        table = PassageTable()
        for vid in ("a", "b"):
            table.set_passages(vid, (Passage(link, 100.0),), game and vid == "b")
            table.set_offset(vid, 0.0)
        s, reach, moved, entries = table.place_and_reach(("a", "b"), [95.0, 80.0], [5.0, 5.0],
                                                         [10.0, 10.0], 3.0, 0.0)
        assert s == [92.5, 77.5] and reach == [35.0, 35.0] and moved == []
        assert entries == ([(0, 0, 7.5)] if game else [])
