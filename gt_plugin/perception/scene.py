"""Where an ego meets the others: the stage's geometry, behind one small interface.

Pure. Each stage knows its paths in its own way, so each has a scene that answers one question,
:meth:`Scene.look`: every vehicle whose path meets the ego's ahead (the nearest meeting with each,
as a :class:`Meeting`), the conflicts among those vehicles, and what lies ahead of the ego.

- :class:`LinkScene`: paths through a network's lanes and the links they take through junctions,
  the vehicles indexed at the junctions they will use (:mod:`gt_plugin.geometry.junctions`); the
  SUMO loop's scene;
- :class:`PathScene`: every other vehicle's whole path, conflicts found between whole paths (a
  QCar knows every car of the link and its route); the hil stage's;
- :class:`PairScene`: two vehicles on straight lines through one conflict point; the ideal and
  qlabs stages'.

What the ego may use of a meeting (right of way, signals, who is inside, lane shapes) is decided
by the stage's :class:`~gt_plugin.perception.knowledge.Knows` when the view is built, not here.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, NamedTuple, Protocol

from gt_plugin.control import MutualEncounter
from gt_plugin.geometry import ConflictCache, Path
from gt_plugin.geometry.junctions import (JunctionIndex, Link, LinkTable, Occupant, Passage,
                                          junction_of)
from gt_plugin.perception.knowledge import EgoKnowledge, Knows, Sighting

__all__ = ["Meeting", "Look", "Scene", "WorldReads", "LinkScene", "PathScene",
           "PairScene", "BLOCKING_SPEED_MPS", "NOTHING_AHEAD"]

BLOCKING_SPEED_MPS = 1.0  # a vehicle beyond a junction slower than this may block its exit
# [m/s^2] a vehicle ahead on the ego's link that can stop at its internal junction braking at
# most this (SUMO's default decel for cars) may be held there
HOLD_DECEL_MPS2 = 4.5
HOLD_SLACK_M = 0.5  # [m] a front this close past its internal junction stands there (rounding)
TIE_M = 1e-6  # [m] two fronts this close are side by side (the two computations round apart)
# a driver follows the ego through at most this many leaders (a short queue behind it at a
# merge: cologne3 30%, seed 5, two drivers of SUMO's stood behind a game car inside the cluster,
# the first nearer the merge point by the lanes than the car), each within this range [m]
FOLLOW_HOPS = 4
FOLLOW_RANGE_M = 30.0
_UNSEEN = object()  # a pair of links not in the conflict cache yet


class Meeting(NamedTuple):
    """The nearest place where the ego's path meets another's (world units).

    Attributes
    ----------
    other_id
        The other vehicle.
    ego_distance_m, other_distance_m
        Each one's centre to the conflict point along its own path [m] (NaN: the other's state
        is not known).
    angle_rad
        The angle between the two travel directions there [rad].
    ego_band_m, other_band_m
        Where the lanes' centrelines are close around the point (None: not measured).
    ego_major, other_major
        Each link's right of way (signal-aware), None where the scene has no network.
    ego_signal, other_signal
        Each link's signal state ('' where no light controls it).
    ego_inside, other_inside
        Each one has entered the junction where they meet (its centre past the start, or its
        front on one of that junction's internal lanes).
    other_across_path, ego_across_path
        For one standing still: whether its footprint is across the other's path on the way
        through this conflict (None: not measured).
    ego_entry_m
        The ego's centre to the start of the junction where they meet (None: no network).
    other_wait_m
        The other's centre to the internal junction on its link where SUMO holds a vehicle of a
        minor link until its foes are by (:attr:`Link.wait_m`) [m]; NaN where its link has none.
    ego_seen
        Whether the other finds the ego in its own look (False: the ego approaches behind
        another vehicle on its lane, and only each lane's front approacher is indexed).
    merges
        The two ways end on one lane (a merge): past the point one follows the other.
    ego_wait_m
        The ego's centre to the internal junction on its own link (as ``other_wait_m``) [m]; NaN
        where its link has none.
    ego_waits_for_other
        The internal junction on the ego's link holds it for vehicles approaching on the other's
        link (:attr:`Link.wait_foes` of the ego's: the other's approach lane and one of its
        internal lanes among them).
    other_gives_way
        SUMO's right of way makes the other's link give way to the ego's, and not the other way
        round (:meth:`LinkTable.gives_way`; neither link signalised).
    other_waits_for_ego
        The internal junction on the other's link holds it for vehicles approaching on the
        ego's link (``ego_waits_for_other`` the other way round).
    other_follows_ego
        The two ways merge, the ego is inside the junction, the other is a driver of the world,
        and the world names the ego as the vehicle it follows (its leader, or its leader's
        leader and so on, at most ``FOLLOW_HOPS`` of them, each within ``FOLLOW_RANGE_M``): its
        car-following keeps it behind the ego, whatever the two distances to the merge point
        say (SUMO measures who is ahead on merging internal lanes its own way).
    """

    other_id: str
    ego_distance_m: float
    other_distance_m: float
    angle_rad: float
    ego_band_m: tuple[float, float] | None = None
    other_band_m: tuple[float, float] | None = None
    ego_major: bool | None = None
    other_major: bool | None = None
    ego_signal: str = ""
    other_signal: str = ""
    ego_inside: bool = False
    other_inside: bool = False
    other_across_path: bool | None = None
    ego_across_path: bool | None = None
    ego_entry_m: float | None = None
    other_wait_m: float = math.nan
    ego_seen: bool = True
    merges: bool = False
    ego_wait_m: float = math.nan
    ego_waits_for_other: bool = False
    other_gives_way: bool = False
    other_waits_for_ego: bool = False
    other_follows_ego: bool = False


class Look(NamedTuple):
    """What an ego finds around it (world units).

    Attributes
    ----------
    meetings
        The nearest meeting with each vehicle whose path meets its own.
    mutual
        Conflicts between two of those vehicles.
    junction_ahead_m, exit_room_m
        Its centre to the start of the next junction it has not entered, and the free length
        beyond that junction's exit before a slow vehicle ahead, or before where a vehicle ahead
        on its own link would stand held at the link's internal junction, if the ego would queue
        behind it beside a merging way (inf: none; negative: the vehicle ahead is inside).
    diverging_gap_m, diverging_speed_mps
        Its front to the rear of a vehicle that left its approach lane on another link and is
        still in its way (inf: none), and that vehicle's speed (NaN: none).
    swap_room_m
        Its front to the rear of a vehicle beside or ahead of it on the approach lane its path
        takes (a lane change it still has to make) that must change onto its own lane: the two
        block each other's change (inf: none, or the ego is the one ahead).
    """

    meetings: tuple[Meeting, ...]
    mutual: tuple[MutualEncounter, ...] = ()
    junction_ahead_m: float = math.inf
    exit_room_m: float = math.inf
    diverging_gap_m: float = math.inf
    diverging_speed_mps: float = math.nan
    swap_room_m: float = math.inf


NOTHING_AHEAD = Look(())


class Scene(Protocol):
    """A stage's geometry for one step."""

    knows: Knows

    def sighting(self, vehicle_id: str) -> Sighting:
        """What the ego knows of another vehicle."""
        ...

    def look(self, ego: EgoKnowledge) -> Look:
        """The meetings of the ego's path with the others' ahead, and what lies ahead."""
        ...


class WorldReads(Protocol):
    """What a network scene reads from the running world, on demand (each at most once a step
    and lane or vehicle)."""

    def link_states(self, from_lane: str) -> dict[str, str]:
        """The signal state of each link leaving a lane (to lane -> SUMO's state letter)."""
        ...

    def leader(self, vehicle_id: str, range_m: float) -> tuple[str, float] | None:
        """The vehicle ahead within ``range_m`` along the route and the gap to its rear."""
        ...

    def pose(self, vehicle_id: str) -> tuple[float, float, float]:
        """The centre (x, y) [m] and heading [rad] of the vehicle's footprint."""
        ...


ACROSS_MARGIN_M = 0.25  # [m] a standing footprint this close to a path's swept width is in it
SAMPLE_STEP_M = 0.5  # [m] the path's centreline is sampled at most this far apart
STANDING_MPS = 0.1  # world units: below this a vehicle stands (the policies' REST_SPEED_MPS)


def across_path(pose: tuple[float, float, float], length_m: float, width_m: float, path: Path,
                s_from_m: float, s_to_m: float, swept_half_width_m: float) -> bool:
    """Whether a footprint standing at ``pose`` is across ``path`` between two arc lengths
    (``s_from_m <= s_to_m``): its distance to the path's centreline is below the half width the
    path's vehicle sweeps.

    The centreline is sampled every half metre or less (``SAMPLE_STEP_M``). Where the centre's
    distance to the path's own polyline decides the question whatever the samples (the common
    case: a footprint far away), it is decided from that distance alone, with the same answer:
    the samples' chords are within half a chord (the path's stretch times the sample step) of
    the path, and the footprint within half its diagonal of its centre. The rest are measured
    against the samples. All of it compiled (:meth:`Path.footprint_near_span`)."""
    return bool(path.footprint_near_span(pose, length_m, width_m, s_from_m, s_to_m,
                                         swept_half_width_m + ACROSS_MARGIN_M, SAMPLE_STEP_M)
                & 1)


class LinkScene:
    """Vehicles on paths through a network's lanes, indexed at the junctions they will use.

    Parameters
    ----------
    knows
        What the stage's vehicles know.
    links
        The links of the network's junctions and their conflicts.
    index
        This step's occupants of each junction.
    passages
        Each vehicle's passages through junctions, in path order.
    sight
        Every vehicle as the egos know it (None: not in the world); asked once a step a vehicle,
        only for the vehicles a view needs.
    reads
        The world's signal states, leaders and poses.
    paths
        Each vehicle's path (for whether one standing is across another's, with ``knows.poses``).
    """

    def __init__(self, knows: Knows, links: LinkTable, index: JunctionIndex,
                 passages: Mapping[str, tuple[Passage, ...]],
                 sight: Callable[[str], Sighting | None], reads: WorldReads,
                 paths: Mapping[str, Path | None] | None = None) -> None:
        self.knows = knows
        self._paths = paths if knows.poses else None
        self._links = links
        self._index = index
        self._passages = passages
        self._sight = sight
        self._seen: dict[str, Sighting | None] = {}
        self._reads = reads
        self._states: dict[str, dict[str, str]] = {}

    def _get(self, vehicle_id: str) -> Sighting | None:
        try:
            return self._seen[vehicle_id]
        except KeyError:
            s = self._seen[vehicle_id] = self._sight(vehicle_id)
            return s

    def sighting(self, vehicle_id: str) -> Sighting:
        s = self._get(vehicle_id)
        if s is None:
            raise KeyError(f"vehicle {vehicle_id!r} is not in this step's world")
        return s

    def _state(self, pas: Passage) -> str:
        """The link's signal state ('' if no light controls it), read once a step a lane."""
        link = pas.link
        if not link.signalised:
            return ""
        states = self._states.get(link.from_lane)
        if states is None:
            states = self._states[link.from_lane] = self._reads.link_states(link.from_lane)
        return states.get(link.to_lane, "")

    def look(self, ego: EgoKnowledge) -> Look:
        gid = ego.vehicle_id
        s_me, length = ego.s_m, ego.length_m
        half = length / 2
        reach = ego.reach_m
        links, get, at = self._links, self._get, self._index.at
        conflict, known, gives_way = links.conflict, links.known_conflicts, links.gives_way
        waits_for = links.waits_for
        found: dict[str, tuple[Meeting, Passage, float]] = {}
        ahead, room, gap, gap_speed = math.inf, math.inf, math.inf, math.nan
        swap = math.inf
        # inside a junction: its centre past the start, or its front on one of that junction's
        # internal lanes (not another's: two junctions in a row)
        my_junction = junction_of(ego.lane_id) if ego.lane_id.startswith(":") else None
        for mine in self._passages[gid]:  # the passages ahead within reach, not yet left
            if mine.s_start_m - s_me > reach:
                break
            mlink = mine.link
            if mine.s_start_m + mlink.length_m + length < s_me:
                continue
            if ahead == math.inf and mine.s_start_m > s_me:
                # the next junction it has not entered: is there room beyond its exit? Only a
                # slow vehicle that is already past the junction's start can block it (one still
                # ahead on the approach is car-following's business, one driving on clears it)
                ahead = mine.s_start_m - s_me
                to_start = mine.s_start_m - (s_me + half)  # its front to the start
                to_exit = mine.s_end_m - (s_me + half)  # ... and to the exit
                lead = self._reads.leader(gid, to_exit + 2 * length + 10.0)
                ahead_of_it = get(lead[0]) if lead is not None else None
                if lead is not None and lead[1] > to_start and ahead_of_it is not None:
                    if ahead_of_it.speed_mps < BLOCKING_SPEED_MPS:
                        room = lead[1] - to_exit
                    elif ahead_of_it.lane_id == mlink.chain[0]:
                        # ahead on the ego's own link, before the internal junction where the
                        # world may hold it: while it can still stop there, and the ego queued
                        # behind it would stand beside a way merging into its exit lane (whose
                        # drivers SUMO does not stop for a car on another internal lane), the
                        # room is what it would leave standing there (cologne1_unsig 30%, seed
                        # 0: a leader so held went from 6.5 m/s to rest in 1.3 s, the ego saw it
                        # slow too late to stop at the line, queued behind it beside a merging
                        # left turn and was hit)
                        held = _ahead_to_wait_m(at(mlink.junction), lead[0], mlink,
                                                ahead_of_it.length_m)
                        v = ahead_of_it.speed_mps
                        if held > -HOLD_SLACK_M and v * v <= 2 * HOLD_DECEL_MPS2 * (
                                held + HOLD_SLACK_M):
                            front = lead[1] + held - to_start  # the ego's front, queued there
                            if self._beside_a_merge(mlink, front - length, front):
                                room = lead[1] + held - to_exit
                target = mlink.approach_lane
                if target and target != ego.lane_id:  # a lane change still to make
                    swap = self._swap_room_m(gid, ego.lane_id, mlink, to_start)
            my_state = None
            me_seen = None
            for occ in at(mlink.junction):
                oid = occ.vehicle_id
                if oid == gid:
                    continue
                opas = occ.passage
                olink = opas.link
                if olink.from_lane == mlink.from_lane:
                    other = self.sighting(oid) if olink is not mlink else None
                    # it left the ego's approach lane on another link: in the way until they
                    # part. Only one on that lane, or with its front past the chain's start, is
                    # ahead on it: one still upstream on another lane meets the ego first where
                    # their ways merge (an encounter there; cologne3_unsig 30%, seed 3: a car
                    # stood 1.2 m behind one that waited behind it, 41 stalled), one on the
                    # ego's own lane ahead of it is its leader (car-following)
                    if other is not None and (other.lane_id == mlink.from_lane
                                              or occ.to_start_m < other.length_m / 2):
                        rear_past = -occ.to_start_m - other.length_m / 2
                        my_front = mine.s_start_m - (s_me + half)
                        ahead_of_me = -occ.to_start_m > s_me - mine.s_start_m  # centre first
                        if ahead_of_me and rear_past < links.apart_after(mlink, olink) \
                                and my_front + rear_past < gap:
                            gap, gap_speed = my_front + rear_past, other.speed_mps
                    continue
                c = known.get((mlink.key, olink.key), _UNSEEN)
                if c is _UNSEEN:
                    c = conflict(mlink, olink)
                if c is None:
                    continue
                d_me = mine.s_start_m + c.s_a - s_me
                prev = found.get(oid)
                if prev is not None and prev[0].ego_distance_m <= d_me:
                    continue  # the nearest meeting with a vehicle is the one that matters
                if my_state is None:
                    my_state = self._state(mine)
                    me_seen = mine.s_start_m <= s_me or self._index.seen(
                        mlink.junction, mlink.from_lane, gid)
                o_state = self._state(opas)
                other = self.sighting(oid)
                d_other = occ.to_start_m + c.s_b
                other_across = ego_across = None
                if self._paths is not None:
                    other_across, ego_across = self._across(ego, other, d_me, d_other)
                merges = mlink.to_lane == olink.to_lane
                me_inside = mine.s_start_m <= s_me or my_junction == mlink.junction
                m = Meeting(oid, d_me, d_other, c.angle_rad, c.band_a, c.band_b,
                            my_state == "G" if mlink.signalised else mlink.major,
                            o_state == "G" if olink.signalised else olink.major,
                            my_state, o_state, me_inside,
                            occ.to_start_m <= 0 or _on_internal_lane_of(other.lane_id,
                                                                        olink.junction),
                            other_across, ego_across, mine.s_start_m - s_me,
                            occ.to_start_m + olink.wait_m, bool(me_seen),
                            merges, mine.s_start_m - s_me + mlink.wait_m,
                            waits_for(mlink, olink), gives_way(olink, mlink),
                            waits_for(olink, mlink),
                            merges and me_inside and not other.is_game and other.keeps_rules
                            and self._follows(oid, gid))
                found[oid] = (m, opas, occ.to_start_m)
        if not found:
            if ahead == math.inf and gap == math.inf:
                return NOTHING_AHEAD
            return Look((), (), ahead, room, gap, gap_speed, swap)
        mutual = []
        if len(found) > 1:
            items = list(found.values())
            for a in range(len(items)):
                ma, pa, ta = items[a]
                for b in range(a + 1, len(items)):
                    mb, pb, tb = items[b]
                    c = known.get((pa.link.key, pb.link.key), _UNSEEN)
                    if c is _UNSEEN:
                        c = conflict(pa.link, pb.link)
                    if c is not None:
                        mutual.append(MutualEncounter(ma.other_id, mb.other_id, ta + c.s_a,
                                                      tb + c.s_b, c.angle_rad))
        return Look(tuple(m for m, _, _ in found.values()), tuple(mutual), ahead, room, gap,
                    gap_speed, swap)

    def _follows(self, vehicle_id: str, ego_id: str) -> bool:
        """Whether the world names the ego as the vehicle ``vehicle_id`` follows: its leader,
        or its leader's leader and so on (at most ``FOLLOW_HOPS``, each within
        ``FOLLOW_RANGE_M``)."""
        for _ in range(FOLLOW_HOPS):
            lead = self._reads.leader(vehicle_id, FOLLOW_RANGE_M)
            if lead is None:
                return False
            if lead[0] == ego_id:
                return True
            vehicle_id = lead[0]
        return False

    def _swap_room_m(self, ego_id: str, lane: str, link: Link, front_to_start_m: float
                     ) -> float:
        """The ego on ``lane`` must still change to ``link``'s approach lane, the lane beside
        it: its front to the rear of the nearest game car on that lane, not ahead of it, that
        must change to ``lane`` (they block each other's change: random 100%, seed 1, two such
        cars drove side by side to their lanes' end and stood there to the end, 15 stalled
        behind them); inf where none, or where the ego is the one ahead. Fronts within
        ``TIE_M`` of each other are a tie: the larger id is the one behind. An ego hidden from
        the others (another car nearer the junction on its link's lane takes its place in the
        index) cannot be seen as the one ahead, so it is the one behind."""
        target = link.approach_lane
        if not _beside(lane, target):
            return math.inf
        best = math.inf
        index = self._index
        hidden = None
        for occ in index.at(link.junction):
            olink = occ.passage.link
            if occ.to_start_m <= 0 or olink.approach_lane != lane or olink.from_lane != target:
                continue
            other = self.sighting(occ.vehicle_id)
            if other.lane_id != target or not other.is_game:
                continue  # one of SUMO's drivers: its own lane-change model makes the room
            o_front = occ.to_start_m - other.length_m / 2  # its front to the stop line
            ahead = o_front < front_to_start_m - TIE_M or (
                abs(o_front - front_to_start_m) <= TIE_M and occ.vehicle_id < ego_id)
            if not ahead:
                if hidden is None:
                    hidden = not index.seen(link.junction, link.from_lane, ego_id)
                if not hidden:
                    continue  # the ego is ahead: the other lets it in
            best = min(best, front_to_start_m - (o_front + other.length_m))
        return best

    def _beside_a_merge(self, link: Link, rear_m: float, front_m: float) -> bool:
        """Whether a car from ``rear_m`` to ``front_m`` along ``link``'s chain stands within
        the band of a link from another approach lane into the same exit lane."""
        links = self._links
        for other in links.merging(link):
            c = links.conflict(link, other)
            if c is not None and c.s_a - c.band_a[0] < front_m and rear_m < c.s_a + c.band_a[1]:
                return True
        return False

    def _across(self, ego: EgoKnowledge, other: Sighting, d_me: float,
                d_other: float) -> tuple[bool | None, bool | None]:
        """For each of the two standing still: whether it is across the other's way through the
        conflict (from its own place to a vehicle length beyond the point)."""
        assert self._paths is not None
        other_across = ego_across = None
        if other.speed_mps < STANDING_MPS:
            path = self._paths.get(ego.vehicle_id)
            by_s = ego.s_m
            if path is not None and by_s == by_s:  # a path, and placed on it (not NaN)
                other_across = across_path(self._reads.pose(other.vehicle_id), other.length_m,
                                           other.width_m, path, by_s,
                                           by_s + max(d_me, 0.0) + ego.length_m, ego.width_m / 2)
        if ego.speed_mps < STANDING_MPS:
            path = self._paths.get(other.vehicle_id)
            by_s = other.s_m
            if path is not None and by_s == by_s:
                ego_across = across_path(self._reads.pose(ego.vehicle_id), ego.length_m,
                                         ego.width_m, path, by_s,
                                         by_s + max(d_other, 0.0) + other.length_m,
                                         other.width_m / 2)
        return other_across, ego_across


def _on_internal_lane_of(lane_id: str, junction: str) -> bool:
    return lane_id.startswith(":") and junction_of(lane_id) == junction


class PathScene:
    """Every vehicle's whole path, and where two paths first cross (found once per pair of
    paths); every other vehicle is seen, with or without a known state.

    Parameters
    ----------
    knows
        What the stage's vehicles know.
    paths
        Every vehicle's path, the ego's included.
    sightings
        Every other vehicle as the ego knows it (``s_m`` along its path).
    conflicts
        The cache of conflicts between paths (kept across steps).
    """

    def __init__(self, knows: Knows, paths: Mapping[str, Path],
                 sightings: Mapping[str, Sighting], conflicts: ConflictCache) -> None:
        self.knows = knows
        self._paths = paths
        self._sightings = sightings
        self._conflicts = conflicts

    def sighting(self, vehicle_id: str) -> Sighting:
        return self._sightings[vehicle_id]

    def look(self, ego: EgoKnowledge) -> Look:
        gid = ego.vehicle_id
        mine = self._paths[gid]
        meetings = []
        for oid, seen in self._sightings.items():
            c = self._conflicts.get(gid, mine, oid, self._paths[oid])
            if c is None:
                continue
            d_other = c.s_b - seen.s_m if seen.known else math.nan
            meetings.append(Meeting(oid, c.s_a - ego.s_m, d_other, c.angle_rad))
        mutual = []
        known = [m for m in meetings if self._sightings[m.other_id].known]
        for a in range(len(known)):
            for b in range(a + 1, len(known)):
                ia, ib = known[a].other_id, known[b].other_id
                c = self._conflicts.get(ia, self._paths[ia], ib, self._paths[ib])
                if c is not None:
                    mutual.append(MutualEncounter(ia, ib, c.s_a - self._sightings[ia].s_m,
                                                  c.s_b - self._sightings[ib].s_m, c.angle_rad))
        return Look(tuple(meetings), tuple(mutual))


class PairScene:
    """Vehicles on straight lines through one conflict point, each with its heading; each one's
    distance to the point along its line [world m] (the ideal and qlabs stages: a pair, or more).

    Parameters
    ----------
    knows
        What the stage's vehicles know.
    headings
        Each vehicle's travel direction [rad]; two meet at the angle between their directions.
    distances
        Each vehicle's distance to the point (the others' as the ego knows them).
    sightings
        The other vehicles as the ego knows them.
    """

    def __init__(self, knows: Knows, headings: Mapping[str, float],
                 distances: Mapping[str, float], sightings: Mapping[str, Sighting]) -> None:
        self.knows = knows
        self._headings = headings
        self._distances = distances
        self._sightings = sightings

    def sighting(self, vehicle_id: str) -> Sighting:
        return self._sightings[vehicle_id]

    def _angle(self, a: str, b: str) -> float:
        diff = abs(self._headings[a] - self._headings[b]) % (2 * math.pi)
        return 2 * math.pi - diff if diff > math.pi else diff

    def look(self, ego: EgoKnowledge) -> Look:
        d = self._distances
        me = ego.vehicle_id
        others = [oid for oid in self._sightings if oid != me]
        mutual = tuple(MutualEncounter(a, b, d[a], d[b], self._angle(a, b))
                       for n, a in enumerate(others) for b in others[n + 1:]
                       if self._sightings[a].known and self._sightings[b].known)
        return Look(tuple(Meeting(oid, d[me], d[oid], self._angle(me, oid)) for oid in others),
                    mutual)


def _ahead_to_wait_m(occupants: tuple[Occupant, ...], vehicle_id: str, link: Link,
                     length_m: float) -> float:
    """The front of ``vehicle_id``, inside on ``link``, to the link's internal junction [m]
    (NaN: not among the junction's occupants on that link, or no internal junction)."""
    for occ in occupants:
        if occ.vehicle_id == vehicle_id and occ.passage.link is link:
            return link.wait_m - (length_m / 2 - occ.to_start_m)
    return math.nan


def _beside(lane: str, other: str) -> bool:
    """Whether two lanes of one edge lie side by side (their indices differ by one)."""
    a, _, i = lane.rpartition("_")
    b, _, j = other.rpartition("_")
    return a == b and i.isdigit() and j.isdigit() and abs(int(i) - int(j)) == 1
