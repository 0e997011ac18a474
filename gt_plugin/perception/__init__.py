"""Perception: what each game vehicle can know, in one type, and the one function that turns it
into the vehicle's view (:func:`view_of`); the one registration of a game vehicle.

Pure: the control layer, geometry and specs only.
"""

from gt_plugin.perception.knowledge import (PAIR_KNOWS, QCAR_LINK_KNOWS, SUMO_KNOWS, EgoKnowledge,
                                            Knows, Sighting)
from gt_plugin.perception.scene import (BLOCKING_SPEED_MPS, LinkScene, Look, Meeting, PairScene,
                                        PathScene, Scene, WorldReads)
from gt_plugin.perception.vehicles import GameVehicle, register_game_vehicle
from gt_plugin.perception.views import view_of

__all__ = ["Knows", "SUMO_KNOWS", "QCAR_LINK_KNOWS", "PAIR_KNOWS", "Sighting", "EgoKnowledge",
           "Meeting", "Look", "Scene", "WorldReads", "LinkScene", "PathScene", "PairScene",
           "BLOCKING_SPEED_MPS", "GameVehicle", "register_game_vehicle", "view_of"]
