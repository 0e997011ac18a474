"""As Quanser's qvl.qcar2.QLabsQCar2 (Quanser_Interactive_Labs_Resources python/qvl/qcar2.py,
actor.py): spawn_id's status (0, or 2 for an actor number in use), the state tuples of
set_velocity_and_request_state and get_world_transform, possess. Places and moves actors in the
stand-in world's units (standin_world.WORLD_UNITS_PER_M)."""

import standin_world as W


class QLabsQCar2:
    ID_QCAR = 161
    CAMERA_TRAILING = 7

    def __init__(self, qlabs, verbose=False):
        self.actorNumber = None

    def spawn_id(self, actorNumber, location=[0, 0, 0], rotation=[0, 0, 0], scale=[1, 1, 1],
                 configuration=0, waitForConfirmation=True):
        W.CALLS.append(("spawn_id", actorNumber, list(location), list(rotation), list(scale),
                        configuration, waitForConfirmation))
        if actorNumber in W.ACTORS:
            return 2
        W.ACTORS[actorNumber] = {"location": list(location), "rotation": list(rotation),
                                 "progress": 0.0, "speed": 0.0}
        self.actorNumber = actorNumber
        return 0

    def set_velocity_and_request_state(self, forward, turn, headlights, leftTurnSignal,
                                       rightTurnSignal, brakeSignal, reverseSignal):
        W.CALLS.append(("set_velocity_and_request_state", self.actorNumber, forward, turn))
        if self.actorNumber not in W.ACTORS:  # QLabs does not answer: status False, zeros
            return False, [0, 0, 0], [0, 0, 0], False, False
        W.ACTORS[self.actorNumber]["speed"] = forward
        loc, rot = W.pose(self.actorNumber)
        return True, loc, rot, False, False

    def get_world_transform(self):
        if self.actorNumber not in W.ACTORS:
            return False, [0, 0, 0], [0, 0, 0], [0, 0, 0]
        loc, rot = W.pose(self.actorNumber)
        return True, loc, rot, [0.1, 0.1, 0.1]

    def possess(self, camera=7):
        W.CALLS.append(("possess", self.actorNumber, camera))
        return True
