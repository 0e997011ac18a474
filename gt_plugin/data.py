"""The data shipped with gt-sumo: the intersection network, its demo and examples, the matrices.

They live in the repository's top-level ``sumo_net/`` and ``scenarios/`` folders, which an install
places inside the package, as ``gt_plugin.sumo_net`` and ``gt_plugin.scenarios`` (pyproject.toml's
``package-dir``: nothing but gt_plugin and hil_bridge at the top of site-packages), so they are
found through :mod:`importlib.resources` after any install, editable or not. In a checkout that is
not installed (or was installed before that mapping) they are the repository's own folders.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["ShippedDataError", "shipped_net_dir", "shipped_net", "shipped_demo",
           "shipped_scenarios", "scenario_path"]


class ShippedDataError(Exception):
    """Shipped data that cannot be found, or a scenario name that is not shipped."""


def _folder(name: str) -> Path:
    try:
        root = files(f"gt_plugin.{name}")
    except ModuleNotFoundError:  # a checkout run from its root: the repository's folder itself
        here = Path(__file__).resolve().parents[1] / name
        if not here.is_dir():
            raise ShippedDataError(f"the shipped data gt_plugin.{name} is not installed, and "
                                   f"{here} is not there; reinstall gt-sumo") from None
        return here
    if not isinstance(root, Path):  # e.g. a zipped install: SUMO needs real files
        raise ShippedDataError(f"the shipped package gt_plugin.{name} is not a folder on disk "
                               f"({root!r}); install gt-sumo unzipped")
    return root


def shipped_net_dir() -> Path:
    """The folder of the shipped network (``sumo_net/``)."""
    return _folder("sumo_net")


def shipped_net() -> Path:
    """The shipped 4-way intersection, ``cross.net.xml``."""
    return shipped_net_dir() / "cross.net.xml"


def shipped_demo() -> Path:
    """The shipped demonstration configuration, ``net.sumocfg``."""
    return shipped_net_dir() / "net.sumocfg"


def shipped_scenarios() -> dict[str, Path]:
    """The shipped scenario matrices by name (``paper_simulation``, ``paper_hardware``)."""
    return {p.stem: p for p in sorted(_folder("scenarios").glob("*.toml"))}


def scenario_path(name_or_path: str | Path) -> Path:
    """A scenario file: an existing path as given, else a shipped matrix by name.

    ``paper_hardware`` and ``paper_hardware.toml`` both name the shipped Table II matrix.

    Raises
    ------
    ShippedDataError
        If it is neither an existing file nor a shipped name.
    """
    p = Path(name_or_path)
    if p.exists():
        return p
    shipped = shipped_scenarios()
    stem = p.name[:-5] if p.name.endswith(".toml") else p.name
    if p.parent == Path(".") and stem in shipped:
        return shipped[stem]
    raise ShippedDataError(f"{name_or_path}: no such scenario file, and not a shipped matrix "
                           f"({', '.join(shipped)})")
