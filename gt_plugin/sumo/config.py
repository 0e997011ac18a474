"""Reading a ``.sumocfg`` before SUMO does, so that bad input gets a clear one-line error."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

__all__ = ["SumoConfigError", "SumoConfig", "read_config"]


class SumoConfigError(Exception):
    """A user error in the configuration or the files it names; the message is one line."""


@dataclass(frozen=True)
class SumoConfig:
    """What the plugin needs to know of a configuration (paths resolved against its folder)."""

    path: Path
    net_files: tuple[Path, ...]
    route_files: tuple[Path, ...]
    step_length_s: float


def read_config(path: str | Path) -> SumoConfig:
    """Parse and check a SUMO configuration.

    Raises
    ------
    SumoConfigError
        If the file is missing or not XML, names no net file, or a net or route file is missing.
    """
    p = Path(path)
    if not p.is_file():
        raise SumoConfigError(f"{p}: no such configuration file")
    try:
        root = ET.parse(p).getroot()
    except ET.ParseError as exc:
        raise SumoConfigError(f"{p}: malformed XML: {exc}") from None
    if root.tag != "configuration" and root.tag != "sumoConfiguration":
        raise SumoConfigError(f"{p}: not a SUMO configuration (root element <{root.tag}>)")

    def option(name: str) -> str | None:
        el = root.find(f".//{name}")
        return el.get("value") if el is not None else None

    def files(name: str) -> tuple[Path, ...]:
        value = option(name)
        if not value:
            return ()
        return tuple((p.parent / f.strip()) for f in value.split(",") if f.strip())

    nets = files("net-file")
    if not nets:
        raise SumoConfigError(f"{p}: names no <net-file>")
    routes = files("route-files")
    for f in nets + routes:
        if not f.is_file():
            raise SumoConfigError(f"{p}: the file it names does not exist: {f}")
        try:
            ET.parse(f)
        except ET.ParseError as exc:
            raise SumoConfigError(f"{f}: malformed XML: {exc}") from None
    step = option("step-length") or "1"
    try:
        step_s = float(step)
    except ValueError:
        raise SumoConfigError(f"{p}: step-length {step!r} is not a number") from None
    return SumoConfig(p, nets, routes, step_s)
