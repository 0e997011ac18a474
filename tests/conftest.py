"""Shared test settings: hypothesis's profile, ``--slow`` for the long comparisons, and the
stand-ins of Quanser's software as a fixture."""

import shutil
import sys
from pathlib import Path
from types import ModuleType
from typing import Iterator, NamedTuple

import pytest
from hypothesis import HealthCheck, Phase, settings

from tests.mutation import under_mutation

# Mutation testing (docs/mutation.md) runs these tests inside mutmut's own process.
UNDER_MUTMUT = under_mutation()

# Deterministic property runs in CI; the "ci" profile is loaded by default. Under mutation testing
# without the example database (a failure found on one mutant is not replayed on the next: every
# mutant meets the examples a clean run meets) and without shrinking (a mutant is killed by its
# first failing example; making it minimal would cost seconds a mutant and change no verdict).
MUTATION = {"database": None, "phases": (Phase.explicit, Phase.reuse, Phase.generate, Phase.target)}
settings.register_profile("ci", derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow],
                          **(MUTATION if UNDER_MUTMUT else {}))
settings.load_profile("ci")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--slow", action="store_true",
                     help="also run the long comparisons with the stored baseline (every trial "
                          "of Tables I and II, the whole traffic survey: about an hour)")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: a long comparison, run with --slow")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Compile the decision (and geometry) kernels once, before any test: on a cold cache (a fresh clone) each
    command's first run would add its one-line compile notice to stderr, which the tests of
    one-line errors count. The notice itself is tested on an install of its own
    (tests/integration/test_install.py)."""
    from gt_plugin.game import GameParams, warm_up
    from gt_plugin.geometry.kernels import warm_up_geometry

    warm_up(GameParams())
    warm_up_geometry()  # the SUMO loop's kernels: the notice counts them too


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--slow"):
        return
    skip = pytest.mark.skip(reason="long: run with --slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


STANDINS = Path(__file__).parent / "quanser_standins"
_STANDIN_ROOTS = ("qvl", "pal", "quanser", "standin_world")


class Standins(NamedTuple):
    """Quanser's qvl and pal as the stand-ins of ``tests/quanser_standins`` (see its README)."""

    world: ModuleType  # standin_world: the calls made, the clock, the models and actors
    root: Path  # the fresh copy on sys.path
    rt_models: Path  # RTMODELS_DIR, holding the 0.1-scale QCar 2's model as Quanser ships it


def stand_in_rt_models(folder: Path) -> Path:
    """A folder laid out as Quanser's RTMODELS_DIR for the qlabs stage: the 0.1-scale QCar 2's
    workspace model, in the builds Quanser ships (files the stand-in quarc_run only looks for)."""
    (folder / "QCar2").mkdir(parents=True, exist_ok=True)
    for ext in (".rt-win64", ".rt-linux_x86_64"):
        (folder / "QCar2" / f"QCar2_Workspace_studio{ext}").write_bytes(b"stand-in model\n")
    return folder


def _forget_standins() -> None:
    for name in [m for m in sys.modules if m.split(".")[0] in _STANDIN_ROOTS]:
        del sys.modules[name]


@pytest.fixture
def quanser(tmp_path, monkeypatch) -> Iterator[Standins]:
    """The stand-ins importable as qvl and pal (a fresh copy: pal writes its config beside it),
    ``RTMODELS_DIR`` a fresh folder with the QCar 2's model; every stand-in module forgotten
    before and after."""
    root = tmp_path / "quanser"
    shutil.copytree(STANDINS, root)
    monkeypatch.syspath_prepend(str(root))
    rt_models = stand_in_rt_models(tmp_path / "rt_models")
    monkeypatch.setenv("RTMODELS_DIR", str(rt_models))
    saved = {k: v for k, v in sys.modules.items() if k.split(".")[0] in _STANDIN_ROOTS}
    _forget_standins()
    import standin_world

    standin_world.reset()
    yield Standins(standin_world, root, rt_models)
    _forget_standins()
    sys.modules.update(saved)
