"""The filter's last resort: of two committed vehicles, one brakes (they no longer both drive on
into one zone, the case a merge met late after one of SUMO's lane changes showed)."""

from __future__ import annotations

import math

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.safety import SafetyOptions, filter_command, zone_clear_times

A_MAX, B_MAX, DT = 2.6, 4.5, 0.1
ACTIONS = [A_MAX * a for a in (-1.0, -0.5, 0.0, 0.5, 1.0)]


def _pair(d_a: float, v_a: float, d_b: float, v_b: float, angle: float
          ) -> tuple[tuple[EgoView, Encounter], tuple[EgoView, Encounter]]:
    """Two 5 m x 2 m cars meeting at a point; each one's view of the other (exact states)."""
    e_ab = Encounter("b", d_a, d_b, v_b, angle, 5.0, 2.0, known=True, other_is_game=True,
                     other_policy="safe")
    e_ba = Encounter("a", d_b, d_a, v_a, angle, 5.0, 2.0, known=True, other_is_game=True,
                     other_policy="safe")
    view_a = EgoView("a", v_a, 5.0, 2.0, 1.0, A_MAX, B_MAX, (e_ab,))
    view_b = EgoView("b", v_b, 5.0, 2.0, 1.0, A_MAX, B_MAX, (e_ba,))
    return (view_a, e_ab), (view_b, e_ba)


def _command(view: EgoView, e: Encounter, accel: float) -> float:
    return filter_command(view, accel, ACTIONS, DT, [e], A_MAX, B_MAX, SafetyOptions())[0]


def _committed_outside(view: EgoView, e: Encounter) -> bool:
    """Not yet in its zone, and unable to stop before it even braking fully from now on."""
    entry = zone_clear_times(view, e, A_MAX, SafetyOptions(), view.uncertainty)[0]
    v1 = max(view.speed_mps - B_MAX * DT, 0.0)
    return entry > 0 and entry - stopping_distance_m(v1, B_MAX, DT) < 0


@settings(max_examples=400, deadline=None)
@given(v_a=st.floats(8.0, 22.0), v_b=st.floats(8.0, 22.0), angle=st.floats(0.15, math.pi / 2),
       f_a=st.floats(0.0, 1.0), f_b=st.floats(0.0, 1.0), accel=st.sampled_from(ACTIONS))
def test_of_two_committed_cars_at_least_one_brakes(v_a, v_b, angle, f_a, f_b, accel):
    # each somewhere within its stopping distance of the point, both committed, neither inside
    d_a = f_a * v_a ** 2 / (2 * B_MAX) + 12.0
    d_b = f_b * v_b ** 2 / (2 * B_MAX) + 12.0
    (va, ea), (vb, eb) = _pair(d_a, v_a, d_b, v_b, angle)
    assume(_committed_outside(va, ea) and _committed_outside(vb, eb))
    ua, ub = _command(va, ea, accel), _command(vb, eb, accel)
    # the one that would arrive second yields; a command safe by the filter's rule (b) can be
    # only one car's, and then the other finds itself second
    assert ua == -B_MAX or ub == -B_MAX, (ua, ub)


def test_a_committed_car_that_arrives_first_drives_on():
    # a: 12 m/s, 14 m from the point at a right angle (about 17 m to stop): committed, first;
    # b: 12 m/s, 40 m out, can still stop (its filter keeps it so): a drives on
    (va, ea), (vb, eb) = _pair(14.0, 12.0, 40.0, 12.0, math.pi / 2)
    assert _committed_outside(va, ea) and not _committed_outside(vb, eb)
    assert _command(va, ea, 0.0) > -B_MAX



def _inside_each_others_zones(a_speed: float, b_across_a: bool | None) -> tuple[EgoView, list]:
    """b's view: b stands 3.3 m from the point it shares with a, a (moving at ``a_speed``) 3.0 m
    from it, at a right angle: each inside the other's zone (5 m x 2 m cars reach 3.5 m from
    the point); a stands across b's path, and b, measured where it stands, is (or is not) across
    a's. A third car c stands 3.2 m from another point of b's path, b across its path, c not
    across b's."""
    a = Encounter("a", 3.3, 3.0, a_speed, math.pi / 2, 5.0, 2.0, known=True, other_is_game=True,
                  other_policy="safe", other_across_path=True if a_speed == 0 else None,
                  ego_across_path=b_across_a)
    c = Encounter("c", 3.0, 3.2, 0.0, math.pi / 2, 5.0, 2.0, known=True, other_is_game=True,
                  other_policy="safe", other_across_path=False, ego_across_path=True)
    return EgoView("b", 0.0, 5.0, 2.0, 1.0, A_MAX, B_MAX, (a, c)), [a, c]


def _all(view: EgoView, es: list, accel: float) -> float:
    return filter_command(view, accel, ACTIONS, DT, es, A_MAX, B_MAX, SafetyOptions())[0]


def test_inside_each_others_zones_the_one_clear_of_the_others_path_stays_while_it_goes():
    # a starts (it stands across b's path, b not across a's): b, clear of the moving car's path,
    # stays, though it stands across c's (c stands too, and would find b in its way); going as
    # well would meet a in the zone (two game cars did so on cologne3_unsig at 30%)
    view, es = _inside_each_others_zones(0.3, b_across_a=False)
    assert _all(view, es, A_MAX) == -B_MAX
    # while a stands in b's way, b cannot go through it either
    view, es = _inside_each_others_zones(0.0, b_across_a=False)
    assert _all(view, es, A_MAX) == -B_MAX
    # but standing across the moving car's path, b leaves soonest: a cannot pass it
    view, es = _inside_each_others_zones(0.3, b_across_a=True)
    assert _all(view, es, A_MAX) > -B_MAX


def _between_two() -> tuple[EgoView, list[Encounter]]:
    """4.3 m x 1.8 m cars. The ego (1.55 m/s) 6 m before its point with "first", a game car nearer its own (5.4 m,
    creeping at 1.1 m/s), at 141 degrees, and already 4.5 m past its point with "third", a game
    car coming at 6 m/s 10.9 m out (cologne3_unsig at 100%, seed 1, t = 167.7 s; the lanes'
    bands as measured there)."""
    first = Encounter("first", 6.01, 5.37, 1.09, math.radians(141), 4.3, 1.8,
                      other_is_game=True, other_policy="safe", ego_inside=True,
                      other_inside=True, ego_band_m=(3.0, 2.5), other_band_m=(2.25, 3.0))
    third = Encounter("third", -4.54, 10.86, 6.03, math.radians(142), 4.3, 1.8,
                      other_is_game=True, other_policy="safe", ego_inside=True,
                      other_inside=True, ego_band_m=(2.75, 3.25), other_band_m=(3.0, 2.5))
    return EgoView("ego", 1.55, 4.3, 1.8, 1.0, A_MAX, B_MAX, (first, third)), [first, third]


def test_with_nothing_safe_it_keeps_out_of_the_way_of_the_car_that_counts_on_it():
    view, es = _between_two()
    opts = SafetyOptions()
    # the premise: braking keeps it out of the first car's zone, but not out of the third's
    # (it stands in it already); going on meets the first: nothing is safe against both
    assert filter_command(view, -B_MAX, ACTIONS, DT, es[:1], A_MAX, B_MAX, opts) == (-B_MAX, False)
    assert filter_command(view, -B_MAX, ACTIONS, DT, es[1:], A_MAX, B_MAX, opts)[1]
    # the last resort alone leaves soonest, into the first car's way
    assert filter_command(view, A_MAX, ACTIONS, DT, es, A_MAX, B_MAX, opts)[0] > 0
    # told that the first counts on it, it brakes, as little as keeps it out of the first's
    # way (of the game's actions, the nearest to its command); the third guards it and keeps out
    u, changed = filter_command(view, A_MAX, ACTIONS, DT, es, A_MAX, B_MAX, opts,
                                relying=frozenset({"first"}))
    assert changed and u < 0
    assert filter_command(view, u, ACTIONS, DT, es[:1], A_MAX, B_MAX, opts) == (u, False)
    assert all(filter_command(view, c, ACTIONS, DT, es[:1], A_MAX, B_MAX, opts)[1]
               for c in ACTIONS if c > u)
    # counting on it alone changes nothing where something is safe, or where every zone is one
    # of those that count on it (then the last resort's rule for the pair stands)
    assert filter_command(view, -B_MAX, ACTIONS, DT, es[:1], A_MAX, B_MAX, opts,
                          relying=frozenset({"first"})) == (-B_MAX, False)
    assert filter_command(view, A_MAX, ACTIONS, DT, es, A_MAX, B_MAX, opts,
                          relying=frozenset({"first", "third"}))[0] > 0


def test_a_car_counts_on_the_ego_when_by_the_shared_rule_it_may_take_itself_for_first():
    from gt_plugin.control.safe import SafetyFilter
    from gt_plugin.paramsets import load_params

    view, (first, third) = _between_two()
    f = SafetyFilter(load_params("full-scale").base, "", "safe")
    assert f._counts_on_me(view, first)  # nearer its point than the ego to its own
    assert not f._counts_on_me(view, third)  # the ego is the nearer: the third guards it
    for other in (first._replace(other_is_game=False), first._replace(other_policy="paper"),
                  first._replace(ego_seen=False)):
        assert not f._counts_on_me(view, other)  # no such rule, or it cannot see the ego
    lead = SafetyFilter(load_params("full-scale").base, "leader", "safe")
    assert not lead._counts_on_me(view, first._replace(other_role="follower"))
    follow = SafetyFilter(load_params("full-scale").base, "follower", "safe")
    assert follow._counts_on_me(view, third._replace(other_role="leader"))


def test_at_rest_the_promise_gives_way_to_the_old_last_resort():
    # a car standing in another's zone does not wait there for the others while they wait for it
    # (the rule the fallback's other ways out keep for a car at rest)
    view, es = _between_two()
    rest = view._replace(speed_mps=0.0)
    opts = SafetyOptions()
    for accel in (A_MAX, 0.0, -B_MAX):
        assert filter_command(rest, accel, ACTIONS, DT, es, A_MAX, B_MAX, opts,
                              relying=frozenset({"first"})) == \
            filter_command(rest, accel, ACTIONS, DT, es, A_MAX, B_MAX, opts)


def test_at_a_light_the_turner_guards_and_counts_on_nobody_while_it_can_give_way():
    from gt_plugin.control.safe import SafetyFilter
    from gt_plugin.paramsets import load_params

    view, (first, third) = _between_two()
    f = SafetyFilter(load_params("full-scale").base, "", "safe")
    # a car on `g` against the ego on `G` that can still give way (12 m out, slow) guards the
    # ego: it does not count on it, nearer or not
    assert not f._counts_on_me(view, first._replace(ego_signal="G", other_signal="g",
                                                    other_distance_m=12.0, ego_distance_m=6.0))
    # the ego on `g` that can still give way to the farther car on `G`: that car counts on it
    stopping = view._replace(speed_mps=0.5)
    far_out = third._replace(ego_signal="g", other_signal="G", ego_distance_m=12.0,
                             other_distance_m=20.0)
    assert f._counts_on_me(stopping, far_out)
    # once the turner cannot give way (the first: 5.4 m from its point at 1.1 m/s, nearer than
    # its give-way room), nearness settles it as between any two: the nearer counts on the ego
    assert f._counts_on_me(view, first._replace(ego_signal="G", other_signal="g"))
    # the ego on `g` past its point (the third's state): it is the nearer, the third does not
    # count on it
    assert not f._counts_on_me(view, third._replace(ego_signal="g", other_signal="G"))
    # both on `G`: the light settles nothing, nearness does
    assert f._counts_on_me(view, first._replace(ego_signal="G", other_signal="G"))


def _rear_in_a_zone(ahead_m: float) -> tuple[EgoView, list[Encounter]]:
    """ingolstadt21_unsig 100%, seed 5, t = 57,899 s (the fresh seeds' worst stall, 20 vehicles):
    the ego (5 m x 1.8 m) stands just past a junction, 4.2 m past its point with a game car
    that stands 5.0 m before it (66 degrees), its rear across that car's path; a third game car
    stands across the ego's path at the next junction, the ego ``ahead_m`` from their point
    (16.7 m there), 111 degrees. The states and bands as the run measured them."""
    behind = Encounter("behind", -4.16, 5.0, 0.0, 1.1524, 5.0, 1.8, known=True,
                       other_is_game=True, other_policy="safe", other_inside=True,
                       ego_inside=True, ego_band_m=(2.25, 2.0), other_band_m=(2.0, 2.25),
                       other_across_path=False, ego_across_path=True)
    ahead = Encounter("ahead", ahead_m, 0.96, 0.0, 1.9434, 5.0, 1.8, known=True,
                      other_is_game=True, other_policy="safe", other_inside=True,
                      ego_band_m=(2.5, 2.0), other_band_m=(2.0, 2.25), other_across_path=True,
                      ego_across_path=False)
    view = EgoView("ego", 0.0, 5.0, 2.0, 1.0, A_MAX, B_MAX, (behind, ahead), v_max_mps=7.7)
    return view, [behind, ahead]


def test_a_car_standing_far_ahead_does_not_bar_the_way_out_of_a_zone():
    # the ego cannot leave the zone it stands in before the car behind may start (nothing is
    # safe); the car standing ahead is in its way, but its zone begins 11 m on, past where the
    # ego, out of the zone it is in, could stand again: it leaves (before: it stood, and the
    # car behind, finding the ego across its path, stood too, till the run's end)
    view, es = _rear_in_a_zone(16.68)
    assert filter_command(view, 0.0, ACTIONS, DT, es[:1], A_MAX, B_MAX, SafetyOptions())[1]
    u = _all(view, es, 0.0)
    assert u > 0
    # driven on by the filter (the game asking for full throttle), it leaves that zone and
    # comes to stand short of the car ahead, never in its zone
    from gt_plugin.control.safety import zone_reach_m

    _, behind_out = zone_reach_m(5.0, 2.0, 1.8, es[0].crossing_angle_rad, es[0].ego_band_m)
    ahead_in, _ = zone_reach_m(5.0, 2.0, 1.8, es[1].crossing_angle_rad, es[1].ego_band_m)
    v, s = 0.0, 0.0
    for _ in range(150):
        now = view._replace(speed_mps=v, encounters=tuple(
            e._replace(ego_distance_m=e.ego_distance_m - s) for e in es))
        u = _all(now, list(now.encounters), A_MAX)
        v = max(v + u * DT, 0.0)
        s += v * DT
        assert es[1].ego_distance_m - s > ahead_in
    assert es[0].ego_distance_m - s < -behind_out and v == 0.0
    # a car standing in its way just ahead, its zone beginning where the ego would need to
    # stand again, still bars the way: the ego stays
    view, es = _rear_in_a_zone(6.0)
    assert _all(view, es, 0.0) == -B_MAX
