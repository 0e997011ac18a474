"""Which fast-then-brake profile gives the hardware cases 4C, 4D and 4E at once? (ideal stage)

The obstacle of ``scenarios/paper_hardware.toml`` cruises at 0.6 m/s and brakes at 1 m/s^2; this
sweeps where it comes to rest (its centre's distance before the conflict point) and prints each
case's outcome. The paper: 4C and 4D stay stopped (deadlock), the 4E leader goes (ego_first).

    python -m scripts.obstacle_profile_sweep
"""

from __future__ import annotations

import dataclasses

from gt_plugin.data import scenario_path
from gt_plugin.scenario import build_controller, load_cases
from gt_plugin.stages.ideal import simulate_pair
STOPS_M = (0.3, 0.35, 0.4, 0.45, 0.46, 0.5, 0.57, 0.6, 0.7, 0.8, 0.9)


def main() -> int:
    cases = [c for c in load_cases(scenario_path("paper_hardware"))
             if c.id in ("4C", "4D", "4E")]
    print("stop distance [m] | " + " | ".join(f"{c.id} (paper {c.expected_outcome})"
                                              for c in cases))
    for stop in STOPS_M:
        cells = []
        for c in cases:
            ob = c.obstacle
            brake = stop + ob.speed_mps ** 2 / (2 * ob.option("decel_mps2"))
            opts = tuple((k, brake if k == "brake_distance_m" else v) for k, v in ob.options)
            ob = dataclasses.replace(ob, options=opts)
            r = simulate_pair(build_controller(c.ego, c.params), build_controller(ob, c.params),
                              c.ego.initial_state, ob.initial_state, c.duration_s)
            cells.append(r.metrics.outcome)
        print(f"{stop:17.2f} | " + " | ".join(cells))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
