"""Where vehicles meet: the links a path takes through junctions, their conflicts, a per-step index.

Pure. Two vehicles can only be in conflict inside a junction, where each takes one *link* (its
approach lane, the chain of internal lanes through the junction, its exit lane). Whether and where
two links cross is a property of the network, so it is computed once per pair of links
(:class:`LinkTable`) and serves every pair of vehicles that ever take them; a vehicle's own
distance to the point is its path's offset of the link plus the point's place on the link.

Each step the loop puts every vehicle that will use a junction soon into a :class:`JunctionIndex`
(its passages within reach), and a game vehicle looks for partners among the vehicles of the
junctions it will use itself: the cost is linear in the number of vehicles, not game vehicles
times all vehicles.
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass
from typing import Iterable, Iterator, Mapping, NamedTuple, Protocol, Sequence

# BAND_M: centrelines closer than this are a band (two 1.8 m wide cars may touch); defined
# beside the encounter's bands, in the control layer (which geometry may import), so the filter
# and the measure read one value
from gt_plugin.control.views import BAND_M
from gt_plugin.geometry.paths import (Conflict, LaneSource, Path, find_conflict, lane_path,
                                     via_chain)

__all__ = ["LinkSource", "Link", "Passage", "junction_of", "LinkTable", "Occupant",
           "JunctionIndex", "passages_ahead", "APART_M", "BAND_M"]

APART_M = 2.5  # [m] two paths this far apart leave room for two cars side by side
BAND_LOOKBACK_M = 30.0  # [m] how far before a chain the bands are measured


class LinkSource(LaneSource, Protocol):
    """A lane source that also knows SUMO's right of way and signals on each link."""

    def link_info(self, from_lane: str, to_lane: str) -> tuple[bool, bool]:
        """(major: the link has priority, signalised: a traffic light controls it)."""
        ...

    def link_foes(self, from_lane: str, to_lane: str) -> Iterable[str]:
        """The lanes before the links that have right of way over the link between two lanes:
        their approach lanes, and the first internal lane of one that waits inside; lane by
        lane (empty where the source does not know)."""
        ...

    def internal_foes(self, internal_lane: str) -> Iterable[str]:
        """The internal lanes of the links the link leaving an internal lane conflicts with, as
        SUMO's junction logic has them; given the lane after an internal junction, the ones
        that junction waits for where they also have right of way (empty where the source does
        not know)."""
        ...

    def approach_lanes(self, junction: str) -> Iterable[str]:
        """The lanes (not internal ones) that lead into a junction (empty where the source does
        not know)."""
        ...


@dataclass(frozen=True, eq=False)
class Link:
    """One way through a junction (one object per link: :class:`LinkTable` interns them).

    Attributes
    ----------
    key
        Its number in the table (what the conflict cache is keyed by).
    junction
        The junction's id.
    from_lane, to_lane
        The approach and exit lanes.
    chain
        The internal lanes in between.
    length_m
        The chain's length [m].
    major
        SUMO's link has priority (a major link).
    signalised
        A traffic light controls it.
    wait_m
        Where on the chain an internal junction holds a vehicle of a minor link until its foes
        are by: the first internal lane's end [m from the chain's start], where SUMO splits a
        connection's internal lane in two (``via``); NaN for a chain of one lane (no wait inside).
    wait_foes
        The links whose approaching vehicles its internal junction (at ``wait_m``) holds it for,
        as (approach lane, internal lane) sets: SUMO's own answer, finer than ``major`` (a minor
        link may hold a vehicle inside for another minor one). A foe approaching on a lane of the
        first (:meth:`LinkSource.link_foes`: lane by lane) through an internal lane of the second
        (:meth:`LinkSource.internal_foes` of the chain's second lane: link by link) holds it;
        both empty without an internal junction.
    approach_lane
        The lane SUMO enters the chain from: ``from_lane`` where SUMO has this connection, else
        the lane of the same edge that has it (a path built for a lane change still to make
        starts on the lane the vehicle is on, through the chain of the lane it must change to);
        '' where no lane of that edge has it.
    foes
        The lanes before the links that have right of way over it: SUMO's answer for its
        approach lane (:meth:`LinkSource.link_foes` of ``approach_lane``: the approach lane of
        each such link, and the first internal lane of one that waits inside). Lane by lane, not
        link by link: a lane is named if any of its links has right of way. Empty where the
        source does not know, or without an approach lane.
    crossing
        The internal lanes SUMO's junction logic takes for foes of its own (:meth:`LinkSource.
        internal_foes` of each lane of its chain: the links it conflicts with, whoever yields);
        empty where the source does not know.
    """

    key: int
    junction: str
    from_lane: str
    chain: tuple[str, ...]
    to_lane: str
    length_m: float
    major: bool
    signalised: bool
    wait_m: float = math.nan
    wait_foes: tuple[frozenset[str], frozenset[str]] = (frozenset(), frozenset())
    approach_lane: str = ""
    foes: frozenset[str] = frozenset()
    crossing: frozenset[str] = frozenset()


class Passage(NamedTuple):
    """A path's use of one link: where on the path the chain starts [m]."""

    link: Link
    s_start_m: float

    @property
    def s_end_m(self) -> float:
        return self.s_start_m + self.link.length_m


def _among(foes: frozenset[str], link: Link) -> bool:
    """Whether the link's approach lane or one of its internal lanes is among ``foes``."""
    return link.approach_lane in foes or not foes.isdisjoint(link.chain)


def junction_of(internal_lane: str) -> str:
    """The junction of an internal lane (``:J_3_0`` -> ``J``; junction ids may hold ``_``)."""
    return internal_lane[1:].rsplit("_", 2)[0]


class LinkTable:
    """Every link the run has seen, and where two links cross (or merge).

    Links are interned, so a pair of links is a pair of small integers; their conflict (measured
    from each chain's start) is computed on first use and kept: the network does not change
    during a run.
    """

    def __init__(self, src: LinkSource) -> None:
        self._src = src
        self._links: dict[tuple[str, tuple[str, ...], str], Link] = {}
        self._paths: dict[int, Path] = {}
        self._pairs: dict[tuple[int, int], Conflict | None] = {}
        self._merging: dict[int, tuple[Link, ...]] = {}
        self._gives_way: dict[tuple[int, int], bool] = {}

    def link(self, from_lane: str, chain: tuple[str, ...], to_lane: str) -> Link:
        """The link from ``from_lane`` through ``chain`` to ``to_lane``."""
        k = (from_lane, chain, to_lane)
        ln = self._links.get(k)
        if ln is None:
            major, signalised = self._src.link_info(from_lane, to_lane)
            length = sum(self._src.lane_length(c) for c in chain)
            wait = self._src.lane_length(chain[0]) if len(chain) > 1 else math.nan
            approach = self._approach_lane(from_lane, chain[0])
            ln = Link(len(self._links), junction_of(chain[0]), from_lane, chain, to_lane, length,
                      major, signalised, wait,
                      (frozenset(self._src.link_foes(from_lane, to_lane)),
                       frozenset(self._src.internal_foes(chain[1]))) if len(chain) > 1
                      else (frozenset(), frozenset()), approach,
                      frozenset(self._src.link_foes(approach, to_lane)) if approach
                      else frozenset(),
                      frozenset(f for c in chain for f in self._src.internal_foes(c)))
            self._links[k] = ln
        return ln

    def passages(self, path: Path) -> tuple[Passage, ...]:
        """Every link the path takes, in order (a junction at the path's start or end counts only
        if both its approach and its exit are on the path)."""
        out: list[Passage] = []
        lanes = path.lanes
        k = 0
        while k < len(lanes):
            if lanes[k].startswith(":") and k > 0:
                j = k
                while j < len(lanes) and lanes[j].startswith(":"):
                    j += 1
                if j < len(lanes):
                    out.append(Passage(self.link(lanes[k - 1], tuple(lanes[k:j]), lanes[j]),
                                       path.offsets[k][1]))
                k = j
            else:
                k += 1
        return tuple(out)

    def _path(self, link: Link) -> Path:
        p = self._paths.get(link.key)
        if p is None:
            # the approach lane leads the chain so that two links leaving one lane are seen to
            # diverge from their common start rather than to cross there
            p = lane_path(self._src, (link.from_lane, *link.chain, link.to_lane))
            self._paths[link.key] = p
        return p

    def apart_after(self, a: Link, b: Link) -> float:
        """For two links leaving one lane: the arc length along ``a``'s chain after which it is
        ``APART_M`` from ``b``'s path (the chain's length if never): until then a vehicle on ``b``
        ahead is still in the way of one on ``a``."""
        key = (a.key, -1 - b.key)
        c = self._pairs.get(key)
        if c is None:
            pa, pb = self._path(a), self._path(b)
            start = pa.lengths[0]
            end = start + a.length_m
            s = start
            while s < end:
                x, y, _ = pa.pose_at(s)
                if _distance_to(pb, (x, y)) >= APART_M:
                    break
                s += 0.5
            c = Conflict(min(s, end) - start, 0.0, 0.0, (0.0, 0.0))
            self._pairs[key] = c
        return c.s_a

    def _approach_lane(self, from_lane: str, first_internal: str) -> str:
        """The lane of ``from_lane``'s edge whose connection runs through ``first_internal``."""
        src = self._src
        if any(via == first_internal for _, via in src.lane_links(from_lane)):
            return from_lane
        if from_lane.startswith(":"):
            return ""
        for lane in src.edge_lanes(src.lane_edge(from_lane)):
            if lane != from_lane and any(via == first_internal for _, via in src.lane_links(lane)):
                return lane
        return ""

    def gives_way(self, a: Link, b: Link) -> bool:
        """Whether SUMO's right of way makes a vehicle on ``a`` give way to one on ``b`` and not
        the other way round, neither link signalised: SUMO takes the two links for foes
        (:attr:`Link.crossing` of either names a lane of the other's chain), ``b``'s approach
        lane or one of its internal lanes is among ``a``'s foes, and none of ``a``'s among
        ``b``'s. Finer than ``major``: a major road's left turn (a minor link, it yields to the
        oncoming stream) still has right of way over the side roads. The foes are named lane by
        lane, so the links' own conflict is asked too: without it a link that yields to one link
        of a lane would seem to yield to every link of it (in cologne1's cluster a straight that
        yields to the major straight beside a U-turn, which SUMO does not order against it).
        Kept per pair (the network does not change)."""
        key = (a.key, b.key)
        got = self._gives_way.get(key)
        if got is None:
            got = self._gives_way[key] = not (a.signalised or b.signalised) \
                and not (a.crossing.isdisjoint(b.chain) and b.crossing.isdisjoint(a.chain)) \
                and _among(a.foes, b) and not _among(b.foes, a)
        return got

    @staticmethod
    def waits_for(a: Link, b: Link) -> bool:
        """Whether the internal junction on ``a`` holds a vehicle there for vehicles approaching
        on ``b`` (:attr:`Link.wait_foes` of ``a``: ``b.from_lane`` and one of ``b``'s internal
        lanes among them); False where ``a`` has no internal junction, and for a ``b`` whose
        path is built for a lane change still to make (its ``from_lane`` is not the lane SUMO
        enters the chain from: the cautious answer)."""
        return b.from_lane in a.wait_foes[0] and not a.wait_foes[1].isdisjoint(b.chain)

    def merging(self, link: Link) -> tuple[Link, ...]:
        """The links from the junction's other approach lanes into ``link``'s exit lane (read
        from the source once per link)."""
        got = self._merging.get(link.key)
        if got is None:
            src = self._src
            found = []
            for lane in src.approach_lanes(link.junction):
                if lane == link.from_lane:
                    continue
                for to_lane, via in src.lane_links(lane):
                    if to_lane != link.to_lane or not via or via == link.chain[0]:
                        continue  # (the last: the way's own connection, its path built from
                        # a sibling lane for a lane change still to make)
                    found.append(self.link(lane, via_chain(src, via, to_lane), to_lane))
            got = self._merging[link.key] = tuple(found)
        return got

    @property
    def known_conflicts(self) -> Mapping[tuple[int, int], Conflict | None]:
        """The conflicts found so far, by ``(a.key, b.key)`` (what :meth:`conflict` answers for
        a pair it has seen; a caller on a hot path looks here first)."""
        return self._pairs

    def conflict(self, a: Link, b: Link) -> Conflict | None:
        """The first point along ``a`` where it meets ``b`` (arc lengths from each chain's start)."""
        key = (a.key, b.key)
        try:
            return self._pairs[key]
        except KeyError:
            pass
        c = None
        if a.junction == b.junction and a is not b:
            pa, pb = self._path(a), self._path(b)
            raw = find_conflict(pa, pb)
            if raw is not None:
                c = Conflict(raw.s_a - pa.lengths[0], raw.s_b - pb.lengths[0], raw.angle_rad,
                             raw.point, _band(pa, pb, raw.s_a, a.length_m),
                             _band(pb, pa, raw.s_b, b.length_m))
        self._pairs[key] = c
        return c


class Occupant(NamedTuple):
    """A vehicle that will use (or is using) a link soon.

    Attributes
    ----------
    vehicle_id
        The vehicle.
    passage
        Its passage through the junction.
    to_start_m
        Its centre's distance to the chain's start along its path [m]; negative inside.
    """

    vehicle_id: str
    passage: Passage
    to_start_m: float


class JunctionIndex:
    """This step's occupants of every junction.

    Of the vehicles approaching a junction on one lane only the front one is kept: the others are
    behind it on its lane and reach the junction after it (SUMO's car-following keeps them there);
    every vehicle already inside the junction is kept.
    """

    def __init__(self) -> None:
        self._inside: dict[str, list[Occupant]] = defaultdict(list)
        self._front: dict[str, dict[str, Occupant]] = defaultdict(dict)
        self._lists: dict[str, tuple[Occupant, ...]] = {}  # asked for: kept until the next add

    def add(self, vehicle_id: str, passage: Passage, to_start_m: float) -> None:
        if self._lists:
            self._lists.clear()
        link = passage.link
        if to_start_m <= 0:
            self._inside[link.junction].append(Occupant(vehicle_id, passage, to_start_m))
            return
        lanes = self._front[link.junction]
        cur = lanes.get(link.from_lane)
        if cur is None or to_start_m < cur.to_start_m or (
                to_start_m == cur.to_start_m and vehicle_id < cur.vehicle_id):
            lanes[link.from_lane] = Occupant(vehicle_id, passage, to_start_m)

    def seen(self, junction: str, from_lane: str, vehicle_id: str) -> bool:
        """Whether the others find ``vehicle_id``, approaching ``junction`` on ``from_lane``,
        among its occupants (it is that lane's front approacher)."""
        front = self._front.get(junction)
        cur = front.get(from_lane) if front else None
        return cur is not None and cur.vehicle_id == vehicle_id

    def at(self, junction: str) -> tuple[Occupant, ...]:
        """Every occupant of the junction: those inside, then the front approacher of each lane."""
        got = self._lists.get(junction)
        if got is None:
            inside = self._inside.get(junction)
            front = self._front.get(junction)
            got = self._lists[junction] = (*(inside or ()), *(front.values() if front else ()))
        return got


def passages_ahead(passages: Sequence[Passage], s_m: float, reach_m: float,
                   behind_m: float) -> Iterator[Passage]:
    """The passages whose chain starts within ``reach_m`` ahead of ``s_m`` and that the vehicle has
    not left by more than ``behind_m`` (its rear may still be inside)."""
    for p in passages:
        if p.s_start_m - s_m > reach_m:
            break
        if p.s_end_m + behind_m >= s_m:
            yield p


def _band(path: Path, other: Path, s_point: float, chain_m: float) -> tuple[float, float]:
    """(before, after) ``s_point`` along ``path``, within its approach lane and its chain, over
    which ``path`` stays within ``BAND_M`` of ``other`` (0.25 m samples; after the chain a merged
    pair is on one lane, where car-following keeps them apart)."""
    start = max(path.lengths[0] - BAND_LOOKBACK_M, 0.0)
    end = path.lengths[0] + chain_m
    step = 0.25

    def close(s: float) -> bool:
        x, y, _ = path.pose_at(s)
        return _distance_to(other, (x, y)) < BAND_M

    s_in = s_point
    while s_in - step >= start and close(s_in - step):
        s_in -= step
    s_out = s_point
    while s_out + step <= end and close(s_out + step):
        s_out += step
    return s_point - s_in, s_out - s_point


def _distance_to(path: Path, point: tuple[float, float]) -> float:
    """Shortest distance from a point to a path's polyline."""
    best = math.inf
    px, py = point
    pts = path.points
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        dx, dy = x1 - x0, y1 - y0
        span = dx * dx + dy * dy
        f = 0.0 if span == 0 else max(0.0, min(1.0, ((px - x0) * dx + (py - y0) * dy) / span))
        best = min(best, math.hypot(px - (x0 + f * dx), py - (y0 + f * dy)))
    return best
