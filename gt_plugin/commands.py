"""``gt-sumo TASK [OPTIONS]``: the console command, one sub-command per task.

``gt-sumo run`` is ``python -m gt_plugin.run``, and so on (:data:`COMMANDS`); everything after the
task's name goes to that command unchanged, ``--help`` included. ``python -m gt_plugin TASK`` is
the same.
"""

from __future__ import annotations

import importlib
import sys
from typing import Sequence

__all__ = ["COMMANDS", "main"]

# task -> (module, what it does); the report is gt_plugin.analysis.report once installed
COMMANDS: dict[str, tuple[str, str]] = {
    "run": ("gt_plugin.run", "a SUMO configuration with game vehicles (python -m gt_plugin.run)"),
    "batch": ("gt_plugin.batch", "a scenario matrix on one stage, N trials each"),
    "traffic": ("gt_plugin.traffic", "game vehicles in real traffic against SUMO's own model"),
    "hil": ("gt_plugin.run_hil", "the SUMO world with its game cars as QCar 2s "
                                 "(python -m hil_bridge.run)"),
    "qlabs": ("gt_plugin.run_qlabs", "one case on virtual QCar 2s in Quanser Interactive Labs"),
    "report": ("gt_plugin.analysis.report", "tables and figures from batch results "
                                            "(python -m analysis.report in the repository)"),
    "networks": ("gt_plugin.networks", "fetch the RESCO road networks and make a random one"),
}


def _usage() -> str:
    lines = ["usage: gt-sumo TASK [OPTIONS]   (gt-sumo TASK --help: the task's options)", "",
             "tasks:"]
    lines += [f"  {name:9s} {what}" for name, (_, what) in COMMANDS.items()]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``gt-sumo``; returns the task's exit code (2: no such task)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help"):
        print(_usage())
        return 0 if args else 2
    name, rest = args[0], args[1:]
    if name not in COMMANDS:
        print(f"error: gt-sumo: no task {name!r} (tasks: {', '.join(COMMANDS)})", file=sys.stderr)
        return 2
    module = COMMANDS[name][0]
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if not exc.name or not (module + ".").startswith(exc.name + "."):
            raise  # something the task itself imports is missing
        # a checkout that is not installed: the repository's own analysis/ folder
        mod = importlib.import_module(module.removeprefix("gt_plugin."))
    return int(mod.main(rest))


if __name__ == "__main__":
    raise SystemExit(main())
