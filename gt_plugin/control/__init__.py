"""Control: the controllers, their registry by name, and the one policy every stage calls.

Pure: imports the game core only; no simulator, no QCar.
"""

from gt_plugin.control.controllers import (MAX_PLAYERS, ConstantSpeed, Controller, FastThenBrake,
                                           Mutual, NashController, Partner,
                                           StackelbergController)
from gt_plugin.control.safe import LivenessOptions, SafePolicy
from gt_plugin.control.safety import SafetyOptions, filter_command
from gt_plugin.control.policy import (EXACT, RED_STATES, REST_SPEED_MPS, Decision, EgoView,
                                      Encounter, MutualEncounter, PaperPolicy, PolicyOptions,
                                      Uncertainty, VehiclePolicy, cleared, reach_m)
from gt_plugin.control.registry import (CONTROLLER_NAMES, CONTROLLERS, GAME_CONTROLLER_NAMES,
                                        POLICIES, POLICY_NAMES, ROLE_NAMES, ControllerConfig,
                                        ControllerKind, UnknownControllerError,
                                        UnknownPolicyError, build_controller, controller_kind,
                                        make_policy)

__all__ = [
    "Controller", "Partner", "Mutual", "MAX_PLAYERS", "NashController", "StackelbergController",
    "ConstantSpeed", "FastThenBrake", "ControllerConfig", "ControllerKind", "CONTROLLERS",
    "CONTROLLER_NAMES", "GAME_CONTROLLER_NAMES", "ROLE_NAMES", "UnknownControllerError",
    "controller_kind", "build_controller", "Encounter", "MutualEncounter", "EgoView", "Decision",
    "PolicyOptions", "VehiclePolicy", "PaperPolicy", "SafePolicy", "LivenessOptions", "POLICIES",
    "POLICY_NAMES", "UnknownPolicyError", "make_policy", "cleared", "reach_m", "RED_STATES",
    "REST_SPEED_MPS", "Uncertainty", "EXACT", "SafetyOptions", "filter_command",
]
