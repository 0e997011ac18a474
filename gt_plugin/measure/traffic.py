"""The traffic experiment's figures of one run, as a step listener (:mod:`gt_plugin.traffic`).

Collisions (unique pairs, by SUMO's type), who departed, who stood through the last window
(gridlock), the longest standstill of a game vehicle in a game, decision times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from gt_plugin.measure.fleet import STALL_DISTANCE_M, STALL_WINDOW_S, InGameStandstill
from gt_plugin.measure.listener import StepSnapshot

__all__ = ["TrafficMeasure", "GRIDLOCK_WINDOW_S"]

GRIDLOCK_WINDOW_S = STALL_WINDOW_S  # the last window of a run, for standing and stalled vehicles


@dataclass
class TrafficMeasure:
    """A step listener (and, for SUMO's own run, fed by hand) of the traffic figures."""

    end_s: float
    game: set[str] = field(default_factory=set)
    pairs: dict[tuple[str, str], str] = field(default_factory=dict)
    window_max: dict[str, float] = field(default_factory=dict)
    window_way: dict[str, float] = field(default_factory=dict)  # way covered in the window [m]
    last_t: float = math.nan
    present_since: dict[str, float] = field(default_factory=dict)
    present_at_end: set[str] = field(default_factory=set)
    seen: set[str] = field(default_factory=set)
    decision_us: float = 0.0
    decisions: int = 0
    window_s: float = GRIDLOCK_WINDOW_S
    _still: InGameStandstill = field(default_factory=InGameStandstill)

    @property
    def max_standstill_s(self) -> float:
        """The longest a game vehicle stood still in a game [s]."""
        return self._still.longest_s

    def collisions(self, reported: Sequence[tuple[str, str, str]]) -> None:
        for a, b, kind in reported:
            self.pairs.setdefault((min(a, b), max(a, b)), kind)

    def speeds(self, t: float, speeds: dict[str, float]) -> None:
        self.seen.update(speeds)
        for vid in speeds:
            self.present_since.setdefault(vid, t)
        for vid in [v for v in self.present_since if v not in speeds]:
            del self.present_since[vid]
        dt = t - self.last_t if math.isfinite(self.last_t) else 0.0
        self.last_t = t
        if t >= self.end_s - self.window_s - 1e-9:
            way = self.window_way
            for vid, v in speeds.items():
                self.window_max[vid] = max(self.window_max.get(vid, 0.0), v)
                # the first step of the window covers v dt from before the window: not counted
                way[vid] = way.get(vid, 0.0) + (v * dt if vid in way else 0.0)
        self.present_at_end = set(speeds)

    def step(self, snap: StepSnapshot) -> bool:
        self.collisions(snap.collisions)
        self.speeds(snap.time_s, snap.speed_of())
        for d in snap.decisions:
            self.game.add(d.vehicle_id)
            self.decision_us += d.decision_us
            self.decisions += 1
            me = snap.vehicles.get(d.vehicle_id)
            self._still.update(d, me)
        return True

    def cleanup(self, time_s: float) -> None:
        pass

    def stalled(self) -> int:
        """Vehicles present through the whole last window that covered less than
        ``STALL_DISTANCE_M`` in it (progress, whatever their speed)."""
        start = self.end_s - self.window_s
        return sum(1 for v in self.present_at_end
                   if self.present_since.get(v, math.inf) <= start + 1e-9
                   and self.window_way.get(v, math.inf) < STALL_DISTANCE_M)

    def standing(self) -> int:
        """Vehicles present through the whole last window that never moved in it."""
        start = self.end_s - self.window_s
        return sum(1 for v in self.present_at_end
                   if self.present_since.get(v, math.inf) <= start + 1e-9
                   and self.window_max.get(v, math.inf) < 0.1)
