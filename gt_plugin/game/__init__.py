"""The pure game core: prediction, costs and the Nash / Stackelberg solvers.

Imports numpy and numba only; no simulator, no I/O.
"""

from gt_plugin.game.params import PARAM_FIELDS, TANH_SATURATION, GameParams, VehicleState
from gt_plugin.game.nplayer import (MAX_PASSES, NSolution, PairConflict, solve_nash_n,
                                    solve_stackelberg_n)
from gt_plugin.game.reference import (reference_nash, reference_nash_n, reference_player_cost_n,
                                      reference_potential_n, reference_stackelberg,
                                      reference_stackelberg_n)
from gt_plugin.game.solution import JointDecision
from gt_plugin.game.solvers import (free_action, nash_action, solve_nash, solve_stackelberg,
                                    stackelberg_action, warm_up)

__all__ = [
    "PARAM_FIELDS",
    "TANH_SATURATION",
    "GameParams",
    "VehicleState",
    "JointDecision",
    "nash_action",
    "free_action",
    "warm_up",
    "stackelberg_action",
    "solve_nash",
    "solve_stackelberg",
    "reference_nash",
    "reference_stackelberg",
    "PairConflict",
    "NSolution",
    "MAX_PASSES",
    "solve_nash_n",
    "solve_stackelberg_n",
    "reference_player_cost_n",
    "reference_potential_n",
    "reference_nash_n",
    "reference_stackelberg_n",
]
