"""What a game vehicle knows when it decides, and what its policy returns (world units).

Pure data. One function builds every :class:`EgoView` from what a stage can know
(:mod:`gt_plugin.perception`); every policy (:mod:`gt_plugin.control.policy`) reads it and returns
a :class:`Decision`. Two predicates every rule shares are here too: :func:`cleared` and
:func:`signal_separates`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["Encounter", "MutualEncounter", "Uncertainty", "EXACT", "EgoView", "Decision",
           "cleared", "signal_separates", "RED_STATES", "REST_SPEED_MPS"]

RED_STATES = frozenset("ru")  # SUMO link states that stop a vehicle at its light (red, red-yellow)
REST_SPEED_MPS = 0.1  # world units: below this a vehicle stands still (SUMO's "halting" speed)
BAND_M = 2.0  # [m] a band holds centrelines closer than this: two 1.8 m wide cars may touch


class Encounter(NamedTuple):
    """One vehicle whose path crosses the ego's ahead, as the ego knows it (world units).

    Attributes
    ----------
    other_id
        The other vehicle.
    ego_distance_m
        The ego's centre to the conflict point along its own path [m]; negative once past it.
    other_distance_m, other_speed_mps
        The other's centre to the same point along its path [m], and its speed [m/s]; NaN while
        ``known`` is False.
    crossing_angle_rad
        Angle between the two travel directions at the conflict point [rad].
    other_length_m, other_width_m
        The other's footprint [m].
    known
        False while the ego has no state of the other yet (hil: no message has arrived).
    ego_major, other_major
        Whether each one's link through the junction has priority in SUMO (None: not known).
    ego_signal, other_signal
        Each one's link state at a traffic light ('' where no light controls it).
    ego_inside, other_inside
        Each one has entered the junction.
    other_is_game
        The other decides with a game controller too (False: the world drives it, e.g. one of
        SUMO's own vehicles or a scripted obstacle).
    other_keeps_rules
        The world drives it and it gives way by the world's right of way (SUMO's own drivers do;
        a vehicle told to ignore its foes does not).
    other_role, other_policy
        A game vehicle's Stackelberg role (``leader``, ``follower``, ``auto``; '' for none or not
        known) and its policy's name ('' if not known): declared once, as a QCar 2 would send it
        over the link with its first message.
    ego_band_m, other_band_m
        (before, after) the conflict point along each path over which the two lanes' centrelines
        are close (the network's own shapes; None: straight lines, as on the ideal stage).
    other_across_path, ego_across_path
        For a vehicle standing still: whether its footprint, where it stands, is across the other
        one's path on the way through this conflict (measured from the poses where the stage has
        them; None: not measured, the bands stand in).
    ego_entry_m
        The ego's centre to the start of the junction where they meet [m] (its stop line there;
        None where the stage has no network).
    other_wait_m
        The other's centre to the place inside the junction where the world holds it while its
        link must give way (SUMO's internal junction on a turn that waits inside) [m]; NaN where
        its way through has none, or the stage does not know.
    ego_seen
        Whether the other sees the ego (False where the stage shows each vehicle only some of the
        others: SUMO's loop indexes only the front approacher of each lane). A vehicle the other
        does not see cannot count on it to keep out of its way.
    merges
        The two ways end on one lane (a merge; False where the stage does not know): past the
        point one follows the other.
    ego_wait_m
        The ego's centre to the place inside the junction where the world holds it while its own
        link must give way (as ``other_wait_m``) [m]; NaN where its way has none, or the stage
        does not know.
    ego_waits_for_other
        At the place inside the junction where the world holds the ego (``ego_wait_m``), it
        holds it for vehicles approaching on the other's link (SUMO's own foes of that internal
        junction), whatever the links' major/minor letters say; False where its link has no such
        place, or the stage does not know.
    other_gives_way
        The world's right of way makes the other's link give way to the ego's, and not the other
        way round, neither link under a light (SUMO's own foes of each link: finer than the
        major/minor letters, which leave a minor link against a minor one open); False where
        not, or the stage does not know.
    other_waits_for_ego
        At the place inside the junction where the world holds the other (``other_wait_m``),
        it holds it for vehicles approaching on the ego's link (``ego_waits_for_other`` the
        other way round); False where its link has no such place, or the stage does not know.
    other_follows_ego
        The two ways merge, the ego is inside the junction, and the world names the ego as the
        vehicle this driver of the world follows (its leader, directly or through the vehicles
        between them): its car-following keeps it behind the ego; False where not, or the
        stage does not know.
    """

    other_id: str
    ego_distance_m: float
    other_distance_m: float
    other_speed_mps: float
    crossing_angle_rad: float
    other_length_m: float
    other_width_m: float
    known: bool = True
    ego_major: bool | None = None
    other_major: bool | None = None
    ego_signal: str = ""
    other_signal: str = ""
    other_inside: bool = False
    other_is_game: bool = True
    ego_inside: bool = False
    other_keeps_rules: bool = False
    other_role: str = ""
    other_policy: str = ""
    ego_band_m: tuple[float, float] | None = None
    other_band_m: tuple[float, float] | None = None
    other_across_path: bool | None = None
    ego_across_path: bool | None = None
    ego_entry_m: float | None = None
    other_wait_m: float = math.nan
    ego_seen: bool = True
    merges: bool = False
    ego_wait_m: float = math.nan
    ego_waits_for_other: bool = False
    other_gives_way: bool = False
    other_waits_for_ego: bool = False
    other_follows_ego: bool = False


class MutualEncounter(NamedTuple):
    """A conflict between two of the ego's encounters (world units): where two others meet."""

    a_id: str
    b_id: str
    a_distance_m: float
    b_distance_m: float
    crossing_angle_rad: float


class Uncertainty(NamedTuple):
    """What a vehicle does not know of the states in its view, as bounds (world units).

    Attributes
    ----------
    own_position_m, own_speed_mps
        Bounds on the error of its own position along its path and of its speed.
    other_position_m, other_speed_mps
        Bounds on the error of the other vehicles' reported positions and speeds.
    latency_s
        Age of the other vehicles' reports.
    """

    own_position_m: float = 0.0
    own_speed_mps: float = 0.0
    other_position_m: float = 0.0
    other_speed_mps: float = 0.0
    latency_s: float = 0.0


EXACT = Uncertainty()  # the SUMO and ideal stages: every state is known exactly


class EgoView(NamedTuple):
    """Everything a game vehicle knows when it decides (world units).

    Attributes
    ----------
    vehicle_id
        The ego.
    speed_mps
        Its speed [m/s] (measured or estimated).
    length_m, width_m
        Its footprint [m].
    scale
        World metres per controller metre (10 for the QCar's 1/10 scale in a full-scale SUMO
        network); time is not scaled.
    max_accel_mps2, max_decel_mps2
        Its acceleration limits [m/s^2, both > 0] (its vType's accel and decel).
    encounters
        The vehicles whose paths cross its own ahead.
    mutual
        Conflicts between two of those vehicles.
    time_s
        When it decides [s] (NaN where nobody needs it).
    v_desired_mps
        Its desired speed from the world [m/s] (the lane's limit times its speed factor), for a
        vehicle whose parameter set asks for it; None: the game's own.
    junction_ahead_m
        Its centre's distance to the start of the next junction it has not entered [m] (inf: none
        within reach).
    exit_room_m
        The free length beyond that junction's exit before the vehicle ahead [m] (inf: no vehicle
        ahead within sight), a slow one, or one on the ego's link that may be held at its
        internal junction where the ego would queue behind it beside a merging way (there: the
        room it would leave).
    diverging_gap_m
        The gap from its front to the rear of a vehicle that left its approach lane ahead of it on
        another link and is still in its way (the two links have not separated yet) [m]; inf if
        none. SUMO's car-following does not see such a vehicle under speed mode 55. Only one on
        that lane, or with its front past the junction's start, counts: one still upstream on
        another lane meets the vehicle first where their ways merge (an encounter there).
    uncertainty
        Bounds on what it does not know (the hil stage's sensing); exact elsewhere. The paper
        policy ignores it; ``safe`` accounts for it.
    brake_delay_s, brake_decel_mps2
        How its drivetrain carries out full braking: it stops within ``v * brake_delay_s +
        v**2 / (2 * brake_decel_mps2)`` (the hil stage measures its QCar's); 0 and inf where the
        command is carried out as given (SUMO). The paper policy ignores them.
    diverging_speed_mps
        The speed of the vehicle ``diverging_gap_m`` is measured to [m/s]; NaN if none. The
        paper policy ignores it.
    v_max_mps
        The fastest the world lets it drive from here through the junctions within its reach
        [m/s] (SUMO caps a commanded speed at the lane's limit times the vehicle's speed factor:
        a turn's internal lane is often far slower than the approach); inf where none binds.
        The paper policy ignores it.
    swap_room_m
        Before a junction, with a lane change still to make onto the approach lane its path
        takes: the gap from its front to the rear of a vehicle beside or ahead of it on that
        lane that must change onto the ego's lane [m] (negative while they overlap); inf if none,
        or if the ego is the one ahead. The paper policy ignores it.
    """

    vehicle_id: str
    speed_mps: float
    length_m: float
    width_m: float
    scale: float
    max_accel_mps2: float = math.inf
    max_decel_mps2: float = math.inf
    encounters: tuple[Encounter, ...] = ()
    mutual: tuple[MutualEncounter, ...] = ()
    time_s: float = math.nan
    v_desired_mps: float | None = None
    junction_ahead_m: float = math.inf
    exit_room_m: float = math.inf
    diverging_gap_m: float = math.inf
    uncertainty: Uncertainty = EXACT
    brake_delay_s: float = 0.0
    brake_decel_mps2: float = math.inf
    diverging_speed_mps: float = math.nan
    v_max_mps: float = math.inf
    swap_room_m: float = math.inf


class Decision(NamedTuple):
    """What the policy chose (world units).

    Attributes
    ----------
    accel_mps2
        The commanded acceleration [m/s^2], within the vehicle's limits.
    partners
        The vehicles it played with this step.
    held
        Capped at 0 because a vehicle in conflict was not known yet.
    nearest_m
        Its distance to the nearest conflict point it played for [m]; NaN if none.
    note
        What a policy beyond the paper's did ('' for nothing), e.g. ``priority``.
    """

    accel_mps2: float
    partners: tuple[str, ...]
    held: bool
    nearest_m: float
    note: str = ""


def cleared(view: EgoView, e: Encounter) -> bool:
    """Whether the ego or the other has cleared their conflict point (no game left between them):
    its centre past the point by half its own length plus half the other's width."""
    return (e.ego_distance_m < -(view.length_m + e.other_width_m) / 2
            or e.other_distance_m < -(e.other_length_m + view.width_m) / 2)


def signal_separates(e: Encounter) -> bool:
    """Whether a red (or red-yellow) light keeps the pair apart: either one faces it and has not
    entered the junction yet."""
    return (e.other_signal in RED_STATES and not e.other_inside) or \
        (e.ego_signal in RED_STATES and not e.ego_inside)
