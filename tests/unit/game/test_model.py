import math

import pytest

from gt_plugin.game import GameParams, VehicleState
from gt_plugin.game.model import (collision_cost, effort_cost, predict, separation_m,
                                  speed_cost)


def test_prediction_is_euler_with_speed_floor():
    p = GameParams(dt_s=0.1, horizon_steps=3)
    traj = predict(VehicleState(1.0, 0.0), 1.0, p)
    # v(t+1) = max(v + u dt, 0); d(t+1) = d - v(t+1) dt
    assert traj[0] == pytest.approx((1.0 - 0.01, 0.1))
    assert traj[1] == pytest.approx((0.99 - 0.02, 0.2))
    assert traj[2] == pytest.approx((0.97 - 0.03, 0.3))
    braking = predict(VehicleState(0.5, 0.15), -1.0, p)
    assert [v for _, v in braking] == pytest.approx([0.05, 0.0, 0.0])
    assert braking[2][0] == pytest.approx(0.5 - 0.005)


def test_prediction_continues_past_the_centre():
    traj = predict(VehicleState(0.05, 0.5), 0.0, GameParams(horizon_steps=4))
    assert traj[-1][0] == pytest.approx(0.05 - 4 * 0.05)


def test_separation_uses_the_crossing_angle():
    assert separation_m(3.0, 4.0, math.cos(math.pi / 2)) == pytest.approx(5.0)
    # paths at 60 degrees: the law of cosines
    assert separation_m(1.0, 1.0, math.cos(math.pi / 3)) == pytest.approx(1.0)
    # one vehicle past the centre is on the other side of it
    assert separation_m(-1.0, 1.0, math.cos(math.pi / 3)) == pytest.approx(math.sqrt(3.0))


def test_costs_match_equations_by_hand():
    p = GameParams(horizon_steps=2, v_desired_mps=0.4, beta=10.0, d_safe_m=0.3)
    traj = [(1.0, 0.2), (0.9, 0.4)]
    assert speed_cost(traj, p) == pytest.approx(0.25)
    assert effort_cost(0.5, p) == pytest.approx(2 * 0.25)
    far = [(5.0, 0.0), (5.0, 0.0)]
    assert collision_cost(far, far, p) == pytest.approx(2 * (math.tanh(10 * (0.3 - 50 ** 0.5)) + 1))
    at_centre = [(0.0, 0.0), (0.0, 0.0)]
    assert collision_cost(at_centre, at_centre, p) == pytest.approx(2 * (math.tanh(3.0) + 1))


def test_free_action_minimises_own_cost_only():
    from gt_plugin.game import free_action
    from gt_plugin.game.model import own_cost

    p = GameParams()
    for s in (VehicleState(1.0, 0.0), VehicleState(0.5, 0.4), VehicleState(2.0, 0.8)):
        costs = [own_cost(predict(s, u, p), u, p) for u in p.actions_mps2]
        assert free_action(s, p) == p.actions_mps2[costs.index(min(costs))]
