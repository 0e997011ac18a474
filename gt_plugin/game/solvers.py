"""Public decision functions: the fast path the controllers call every step."""

from __future__ import annotations

from gt_plugin.game.kernels import free_kernel, nash_kernel, stackelberg_kernel
from gt_plugin.game.params import GameParams, VehicleState
from gt_plugin.game.solution import JointDecision

__all__ = ["solve_nash", "solve_stackelberg", "nash_action", "stackelberg_action", "free_action", "warm_up"]


def solve_nash(ego: VehicleState, other: VehicleState, params: GameParams) -> JointDecision:
    """Algorithm 1: the joint minimiser of the exact weighted potential.

    Parameters
    ----------
    ego, other
        The two players' states; the ego is the outer loop of the tie-break order.
    params
        The game; both players share it in the ego's model.

    Returns
    -------
    JointDecision
        Both actions and the potential at them. The first minimiser in the order of
        ``actions_mps2`` (ego outer, other inner) is returned.
    """
    acts = params.actions_array
    i, j, f = nash_kernel(float(ego.distance_m), float(ego.speed_mps), float(other.distance_m),
                          float(other.speed_mps), params.kernel_scalars, acts, params.horizon_steps)
    return JointDecision(params.actions_mps2[i], params.actions_mps2[j], int(i), int(j), float(f))


def solve_stackelberg(ego: VehicleState, other: VehicleState, params: GameParams,
                      ego_is_leader: bool) -> JointDecision:
    """Algorithm 2: the strong Stackelberg equilibrium, the ego in the role it is given.

    The follower's best response is computed for every leader action; among equal best responses
    the one with the lower leader cost is taken, then the first in ``actions_mps2``. The leader
    takes the first minimiser of its cost.

    Returns
    -------
    JointDecision
        Ego and other actions (whatever their roles) and the leader's cost at the equilibrium.
    """
    leader, follower = (ego, other) if ego_is_leader else (other, ego)
    il, jf, jl = stackelberg_kernel(float(leader.distance_m), float(leader.speed_mps),
                                    float(follower.distance_m), float(follower.speed_mps),
                                    params.kernel_scalars, params.actions_array,
                                    params.horizon_steps)
    acts = params.actions_mps2
    if ego_is_leader:
        return JointDecision(acts[il], acts[jf], int(il), int(jf), float(jl))
    return JointDecision(acts[jf], acts[il], int(jf), int(il), float(jl))


def nash_action(ego: VehicleState, other: VehicleState, params: GameParams) -> float:
    """The ego's Nash (potential-minimising) acceleration [m/s^2]."""
    acts = params.actions_mps2
    i, _, _ = nash_kernel(float(ego.distance_m), float(ego.speed_mps), float(other.distance_m),
                          float(other.speed_mps), params.kernel_scalars, params.actions_array,
                          params.horizon_steps)
    return acts[i]


def stackelberg_action(ego: VehicleState, other: VehicleState, params: GameParams,
                       ego_is_leader: bool) -> float:
    """The ego's strong-Stackelberg acceleration [m/s^2] in its given role."""
    # The kernel directly, without building a JointDecision: this is the per-step hot call.
    if ego_is_leader:
        il, _, _ = stackelberg_kernel(float(ego.distance_m), float(ego.speed_mps),
                                      float(other.distance_m), float(other.speed_mps),
                                      params.kernel_scalars, params.actions_array,
                                      params.horizon_steps)
        return params.actions_mps2[il]
    _, jf, _ = stackelberg_kernel(float(other.distance_m), float(other.speed_mps),
                                  float(ego.distance_m), float(ego.speed_mps),
                                  params.kernel_scalars, params.actions_array, params.horizon_steps)
    return params.actions_mps2[jf]


def free_action(ego: VehicleState, params: GameParams) -> float:
    """The acceleration [m/s^2] minimising the ego's own cost when nobody conflicts with it.

    Speed tracking and effort only: what either game reduces to without a second player.
    """
    i = free_kernel(float(ego.distance_m), float(ego.speed_mps), params.kernel_scalars,
                    params.actions_array, params.horizon_steps)
    return params.actions_mps2[i]


def warm_up(params: GameParams) -> None:
    """Load (or compile, the first time ever) every kernel, so no decision pays for it.

    Call it once before a timed loop. The compiled code is cached on disk by numba; after the
    first run this costs well under a second (see docs/performance.md).
    """
    from gt_plugin.game.nplayer import PairConflict, solve_nash_n, solve_stackelberg_n

    s = VehicleState(1.0, 0.0)
    nash_action(s, s, params)
    stackelberg_action(s, s, params, True)
    free_action(s, params)
    three = (PairConflict(0, 1, 1.0, 1.0, 1.5708), PairConflict(0, 2, 1.0, 1.2, 1.5708))
    solve_nash_n((0.0, 0.0, 0.0), three, params)  # the many-player kernels, for real traffic
    solve_stackelberg_n((0.0, 0.0, 0.0), three, params, True)
