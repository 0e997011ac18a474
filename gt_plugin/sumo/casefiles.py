"""A scenario case (two vehicles, controller units) written out as SUMO files.

The case's layout on the network (both paths, their conflict point, where each must depart) comes
from one sumolib parse (:func:`layout_case`), which the files, the sumo stage and the hil stage
then share. Scripted obstacles are expressed in pure SUMO XML: a constant-speed vType that ignores
right of way, and a ``<stop>`` on the approach lane for fast-then-brake.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path

from gt_plugin.data import shipped_net
from gt_plugin.control import controller_kind
from gt_plugin.game import GameParams
from gt_plugin.geometry import Path as LanePath
from gt_plugin.geometry import PathError
from gt_plugin.scenario import CaseSpec, VehicleSpec
from gt_plugin.sumo.netgeom import NetLanes, Placement, place_pair

__all__ = ["SumoCaseSetup", "CaseLayout", "layout_case", "write_case_files"]


@dataclass(frozen=True)
class SumoCaseSetup:
    """Where and at what scale a case runs.

    Attributes
    ----------
    net
        The network; the routes must cross at one junction (default: the shipped one).
    ego_route, obstacle_route
        Edge ids of the two vehicles' routes.
    scale
        SUMO metres per controller metre.
    body_length_m, body_width_m
        Vehicle size in the controller's units (the QCar's 0.4 m x 0.2 m).
    """

    net: Path = field(default_factory=shipped_net)
    ego_route: tuple[str, ...] = ("W2C", "C2E")
    obstacle_route: tuple[str, ...] = ("S2C", "C2N")
    scale: float = 10.0
    body_length_m: float = 0.4
    body_width_m: float = 0.2


@dataclass(frozen=True)
class CaseLayout:
    """A case placed on a network (SUMO units).

    Attributes
    ----------
    setup
        The setup it was placed with.
    placement
        Departure positions and the conflict point of the two routes.
    paths
        Each vehicle's path from its first lane, by ``ego`` / ``obstacle``.
    first_lanes, first_lane_lengths
        Each route's first lane and its length.
    """

    setup: SumoCaseSetup
    placement: Placement
    paths: dict[str, LanePath]
    first_lanes: dict[str, str]
    first_lane_lengths: dict[str, float]

    @property
    def conflict_s(self) -> dict[str, float]:
        """Arc length of the conflict point on each vehicle's path [SUMO m]."""
        c = self.placement.conflict
        return {"ego": c.s_a, "obstacle": c.s_b}


def layout_case(case: CaseSpec, setup: SumoCaseSetup) -> CaseLayout:
    """Place a case on the setup's network (one sumolib parse).

    Raises
    ------
    PathError
        If a start distance puts a vehicle off its first lane, or the routes do not cross.
    """
    k = setup.scale
    lanes = NetLanes(setup.net)
    length = setup.body_length_m * k
    place = place_pair(lanes, setup.ego_route, setup.obstacle_route, case.ego.distance_m * k,
                       case.obstacle.distance_m * k, length, length)
    first = {"ego": lanes.first_lane(setup.ego_route[0]),
             "obstacle": lanes.first_lane(setup.obstacle_route[0])}
    return CaseLayout(setup, place, {"ego": place.path_a, "obstacle": place.path_b}, first,
                      {vid: lanes.lane_length(ln) for vid, ln in first.items()})


def _gt_params(spec: VehicleSpec, base: GameParams) -> str:
    """``<param>`` elements for a game vehicle: controller, role, and non-default parameters."""
    p = base.with_overrides(**dict(spec.params)) if spec.params else base
    default = GameParams()
    out = [f'<param key="gt.controller" value="{spec.controller}"/>']
    if spec.role:
        out.append(f'<param key="gt.role" value="{spec.role}"/>')
    for f in fields(GameParams):
        if f.name == "crossing_angle_rad":
            continue  # measured from the network
        value = getattr(p, f.name)
        if value != getattr(default, f.name):
            text = ",".join(repr(a) for a in value) if isinstance(value, tuple) else repr(value)
            out.append(f'<param key="gt.{f.name}" value="{text}"/>')
    return "".join(out)


def write_case_files(case: CaseSpec, folder: Path, layout: CaseLayout) -> Path:
    """Write the route file and ``.sumocfg`` for a placed case; returns the configuration's path.

    Raises
    ------
    PathError
        If a fast-then-brake obstacle's stop falls off its first lane.
    ValueError
        For an obstacle SUMO's XML cannot express (fast-then-brake to a non-zero speed).
    """
    setup = layout.setup
    k = setup.scale
    length, width = setup.body_length_m * k, setup.body_width_m * k
    place = layout.placement
    acts = case.params.actions_mps2
    game_type = (f'<vType id="game" length="{length}" width="{width}" minGap="1" '
                 f'accel="{max(acts) * k}" decel="{-min(acts) * k}" '
                 f'emergencyDecel="{-min(acts) * k}" maxSpeed="{2.0 * k}" sigma="0"/>')
    vehicles = [game_type]
    for vid, spec, pos, edges in (("ego", case.ego, place.depart_pos_a_m, setup.ego_route),
                                  ("obstacle", case.obstacle, place.depart_pos_b_m,
                                   setup.obstacle_route)):
        speed = spec.speed_mps * k
        common = (f'depart="0" departPos="{pos:.4f}" departSpeed="{speed:.4f}" '
                  f'insertionChecks="none"><route edges="{" ".join(edges)}"/>')
        if controller_kind(spec.controller).is_game:
            vehicles.append(f'<vehicle id="{vid}" type="game" {common}'
                            f'{_gt_params(spec, case.params)}</vehicle>')
            continue
        ignore = 'jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100" jmIgnoreJunctionFoeProb="1"'
        scripted_decel = dict(spec.options).get("decel_mps2")
        decel = (scripted_decel or 4.5 / k) * k
        vehicles.append(f'<vType id="{vid}_type" length="{length}" width="{width}" minGap="1" '
                        f'accel="2.6" decel="{decel}" maxSpeed="{max(speed, 0.01):.4f}" '
                        f'speedFactor="1" sigma="0" {ignore}/>')
        stop = ""
        if spec.controller == "fast_then_brake":
            final = spec.option("final_speed_mps")
            if final > 0:
                raise ValueError(f"case {case.id!r}: {vid}: fast_then_brake to {final} m/s is not "
                                 "expressible in SUMO XML here (only a lasting stop, "
                                 "final_speed_mps = 0)")
            brake, dec = spec.option("brake_distance_m"), spec.option("decel_mps2")
            d_stop = brake - spec.speed_mps ** 2 / (2 * dec)
            front = layout.conflict_s[vid] - d_stop * k + length / 2
            first = layout.first_lanes[vid]
            if not 0 < front <= layout.first_lane_lengths[vid]:
                raise PathError(f"case {case.id!r}: {vid}'s stop ({d_stop:.3f} m before the "
                                f"conflict) is off its first lane {first!r}")
            stop = f'<stop lane="{first}" endPos="{front:.4f}" duration="100000"/>'
        vehicles.append(f'<vehicle id="{vid}" type="{vid}_type" {common}{stop}</vehicle>')
    folder.mkdir(parents=True, exist_ok=True)
    routes = folder / f"case_{case.id}.rou.xml"
    routes.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<routes>\n    '
                      + "\n    ".join(vehicles) + "\n</routes>\n", encoding="utf-8")
    cfg = folder / f"case_{case.id}.sumocfg"
    cfg.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<configuration>
    <input><net-file value="{setup.net.resolve()}"/><route-files value="{routes.name}"/></input>
    <time><begin value="0"/><end value="{case.duration_s}"/>
        <step-length value="{case.params.dt_s}"/></time>
    <processing><time-to-teleport value="-1"/><collision.check-junctions value="true"/>
        <collision.action value="warn"/></processing>
</configuration>
""", encoding="utf-8")
    return cfg
