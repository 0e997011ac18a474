"""The conflict cache answers as ``find_conflict`` would, whichever vehicle's path changes (no
SUMO)."""

from __future__ import annotations

import itertools

from gt_plugin.geometry import ConflictCache, build_path, find_conflict
from tests.unit.geometry.test_paths import Lanes


def _paths():
    lanes = Lanes()
    return {"we": build_path(lanes, "W_in", ["W_in", "E_out"]),
            "sn": build_path(lanes, "S_in", ["S_in", "N_out"]),
            "sw": build_path(lanes, "S_in", ["S_in", "W_out"])}


def test_the_cache_answers_every_sequence_of_path_changes_as_find_conflict_does():
    """Two vehicles whose paths change in every way (either one, both, to the other's very path
    object): each answer is the conflict of the two current paths."""
    paths = _paths()
    assert find_conflict(paths["we"], paths["sn"]) is not None  # the sequence has a real one
    cache = ConflictCache()
    pairs = list(itertools.product(paths, repeat=2))
    for a, b in pairs + pairs[::-1] + [p for p in pairs for _ in range(2)]:
        got = cache.get("a", paths[a], "b", paths[b])
        assert got == find_conflict(paths[a], paths[b]), (a, b)


def test_a_changed_path_of_the_first_vehicle_alone_is_noticed():
    """Only ``a`` gets another path (``b`` keeps its own): no stale answer."""
    p = _paths()
    cache = ConflictCache()
    assert cache.get("a", p["we"], "b", p["sn"]) is not None
    assert cache.get("a", p["sw"], "b", p["sn"]) is None  # sw leaves sn's lane: no crossing
    assert cache.get("a", p["we"], "b", p["sn"]) == find_conflict(p["we"], p["sn"])


def test_a_vehicle_that_takes_the_others_path_object_is_not_given_the_old_answer():
    """``a`` now has the very path object ``b`` has (e.g. one path shared by two vehicles)."""
    p = _paths()
    cache = ConflictCache()
    assert cache.get("a", p["we"], "b", p["sn"]) is not None
    assert cache.get("a", p["sn"], "b", p["sn"]) is None  # one path: following, not crossing
