"""What a hand-made world reads for a scene (the calls ``LinkScene`` makes of SUMO): no signals,
no leaders, and no pose (the scene tests' cars move, so none should be asked for)."""

from __future__ import annotations


class MovingReads:
    def link_states(self, from_lane: str) -> dict[str, str]:
        return {}

    def leader(self, vehicle_id: str, range_m: float) -> None:
        return None

    def pose(self, vehicle_id: str) -> tuple[float, float, float]:
        raise AssertionError("no pose is asked of cars that move")
