"""What a game vehicle is doing, in one word: a closed set of states derived from its decisions.

Pure (no simulator). The states, in the order of the legend (``docs/sumo.md``):

- :data:`FREE`: no game and no rule beyond the paper's acts on it: it drives alone (its desired
  speed; behind a vehicle on its lane or at a red light this is SUMO's business, not a game's);
- :data:`GOING`: in a game (partners, or held for one, or a rule beyond the paper's acted) and
  not slowing for it: it accelerates, keeps its speed, or starts off;
- :data:`YIELDING`: in a game and slowing or waiting for it: a negative command, a zero command
  at a standstill, held, giving way to a world driver with right of way (``note = "give way"``),
  keeping a junction clear (``"keep clear"``), waiting at its stop line where SUMO would hold
  it inside in another way (``"wait outside"``), dropping back to let a car change lanes in
  ahead of it (``"let in"``), or waiting its turn in a deadlock group (``"yield"``);
- :data:`STALLED`: it has stood still in a game for :data:`STALL_S` or longer and no rule says
  why it waits (the paper's mutual yielding that lasts, or a command SUMO does not let it carry
  out); a vehicle that gives way, keeps a junction clear or waits its turn is yielding, however
  long it stands;
- :data:`DEADLOCK_BREAKING`: it goes first out of a deadlock (the safe policy's
  ``note = "priority"``).

:func:`decision_state` is the rule; :class:`DecisionStates` keeps, per vehicle, how long it has
stood still in a game and the last state, and says only when a state changes (a display writes
nothing else).
"""

from __future__ import annotations

from typing import Container, Final

from gt_plugin.control.views import REST_SPEED_MPS, Decision

__all__ = ["FREE", "GOING", "YIELDING", "STALLED", "DEADLOCK_BREAKING", "DECISION_STATES",
           "STALL_S", "KNOWN_NOTES", "engaged", "decision_state", "DecisionStates"]

FREE: Final = "free"
GOING: Final = "going"
YIELDING: Final = "yielding"
STALLED: Final = "stalled"
DEADLOCK_BREAKING: Final = "deadlock-breaking"
DECISION_STATES: Final = (FREE, GOING, YIELDING, STALLED, DEADLOCK_BREAKING)

# [s] a standstill in a game this long is a stall: the safe policy's default deadlock wait
# (LivenessOptions.wait_s), after which it would break the deadlock
STALL_S: Final = 1.0

# the notes of a rule that waits
_WAITS: Final = frozenset({"yield", "give way", "keep clear", "wait outside", "let in"})
_PRIORITY: Final = "priority"
# every note a policy's rules write (a test reads the rules for them); another is still engaged
KNOWN_NOTES: Final = frozenset({"", _PRIORITY, "filter"}) | _WAITS


def engaged(decision: Decision) -> bool:
    """Whether a decision was taken in a game: partners, held for one, or a rule beyond the
    paper's acted on it (its ``note``)."""
    return bool(decision.partners) or decision.held or bool(decision.note)


def decision_state(decision: Decision, speed_mps: float, still_s: float) -> str:
    """The state of a vehicle that took ``decision`` (module docstring).

    Parameters
    ----------
    decision
        What its policy chose.
    speed_mps
        Its speed when it decided [world m/s] (below ``REST_SPEED_MPS`` it stands).
    still_s
        How long it has stood still in a game so far [s] (0 if it moves or is free).

    Returns
    -------
    str
        One of :data:`DECISION_STATES`.
    """
    a, partners, held, _, note = decision
    if note == _PRIORITY:
        return DEADLOCK_BREAKING
    if not (partners or held or note):  # engaged(decision), inline: this runs every step
        return FREE
    waits = note in _WAITS
    if not waits and still_s >= STALL_S - 1e-9:
        return STALLED
    if waits or held or a < 0.0 or (a <= 0.0 and speed_mps < REST_SPEED_MPS):
        return YIELDING
    return GOING


class DecisionStates:
    """Each vehicle's state as its decisions come, reported only when it changes.

    Memory per vehicle: since when it stands still in a game with no rule saying why it waits
    (a wait a rule explains, such as its turn in a deadlock group, does not count toward a stall),
    and its last state. Vehicles that left are dropped with :meth:`keep_only`.
    """

    __slots__ = ("_since", "_last")

    def __init__(self) -> None:
        self._since: dict[str, float] = {}
        self._last: dict[str, str] = {}

    def update(self, vehicle_id: str, time_s: float, decision: Decision,
               speed_mps: float) -> str | None:
        """One decision of a vehicle at ``time_s`` [s] with its speed then [world m/s].

        Returns
        -------
        str or None
            Its new state, or None if it is the state it had.
        """
        _, partners, held, _, note = decision
        since = self._since
        if not (partners or held or note):  # alone: the common case, kept short (every step)
            if since:
                since.pop(vehicle_id, None)
            state: str = FREE
        else:
            if speed_mps < REST_SPEED_MPS and note not in _WAITS:
                still = time_s - since.setdefault(vehicle_id, time_s)
            else:
                since.pop(vehicle_id, None)
                still = 0.0
            state = decision_state(decision, speed_mps, still)
        last = self._last
        if last.get(vehicle_id) == state:
            return None
        last[vehicle_id] = state
        return state

    def state(self, vehicle_id: str) -> str | None:
        """The vehicle's last state (None before its first decision)."""
        return self._last.get(vehicle_id)

    def keep_only(self, present: Container[str]) -> None:
        """Forget every vehicle not in ``present``."""
        for vid in [v for v in self._last if v not in present]:
            del self._last[vid]
            self._since.pop(vid, None)

    def __len__(self) -> int:
        return len(self._last)
