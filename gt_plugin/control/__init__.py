"""Control: the controllers, their registry by name, and the policies every stage calls.

Pure: imports the game core only; no simulator, no QCar.
"""

from gt_plugin.control.controllers import (MAX_PLAYERS, ConstantSpeed, Controller, FastThenBrake,
                                           Mutual, NashController, Partner,
                                           StackelbergController)
from gt_plugin.control.policy import (RESOLUTION_DIGITS, Draft, Policy, PolicyOptions, Rule,
                                      VehiclePolicy, paper_rules)
from gt_plugin.control.registry import (CONTROLLER_NAMES, CONTROLLERS, GAME_CONTROLLER_NAMES,
                                        POLICIES, POLICY_NAMES, ROLE_NAMES, ControllerConfig,
                                        ControllerKind, PolicyKind, UnknownControllerError,
                                        UnknownPolicyError, build_controller, controller_kind,
                                        make_policy, policy_kind)
from gt_plugin.control.safe import LivenessOptions, SafeOptions, safe_rules
from gt_plugin.control.safety import SafetyOptions, filter_command
from gt_plugin.control.views import (EXACT, RED_STATES, REST_SPEED_MPS, Decision, EgoView,
                                     Encounter, MutualEncounter, Uncertainty, cleared,
                                     signal_separates)

__all__ = [
    "Controller", "Partner", "Mutual", "MAX_PLAYERS", "NashController", "StackelbergController",
    "ConstantSpeed", "FastThenBrake", "ControllerConfig", "ControllerKind", "CONTROLLERS",
    "CONTROLLER_NAMES", "GAME_CONTROLLER_NAMES", "ROLE_NAMES", "UnknownControllerError",
    "controller_kind", "build_controller", "Encounter", "MutualEncounter", "EgoView", "Decision",
    "PolicyOptions", "VehiclePolicy", "Policy", "Rule", "Draft", "paper_rules", "safe_rules",
    "SafeOptions", "LivenessOptions", "PolicyKind", "POLICIES", "POLICY_NAMES",
    "UnknownPolicyError", "policy_kind", "make_policy", "cleared", "signal_separates",
    "RED_STATES", "REST_SPEED_MPS", "RESOLUTION_DIGITS", "Uncertainty", "EXACT", "SafetyOptions",
    "filter_command",
]
