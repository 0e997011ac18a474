import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hil_bridge import ScaleMap

values = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)
factors = st.floats(min_value=1e-3, max_value=1e3)


def test_default_is_one_tenth_scale():
    s = ScaleMap()
    assert s.to_qcar_m(12.0) == pytest.approx(1.2)
    assert s.to_sumo_m(0.4) == pytest.approx(4.0)
    assert s.to_qcar_mps(4.0) == pytest.approx(0.4)
    assert s.to_sumo_mps(0.4) == pytest.approx(4.0)
    assert s.to_qcar_mps2(10.0) == pytest.approx(1.0)
    assert s.to_sumo_mps2(-1.0) == pytest.approx(-10.0)


@given(values, factors)
def test_round_trips(x, k):
    s = ScaleMap(k)
    assert s.to_sumo_m(s.to_qcar_m(x)) == pytest.approx(x, rel=1e-12, abs=1e-12)
    assert s.to_qcar_m(s.to_sumo_m(x)) == pytest.approx(x, rel=1e-12, abs=1e-12)
    assert s.to_sumo_mps(s.to_qcar_mps(x)) == pytest.approx(x, rel=1e-12, abs=1e-12)
    assert s.to_sumo_mps2(s.to_qcar_mps2(x)) == pytest.approx(x, rel=1e-12, abs=1e-12)


@given(st.floats(min_value=0.0, max_value=1e3), st.floats(min_value=0.1, max_value=100.0), factors)
def test_speed_and_acceleration_scale_like_length_because_time_is_unscaled(d_m, t_s, k):
    s = ScaleMap(k)
    # a car covering d in t at the SUMO scale covers to_qcar_m(d) in the same t on the QCar
    assert s.to_qcar_mps(d_m / t_s) == pytest.approx(s.to_qcar_m(d_m) / t_s, rel=1e-12, abs=1e-15)
    assert s.to_qcar_mps2(d_m / t_s**2) == pytest.approx(s.to_qcar_m(d_m) / t_s**2, rel=1e-12,
                                                         abs=1e-15)


@pytest.mark.parametrize("bad", [0.0, -10.0, math.nan, math.inf, True])
def test_factor_must_be_finite_and_positive(bad):
    with pytest.raises(ValueError, match="sumo_m_per_qcar_m"):
        ScaleMap(bad)


def test_is_frozen():
    with pytest.raises(AttributeError):
        ScaleMap().sumo_m_per_qcar_m = 5.0  # type: ignore[misc]
