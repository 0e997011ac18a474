"""Network geometry from the ``.net.xml`` file itself (sumolib), with no simulation running.

Used to place vehicles before a run: where must a car depart so that its centre starts a given
distance before the point where its path crosses another's?
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from gt_plugin.geometry import Conflict, PathError, build_path, find_conflict
from gt_plugin.geometry import Path as LanePath

__all__ = ["NetLanes", "Placement", "place_pair"]


class NetLanes:
    """The :class:`gt_plugin.geometry.LaneSource` protocol over a network file (one parse)."""

    def __init__(self, net_file: str | Path) -> None:
        import sumolib

        self._net = sumolib.net.readNet(str(net_file), withInternal=True)

    def lane_shape(self, lane_id: str) -> Sequence[tuple[float, float]]:
        return [tuple(p[:2]) for p in self._net.getLane(lane_id).getShape()]

    def lane_length(self, lane_id: str) -> float:
        return self._net.getLane(lane_id).getLength()

    def lane_edge(self, lane_id: str) -> str:
        return self._net.getLane(lane_id).getEdge().getID()

    def lane_links(self, lane_id: str) -> Sequence[tuple[str, str]]:
        return [(c.getToLane().getID(), c.getViaLaneID() or "")
                for c in self._net.getLane(lane_id).getOutgoing()]

    def link_info(self, from_lane: str, to_lane: str) -> tuple[bool, bool]:
        """(major, signalised) of the link between two lanes, from the network file."""
        for c in self._net.getLane(from_lane).getOutgoing():
            if c.getToLane().getID() == to_lane:
                return c.getState() == "M", bool(c.getTLSID())
        return False, False

    def link_foes(self, from_lane: str, to_lane: str) -> Sequence[str]:
        """Not read from the file (the placement needs no right of way): none."""
        return ()

    def internal_foes(self, internal_lane: str) -> Sequence[str]:
        """Not read from the file (the placement needs no right of way): none."""
        return ()

    def approach_lanes(self, junction: str) -> Sequence[str]:
        """The lanes of the edges (not internal ones) that lead into a junction."""
        return [ln.getID() for e in self._net.getNode(junction).getIncoming()
                if not e.getID().startswith(":") for ln in e.getLanes()]

    def edge_lanes(self, edge_id: str) -> Sequence[str]:
        return [ln.getID() for ln in self._net.getEdge(edge_id).getLanes()]

    def first_lane(self, edge_id: str) -> str:
        return self._net.getEdge(edge_id).getLanes()[0].getID()


@dataclass(frozen=True)
class Placement:
    """Departure positions (front bumper, on each route's first lane), the conflict used, and the
    two paths from the routes' first lanes."""

    depart_pos_a_m: float
    depart_pos_b_m: float
    conflict: Conflict
    path_a: LanePath
    path_b: LanePath


def place_pair(lanes: NetLanes, route_a: Sequence[str], route_b: Sequence[str],
               distance_a_m: float, distance_b_m: float, length_a_m: float,
               length_b_m: float) -> Placement:
    """Where two vehicles must depart for their centres to start at given conflict distances.

    Distances and lengths are in SUMO metres. Routes start on their first edge's lane 0.

    Raises
    ------
    PathError
        If the routes do not cross, or a start lies off the first lane.
    """
    pa = build_path(lanes, lanes.first_lane(route_a[0]), route_a)
    pb = build_path(lanes, lanes.first_lane(route_b[0]), route_b)
    c = find_conflict(pa, pb)
    if c is None:
        raise PathError(f"routes {' '.join(route_a)!r} and {' '.join(route_b)!r} do not cross")
    out = []
    for path, s_conf, d, length in ((pa, c.s_a, distance_a_m, length_a_m),
                                    (pb, c.s_b, distance_b_m, length_b_m)):
        front = s_conf - d + length / 2
        first_len = lanes.lane_length(path.lanes[0])
        if not 0.0 <= front <= first_len:
            raise PathError(f"a centre {d} m before the conflict puts the front at {front:.2f} m, "
                            f"off the first lane {path.lanes[0]!r} (0 .. {first_len:.2f} m)")
        out.append(front)
    return Placement(out[0], out[1], c, pa, pb)
