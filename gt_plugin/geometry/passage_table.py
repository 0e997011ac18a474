"""Every vehicle's passages as rows of arrays, for the compiled step that places all vehicles on
their paths and finds the junctions they reach (the SUMO loop's index, issue 15).

Pure (numpy and numba). The loop keeps one row per vehicle: its passages' starts along its path,
their chains' lengths, their junctions and approaches (as small integers), the first passage it
has not left and its lane's offset on its path. Each step one compiled call
(:func:`gt_plugin.geometry.kernels.place_and_reach`, beside the loop's other compiled geometry:
one warm-up and one cache check cover it) takes every vehicle's lane position, length and speed
and returns each one's place and reach and the (vehicle, passage) pairs that
:class:`~gt_plugin.geometry.junctions.JunctionIndex` keeps, in the order it must receive them.
The arithmetic is that of the Python loop it replaces, operation for operation (no fused
multiply-add: numba contracts only under ``fastmath``), so every place and every decision is
the same; ``tests/unit/geometry/test_passage_table.py`` checks it against that loop, kept there
as the reference.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from gt_plugin.geometry.junctions import Passage
from gt_plugin.geometry.kernels import place_and_reach

__all__ = ["PassageTable"]


class PassageTable:
    """One row of arrays per vehicle: its passages, the first it has not left, its lane's offset.

    Rows are reused after a vehicle leaves; the arrays grow (doubled) when the vehicles or a
    path's passages outnumber them.
    """

    def __init__(self, rows: int = 64, width: int = 8) -> None:
        self._row: dict[str, int] = {}
        self._free: list[int] = []
        self._junctions: dict[str, int] = {}
        self._approaches: dict[tuple[str, str], int] = {}  # (junction, approach lane)
        self.offset_m = np.full(rows, np.nan)
        self.first = np.zeros(rows, np.int64)
        self.count = np.zeros(rows, np.int64)
        self.game = np.zeros(rows, np.bool_)
        self.start_m = np.zeros((rows, width))
        self.chain_m = np.zeros((rows, width))
        self.junction = np.zeros((rows, width), np.int64)
        self.approach = np.zeros((rows, width), np.int64)

    def __contains__(self, vehicle_id: object) -> bool:
        return vehicle_id in self._row

    def row(self, vehicle_id: str) -> int:
        """The vehicle's row (KeyError if it has none)."""
        return self._row[vehicle_id]

    def rows(self, vehicle_ids: Sequence[str]) -> np.ndarray:
        """The rows of the listed vehicles, in order (each must have one)."""
        return np.fromiter(map(self._row.__getitem__, vehicle_ids), np.int64, len(vehicle_ids))

    def first_of(self, vehicle_id: str) -> int:
        """The first of the vehicle's passages it has not left."""
        return int(self.first[self._row[vehicle_id]])

    def set_passages(self, vehicle_id: str, passages: Sequence[Passage], game: bool) -> None:
        """The vehicle's (new) path's passages, none left yet; its offset unknown until set."""
        r = self._row.get(vehicle_id)
        if r is None:
            r = self._row[vehicle_id] = self._free.pop() if self._free else len(self._row)
            if r >= len(self.first):
                self._grow(rows=2 * len(self.first))
        if len(passages) > self.start_m.shape[1]:
            self._grow(width=max(2 * self.start_m.shape[1], len(passages)))
        for m, pas in enumerate(passages):
            link = pas.link
            j = self._junctions.get(link.junction)
            if j is None:
                j = self._junctions[link.junction] = len(self._junctions)
            a = self._approaches.get((link.junction, link.from_lane))
            if a is None:
                a = self._approaches[link.junction, link.from_lane] = len(self._approaches)
            self.start_m[r, m] = pas.s_start_m
            self.chain_m[r, m] = link.length_m
            self.junction[r, m] = j
            self.approach[r, m] = a
        self.count[r] = len(passages)
        self.first[r] = 0
        self.game[r] = game
        self.offset_m[r] = math.nan

    def set_offset(self, vehicle_id: str, offset_m: float) -> None:
        """Where the vehicle's lane starts on its path [m] (NaN: it has no path)."""
        self.offset_m[self._row[vehicle_id]] = offset_m

    def drop(self, vehicle_id: str) -> None:
        """Forget a vehicle that has left (its row is given to the next one)."""
        r = self._row.pop(vehicle_id, None)
        if r is not None:
            self._free.append(r)

    def _grow(self, rows: int | None = None, width: int | None = None) -> None:
        old_rows, old_width = self.start_m.shape
        rows, width = rows or old_rows, width or old_width

        def grown(a: np.ndarray, fill: float | int | bool) -> np.ndarray:
            out = np.full((rows, *([width] if a.ndim == 2 else [])), fill, a.dtype)
            out[tuple(slice(0, k) for k in a.shape)] = a
            return out

        self.offset_m = grown(self.offset_m, np.nan)
        self.first = grown(self.first, 0)
        self.count = grown(self.count, 0)
        self.game = grown(self.game, False)
        self.start_m = grown(self.start_m, 0.0)
        self.chain_m = grown(self.chain_m, 0.0)
        self.junction = grown(self.junction, 0)
        self.approach = grown(self.approach, 0)

    def place_and_reach(self, vehicle_ids: Sequence[str], lane_pos_m: Sequence[float],
                        length_m: Sequence[float], speed_mps: Sequence[float], horizon_s: float,
                        fixed_m: float) -> tuple[list[float], list[float], list[int],
                                                 list[tuple[int, int, float]]]:
        """The compiled step over the listed vehicles (each with a row), as Python values: their
        places and reaches [m] (NaN without a path), the positions of those whose first passage
        not left changed, and the index's entries (vehicle position, passage position, distance
        to the chain's start [m]) in order."""
        s, reach, moved, ov, op, ot = place_and_reach(
            self.rows(vehicle_ids), np.array(lane_pos_m, dtype=np.float64),
            np.array(length_m, dtype=np.float64), np.array(speed_mps, dtype=np.float64),
            horizon_s, fixed_m,
            self.offset_m, self.first, self.count, self.start_m, self.chain_m, self.junction,
            self.approach, self.game, max(len(self._junctions), 1),
            max(len(self._approaches), 1))
        return (s.tolist(), reach.tolist(), np.flatnonzero(moved).tolist(),
                list(zip(ov.tolist(), op.tolist(), ot.tolist())))

