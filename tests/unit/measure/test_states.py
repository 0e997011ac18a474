"""The closed set of states a game vehicle is shown in, from its decisions alone (no SUMO)."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from gt_plugin.control import REST_SPEED_MPS, Decision
from gt_plugin.measure.states import (DEADLOCK_BREAKING, DECISION_STATES, FREE, GOING,
                                      KNOWN_NOTES, STALL_S, STALLED, YIELDING, DecisionStates,
                                      decision_state, engaged)

ROOT = Path(__file__).resolve().parents[3]


def dec(accel: float = 0.0, partners: tuple[str, ...] = (), held: bool = False,
        note: str = "") -> Decision:
    return Decision(accel, partners, held, 5.0 if partners else math.nan, note)


@pytest.mark.parametrize("d, speed, still, state", [
    # alone: free, whatever it does (a red light or the car ahead is SUMO's business)
    (dec(2.0), 3.0, 0.0, FREE),
    (dec(-4.0), 3.0, 0.0, FREE),
    (dec(0.0), 0.0, 0.0, FREE),
    # in a game
    (dec(1.0, ("o",)), 2.0, 0.0, GOING),
    (dec(0.0, ("o",)), 2.0, 0.0, GOING),  # keeps its speed
    (dec(2.5, ("o",)), 0.0, 0.0, GOING),  # starts off
    (dec(-2.5, ("o",)), 2.0, 0.0, YIELDING),  # slows for the other
    (dec(0.0, ("o",)), 0.0, 0.5, YIELDING),  # waits
    (dec(0.0, held=True), 1.0, 0.0, YIELDING),  # held for a vehicle not known yet
    (dec(0.0, ("o",)), 0.0, STALL_S, STALLED),  # mutual yielding that lasts
    (dec(2.5, ("o",)), 0.0, 3.0, STALLED),  # a command it has not carried out for 3 s
    # the safe policy's rules
    (dec(-3.0, note="give way"), 2.0, 0.0, YIELDING),
    (dec(0.0, note="give way"), 0.0, 60.0, YIELDING),  # however long: it knows why it waits
    (dec(0.0, note="keep clear"), 0.0, 60.0, YIELDING),
    (dec(0.0, ("o",), True, "yield"), 0.0, 60.0, YIELDING),  # its turn in a deadlock group
    (dec(2.5, ("o",), note="priority"), 0.0, 5.0, DEADLOCK_BREAKING),
    (dec(-1.0, note="priority"), 3.0, 0.0, DEADLOCK_BREAKING),
    (dec(-5.0, ("o",), note="filter"), 3.0, 0.0, YIELDING),
    (dec(1.0, note="filter"), 3.0, 0.0, GOING),
    (dec(0.0, note="filter"), 0.0, STALL_S, STALLED),
])
def test_a_decision_and_progress_make_one_state(d, speed, still, state):
    assert decision_state(d, speed, still) == state


@given(st.floats(-20, 20), st.lists(st.sampled_from("abc"), max_size=3), st.booleans(),
       st.sampled_from(sorted(KNOWN_NOTES) + ["a rule of tomorrow"]), st.floats(0, 30),
       st.floats(0, 100))
def test_every_decision_has_one_of_the_states_and_only_free_is_out_of_a_game(
        accel, partners, held, note, speed, still):
    d = dec(accel, tuple(partners), held, note)
    s = decision_state(d, speed, still)
    assert s in DECISION_STATES
    assert (s == FREE) == (not engaged(d) and note != "priority")


def test_the_tracker_says_only_what_changed_and_times_a_standstill_in_a_game():
    t = DecisionStates()
    waiting = dec(0.0, ("o",))
    assert t.update("a", 0.0, dec(1.0), 2.0) == FREE
    assert t.update("a", 0.1, dec(1.0), 2.0) is None  # unchanged: nothing to write
    assert t.update("a", 0.2, dec(-1.0, ("o",)), 0.5) == YIELDING
    states = [t.update("a", round(0.3 + 0.1 * k, 1), waiting, 0.0) for k in range(12)]
    # it stands from 0.3 s: stalled once it has stood STALL_S, at 1.3 s, said once
    assert states == [None] * 10 + [STALLED, None]
    assert t.state("a") == STALLED
    assert t.update("a", 1.5, dec(2.0, ("o",)), REST_SPEED_MPS) == GOING  # it moves: timer off
    assert t.update("a", 1.6, waiting, 0.0) == YIELDING  # a new standstill starts at 0
    # standing while free does not count toward a stall in a game
    t.update("b", 0.0, dec(0.0), 0.0)
    assert t.update("b", 5.0, waiting, 0.0) == YIELDING


def test_vehicles_that_left_are_forgotten():
    t = DecisionStates()
    for v in "abc":
        t.update(v, 0.0, dec(1.0), 1.0)
    t.keep_only({"b"})
    assert len(t) == 1 and t.state("a") is None and t.state("b") == FREE


def _notes_written() -> set[str]:
    """Every string a rule of gt_plugin/control assigns to a draft's ``note``."""
    notes = set()
    for f in (ROOT / "gt_plugin" / "control").glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant):
                if any(isinstance(t, ast.Attribute) and t.attr == "note" for t in node.targets):
                    notes.add(node.value.value)
    return notes


def test_every_note_a_rule_writes_is_a_known_state():
    written = _notes_written()
    assert {"yield", "priority", "give way", "keep clear", "filter"} <= written
    assert written <= KNOWN_NOTES, "a new note: say which state it shows in measure/states.py"


def test_a_wait_a_rule_explains_does_not_count_toward_a_stall():
    t = DecisionStates()
    for k in range(50):  # 5 s waiting its turn in a deadlock group
        t.update("a", 0.1 * k, dec(0.0, ("o",), True, "yield"), 0.0)
    assert t.state("a") == YIELDING
    assert t.update("a", 5.0, dec(2.5, ("o",)), 0.0) == GOING  # its turn: it starts off
