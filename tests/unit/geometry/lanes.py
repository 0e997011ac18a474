"""What a hand-made network answers of its lanes (the calls the geometry makes of sumolib)."""

from __future__ import annotations

import math


class HandMadeLanes:
    """Lanes given as ``shape`` (lane -> points) and ``links`` (lane -> [(to lane, via lane)]);
    every lane is its own edge."""

    shape: dict[str, list[tuple[float, float]]]
    links: dict[str, list[tuple[str, str]]]

    def lane_shape(self, lane: str) -> list[tuple[float, float]]:
        return self.shape[lane]

    def lane_length(self, lane: str) -> float:
        pts = self.shape[lane]
        return sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))

    def lane_edge(self, lane: str) -> str:
        return lane

    def lane_links(self, lane: str) -> list[tuple[str, str]]:
        return self.links.get(lane, [])

    def edge_lanes(self, edge: str) -> list[str]:
        return [edge]

    def approach_lanes(self, junction: str) -> list[str]:
        """The lanes (not internal ones) with a link through one of the junction's lanes."""
        prefix = f":{junction}_"
        return [lane for lane, links in self.links.items() if not lane.startswith(":")
                and any(via.startswith(prefix) for _, via in links)]

    def link_foes(self, from_lane: str, to_lane: str) -> list[str]:
        """No right of way read (a test that needs it says so)."""
        return []

    def internal_foes(self, internal_lane: str) -> list[str]:
        return []
