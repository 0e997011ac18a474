"""Prediction (eqs. 1-2) and costs (eqs. 3-6) in plain Python: the literal model.

These functions are the definition the compiled kernels are tested against. They follow the
paper with one reading made explicit: the sums of eqs. (4)-(6) run over the T predicted states
that the candidate action produces, tau = t+1 .. t+T. The printed range tau = t .. t+T-1 differs
from it by the current state (the same for every candidate action, so no decision changes) and by
the last predicted step (which the printed range would leave unused).

Geometry: vehicle i is at ``d_i * e_i`` where ``e_i`` is the unit vector from the conflict point
back along its approach, and ``e_1 . e_2 = cos(crossing_angle)``. ``d`` is not clamped after the
centre: a vehicle that has passed the conflict point keeps moving along its straight path, so the
distance between the two predicted positions stays the true Euclidean distance.
"""

from __future__ import annotations

import math

from gt_plugin.game.params import GameParams, VehicleState

__all__ = [
    "predict",
    "separation_m",
    "speed_cost",
    "effort_cost",
    "collision_cost",
    "own_cost",
    "player_cost",
    "potential",
]


def predict(state: VehicleState, accel_mps2: float, params: GameParams) -> list[tuple[float, float]]:
    """Predict T states under a constant candidate acceleration (eqs. 1-2, Euler as in SUMO).

    Returns
    -------
    list of (distance_m, speed_mps)
        The states at tau = t+1 .. t+T.
    """
    d, v = state.distance_m, state.speed_mps
    out = []
    for _ in range(params.horizon_steps):
        v = max(v + accel_mps2 * params.dt_s, 0.0)
        d = d - v * params.dt_s
        out.append((d, v))
    return out


def separation_m(d1_m: float, d2_m: float, cos_angle: float) -> float:
    """Euclidean distance between two vehicles at distances d1, d2 on paths crossing at an angle."""
    sq = d1_m * d1_m + d2_m * d2_m - 2.0 * cos_angle * (d1_m * d2_m)  # symmetric in (d1, d2)
    return math.sqrt(max(sq, 0.0))


def speed_cost(traj: list[tuple[float, float]], params: GameParams) -> float:
    """Eq. (4): sum of squared relative speed errors over the predicted states."""
    vd = params.v_desired_mps
    total = 0.0
    for _, v in traj:  # an explicit loop: sum() compensates rounding on Python >= 3.12
        r = (v - vd) / vd
        total += r * r  # not r ** 2: libm's pow can differ from the exact product by an ulp
    return total


def effort_cost(accel_mps2: float, params: GameParams) -> float:
    """Eq. (5): the candidate acceleration, held over the horizon, squared and summed."""
    total = 0.0
    for _ in range(params.horizon_steps):
        total += accel_mps2 * accel_mps2
    return total


def collision_cost(traj_1: list[tuple[float, float]], traj_2: list[tuple[float, float]],
                   params: GameParams) -> float:
    """Eq. (6): sum over the horizon of tanh(beta * (d_safe - |dx|)) + 1."""
    c = math.cos(params.crossing_angle_rad)
    total = 0.0
    for (d1, _), (d2, _) in zip(traj_1, traj_2):
        total += math.tanh(params.beta * (params.d_safe_m - separation_m(d1, d2, c))) + 1.0
    return total


def own_cost(traj: list[tuple[float, float]], accel_mps2: float, params: GameParams) -> float:
    """The part of a player's cost that depends on its own action only (weighted speed + effort)."""
    return (params.theta_speed * speed_cost(traj, params)
            + params.theta_effort * effort_cost(accel_mps2, params))


def player_cost(me: VehicleState, u_me: float, other: VehicleState, u_other: float,
                params: GameParams) -> float:
    """Eq. (3): J_i = th1*Jspeed_i + th2*Jeffort_i + th3*Jcollision_i for the player ``me``."""
    t_me = predict(me, u_me, params)
    t_other = predict(other, u_other, params)
    return own_cost(t_me, u_me, params) + params.theta_collision * collision_cost(t_me, t_other, params)


def potential(s1: VehicleState, u1: float, s2: VehicleState, u2: float, params: GameParams) -> float:
    """The exact potential of the weighted game (collision term counted once for the pair).

    ``sum_i (th1*Jspeed_i + th2*Jeffort_i) + th3*Jcollision``. The printed eq. (7) omits the
    weights, which makes it the potential of a different game whenever theta_1 != theta_2 (see
    ``docs/model.md``).
    """
    t1 = predict(s1, u1, params)
    t2 = predict(s2, u2, params)
    return (own_cost(t1, u1, params) + own_cost(t2, u2, params)
            + params.theta_collision * collision_cost(t1, t2, params))
