import math

import pytest

from gt_plugin.game import PARAM_FIELDS, GameParams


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
