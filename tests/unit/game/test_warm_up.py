"""``warm_up`` loads every kernel a decision calls, with the argument types a decision gives it.

numba compiles one specialisation per tuple of argument types, so a kernel that ``warm_up`` skips
(or calls with other types) would be compiled by the first decision that needs it, inside a timed
loop. Recorded here by wrapping each kernel where its caller looks it up (under
``NUMBA_DISABLE_JIT=1`` too, where they are plain functions).
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
import pytest

import gt_plugin.game.nplayer as nplayer
import gt_plugin.game.solvers as solvers
from gt_plugin.game import (GameParams, PairConflict, VehicleState, free_action, nash_action,
                            solve_nash, solve_nash_n, solve_stackelberg, solve_stackelberg_n,
                            stackelberg_action, warm_up)

# (module, name) of every kernel the public solvers call
KERNELS = [(solvers, "nash_kernel"), (solvers, "stackelberg_kernel"), (solvers, "free_kernel"),
           (nplayer, "nash_kernel"), (nplayer, "stackelberg_kernel"),
           (nplayer, "nash_n_kernel"), (nplayer, "stackelberg_n_kernel")]


def _types(args: tuple[Any, ...]) -> tuple[Any, ...]:
    """What numba specialises on: each argument's type (an array's dtype and rank)."""
    return tuple((type(a), a.dtype, a.ndim) if isinstance(a, np.ndarray) else type(a)
                 for a in args)


@pytest.fixture
def calls(monkeypatch: pytest.MonkeyPatch) -> dict[str, set[tuple[Any, ...]]]:
    seen: dict[str, set[tuple[Any, ...]]] = {}

    def spy(name: str, real: Callable[..., Any]) -> Callable[..., Any]:
        def wrapper(*args: Any) -> Any:
            seen.setdefault(name, set()).add(_types(args))
            return real(*args)
        return wrapper

    for module, name in KERNELS:
        monkeypatch.setattr(module, name, spy(name, getattr(module, name)))
    return seen


def _decide_as_the_controllers_do(p: GameParams) -> None:
    """Every public solver the controllers and stages call, both roles, two and three players."""
    ego, other = VehicleState(1.2, 0.3), VehicleState(0.9, 0.25)
    nash_action(ego, other, p)
    solve_nash(ego, other, p)
    for leader in (True, False):
        stackelberg_action(ego, other, p, leader)
        solve_stackelberg(ego, other, p, leader)
    free_action(ego, p)
    pair = [PairConflict(0, 1, 1.2, 0.9, math.pi / 3, 0.5)]
    solve_nash_n([0.3, 0.25], pair, p)
    solve_stackelberg_n([0.3, 0.25], pair, p, True)
    three = pair + [PairConflict(0, 2, 1.0, 1.1, math.pi / 2), PairConflict(1, 2, 0.4, 0.6, 1.0)]
    solve_nash_n([0.3, 0.25, 0.0], three, p)
    for leader in (True, False):
        solve_stackelberg_n([0.3, 0.25, 0.0], three, p, leader)


def test_warm_up_calls_every_kernel_with_the_types_a_decision_uses(calls):
    p = GameParams()
    warm_up(p)
    warmed = {name: set(types) for name, types in calls.items()}
    calls.clear()
    _decide_as_the_controllers_do(p)
    assert set(calls) == {"nash_kernel", "stackelberg_kernel", "free_kernel", "nash_n_kernel",
                          "stackelberg_n_kernel"}
    for name, types in calls.items():  # (nplayer's two-player kernels are the solvers' own)
        assert types <= warmed.get(name, set()), name
