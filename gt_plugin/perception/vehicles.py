"""One registration of a game vehicle, for every stage: its spec, policy, limits and braking.

Pure. A stage reads a vehicle's ``gt.*`` keys (or a scenario case's vehicle) into a
:class:`~gt_plugin.specs.GameSpec` and registers it here once; what the vehicle then is
(:class:`GameVehicle`) is the same whatever the stage: its policy built from the registry with
the policy's options, its acceleration limits, the scale of its world, and how its drivetrain
brakes where its policy uses that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from gt_plugin.control import VehiclePolicy, make_policy, policy_kind
from gt_plugin.specs import GameSpec, check_step

__all__ = ["GameVehicle", "register_game_vehicle"]


@dataclass(frozen=True)
class GameVehicle:
    """A registered game vehicle.

    Attributes
    ----------
    vehicle_id
        Who it is.
    spec
        Its controller, role, parameters and policy.
    policy
        Its policy (with its rules' memory).
    max_accel_mps2, max_decel_mps2
        Its limits [world m/s^2] (its vType's; inf where the stage sets none).
    scale
        World metres per controller metre.
    brake_delay_s, brake_decel_mps2
        How its drivetrain carries out full braking, for a policy that uses it (else 0 and inf).
    """

    vehicle_id: str
    spec: GameSpec
    policy: VehiclePolicy
    max_accel_mps2: float
    max_decel_mps2: float
    scale: float
    brake_delay_s: float = 0.0
    brake_decel_mps2: float = math.inf

    @property
    def declared(self) -> tuple[str, str]:
        """What it declares of itself to the others: its role ('' for none) and its policy."""
        return (self.spec.role if self.spec.role != "-" else "", self.spec.policy)


def register_game_vehicle(vehicle_id: str, spec: GameSpec, step_s: float, scale: float,
                          limits: tuple[float, float] = (math.inf, math.inf),
                          braking: Callable[[GameSpec], tuple[float, float]] | None = None
                          ) -> GameVehicle:
    """Register one game vehicle.

    Parameters
    ----------
    vehicle_id
        Who it is (named in errors).
    spec
        What it is (from its ``gt.*`` keys or a scenario case).
    step_s
        The world's step [s]: the controller's ``dt_s`` must be it.
    scale
        World metres per controller metre.
    limits
        Its (accel, decel) [world m/s^2].
    braking
        ``spec -> (delay [s], deceleration [world m/s^2])`` of its drivetrain's full braking, where
        the stage measures it; asked only for a policy that uses estimates.

    Raises
    ------
    SpecError
        Its ``dt_s`` is not the world's step (naming the vehicle and the fix).
    """
    check_step(spec, step_s, f"vehicle {vehicle_id!r}")
    policy = make_policy(spec.policy, spec.build(), spec.policy_options)
    delay, decel = 0.0, math.inf
    if braking is not None and policy_kind(spec.policy).uses_estimates:
        delay, decel = braking(spec)
    return GameVehicle(vehicle_id, spec, policy, limits[0], limits[1], scale, delay, decel)
