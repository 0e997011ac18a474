import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.game import PARAM_FIELDS, GameParams, VehicleState
from gt_plugin.game.model import collision_cost, predict
from tests.unit.strategies import params


def test_required_field_names_and_paper_values():
    for name in ("dt_s", "horizon_steps", "theta_speed", "theta_effort", "theta_collision", "beta",
                 "d_safe_m", "v_desired_mps", "actions_mps2", "crossing_angle_rad"):
        assert name in PARAM_FIELDS
    p = GameParams()
    assert p.dt_s == 0.1 and p.horizon_steps == 15
    assert p.crossing_angle_rad == pytest.approx(math.pi / 2)
    assert list(p.actions_mps2) == sorted(p.actions_mps2)


@pytest.mark.parametrize("kwargs, key", [
    ({"dt_s": 0.0}, "dt_s"),
    ({"beta": -1.0}, "beta"),
    ({"v_desired_mps": float("nan")}, "v_desired_mps"),
    ({"horizon_steps": 0}, "horizon_steps"),
    ({"horizon_steps": 1.5}, "horizon_steps"),
    ({"actions_mps2": (0.5, -0.5)}, "actions_mps2"),
    ({"actions_mps2": (0.0, 0.0)}, "actions_mps2"),
    ({"actions_mps2": ()}, "actions_mps2"),
    ({"crossing_angle_rad": math.pi}, "crossing_angle_rad"),
])
def test_bad_values_name_the_field(kwargs, key):
    with pytest.raises(ValueError, match=key):
        GameParams(**kwargs)


def test_overrides_are_validated_and_unknown_keys_refused():
    p = GameParams().with_overrides(v_desired_mps=0.5)
    assert p.v_desired_mps == 0.5 and GameParams().v_desired_mps != 0.5
    with pytest.raises(KeyError, match="v_max"):
        GameParams().with_overrides(v_max=1.0)
    with pytest.raises(ValueError, match="d_safe_m"):
        GameParams().with_overrides(d_safe_m=0.0)


def test_frozen_and_hashable():
    p = GameParams(actions_mps2=[-1, 0, 1])
    assert p.actions_mps2 == (-1.0, 0.0, 1.0)
    assert hash(p) == hash(GameParams(actions_mps2=(-1.0, 0.0, 1.0)))
    with pytest.raises(AttributeError):
        p.beta = 3.0  # type: ignore[misc]


@settings(max_examples=200)
@given(params(), st.floats(min_value=0.0, max_value=0.8))
def test_reach_is_the_farthest_advance_the_model_predicts(p, v):
    """``reach_m``: the advance over the horizon under the largest action (eqs. 1-2, ``predict``),
    and no action advances farther."""
    def advance(u: float) -> float:
        return -predict(VehicleState(0.0, v), u, p)[-1][0]

    assert all(advance(u) <= p.reach_m(v) * (1 + 1e-12) + 1e-12 for u in p.actions_mps2)
    assert math.isclose(p.reach_m(v), advance(max(p.actions_mps2[-1], 0.0)), rel_tol=1e-9,
                        abs_tol=1e-12)


def test_reach_with_only_braking_actions_is_the_cruise():
    p = GameParams(actions_mps2=(-1.0, -0.5))
    cruise = -predict(VehicleState(0.0, 0.4), 0.0, p)[-1][0]  # 0.4 m/s for 1.5 s
    assert math.isclose(p.reach_m(0.4), cruise) and math.isclose(cruise, 0.6)


def _term(p: GameParams, d_safe: float, separation: float) -> float:
    """One step's collision term of eq. (6) at a separation."""
    return math.tanh(p.beta * (d_safe - separation)) + 1.0


@settings(max_examples=200)
@given(params(), st.one_of(st.none(), st.floats(min_value=0.1, max_value=0.8)))
def test_collision_range_is_where_the_collision_term_vanishes(p, d_safe):
    """Beyond ``collision_range_m`` the term is exactly 0; 5 / beta inside it, it is not yet."""
    far = p.collision_range_m(d_safe)
    ds = p.d_safe_m if d_safe is None else d_safe
    assert _term(p, ds, far) == 0.0 and _term(p, ds, 2 * far) == 0.0
    assert _term(p, ds, far - 5.0 / p.beta) > 0.0
    if d_safe is not None:  # the pair's own safety distance, not the game's
        assert math.isclose(far - p.collision_range_m(), d_safe - p.d_safe_m, abs_tol=1e-12)


@settings(max_examples=200)
@given(params())
def test_a_vehicle_at_rest_beyond_the_interaction_range_is_in_no_game(p):
    """``interaction_range_m``: a vehicle at rest that far from a conflict point cannot bring
    the collision term (eq. 6) above 0 against one standing at the point, whatever it does; 5 /
    beta nearer, its largest action can."""
    at_point = predict(VehicleState(0.0, 0.0), 0.0, p)
    far = p.interaction_range_m()

    def cost(d: float, u: float) -> float:
        return collision_cost(predict(VehicleState(d, 0.0), u, p), at_point, p)

    assert all(cost(far, u) == 0.0 for u in p.actions_mps2)
    assert cost(far - 5.0 / p.beta, p.actions_mps2[-1]) > 0.0
