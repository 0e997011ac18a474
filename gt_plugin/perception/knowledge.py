"""What a stage's game vehicles can know: the capability flags, and each vehicle as another sees it.

Pure data. A stage states what its vehicles know in a :class:`Knows` (what it cannot know is a
False here, not a default left in a view), and describes every vehicle an ego may meet as a
:class:`Sighting` (its state with the state's age and error bounds where the stage has them)
and the ego itself as an :class:`EgoKnowledge`. :func:`gt_plugin.perception.views.view_of` turns
them, with the stage's geometry (:mod:`gt_plugin.perception.scene`), into the ego's view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

__all__ = ["Knows", "SUMO_KNOWS", "QCAR_LINK_KNOWS", "PAIR_KNOWS", "Sighting", "EgoKnowledge"]


@dataclass(frozen=True)
class Knows:
    """What a stage's game vehicles know beyond the others' states (False: nothing of it reaches
    the view, on purpose).

    Attributes
    ----------
    right_of_way
        The network's major and minor links, and whether a driver of the world gives way by them
        (SUMO's junction model).
    signals
        The state of each link at a traffic light.
    occupancy
        Who has entered a junction.
    lane_shapes
        The stretch around each conflict point where the two lanes' centrelines are close, from
        the lanes' own shapes.
    exit_room
        The next junction ahead and the room beyond its exit (the vehicle ahead past it).
    approach_lane
        A vehicle that left the ego's approach lane on another link and is still in its way, and
        one beside it that must change onto the ego's lane while the ego must change onto its.
    desired_speed
        The world's desired speed for the ego (its lane's limit times its speed factor).
    poses
        Every vehicle's footprint where it is: whether one standing still is across another's
        path is measured, not taken from the lanes' bands.
    """

    right_of_way: bool
    signals: bool
    occupancy: bool
    lane_shapes: bool
    exit_room: bool
    approach_lane: bool
    desired_speed: bool
    poses: bool = False


# SUMO: the network and the simulation tell a game vehicle all of it
SUMO_KNOWS = Knows(True, True, True, True, True, True, True, True)
# a QCar 2 (the hil and qlabs stages, as the paper's cars): its own estimate and what the link
# carries, the others' states, their ages and bounds, and each car's declared role and policy;
# the paper's QCars use no map rules, and nothing else reaches the view
QCAR_LINK_KNOWS = Knows(False, False, False, False, False, False, False)
# the ideal stage: two straight paths and their states, no network
PAIR_KNOWS = Knows(False, False, False, False, False, False, False)


class Sighting(NamedTuple):
    """Another vehicle as the ego knows it (world units).

    Attributes
    ----------
    vehicle_id
        Who it is.
    known
        False while the ego has no state of it yet (hil: before its first message).
    s_m, speed_mps
        Its centre's arc length along its own path [m] and its speed [m/s]; NaN while unknown.
    length_m, width_m
        Its footprint [m].
    lane_id
        Its lane ('' where the stage does not place it on one).
    is_game
        It decides with a game controller too.
    keeps_rules
        The world drives it and it gives way by the world's right of way.
    role, policy
        A game vehicle's declared Stackelberg role and policy ('' for none or not known).
    age_s, position_bound_m, speed_bound_mps
        The age of its state and bounds on the error of its position and speed (0: exact).
    """

    vehicle_id: str
    known: bool
    s_m: float
    speed_mps: float
    length_m: float
    width_m: float
    lane_id: str = ""
    is_game: bool = False
    keeps_rules: bool = False
    role: str = ""
    policy: str = ""
    age_s: float = 0.0
    position_bound_m: float = 0.0
    speed_bound_mps: float = 0.0


class EgoKnowledge(NamedTuple):
    """A game vehicle as it knows itself (world units).

    Attributes
    ----------
    vehicle_id
        The ego.
    s_m, speed_mps
        Its centre along its path [m] and its speed [m/s], measured or estimated.
    length_m, width_m
        Its footprint [m].
    max_accel_mps2, max_decel_mps2
        Its limits [m/s^2] (its vType's).
    lane_id
        Its lane ('' where not known).
    position_bound_m, speed_bound_mps
        Bounds on its own estimate's errors (0: exact).
    brake_delay_s, brake_decel_mps2
        How its drivetrain carries out full braking (0 and inf: as commanded).
    v_desired_mps
        Its desired speed from the world, if its parameters ask for it (else None).
    reach_m
        How far ahead it looks for junctions [m] (inf: every junction of its path).
    v_max_mps
        The fastest the world lets it drive from here through the junctions within its reach
        [m/s] (SUMO: the lowest lane limit times its speed factor); inf where none binds.
    """

    vehicle_id: str
    s_m: float
    speed_mps: float
    length_m: float
    width_m: float
    max_accel_mps2: float = math.inf
    max_decel_mps2: float = math.inf
    lane_id: str = ""
    position_bound_m: float = 0.0
    speed_bound_mps: float = 0.0
    brake_delay_s: float = 0.0
    brake_decel_mps2: float = math.inf
    v_desired_mps: float | None = None
    reach_m: float = math.inf
    v_max_mps: float = math.inf
