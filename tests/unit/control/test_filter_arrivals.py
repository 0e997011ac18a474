"""Two rules of the safety filter about where and in which order vehicles arrive, against their
docstrings (``gt_plugin.control.safety``; world units, 4 m x 2 m cars): toward a driver of the
world the ego's zone begins at the stop line, and a committed vehicle not yet in its zones that
arrives second brakes (``_comes_second``), at the boundaries of each of its terms (dyadic
numbers, so that equalities are exact)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter, Uncertainty
from gt_plugin.control.safety import SafetyOptions, _comes_second, footprint_half_m, \
    zone_clear_times

L, W = 4.0, 2.0
OPT = SafetyOptions()
UNC = Uncertainty(own_position_m=0.25)


def _view() -> EgoView:
    return EgoView("a", 5.0, L, W, 10.0, 10.0, 8.0, (), time_s=0.0, uncertainty=UNC)


def _toward(keeps_rules: bool, inside: bool, entry: float | None) -> Encounter:
    return Encounter("w", 20.0, 15.0, 5.0, math.pi / 2, L, W, other_keeps_rules=keeps_rules,
                     ego_inside=inside, ego_entry_m=entry, other_is_game=False)


ZONE_ENTRY = 20.0 - footprint_half_m(L, W, W, math.pi / 2) - OPT.clearance_m - 0.25  # 16.25 m


@pytest.mark.parametrize("keeps_rules, inside, entry, want", [
    (True, False, 6.0, 6.0 - L / 2 - OPT.clearance_m - 0.25),  # its front short of the line
    (True, False, 30.0, ZONE_ENTRY),         # the line beyond the zone's own entry: the zone's
    (True, True, 6.0, ZONE_ENTRY),           # already in the junction: no line to wait at
    (False, False, 6.0, ZONE_ENTRY),         # toward a game vehicle: the zone's own entry
    (True, False, None, ZONE_ENTRY),         # no stop line known
])
def test_toward_a_driver_of_the_world_the_ego_waits_at_the_stop_line(keeps_rules, inside, entry,
                                                                     want):
    """Where the ego waits for a driver of the world outside the junction, its zone begins its
    clearance and position bound before its front would reach the stop line (SUMO's drivers
    take a vehicle inside the junction for one that goes first)."""
    e = _toward(keeps_rules, inside, entry)
    got, _, _, _ = zone_clear_times(_view(), e, 3.0, OPT, UNC)
    assert got == pytest.approx(want, abs=1e-12)


# --- the second to arrive -------------------------------------------------------------------------

def test_standing_it_arrives_nowhere():
    assert not _comes_second(0.0, [(1.0, 10.0, 0.0, 5.0)], 2.0)
    assert not _comes_second(-0.0, [(1.0, 10.0, 0.0, 5.0)], 2.0)


@pytest.mark.parametrize("v, zone, stop, second", [
    (0.5, (1.0, 9.0, 1.0, 5.0), 2.0, True),    # slow, but committed, and the other comes first
    (2.0, (4.0, 9.0, 1.0, 5.0), 6.0, True),    # the other enters at 1 s, the ego at 2 s
    (2.0, (4.0, 9.0, 3.0, 5.0), 6.0, False),   # the ego would be first (2 s before 3 s)
    (2.0, (4.0, 9.0, 2.0, 5.0), 6.0, True),    # together: the other is not later, it is second
    (2.0, (4.0, 9.0, 1.0, 5.0), 3.5, False),   # 0.5 m of room beyond its stop: not committed
    (2.0, (4.0, 9.0, 1.0, 5.0), 4.0, False),   # it stops exactly at its zone: not committed
    (2.0, (0.0, 9.0, 0.0, 5.0), 6.0, False),   # at its zone's entry: in it, not before it
    (2.0, (-1.0, 9.0, 0.0, 5.0), 6.0, False),  # in it
])
def test_a_committed_vehicle_before_its_zone_is_second_when_the_other_can_enter_first(
        v, zone, stop, second):
    assert _comes_second(v, [zone], stop) is second


def test_it_is_second_only_if_second_at_every_zone_it_cannot_stop_before():
    first_here = (4.0, 9.0, 3.0, 5.0)
    second_there = (4.0, 9.0, 1.0, 5.0)
    can_stop = (40.0, 50.0, 0.0, 5.0)  # the other comes at once, but the ego can still stop
    assert _comes_second(2.0, [second_there, can_stop], 6.0)
    assert not _comes_second(2.0, [second_there, first_here], 6.0)
    assert not _comes_second(2.0, [can_stop], 6.0)  # nothing it is committed to
