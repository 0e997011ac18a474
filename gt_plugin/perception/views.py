"""The one place a game vehicle's view is built: what its stage can know -> an ``EgoView``.

Pure. Every stage hands :func:`view_of` its scene (the geometry of the step, with what the stage's
vehicles know, :class:`~gt_plugin.perception.knowledge.Knows`) and the ego's knowledge of itself;
no other module builds an :class:`~gt_plugin.control.EgoView` or an
:class:`~gt_plugin.control.Encounter`. A capability the stage does not have leaves its fields at
"not known" here, by the flag, for every rule of every policy alike:

- ``right_of_way``: without it both links' priority is None and no driver of the world is taken
  to keep the rules;
- ``signals``: every signal state '';
- ``occupancy``: nobody is inside a junction;
- ``lane_shapes``: no bands (the straight-line geometry stands in);
- ``exit_room``: no junction ahead, no exit to keep clear;
- ``approach_lane``: no diverging vehicle to follow.

The view's uncertainty: the ego's own bounds, and the largest bounds and age over the states it
holds of the vehicles it meets.
"""

from __future__ import annotations

import math

from gt_plugin.control import EgoView, Encounter, Uncertainty
from gt_plugin.perception.knowledge import EgoKnowledge
from gt_plugin.perception.scene import Look, Scene

__all__ = ["view_of"]


def view_of(scene: Scene, ego: EgoKnowledge, scale: float, time_s: float,
            look: Look | None = None) -> EgoView:
    """What ``ego`` knows this step, as its policy reads it (world units).

    Parameters
    ----------
    scene
        The stage's geometry and the other vehicles as the ego knows them.
    ego
        The ego as it knows itself.
    scale
        World metres per controller metre.
    time_s
        When it decides [s].
    look
        ``scene.look(ego)``, if the stage has already asked (e.g. to check the states' ages).
    """
    knows = scene.knows
    if look is None:
        look = scene.look(ego)
    rules, signals, inside, shapes = (knows.right_of_way, knows.signals, knows.occupancy,
                                      knows.lane_shapes)
    encounters = []
    pos_bound = speed_bound = age = 0.0
    for m in look.meetings:
        o = scene.sighting(m.other_id)
        if o.known:
            pos_bound = max(pos_bound, o.position_bound_m)
            speed_bound = max(speed_bound, o.speed_bound_mps)
            age = max(age, o.age_s)
            encounters.append(Encounter(
                other_id=o.vehicle_id, ego_distance_m=m.ego_distance_m,
                other_distance_m=m.other_distance_m, other_speed_mps=o.speed_mps,
                crossing_angle_rad=m.angle_rad, other_length_m=o.length_m,
                other_width_m=o.width_m, known=True,
                ego_major=m.ego_major if rules else None,
                other_major=m.other_major if rules else None,
                ego_signal=m.ego_signal if signals else "",
                other_signal=m.other_signal if signals else "",
                other_inside=m.other_inside if inside else False, other_is_game=o.is_game,
                ego_inside=m.ego_inside if inside else False,
                other_keeps_rules=o.keeps_rules if rules and not o.is_game else False,
                other_role=o.role, other_policy=o.policy,
                ego_band_m=m.ego_band_m if shapes else None,
                other_band_m=m.other_band_m if shapes else None))
        else:
            encounters.append(Encounter(o.vehicle_id, m.ego_distance_m, math.nan, math.nan,
                                        m.angle_rad, o.length_m, o.width_m, known=False,
                                        other_is_game=o.is_game))
    uncertainty = Uncertainty(ego.position_bound_m, ego.speed_bound_mps, pos_bound,
                              speed_bound, age)
    return EgoView(
        vehicle_id=ego.vehicle_id, speed_mps=ego.speed_mps, length_m=ego.length_m,
        width_m=ego.width_m, scale=scale, max_accel_mps2=ego.max_accel_mps2,
        max_decel_mps2=ego.max_decel_mps2, encounters=tuple(encounters), mutual=look.mutual,
        time_s=time_s, v_desired_mps=ego.v_desired_mps if knows.desired_speed else None,
        junction_ahead_m=look.junction_ahead_m if knows.exit_room else math.inf,
        exit_room_m=look.exit_room_m if knows.exit_room else math.inf,
        diverging_gap_m=look.diverging_gap_m if knows.approach_lane else math.inf,
        uncertainty=uncertainty, brake_delay_s=ego.brake_delay_s,
        brake_decel_mps2=ego.brake_decel_mps2)
