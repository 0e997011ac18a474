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
- ``approach_lane``: no diverging vehicle to follow, no lane-change partner to let in.

The view's uncertainty: the ego's own bounds, and the largest bounds and age over the states it
holds of the vehicles it meets.
"""

from __future__ import annotations

import math

from gt_plugin.control import EXACT, EgoView, Encounter, Uncertainty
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
            # positional, in Encounter's field order (this is the hot path: keywords cost 3x)
            encounters.append(Encounter(
                o.vehicle_id, m.ego_distance_m, m.other_distance_m, o.speed_mps,  # id, d, d, v
                m.angle_rad, o.length_m, o.width_m, True,  # angle, footprint, known
                m.ego_major if rules else None, m.other_major if rules else None,
                m.ego_signal if signals else "", m.other_signal if signals else "",
                m.other_inside if inside else False,  # other_inside
                o.is_game,  # other_is_game
                m.ego_inside if inside else False,  # ego_inside
                o.keeps_rules if rules and not o.is_game else False,  # other_keeps_rules
                o.role, o.policy,  # other_role, other_policy
                m.ego_band_m if shapes else None, m.other_band_m if shapes else None,
                m.other_across_path, m.ego_across_path,
                m.ego_entry_m if knows.occupancy else None,
                m.other_wait_m if rules and inside else math.nan,
                m.ego_seen, m.merges if shapes else False,
                m.ego_wait_m if rules and inside else math.nan,
                m.ego_waits_for_other if rules and inside else False,
                m.other_gives_way if rules else False,
                m.other_waits_for_ego if rules and inside else False,
                m.other_follows_ego if rules and inside else False))
        else:
            encounters.append(Encounter(o.vehicle_id, m.ego_distance_m, math.nan, math.nan,
                                        m.angle_rad, o.length_m, o.width_m, known=False,
                                        other_is_game=o.is_game))
    uncertainty = EXACT if not (ego.position_bound_m or ego.speed_bound_mps or pos_bound
                                or speed_bound or age) else \
        Uncertainty(ego.position_bound_m, ego.speed_bound_mps, pos_bound, speed_bound, age)
    # positional, in EgoView's field order (the hot path)
    return EgoView(ego.vehicle_id, ego.speed_mps, ego.length_m, ego.width_m, scale,
                   ego.max_accel_mps2, ego.max_decel_mps2, tuple(encounters), look.mutual,
                   time_s, ego.v_desired_mps if knows.desired_speed else None,  # v_desired
                   look.junction_ahead_m if knows.exit_room else math.inf,  # junction_ahead
                   look.exit_room_m if knows.exit_room else math.inf,  # exit_room
                   look.diverging_gap_m if knows.approach_lane else math.inf,  # diverging_gap
                   uncertainty, ego.brake_delay_s, ego.brake_decel_mps2,
                   look.diverging_speed_mps if knows.approach_lane else math.nan,
                   ego.v_max_mps, look.swap_room_m if knows.approach_lane else math.inf)
