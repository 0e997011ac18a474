"""Two ``safe`` game cars both inside their zones before a merge: the later one follows the
earlier (``later_inside_merge_room_m``), and both read the same order from the same states."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.safe import later_inside_merge_room_m
from gt_plugin.control.safety import zone_reach_m

L, W = 5.0, 1.8
ANGLE = math.radians(6.0)


def _pair(d_a: float, v_a: float, d_b: float, v_b: float) -> tuple[EgoView, Encounter,
                                                                   EgoView, Encounter]:
    def enc(other: str, d_me: float, d_o: float, v_o: float) -> Encounter:
        return Encounter(other, d_me, d_o, v_o, ANGLE, L, W, other_is_game=True,
                         other_policy="safe", merges=True)

    ea, eb = enc("b", d_a, d_b, v_b), enc("a", d_b, d_a, v_a)
    va = EgoView("a", v_a, L, W, 1.0, 2.6, 4.5, (ea,), time_s=0.0)
    vb = EgoView("b", v_b, L, W, 1.0, 2.6, 4.5, (eb,), time_s=0.0)
    return va, ea, vb, eb


REACH, _ = zone_reach_m(L, W, W, ANGLE, None)


@settings(max_examples=400, deadline=None)
@given(d_a=st.floats(0.0, REACH), d_b=st.floats(0.0, REACH), v_a=st.floats(0.0, 20.0),
       v_b=st.floats(0.0, 20.0))
def test_exactly_one_of_a_pair_inside_its_zones_follows(d_a, d_b, v_a, v_b):
    va, ea, vb, eb = _pair(d_a, v_a, d_b, v_b)
    ra = later_inside_merge_room_m(va, ea, "safe")
    rb = later_inside_merge_room_m(vb, eb, "safe")
    assert (ra is None) != (rb is None)


def test_the_later_one_follows_and_one_outside_its_zone_is_left_to_the_filter():
    # cologne3 at 100%, seed 0: 14.7 m at 1.6 m/s (after the lane change) and 17.1 m at 4.4 m/s
    va, ea, vb, eb = _pair(14.7, 1.56, 17.1, 4.42)
    assert later_inside_merge_room_m(va, ea, "safe") is not None  # 9.4 s against 3.9 s: later
    assert later_inside_merge_room_m(vb, eb, "safe") is None
    va, ea, vb, eb = _pair(REACH + 1.0, 10.0, 5.0, 5.0)
    assert later_inside_merge_room_m(va, ea, "safe") is None
    assert later_inside_merge_room_m(vb, eb, "safe") is None
    assert later_inside_merge_room_m(va, ea, "paper") is None
