"""The three kinematic formulas every rule uses, once each (any consistent units).

Pure. Rules differ in what they do at the edges (a vehicle already too close, one that can no
longer stop); those decisions stay with the rule, the formulas live here.
"""

from __future__ import annotations

import math

__all__ = ["stopping_distance_m", "stop_accel_mps2", "time_to_cover_s"]


def stopping_distance_m(speed_mps: float, decel_mps2: float, reaction_s: float = 0.0) -> float:
    """How far a vehicle travels until it stands [m]: ``v * reaction + v^2 / (2 b)`` (it keeps its
    speed for ``reaction_s``, then brakes at ``decel_mps2`` > 0)."""
    return speed_mps * reaction_s + speed_mps * speed_mps / (2 * decel_mps2)


def stop_accel_mps2(speed_mps: float, room_m: float) -> float:
    """The constant acceleration that stops a vehicle within ``room_m`` [m/s^2, <= 0]:
    ``-v^2 / (2 room)``; ``-inf`` when there is no room and it moves, 0 when it stands."""
    if room_m <= 0:
        return 0.0 if speed_mps <= 0 else -math.inf
    return -speed_mps * speed_mps / (2 * room_m)


def time_to_cover_s(dist_m: float, speed_mps: float, accel_mps2: float,
                    speed_cap_mps: float = math.inf) -> float:
    """Time to cover ``dist_m`` [s] from ``speed_mps`` at a constant ``accel_mps2`` (the speed kept
    within [0, ``speed_cap_mps``]); inf if it never gets there (it stops first, or stands)."""
    if dist_m <= 0:
        return 0.0
    v, a = min(speed_mps, speed_cap_mps), accel_mps2  # the world holds it to the cap at once
    if a > 0:
        t_cap = (speed_cap_mps - v) / a if speed_cap_mps < math.inf else math.inf
        d_cap = v * t_cap + a * t_cap * t_cap / 2 if t_cap < math.inf else math.inf
        if dist_m <= d_cap:
            return (-v + math.sqrt(v * v + 2 * a * dist_m)) / a
        return t_cap + (dist_m - d_cap) / max(speed_cap_mps, 1e-9)
    if a == 0:
        return dist_m / v if v > 0 else math.inf
    stop = v * v / (2 * -a)
    if stop < dist_m:
        return math.inf
    return (v - math.sqrt(max(v * v - 2 * -a * dist_m, 0.0))) / -a
