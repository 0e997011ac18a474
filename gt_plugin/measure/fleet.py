"""What a whole run measures per game vehicle, and its per-step trace: two step listeners.

Both read only the loops' snapshots (:mod:`gt_plugin.measure.listener`), so the SUMO loop and the
hil loop are measured the same way. Figures are in controller units (world units / scale).
"""

from __future__ import annotations

import collections
import math
from dataclasses import dataclass, field
from typing import Callable

from gt_plugin.control.views import REST_SPEED_MPS, cleared
from gt_plugin.geometry import Body, footprints_overlap
from gt_plugin.measure.listener import DecisionSample, StepSnapshot, VehicleSample
from gt_plugin.measure.metrics import summarise_latency
from gt_plugin.measure.trace import TraceRow

__all__ = ["VehicleSummary", "FleetRecorder", "TraceRecorder", "InGameStandstill", "in_a_game",
           "Progress", "STALL_WINDOW_S", "STALL_DISTANCE_M"]

STALL_WINDOW_S = 60.0  # a vehicle that covers less than STALL_DISTANCE_M in this long stalls
STALL_DISTANCE_M = 1.0  # [world m], whatever its speed: one creeping at 1e-13 m/s stalls too


class Progress:
    """A vehicle's progress along its way: the distance it covered, step by step (SUMO's Euler
    update: a step covers the speed after it times the step), and whether it has covered less
    than ``STALL_DISTANCE_M`` over the last ``STALL_WINDOW_S`` (it stalls)."""

    __slots__ = ("since", "odometer_m", "samples", "stall_since", "longest_stall_s", "last_t")

    def __init__(self, t: float) -> None:
        self.since = t
        self.odometer_m = 0.0
        self.samples: collections.deque[tuple[float, float]] = collections.deque([(t, 0.0)])
        self.stall_since = math.nan
        self.longest_stall_s = 0.0
        self.last_t = t

    def update(self, t: float, speed_mps: float) -> bool:
        """The vehicle at ``t`` with this speed after the step; whether it stalls now."""
        self.odometer_m += speed_mps * (t - self.last_t)
        self.last_t = t
        q = self.samples
        q.append((t, self.odometer_m))
        while len(q) > 1 and q[1][0] <= t - STALL_WINDOW_S + 1e-9:
            q.popleft()
        stalled = t - self.since >= STALL_WINDOW_S - 1e-9 and \
            self.odometer_m - q[0][1] < STALL_DISTANCE_M
        if stalled:
            if not math.isfinite(self.stall_since):
                self.stall_since = t - STALL_WINDOW_S  # it has made no way since then
            self.longest_stall_s = max(self.longest_stall_s, t - self.stall_since)
        else:
            self.stall_since = math.nan
        return stalled


def in_a_game(d: DecisionSample) -> bool:
    """Whether a decision was taken in a game: playing with partners, or held for one."""
    return bool(d.decision.partners) or d.decision.held


class InGameStandstill:
    """How long each game vehicle has stood still (below ``REST_SPEED_MPS``) while in a game,
    and the longest of them all [s]."""

    def __init__(self) -> None:
        self.since: dict[str, float] = {}
        self.longest_s = 0.0

    def update(self, d: DecisionSample, me: VehicleSample | None) -> float:
        """One decision of a vehicle (``me``: its state then); its standstill so far [s]."""
        if me is not None and in_a_game(d) and me.speed_mps < REST_SPEED_MPS:
            since = self.since.setdefault(d.vehicle_id, d.time_s)
            still = d.time_s - since
            self.longest_s = max(self.longest_s, still)
            return still
        self.since.pop(d.vehicle_id, None)
        return 0.0


@dataclass(frozen=True)
class VehicleSummary:
    """One game vehicle's results (controller scale), a row of ``--output``."""

    vehicle: str
    controller: str
    role: str
    min_distance_m: float
    avg_speed_mps: float
    decisions: int
    decision_mean_us: float
    decision_p95_us: float
    decision_max_us: float
    collision: bool
    crossed_first: str
    clear_time_s: float
    sim_end_s: float
    max_standstill_s: float = 0.0
    stalled_s: float = 0.0
    stalled_at_end: bool = False


@dataclass
class _Record:
    """Accumulator of one game vehicle while it is in the run."""

    controller: str
    role: str
    min_dist_m: float = math.inf
    speed_sum: float = 0.0
    steps: int = 0
    decision_us: list[float] = field(default_factory=list)
    collision: bool = False
    partner: str | None = None
    conflict_at: tuple[str, float] | None = None  # (lane, position) where it meets the partner
    clear_after_m: float = 0.0  # past that point by this much, it has cleared it
    crossed: dict[str, float] = field(default_factory=dict)
    max_still_s: float = 0.0
    progress: Progress | None = None
    stalled_now: bool = False


class FleetRecorder:
    """Per game vehicle: closest approach, speed, decision times, collisions, crossing order.

    - ``min_distance_m``: centre to centre, to the vehicles it played with;
    - ``collision``: the simulator reported one involving it, or its footprint overlapped that of
      a vehicle in its view (the simulator checks the rest);
    - ``crossed_first``: who first *cleared* the conflict point it shares with its first partner
      (centre past it by half its own length plus half the other's width; ``+``-joined if at
      once; ``none``), and ``clear_time_s`` when it cleared it itself;
    - ``max_standstill_s``: the longest it stood still (below ``REST_SPEED_MPS``) while in a game
      (playing with partners, or held for one);
    - ``stalled_s``: the longest it stalled, making less than ``STALL_DISTANCE_M`` of way in
      ``STALL_WINDOW_S`` (measured by progress, whatever its speed), and ``stalled_at_end``:
      whether it stalled when it left or the run ended.

    A vehicle's summary is made when it leaves (or at the end) and handed to ``on_done``.
    """

    def __init__(self, on_done: Callable[[VehicleSummary], None] | None = None) -> None:
        self.summaries: list[VehicleSummary] = []
        self._on_done = on_done
        self._records: dict[str, _Record] = {}
        self._still = InGameStandstill()

    def step(self, snap: StepSnapshot) -> bool:
        t = snap.time_s
        for vid in [v for v in self._records if v not in snap.vehicles]:
            self._finish(vid, t)  # arrived, removed or teleported away: its record is complete
        collided = {v for c in snap.collisions for v in c[:2]}
        for d in snap.decisions:
            rec = self._records.get(d.vehicle_id)
            if rec is None:
                rec = self._records[d.vehicle_id] = _Record(d.controller, d.role)
            me = snap.vehicles.get(d.vehicle_id)
            if me is None:
                continue
            if d.vehicle_id in collided:
                rec.collision = True
            self._one(rec, d, me, snap)
        return True

    def cleanup(self, time_s: float) -> None:
        for vid in list(self._records):
            self._finish(vid, time_s)

    def _one(self, rec: _Record, d: DecisionSample, me: VehicleSample,
             snap: StepSnapshot) -> None:
        k = snap.scale
        gid = d.vehicle_id
        view = d.view
        encounters = view.encounters
        if encounters:
            mp = me.pose
            my_diag = math.hypot(me.length_m, me.width_m)
        for e in encounters:
            o = snap.vehicles.get(e.other_id)
            apart = math.nan
            if o is not None:
                op = o.pose
                apart = math.hypot(mp[0] - op[0], mp[1] - op[1])
                # footprints_overlap's own first test (beyond the circumscribed circles), here
                # before the bodies are made: most pairs end there
                if not apart > (my_diag + math.hypot(o.length_m, o.width_m)) / 2 and \
                        footprints_overlap(mp, Body(me.length_m, me.width_m), op,
                                           Body(o.length_m, o.width_m)):
                    rec.collision = True
            if not e.known:
                continue
            gone = cleared(view, e)
            if rec.partner is None and not gone and me.path is not None:
                rec.partner = e.other_id  # the first vehicle it plays with: crossing order is
                rec.conflict_at = me.path.lane_at(me.s_m + e.ego_distance_m)  # about this pair
                rec.clear_after_m = (view.length_m + e.other_width_m) / 2
            if rec.partner == e.other_id:
                if e.ego_distance_m < -(view.length_m + e.other_width_m) / 2 \
                        and gid not in rec.crossed:
                    rec.crossed[gid] = d.time_s
                if e.other_distance_m < -(e.other_length_m + view.width_m) / 2 \
                        and e.other_id not in rec.crossed:
                    rec.crossed[e.other_id] = d.time_s
            if gone or o is None:
                continue
            rec.min_dist_m = min(rec.min_dist_m, apart / k)
        if rec.conflict_at is not None and gid not in rec.crossed and me.path is not None:
            off = me.path.offset_of(rec.conflict_at[0])
            if off is None or me.s_m > off + rec.conflict_at[1] + rec.clear_after_m:
                rec.crossed[gid] = d.time_s  # also when the partner has gone
        rec.max_still_s = max(rec.max_still_s, self._still.update(d, me))
        if rec.progress is None:
            rec.progress = Progress(d.time_s)
        rec.stalled_now = rec.progress.update(d.time_s, me.speed_mps)
        rec.decision_us.append(d.decision_us)
        rec.speed_sum += me.speed_mps / k
        rec.steps += 1

    def _finish(self, vid: str, t_end: float) -> None:
        rec = self._records.pop(vid)
        self._still.since.pop(vid, None)
        lat = summarise_latency(rec.decision_us)
        if rec.crossed:
            first_t = min(rec.crossed.values())
            crossed_first = "+".join(sorted(v for v, tt in rec.crossed.items() if tt == first_t))
        else:
            crossed_first = "none"
        s = VehicleSummary(
            vehicle=vid, controller=rec.controller, role=rec.role,
            min_distance_m=rec.min_dist_m if rec.min_dist_m < math.inf else math.nan,
            avg_speed_mps=rec.speed_sum / rec.steps if rec.steps else math.nan,
            decisions=lat.decisions, decision_mean_us=lat.mean_us, decision_p95_us=lat.p95_us,
            decision_max_us=lat.max_us, collision=rec.collision, crossed_first=crossed_first,
            clear_time_s=rec.crossed.get(vid, math.nan), sim_end_s=t_end,
            max_standstill_s=rec.max_still_s,
            stalled_s=rec.progress.longest_stall_s if rec.progress else 0.0,
            stalled_at_end=rec.stalled_now)
        self.summaries.append(s)
        if self._on_done:
            self._on_done(s)


class TraceRecorder:
    """One :class:`~gt_plugin.measure.trace.TraceRow` per vehicle per snapshot, to ``on_row``.

    Game vehicles: ``distance_m`` to the nearest conflict point it played for, the commanded
    acceleration and the decision time; other vehicles: ``distance_m`` to the nearest conflict
    point a game vehicle played with them for (NaN if none), their own acceleration.
    """

    def __init__(self, on_row: Callable[[TraceRow], None]) -> None:
        self._on_row = on_row

    def step(self, snap: StepSnapshot) -> bool:
        k, t = snap.scale, snap.time_s
        last: dict[str, DecisionSample] = {}
        for d in snap.decisions:
            last[d.vehicle_id] = d
        bg_dist: dict[str, float] = {}
        for gid, d in last.items():
            me = snap.vehicles.get(gid)
            if me is None:
                continue
            near = d.decision.nearest_m
            self._on_row(TraceRow(t, gid, True, near / k if math.isfinite(near) else math.nan,
                                  me.speed_mps / k, d.accel_mps2 / k, d.decision_us))
            played = set(d.decision.partners)
            for e in d.view.encounters:
                if e.other_id in played and e.other_id not in last:
                    bg_dist[e.other_id] = min(bg_dist.get(e.other_id, math.inf),
                                              e.other_distance_m / k)
        for vid, v in snap.vehicles.items():
            if vid not in last:
                self._on_row(TraceRow(t, vid, v.controlled, bg_dist.get(vid, math.nan),
                                      v.speed_mps / k, v.accel_mps2 / k, math.nan))
        return True

    def cleanup(self, time_s: float) -> None:
        pass
