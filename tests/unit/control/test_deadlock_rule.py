"""The deadlock rule (``safe.BreakDeadlocks``) step by step on a clock: who counts as standing,
when ``wait_s`` of mutual standstill makes a group, the order it is served in, and when it ends
(world units: 4 m x 2 m cars; ``REST_SPEED_MPS`` = 0.1 m/s)."""

from __future__ import annotations

import math

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.policy import CLEARED, PARTNER, Candidate, Draft
from gt_plugin.control.safe import STANDING, BreakDeadlocks, LivenessOptions
from gt_plugin.control.views import REST_SPEED_MPS

L, W = 4.0, 2.0


def _enc(oid: str = "b", v: float = 0.0, d_me: float = 10.0, d_other: float = 10.0,
         **kw) -> Encounter:
    return Encounter(oid, d_me, d_other, v, math.pi / 2, L, W, **kw)


def _step(rule: BreakDeadlocks, t: float, speed: float, *enc: Encounter,
          status: str = PARTNER, vid: str = "a") -> Draft:
    d = Draft()
    d.candidates.extend(Candidate(e, None, status) for e in enc)
    rule.apply(EgoView(vid, speed, L, W, 10.0, 10.0, 8.0, tuple(enc), time_s=t), d)
    return d


def _rule(wait: float = 1.0) -> BreakDeadlocks:
    return BreakDeadlocks(LivenessOptions(wait_s=wait))


def test_a_group_forms_after_exactly_wait_s_of_mutual_standstill():
    r = _rule()
    for t in (0.0, 0.5, 0.9999):
        _step(r, t, 0.0, _enc())
        assert not r.memory.group, t
    _step(r, 1.0, 0.0, _enc())
    assert set(r.memory.group) == {"b"}


def test_the_rest_speed_itself_is_moving_for_either_of_the_pair():
    for ego_v, other_v in ((REST_SPEED_MPS, 0.0), (0.0, REST_SPEED_MPS)):
        r = _rule()
        for t in (0.0, 1.0, 2.0):
            _step(r, t, ego_v, _enc(v=other_v))
        assert not r.memory.group
    r = _rule()
    for t in (0.0, 1.0):
        _step(r, t, REST_SPEED_MPS * 0.99, _enc(v=REST_SPEED_MPS * 0.99))
    assert r.memory.group


def test_standing_without_a_partner_is_no_standstill_in_a_game():
    r = _rule()
    _step(r, 0.0, 0.0, _enc(), status=CLEARED)  # an encounter, but none in the game
    assert math.isnan(r.memory.me_still_since)
    _step(r, 0.5, 0.0, _enc())
    assert r.memory.me_still_since == 0.5  # from when it has a partner
    _step(r, 0.7, 0.0, _enc())
    assert r.memory.me_still_since == 0.5  # kept, not restarted


def test_both_must_have_stood_wait_s_the_ego_since_it_stopped():
    r = _rule()
    _step(r, 0.0, 3.0, _enc())  # the partner stands from 0; the ego still drives
    _step(r, 5.0, 3.0, _enc())
    _step(r, 5.0001, 0.0, _enc())  # now the ego stands too
    _step(r, 5.5, 0.0, _enc())
    assert not r.memory.group
    _step(r, 6.0001, 0.0, _enc())
    assert set(r.memory.group) == {"b"}


def test_both_must_have_stood_wait_s_the_partner_since_it_stopped():
    r = _rule()
    _step(r, 0.0, 0.0, _enc(v=3.0))  # the ego stands from 0; the partner still drives
    _step(r, 5.0, 0.0, _enc(v=3.0))
    _step(r, 5.0001, 0.0, _enc())
    _step(r, 5.5, 0.0, _enc())
    assert not r.memory.group
    _step(r, 6.0001, 0.0, _enc())
    assert set(r.memory.group) == {"b"}


def _form(r: BreakDeadlocks, *enc: Encounter, vid: str = "a") -> Draft:
    _step(r, 0.0, 0.0, *enc, vid=vid)
    return _step(r, 1.0, 0.0, *enc, vid=vid)


def test_the_lower_member_yields_to_the_higher_until_it_has_gone():
    """Both outside, both game vehicles, same priority: the lower id goes first."""
    r = _rule()
    d = _form(r, _enc("b"), vid="c")
    assert d.held and d.note == "yield"
    r2 = _rule()
    d2 = _form(r2, _enc("b"), vid="a")
    assert not d2.held and d2.note == "priority" and r2.memory.going
    assert d2.candidates[0].status == STANDING  # the other stands by the rule


def test_a_partner_on_a_major_link_goes_before_one_on_a_minor_link_whatever_the_ids():
    r = _rule()
    d = _form(r, _enc("b", ego_major=False, other_major=True), vid="a")
    assert d.held and d.note == "yield"
    r2 = _rule()
    d2 = _form(r2, _enc("b", ego_major=True, other_major=False), vid="c")
    assert d2.note == "priority"


def test_a_partner_in_the_junction_goes_first():
    r = _rule()
    d = _form(r, _enc("b", other_inside=True), vid="a")
    assert d.held and d.note == "yield"
    # standing in the ego's way (2 m before its point: its footprint across the ego's path)
    r2 = _rule()
    assert _form(r2, _enc("b", d_other=2.0), vid="a").note == "yield"


def test_a_game_vehicle_goes_before_a_world_driver_whatever_the_ids():
    """The docstring's order: SUMO's drivers keep to SUMO's rules; one that has waited this long
    with us is waiting for us."""
    r = _rule()
    assert _form(r, _enc("a", other_is_game=False), vid="c").note == "priority"
    r2 = _rule()
    # and inside before outside whatever the kind
    assert _form(r2, _enc("c", other_is_game=False, other_inside=True), vid="a").note == "yield"


def test_a_yielding_member_that_moves_ends_the_group():
    r = _rule()
    _form(r, _enc("b", other_inside=True), vid="a")
    assert r.memory.group
    _step(r, 1.1, 1.0, _enc("b", other_inside=True), vid="a")  # it drives off after all
    assert not r.memory.group and r.memory.me_key is None


def test_a_yielding_member_at_the_rest_speed_is_moving():
    r = _rule()
    _form(r, _enc("b", other_inside=True), vid="a")
    _step(r, 1.1, REST_SPEED_MPS, _enc("b", other_inside=True), vid="a")
    assert not r.memory.group


def test_a_group_outlasts_a_moment_without_partners_while_the_ego_stands():
    r = _rule()
    _form(r, _enc("b", other_inside=True), vid="a")
    _step(r, 1.1, 0.0, _enc("b", other_inside=True), status=CLEARED, vid="a")
    assert set(r.memory.group) == {"b"}


def test_the_group_that_went_ends_once_every_member_has_gone():
    r = _rule()
    _form(r, _enc("b"), vid="a")
    assert r.memory.going
    _step(r, 1.5, 3.0, _enc("b", d_me=-1.0), vid="a")  # on its way, not yet past
    assert r.memory.group and r.memory.going
    _step(r, 2.0, 3.0, _enc("b", d_me=-10.0), vid="a")  # past the point: cleared
    assert not r.memory.group and not r.memory.going


def test_a_yielding_member_waits_for_a_higher_one_while_it_moves_and_wait_s_after_it_stops():
    r = _rule()
    inside = _enc("b", other_inside=True)
    assert _form(r, inside, vid="a").note == "yield"  # yields from t = 1
    # the higher one creeps on (at the rest speed: moving), not yet clear: keep waiting for it
    for t in (1.5, 2.0, 2.5):
        assert _step(r, t, 0.0, inside._replace(other_speed_mps=REST_SPEED_MPS),
                     vid="a").note == "yield", t
    # it stands again from 2.5: after wait_s more it is held up by something the ego cannot see
    assert _step(r, 3.0, 0.0, inside, vid="a").note == "yield"
    assert _step(r, 3.5 - 1e-6, 0.0, inside, vid="a").note == "yield"
    assert _step(r, 3.5, 0.0, inside, vid="a").note == "priority"


def test_a_higher_member_that_has_not_moved_for_wait_s_is_passed_at_exactly_wait_s():
    r = _rule()
    inside = _enc("b", other_inside=True)
    _form(r, inside, vid="a")  # yields from t = 1
    assert _step(r, 2.0 - 1e-6, 0.0, inside, vid="a").note == "yield"
    assert _step(r, 2.0, 0.0, inside, vid="a").note == "priority"


def test_a_member_at_the_rest_speed_is_not_taken_for_standing():
    r = _rule()
    d = _form(r, _enc("b"), vid="a")
    assert d.note == "priority" and d.candidates[0].status == STANDING
    d = _step(r, 1.1, 0.0, _enc("b", v=REST_SPEED_MPS), vid="a")
    assert d.note == "priority" and d.candidates[0].status == PARTNER


def test_a_group_outlasts_a_step_without_any_encounter_while_the_ego_stands():
    r = _rule()
    _form(r, _enc("b", other_inside=True), vid="a")
    _step(r, 1.1, 0.0, vid="a")  # nothing seen this step
    assert set(r.memory.group) == {"b"}


def test_a_member_that_goes_but_still_stands_takes_new_standing_partners_into_its_group():
    """A knot inside a junction (docs/traffic.md): each car went by "priority" with its own
    group, and stood for partners that joined no group. While it goes but still stands, a
    partner it has stood with for wait_s joins: below it, the partner stands by the rule; above
    it, the ego yields to it, as any member does."""
    r = _rule()
    d = _form(r, _enc("d"), vid="c")
    assert d.note == "priority" and r.memory.going and set(r.memory.group) == {"d"}
    # a new partner "e" (below "c") stands with it: after wait_s it joins and stands by the rule
    d = _step(r, 1.1, 0.0, _enc("d"), _enc("e"), vid="c")
    assert set(r.memory.group) == {"d"}  # not yet wait_s together
    d = _step(r, 2.1, 0.0, _enc("d"), _enc("e"), vid="c")
    assert set(r.memory.group) == {"d", "e"}
    assert d.note == "priority" and [c.status for c in d.candidates] == [STANDING, STANDING]
    # a new partner "b" (above "c") stands with it: after wait_s the ego yields to it
    _step(r, 2.2, 0.0, _enc("d"), _enc("e"), _enc("b"), vid="c")
    d = _step(r, 3.2, 0.0, _enc("d"), _enc("e"), _enc("b"), vid="c")
    assert set(r.memory.group) == {"b", "d", "e"}
    assert d.held and d.note == "yield"
    # moving, it takes no one in: its group lasts until it has cleared them
    r = _rule()
    _form(r, _enc("d"), vid="c")
    _step(r, 1.1, 2.0, _enc("d"), _enc("e"), vid="c")
    _step(r, 2.2, 2.0, _enc("d"), _enc("e"), vid="c")
    assert set(r.memory.group) == {"d"}

