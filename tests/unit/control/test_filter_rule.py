"""The safety filter as a rule of the ``safe`` policy (``SafetyFilter.apply``): its memory of
whom it is first over (kept only for vehicles still in play), the limits it takes from the
game's action set at the vehicle's scale, and which encounters it guards against, each against
``safe.py``'s docstrings (world units: 4 m x 2 m cars, 10 world metres per controller metre)."""

from __future__ import annotations

import math
import random

import pytest

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import SafetyFilter
from gt_plugin.control.safety import SafetyOptions, filter_command
from gt_plugin.game import GameParams

P = GameParams()
K = 10.0
L, W = 4.0, 2.0
OPT = SafetyOptions()


def _enc(oid: str, d_me: float, d_other: float, v_other: float, **kw) -> Encounter:
    base = dict(other_is_game=True, other_policy="safe")
    base.update(kw)
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, L, W, **base)


def _view(speed: float, *enc: Encounter, acc: float = 10.0, dec: float = 8.0) -> EgoView:
    return EgoView("a", speed, L, W, K, acc, dec, tuple(enc), time_s=0.0)


def _step(f: SafetyFilter, view: EgoView, accel: float = 10.0) -> Draft:
    d = Draft()
    d.candidates.extend(Candidate(e, None, PARTNER) for e in view.encounters)
    d.accel_mps2 = accel
    f.apply(view, d)
    return d


FIRST = dict(d_me=2.0, d_other=200.0, v_other=0.0)  # the ego clearly first
NEARER = dict(d_me=8.0, d_other=8.4, v_other=8.0)  # the nearer, but by less than the margin


def _first_over_b() -> SafetyFilter:
    f = SafetyFilter(P, "", "safe", OPT)
    _step(f, _view(8.0, _enc("b", **FIRST)))
    assert f.memory.first_over == {"b"}
    return f


def test_a_vehicle_it_is_first_over_stays_so_step_after_step_while_it_is_the_nearer():
    f = _first_over_b()
    for _ in range(3):
        d = _step(f, _view(8.0, _enc("b", **NEARER)))
        assert d.note == "" and f.memory.first_over == {"b"}
    # the premise: without that memory, the filter guards against it
    assert _step(SafetyFilter(P, "", "safe", OPT), _view(8.0, _enc("b", **NEARER))).note == \
        "filter"


@pytest.mark.parametrize("between", [
    (),                                                          # out of sight
    (_enc("b", **NEARER)._replace(known=False),),                # no state of it
    (_enc("b", -3.5, 8.4, 8.0),),                                # the ego has cleared the point
    (_enc("b", 8.0, -3.5, 8.0),),                                # so has the other
])
def test_a_vehicle_out_of_sight_unknown_or_cleared_starts_anew(between):
    """Once out of play for a step, met again (the next junction, say): not first any more
    until the rule finds it so again."""
    f = _first_over_b()
    _step(f, _view(8.0, *between))
    assert f.memory.first_over == set()
    assert _step(f, _view(8.0, _enc("b", **NEARER))).note == "filter"


def test_the_memory_holds_only_whom_it_found_itself_first_over():
    """Being first over one vehicle says nothing of another seen at the same time."""
    f = _first_over_b()
    d = _step(f, _view(8.0, _enc("b", **NEARER), _enc("c", **NEARER)))
    assert f.memory.first_over == {"b"} and d.note == "filter"


def test_a_vehicle_cleared_while_it_was_first_starts_anew_when_met_again():
    """Past the point with ``b`` (cleared) it is first over nobody: meeting ``b`` at the next
    conflict the step after, it starts anew."""
    f = SafetyFilter(P, "", "safe", OPT)
    _step(f, _view(8.0, _enc("b", -3.5, 200.0, 0.0), _enc("c", 30.0, 300.0, 0.0)))
    assert "b" not in f.memory.first_over
    assert _step(f, _view(8.0, _enc("b", **NEARER))).note == "filter"


# --- the limits from the action set -------------------------------------------------------------

def _dangerous(rng: random.Random) -> Encounter:
    return _enc("b", rng.uniform(4.0, 12.0), rng.uniform(4.0, 12.0), rng.uniform(0.0, 10.0),
                other_is_game=False)


@pytest.mark.parametrize("actions", [(-1.0, -0.5, 0.0, 0.5, 1.0), (-0.6, -0.2, 0.1, 0.3),
                                     (-0.5, 0.0, 0.05, 0.8, 0.9)])
def test_the_filter_works_at_the_action_sets_extremes_at_the_vehicles_scale(actions):
    """Every vehicle accelerates at most the largest action, the ego brakes at most the hardest
    (each times the scale, within the vehicle's limits), and its candidate commands are the
    actions at the scale: the filter's command is ``filter_command``'s with those."""
    p = P.with_overrides(actions_mps2=actions)
    a_max, b_max = actions[-1] * K, -actions[0] * K
    rng = random.Random(len(actions))
    differs = [0, 0, 0]
    for _ in range(200):
        e = _dangerous(rng)
        view = _view(rng.uniform(0.0, 12.0), e, acc=math.inf, dec=math.inf)
        d = _step(SafetyFilter(p, "", "safe", OPT), view, accel=a_max)
        cands = [a * K for a in actions]
        want, changed = filter_command(view, a_max, cands, p.dt_s, [e], a_max, b_max, OPT)
        assert d.accel_mps2 == want and (d.note == "filter") is changed
        others = [filter_command(view, a_max, cands, p.dt_s, [e], a_max * 0.75, b_max, OPT),
                  filter_command(view, a_max, cands, p.dt_s, [e], a_max, b_max * 0.75, OPT),
                  filter_command(view, a_max, [c / K ** 2 for c in cands], p.dt_s, [e],
                                 a_max, b_max, OPT)]
        differs = [n + (o[0] != want) for n, o in zip(differs, others)]
    assert all(n > 0 for n in differs), differs  # the premise: each limit decides somewhere


@pytest.mark.parametrize("actions", [(-1.0, -0.5, 0.0), (0.0, 0.5, 1.0), (0.0,)])
def test_an_action_set_without_acceleration_or_braking_leaves_the_command_alone(actions):
    """The filter's rule needs a bound on every vehicle's acceleration and the ego's braking,
    both > 0 (module docstring of ``safety``); an action set that gives none of one keeps the
    game's command, even where the filter would otherwise act."""
    e = _enc("b", 8.0, 7.0, 8.0, other_is_game=False)
    d = _step(SafetyFilter(P.with_overrides(actions_mps2=actions), "", "safe", OPT),
              _view(8.0, e), accel=3.0)
    assert (d.accel_mps2, d.note) == (3.0, "")
    assert _step(SafetyFilter(P, "", "safe", OPT), _view(8.0, e), accel=3.0).note == "filter"


def test_small_actions_still_bound_the_filter():
    """Actions of 0.05 (0.5 m/s^2 at the scale): the filter acts, with those limits."""
    e = _enc("b", 8.0, 7.0, 8.0, other_is_game=False)
    p = P.with_overrides(actions_mps2=(-0.05, 0.0, 0.05))
    d = _step(SafetyFilter(p, "", "safe", OPT), _view(8.0, e), accel=0.5)
    want = filter_command(_view(8.0, e), 0.5, [-0.5, 0.0, 0.5], p.dt_s, [e], 0.5, 0.5, OPT)
    assert want[1] and (d.accel_mps2, d.note) == (want[0], "filter")


# --- whom it guards against ----------------------------------------------------------------------

DANGER = dict(d_me=8.0, d_other=7.0, v_other=8.0, other_is_game=False)


def test_it_guards_against_every_vehicle_in_the_way_whatever_comes_before_it_in_the_list():
    """An unknown vehicle, one cleared, one that gives way or one a red light holds, listed
    first, does not hide the dangerous one after it."""
    danger = _enc("z", **DANGER)
    alone = _step(SafetyFilter(P, "", "safe", OPT), _view(8.0, danger))
    assert alone.note == "filter"
    before = [_enc("u", 8.0, 7.0, 8.0)._replace(known=False),
              _enc("c", -20.0, 7.0, 8.0),
              _enc("y", 8.0, 60.0, 2.0, other_is_game=False, other_keeps_rules=True,
                   ego_major=True, other_major=False),
              _enc("r", 8.0, 7.0, 8.0, other_is_game=False, other_signal="r")]
    for first in before:
        d = _step(SafetyFilter(P, "", "safe", OPT), _view(8.0, first, danger))
        assert (d.accel_mps2, d.note) == (alone.accel_mps2, "filter"), first.other_id


@pytest.mark.parametrize("kw", [
    dict(other_signal="r"),                                      # a red light holds the other
    dict(ego_signal="u"),                                        # ... or the ego
    dict(other_keeps_rules=True, ego_major=True, other_major=False, d_other=60.0, v_other=2.0),
])
def test_a_light_or_a_driver_that_gives_way_is_not_guarded_against(kw):
    e = _enc("o", **{**DANGER, **kw})
    assert _step(SafetyFilter(P, "", "safe", OPT), _view(8.0, e)).note == ""
