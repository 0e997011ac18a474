"""Control: the controllers, their registry by name, and the one policy every stage calls.

Pure: imports the game core only; no simulator, no QCar.
"""

from gt_plugin.control.controllers import (ConstantSpeed, Controller, FastThenBrake,
                                           NashController, Partner, StackelbergController)
from gt_plugin.control.policy import (POLICIES, POLICY_NAMES, Decision, EgoView, Encounter,
                                      PaperPolicy, UnknownPolicyError, VehiclePolicy, make_policy)
from gt_plugin.control.registry import (CONTROLLER_NAMES, CONTROLLERS, GAME_CONTROLLER_NAMES,
                                        ROLE_NAMES, ControllerConfig, ControllerKind,
                                        UnknownControllerError, build_controller, controller_kind)

__all__ = [
    "Controller", "Partner", "NashController", "StackelbergController", "ConstantSpeed",
    "FastThenBrake", "ControllerConfig", "ControllerKind", "CONTROLLERS", "CONTROLLER_NAMES",
    "GAME_CONTROLLER_NAMES", "ROLE_NAMES", "UnknownControllerError", "controller_kind",
    "build_controller", "Encounter", "EgoView", "Decision", "VehiclePolicy", "PaperPolicy",
    "POLICIES", "POLICY_NAMES", "UnknownPolicyError", "make_policy",
]
