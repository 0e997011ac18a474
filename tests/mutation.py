"""Mutation testing of one package against the unit tests that mirror it (``docs/mutation.md``).

    python -m tests.mutation game|control|geometry [run [MUTANT ...] | results | show MUTANT | ...]
    python -m tests.mutation game|control|geometry survivors   # each survivor's changed lines
    python -m tests.mutation game|control|geometry counts      # mutants by verdict, kill rate

mutmut (from PyPI, the version ``docs/mutation.md`` gives) reads its settings from
``[tool.mutmut]`` in pyproject.toml; this sets the three that differ by package, then hands the
rest of the command line to mutmut's own: the files it mutates (``gt_plugin/<package>/``), the
tests it runs (``tests/unit/<package>/``) and the folder of its mutants and verdicts
(``mutants/<package>/``, so each package keeps its own). ``game`` runs with numba's compiler off
(``NUMBA_DISABLE_JIT=1``): its kernels are what is mutated, as the plain Python they are written
in. ``control`` and ``geometry`` leave the game unmutated, so its kernels stay compiled and their
tests run at full speed. The process lowers its own priority to nice 19, and ``run`` uses one
worker unless ``--max-children`` says otherwise.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

PACKAGES = ("game", "control", "geometry")


def under_mutation() -> bool:
    """Whether these tests run inside mutmut's own process (a mutation run)."""
    return "mutmut" in sys.modules


def examples(full: int, under_mutation_runs: int) -> int:
    """A property test's example count: fewer inside a mutation run, where the kernels may run as
    plain Python and every surviving mutant pays for the whole count (docs/mutation.md)."""
    return under_mutation_runs if under_mutation() else full


def configure(package: str) -> None:
    """Narrow the ``[tool.mutmut]`` settings to one package (before mutmut's command runs)."""
    from mutmut.configuration import config

    cfg = config()
    cfg.only_mutate = [f"gt_plugin/{package}/*"]
    cfg.pytest_add_cli_args_test_selection = [f"tests/unit/{package}"]
    cfg.mutants_dir = Path("mutants") / package
    cfg.debug = os.environ.get("MUTMUT_DEBUG") == "1"
    root = Path.cwd().resolve()
    cfg.resolved_mutated_source_paths = [(root / cfg.mutants_dir / p).resolve()
                                         for p in cfg.source_paths]


def print_survivors() -> None:
    """Print every surviving mutant of the configured package with the lines it changes."""
    from mutmut.__main__ import SourceFileMutationData, walk_mutatable_files
    from mutmut.mutation.diff_apply import get_diff_for_mutant
    from mutmut.stats import status_by_exit_code

    for path in walk_mutatable_files():
        data = SourceFileMutationData(path=path)
        data.load()
        for key, code in data.exit_code_by_key.items():
            status = status_by_exit_code[code]
            if status == "killed":
                continue
            diff = get_diff_for_mutant(key, path=data.path).splitlines()
            changed = [ln for ln in diff[2:] if ln[:1] in "+-"]
            print(f"{key}: {status}")
            for line in changed:
                print(f"    {line[0]} {line[1:].strip()}")


def print_counts() -> None:
    """Print the configured package's mutants by verdict and the share killed."""
    from collections import Counter

    from mutmut.__main__ import SourceFileMutationData, walk_mutatable_files
    from mutmut.stats import status_by_exit_code

    verdicts: Counter[str] = Counter()
    for path in walk_mutatable_files():
        data = SourceFileMutationData(path=path)
        data.load()
        verdicts.update(status_by_exit_code[c] for c in data.exit_code_by_key.values())
    total = sum(verdicts.values())
    print(f"mutants {total}: " + ", ".join(f"{k} {v}" for k, v in sorted(verdicts.items())))
    if total:
        print(f"killed {verdicts['killed'] / total:.1%}")


def main(argv: list[str]) -> None:
    if not argv or argv[0] not in PACKAGES:
        sys.exit(f"usage: python -m tests.mutation {{{'|'.join(PACKAGES)}}} [mutmut command]")
    package, command = argv[0], argv[1:] or ["run"]
    if package == "game":
        os.environ["NUMBA_DISABLE_JIT"] = "1"  # before anything imports numba
    os.nice(max(19 - os.nice(0), 0))
    if command[0] == "run" and not any(a.startswith("--max-children") for a in command):
        command = ["run", "--max-children", "1", *command[1:]]
    configure(package)
    if command == ["survivors"]:
        print_survivors()
        return
    if command == ["counts"]:
        print_counts()
        return
    from mutmut.__main__ import cli

    # mutmut runs pytest in this process, in mutants/PACKAGE: the tests package imported to run
    # this module would shadow that copy's conftest (pytest's ImportPathMismatchError)
    for name in [m for m in sys.modules if m == "tests" or m.startswith("tests.")]:
        del sys.modules[name]

    cli(command, prog_name=f"python -m tests.mutation {package}")


if __name__ == "__main__":
    main(sys.argv[1:])
