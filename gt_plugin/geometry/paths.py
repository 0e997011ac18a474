"""Vehicle paths through a network as polylines, and where two paths cross.

Pure: lane shapes and links come in through the small :class:`LaneSource` protocol, so the
geometry is tested without SUMO. Arc lengths are in lane-position units (SUMO's ``getLanePosition``)
so that a vehicle's place on its path is ``offset[lane] + lanePosition``.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol, Sequence

import numpy as np

from gt_plugin.geometry.kernels import across_span, span_distance

__all__ = ["LaneSource", "Path", "Conflict", "ConflictCache", "build_path", "lane_path",
           "via_chain", "find_conflict", "PathError", "centre_s"]

Point = tuple[float, float]


class PathError(Exception):
    """A route whose lanes cannot be followed (no connection between consecutive edges)."""


class LaneSource(Protocol):
    """What path building needs to know about lanes."""

    def lane_shape(self, lane_id: str) -> Sequence[Point]: ...
    def lane_length(self, lane_id: str) -> float: ...
    def lane_edge(self, lane_id: str) -> str: ...
    def lane_links(self, lane_id: str) -> Sequence[tuple[str, str]]:
        """(to_lane, via_internal_lane or '') for each link leaving the lane."""
        ...

    def edge_lanes(self, edge_id: str) -> Sequence[str]:
        """The lane ids of an edge."""
        ...


@dataclass(frozen=True)
class Path:
    """A vehicle's path: its lanes in order, their start offsets and (on first use) the polyline.

    Attributes
    ----------
    lanes
        Lane ids along the path, internal lanes included.
    offsets
        Start arc length of each lane [m, lane-position units], keyed by lane id.
    lengths
        Each lane's length [m].
    shapes
        Each lane's shape (its polyline vertices).
    points, s
        Polyline vertices and their arc lengths (scaled per lane to lane-position units);
        ``lane_of_segment[k]`` is the lane of segment k. Computed when first asked for (conflict
        finding, the hil stage's poses, whether a standing car is across the path).
    """

    lanes: tuple[str, ...]
    offsets: tuple[tuple[str, float], ...]
    lengths: tuple[float, ...]
    shapes: tuple[tuple[Point, ...], ...]

    def offset_of(self, lane_id: str) -> float | None:
        return self._offset_map.get(lane_id)

    @cached_property
    def _offset_map(self) -> dict[str, float]:
        return dict(self.offsets)

    @cached_property
    def _polyline(self) -> tuple[tuple[Point, ...], tuple[float, ...], tuple[str, ...]]:
        points: list[Point] = []
        s: list[float] = []
        seg_lane: list[str] = []
        for (ln, off), shape, length in zip(self.offsets, self.shapes, self.lengths):
            geo = sum(math.dist(a, b) for a, b in zip(shape, shape[1:]))
            k = length / geo if geo > 0 else 1.0
            acc = off
            if not points:
                points.append(shape[0])
                s.append(acc)
            for a, b in zip(shape, shape[1:]):
                acc += math.dist(a, b) * k
                points.append(b)
                s.append(acc)
                seg_lane.append(ln)
        return tuple(points), tuple(s), tuple(seg_lane)

    @property
    def points(self) -> tuple[Point, ...]:
        return self._polyline[0]

    @property
    def s(self) -> tuple[float, ...]:
        return self._polyline[1]

    @property
    def lane_of_segment(self) -> tuple[str, ...]:
        return self._polyline[2]

    def lane_at(self, s_m: float) -> tuple[str, float]:
        """(lane id, position along it) of the point at arc length ``s_m`` on this path."""
        lane, start = self.offsets[0]
        for ln, off in self.offsets:
            if off <= s_m:
                lane, start = ln, off
        return lane, s_m - start

    def pose_at(self, s_m: float) -> tuple[float, float, float]:
        """(x, y, heading [rad]) of the point at arc length ``s_m`` (extrapolated past the ends)."""
        k = bisect.bisect_right(self.s, s_m) - 1
        k = min(max(k, 0), len(self.s) - 2)
        (x0, y0), (x1, y1) = self.points[k], self.points[k + 1]
        span = self.s[k + 1] - self.s[k]
        f = (s_m - self.s[k]) / span if span > 0 else 0.0
        return x0 + f * (x1 - x0), y0 + f * (y1 - y0), math.atan2(y1 - y0, x1 - x0)

    @cached_property
    def _arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        pts = np.asarray(self.points, dtype=float)
        return (np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1]),
                np.asarray(self.s, dtype=float))

    def distance_in_span(self, point: Point, s_from_m: float, s_to_m: float
                         ) -> tuple[float, float]:
        """A point's distance to the path between two arc lengths (``s_from_m <= s_to_m``): to
        the polyline through the :meth:`pose_at` points at both (extrapolated past the ends) and
        the vertices between, on which every ``pose_at`` point of the span lies; and the
        stretch there, the largest ratio of a segment's length in the plane to its arc length
        over the segments the span uses (inf where a segment of no arc length has a length: the
        poses jump), so that two poses ``ds`` apart in the span are at most ``stretch * ds``
        apart (:func:`gt_plugin.geometry.kernels.span_distance`)."""
        xs, ys, ss = self._arrays
        return span_distance(xs, ys, ss, s_from_m, s_to_m, point[0], point[1])

    def footprint_near_span(self, pose_xyh: tuple[float, float, float], length_m: float,
                            width_m: float, s_from_m: float, s_to_m: float, limit_m: float,
                            step_m: float) -> int:
        """Whether a footprint at ``pose_xyh`` is nearer than ``limit_m`` to the polyline of
        :meth:`pose_at` samples every ``step_m`` or less from ``s_from_m`` to ``s_to_m``
        (``s_from_m <= s_to_m``), and how that was decided: 1 / 0 (near / not) from the
        centre's :meth:`distance_in_span`, 3 / 2 measured against the samples
        (:func:`gt_plugin.geometry.kernels.across_span`; ``& 1`` is the answer)."""
        xs, ys, ss = self._arrays
        return across_span(xs, ys, ss, s_from_m, s_to_m, pose_xyh[0], pose_xyh[1], pose_xyh[2],
                           length_m, width_m, limit_m, step_m)


@dataclass(frozen=True)
class Conflict:
    """Where two paths cross: arc lengths on each, and the angle between travel directions.

    ``band_a`` / ``band_b``: where the paths are close, as measured from the lanes' own shapes
    (:meth:`gt_plugin.geometry.junctions.LinkTable.conflict`): (before, after) the conflict point
    along each path [m] over which its centreline is within ``BAND_M`` of the other's; None where
    not measured (straight-line geometry then stands in)."""

    s_a: float
    s_b: float
    angle_rad: float
    point: Point
    band_a: tuple[float, float] | None = None
    band_b: tuple[float, float] | None = None


def build_path(src: LaneSource, start_lane: str, route_edges: Sequence[str]) -> Path:
    """Follow a route from ``start_lane`` through the links to each next edge.

    ``route_edges`` are the edges still ahead, starting with the edge of ``start_lane``.

    Raises
    ------
    PathError
        If no link leads from the current lane to the next edge.
    """
    lanes = [start_lane]
    lane = start_lane
    for nxt in route_edges[1:]:
        found = _link_to(src, lane, nxt)
        if found is None and not lane.startswith(":"):
            # on a multi-lane edge the vehicle may still have to change lanes: continue from a
            # sibling lane that connects (same length; SUMO will move it there)
            for sibling in src.edge_lanes(src.lane_edge(lane)):
                found = _link_to(src, sibling, nxt)
                if found is not None:
                    break
        if found is None:
            raise PathError(f"no connection from lane {lane!r} to edge {nxt!r}")
        to_lane, via = found
        lanes.extend(via_chain(src, via, to_lane))
        lanes.append(to_lane)
        lane = to_lane
    return lane_path(src, lanes)


def via_chain(src: LaneSource, via: str, to_lane: str) -> tuple[str, ...]:
    """The internal lanes from ``via`` (a link's first internal lane; '' for none) to
    ``to_lane``: internal lanes may chain (a left turn split in two at its internal junction)."""
    chain: list[str] = []
    while via:
        chain.append(via)
        via = next((v for t, v in src.lane_links(via) if t == to_lane), "")
    return tuple(chain)


def lane_path(src: LaneSource, lanes: Sequence[str]) -> Path:
    """The path along exactly these lanes (no link following)."""
    offsets: list[tuple[str, float]] = []
    lengths: list[float] = []
    shapes: list[tuple[Point, ...]] = []
    off = 0.0
    for ln in lanes:
        length = src.lane_length(ln)
        offsets.append((ln, off))
        lengths.append(length)
        shapes.append(tuple(src.lane_shape(ln)))
        off += length
    return Path(tuple(lanes), tuple(offsets), tuple(lengths), tuple(shapes))


def centre_s(path: Path, vehicle_id: str, lane_id: str, lane_pos_m: float, length_m: float) -> float:
    """Arc length of a vehicle's centre on its path, from its lane and front-bumper lane position.

    Raises
    ------
    PathError
        If the lane is not on the path (only between a lane change and the path's rebuild).
    """
    off = path.offset_of(lane_id)
    if off is None:
        raise PathError(f"vehicle {vehicle_id!r} is on lane {lane_id!r}, off its path")
    return off + lane_pos_m - length_m / 2


def _link_to(src: LaneSource, lane: str, edge: str) -> tuple[str, str] | None:
    for to_lane, via in src.lane_links(lane):
        if src.lane_edge(to_lane) == edge:
            return to_lane, via
    return None


class ConflictCache:
    """Conflicts between vehicles' current paths, by vehicle ids.

    An entry holds the two paths it was computed for and is recomputed when either vehicle's path
    object changes (a rebuilt path after a lane change, or a new vehicle with a recycled id).
    """

    def __init__(self) -> None:
        self._entries: dict[tuple[str, str], tuple[Path, Path, Conflict | None]] = {}

    def get(self, a_id: str, a_path: Path, b_id: str, b_path: Path) -> Conflict | None:
        e = self._entries.get((a_id, b_id))
        if e is None or e[0] is not a_path or e[1] is not b_path:
            e = (a_path, b_path, find_conflict(a_path, b_path))
            self._entries[(a_id, b_id)] = e
        return e[2]

    def forget(self, vid: str) -> None:
        """Drop every entry of a vehicle that has left."""
        for key in [k for k in self._entries if vid in k]:
            del self._entries[key]


def _segment_hit(p: Point, p2: Point, q: Point, q2: Point) -> tuple[float, float] | None:
    rx, ry = p2[0] - p[0], p2[1] - p[1]
    sx, sy = q2[0] - q[0], q2[1] - q[1]
    den = rx * sy - ry * sx
    if abs(den) < 1e-12:
        return None  # parallel or collinear: following or side by side, not a crossing
    qpx, qpy = q[0] - p[0], q[1] - p[1]
    t = (qpx * sy - qpy * sx) / den
    u = (qpx * ry - qpy * rx) / den
    eps = 1e-9
    if -eps <= t <= 1 + eps and -eps <= u <= 1 + eps:
        return t, u
    return None


def find_conflict(a: Path, b: Path) -> Conflict | None:
    """The first point along ``a`` where it crosses or merges into ``b`` inside a junction.

    Only internal-lane segments are compared (conflicts are at junctions). Paths that share a lane
    are following or diverging there, and their shared start point is not a conflict.
    """
    shared = set(a.lanes) & set(b.lanes)
    best: Conflict | None = None
    for i, la in enumerate(a.lane_of_segment):
        if not la.startswith(":") or la in shared:
            continue
        for j, lb in enumerate(b.lane_of_segment):
            if not lb.startswith(":") or lb in shared:
                continue
            hit = _segment_hit(a.points[i], a.points[i + 1], b.points[j], b.points[j + 1])
            if hit is None:
                continue
            t, u = hit
            pa = _lerp(a.points[i], a.points[i + 1], t)
            if _diverge(a, b, la, lb, pa):
                continue
            sa = a.s[i] + t * (a.s[i + 1] - a.s[i])
            if best is not None and sa >= best.s_a:
                continue
            sb = b.s[j] + u * (b.s[j + 1] - b.s[j])
            da = _unit(a.points[i], a.points[i + 1])
            db = _unit(b.points[j], b.points[j + 1])
            cos = max(-1.0, min(1.0, da[0] * db[0] + da[1] * db[1]))
            best = Conflict(sa, sb, math.acos(cos), pa)
    return best


def _diverge(a: Path, b: Path, la: str, lb: str, point: Point) -> bool:
    """Two internal lanes that leave the same lane touch at their common start: not a conflict."""
    ia, ib = a.lanes.index(la), b.lanes.index(lb)
    if ia == 0 or ib == 0 or a.lanes[ia - 1] != b.lanes[ib - 1]:
        return False
    return math.dist(a.shapes[ia][0], point) < 1e-6  # the internal lane's own first point


def _lerp(p: Point, q: Point, t: float) -> Point:
    return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))


def _unit(p: Point, q: Point) -> Point:
    d = math.dist(p, q)
    return ((q[0] - p[0]) / d, (q[1] - p[1]) / d) if d > 0 else (1.0, 0.0)
