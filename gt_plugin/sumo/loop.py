"""The per-step plugin loop: observe every vehicle, ask the policy for each game vehicle, command.

Each SUMO step:

1. every vehicle is observed (lane, position, speed, pose; type sizes once) and its path through
   the lanes is built once (rebuilt after a lane change), with the links it takes through
   junctions (:class:`~gt_plugin.geometry.junctions.LinkTable`);
2. every vehicle that can reach a junction within the game's horizon is put in that junction's
   index (of the vehicles approaching on one lane only the front one: the rest are behind it);
3. for each game vehicle the loop describes what it knows, an :class:`~gt_plugin.control.EgoView`:
   the vehicles of the junctions it will use whose links cross or merge with its own (the
   conflict point's distance along each path, speeds, the crossing angle from the lane shapes,
   right of way and signal states), in SUMO units with the scale to the controller's; the one
   control policy (:mod:`gt_plugin.control.policy`) turns it into an acceleration;
4. the command is ``setSpeed(v + a dt)`` under speed mode 55 (``gt_plugin.sumo.world.SPEED_MODE``):
   SUMO still bounds it by its safe speed behind the vehicle ahead and brakes for red lights;
5. step listeners (:mod:`gt_plugin.measure.listener`) get the step's snapshot.

The cost per step is linear in the number of vehicles: a game vehicle only looks at the vehicles
indexed at its own junctions.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable, Iterator, Mapping, NamedTuple

from gt_plugin.control import policy_kind
from gt_plugin.game import GameParams, warm_up
from gt_plugin.geometry import Path, PathError, build_path, lane_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable, Passage
from gt_plugin.geometry.kernels import warm_up_geometry
from gt_plugin.geometry.passage_table import PassageTable
from gt_plugin.measure.listener import (DecisionSample, StepListener, StepSnapshot,
                                        VehicleSample, cleanup, notify)
from gt_plugin.paramsets import PAPER, ParamSet
from gt_plugin.perception import (SUMO_KNOWS, EgoKnowledge, GameVehicle, LinkScene, Sighting,
                                  register_game_vehicle, view_of)
from gt_plugin.specs import parse_spec
from gt_plugin.sumo.junction_model import JunctionModelShare, committed_to_link
from gt_plugin.sumo.world import SPEED_MODE, SumoWorld

__all__ = ["LoopOptions", "PhaseTimes", "run_loop"]


@dataclass(frozen=True)
class LoopOptions:
    """How the loop runs.

    Attributes
    ----------
    scale
        SUMO metres per controller metre (10 for the QCar's 1/10 scale); time is not scaled.
    params
        The parameter set every game vehicle's ``gt.*`` overrides start from.
    end_s
        Stop at this simulation time [s]; ``None``: the configuration's end, else until every
        vehicle has left.
    policy
        The control policy of every game vehicle without its own ``gt.policy``.
    speed_mode
        SUMO's speed mode for game vehicles whose policy leaves SUMO's junction model out (55:
        see ``gt_plugin.sumo.world.SPEED_MODE``); a policy that shares it (``safe``) drives under
        ``gt_plugin.sumo.junction_model.JUNCTION_MODE``.
    assign
        Optional ``vehicle id -> {gt.* key: value}`` for vehicles whose files mark nothing (the
        traffic experiment's share of game vehicles); consulted when a vehicle departs.
    """

    scale: float = 10.0
    params: ParamSet = field(default_factory=lambda: PAPER)
    end_s: float | None = None
    policy: str = "paper"
    speed_mode: int = SPEED_MODE
    assign: Callable[[str], dict[str, str]] | None = None


@dataclass
class _Track:
    """A vehicle's path and the links it takes (None: a route the loop cannot follow); the first
    of them it has not left is kept in the loop's :class:`PassageTable` (the ones before stay
    behind it: its place only grows along one path)."""

    path: Path | None
    passages: tuple[Passage, ...] = ()
    offsets: dict[str, float] | None = field(init=False)  # the path's offset_of, as a dict

    def __post_init__(self) -> None:
        self.offsets = dict(self.path.offsets) if self.path is not None else None


class _Read(NamedTuple):
    """This step's vehicles, in the world's order, as columns: what was read (lane, place on it,
    speed, the type's sizes) and where each is on its path (NaN without one)."""

    ids: tuple[str, ...]
    at: dict[str, int]  # each vehicle's position in the columns
    lanes: list[str]
    lane_pos_m: list[float]
    speeds: list[float]
    sizes: list[tuple[float, float, float, float]]  # length, width, max accel, max decel
    s_m: list[float]
    reach_m: list[float]


class PhaseTimes:
    """Wall time of each phase of the loop [ns], summed over a run (the benchmarks read it).

    Phases: ``read`` (observing every vehicle, rebuilding paths), ``index`` (places on paths, the
    junction index), ``views`` (each game vehicle's view), ``decisions`` (the policies),
    ``commands`` (setting speeds), ``listeners`` (the snapshots), ``sumo`` (SUMO's own step).
    """

    PHASES = ("read", "index", "views", "decisions", "commands", "listeners", "sumo")

    def __init__(self) -> None:
        self.ns = dict.fromkeys(self.PHASES, 0)
        self.steps = 0
        self.vehicle_steps = 0
        self.game_steps = 0


class _Samples(Mapping[str, VehicleSample]):
    """This step's vehicles for the listeners, each sample built (its pose read) only when one
    asks for it; valid until the world steps (the world does not move in between, so a pose read
    late is the pose of the step)."""

    def __init__(self, world: SumoWorld, read: _Read, tracks: dict[str, "_Track"],
                 games: dict[str, GameVehicle]) -> None:
        self._world, self._read, self._tracks, self._games = world, read, tracks, games
        self._made: dict[str, VehicleSample] = {}

    def __getitem__(self, vid: str) -> VehicleSample:
        v = self._made.get(vid)
        if v is None:
            r = self._read
            i = r.at[vid]  # KeyError for a vehicle not in the world
            size = r.sizes[i]
            v = self._made[vid] = VehicleSample(
                vid, vid in self._games, None, size[0], size[1], r.speeds[i], None,
                self._tracks[vid].path, r.s_m[i], r.lanes[i], r.lane_pos_m[i], self._world)
        return v

    def get(self, vid: str, default: VehicleSample | None = None  # type: ignore[override]
            ) -> VehicleSample | None:
        v = self._made.get(vid)  # the listeners ask for the same vehicles again and again
        if v is not None:
            return v
        return self[vid] if vid in self._read.at else default

    def __contains__(self, vid: object) -> bool:
        return vid in self._read.at

    def __iter__(self) -> Iterator[str]:
        return iter(self._read.ids)

    def __len__(self) -> int:
        return len(self._read.ids)


def run_loop(world: SumoWorld, options: LoopOptions, listeners: Iterable[StepListener] = (),
             clock_ns: Callable[[], int] = time.perf_counter_ns,
             phases: PhaseTimes | None = None) -> float:
    """Run the simulation to its end (or ``options.end_s``) with the game controllers in the loop.

    Parameters
    ----------
    world
        A started simulation.
    options
        Scale, parameters, end time, policy.
    listeners
        Step listeners, called after every step's commands with its snapshot, and at the end.
    clock_ns
        Times each decision.
    phases
        If given, the wall time of each phase is added to it (benchmarks).

    Returns
    -------
    float
        The simulation time at which the loop stopped [s].

    Raises
    ------
    SpecError
        A departing vehicle's ``gt.*`` parameters are bad, or its ``dt_s`` is not the step length.
    PathError
        A game vehicle's route cannot be followed through the lanes.
    """
    dt = world.step_length_s()
    scale = options.scale
    end_s = options.end_s
    if end_s is None and world.end_time_s() > 0:
        end_s = world.end_time_s()  # the configuration's <end>: libsumo itself steps past it
    warm_up(options.params.base)
    warm_up_geometry()
    active = list(listeners)
    games: dict[str, GameVehicle] = {}
    tracks: dict[str, _Track] = {}
    passages: dict[str, tuple[Passage, ...]] = {}
    paths: dict[str, Path | None] = {}
    keeps: dict[str, bool] = {}  # whether a world driver gives way by SUMO's rules (its vType's)
    links = LinkTable(world)
    approach: dict[str, str] = {}  # each vehicle's last lane outside a junction
    # each vehicle's lane at the last step its track was checked (None: no path, checked every
    # step): a vehicle on the same lane keeps its track, offset and approach
    last_lane: dict[str, str | None] = {}
    table = PassageTable()
    widest = options.params.base  # the widest reach any game vehicle's model has
    share = JunctionModelShare(world)
    clock = time.perf_counter_ns if phases is not None else None
    ns = phases.ns if phases is not None else {}

    while True:
        t0 = clock() if clock else 0
        t = world.time_s()
        present = world.vehicle_ids()
        at = dict(zip(present, range(len(present))))  # each one's place in this step's columns
        for vid in [v for v in games if v not in at]:
            del games[vid]  # arrived, removed or teleported away
            share.left(vid)
        for vid in [v for v in tracks if v not in at]:
            del tracks[vid]
            passages.pop(vid, None)
            paths.pop(vid, None)
            keeps.pop(vid, None)
            approach.pop(vid, None)
            last_lane.pop(vid, None)
            table.drop(vid)
        for vid in world.departed_ids():
            if vid in at and vid not in games:
                g = _register(world, vid, options, dt, share)
                if g is not None:
                    games[vid] = g
                    if g.spec.params.interaction_range_m() > widest.interaction_range_m():
                        widest = g.spec.params
        share.refresh()
        if end_s is not None and t >= end_s - 1e-9:
            break
        if not present and world.min_expected() == 0:
            break
        lanes, places, speeds, sizes = world.observe_columns(present)
        last = last_lane.get
        for i in [i for i, (v, ln) in enumerate(zip(present, lanes)) if last(v) != ln]:
            vid, lane = present[i], lanes[i]
            tr = tracks.get(vid)
            if tr is None or tr.offsets is None or lane not in tr.offsets:
                try:
                    path = build_path(world, lane, world.route_ahead(vid))
                    if lane.startswith(":") and vid in approach:
                        # rebuilt inside a junction: its approach lane names the link it takes
                        path = lane_path(world, (approach[vid], *path.lanes))
                    tr = tracks[vid] = _Track(path, links.passages(path))
                except PathError:
                    if vid in games:
                        raise  # a game vehicle must be able to follow its route
                    tr = tracks[vid] = _Track(None)  # SUMO drives it: not a partner now
                passages[vid] = tr.passages
                paths[vid] = tr.path
                table.set_passages(vid, tr.passages, vid in games)
            if not lane.startswith(":"):
                approach[vid] = lane
            if tr.offsets is None:
                last_lane[vid] = None  # tried again next step
            else:
                table.set_offset(vid, tr.offsets[lane])
                last_lane[vid] = lane
        if clock:
            t1 = clock()
            ns["read"] += t1 - t0
            t0 = t1
        read, index = _index(table, tracks, passages, present, at, lanes, places, speeds,
                             sizes, widest, scale)
        if clock:
            t1 = clock()
            ns["index"] += t1 - t0
        s_now, reach_now = read.s_m, read.reach_m

        def sight(vid: str) -> Sighting | None:
            i = at.get(vid)
            if i is None:
                return None
            size = sizes[i]
            g = games.get(vid)
            if g is not None:
                role, pol = g.declared
                return Sighting(vid, True, s_now[i], speeds[i], size[0], size[1], lanes[i], True,
                                False, role, pol)
            k = keeps.get(vid)
            if k is None:
                k = keeps[vid] = world.keeps_right_of_way(vid)
            return Sighting(vid, True, s_now[i], speeds[i], size[0], size[1], lanes[i], False,
                            k)

        scene = LinkScene(SUMO_KNOWS, links, index, passages, sight, world, paths)
        decisions: list[DecisionSample] = []
        for gid, g in games.items():
            if clock:
                t0 = clock()
            i = at[gid]
            my_lane, my_speed, size = lanes[i], speeds[i], sizes[i]
            my_s, my_reach = s_now[i], reach_now[i]
            # its front to the next stop line ahead of it, and the lanes it drives on through
            # the junctions within reach (their limits cap its speed), in one walk
            front = my_s + size[0] / 2
            to_stop = math.inf
            ways = [my_lane]
            for pas in passages[gid]:
                within = pas.s_start_m - my_s <= my_reach
                if within:
                    ways += (pas.link.from_lane, *pas.link.chain, pas.link.to_lane)
                if to_stop == math.inf and pas.s_start_m >= front:
                    to_stop = pas.s_start_m - front
                if not within and to_stop < math.inf:
                    break
            share.on_lane(gid, my_lane,
                          committed_to_link(to_stop, my_speed, g.max_decel_mps2, dt))
            v_des = world.allowed_speed(gid) if g.spec.v_desired_from_world else None
            # positional, in EgoKnowledge's order (the hot path): id, s, v, footprint, limits,
            # lane, its bounds (exact), braking (as commanded), desired speed, reach, top speed
            view = view_of(scene, EgoKnowledge(gid, my_s, my_speed, size[0], size[1],
                                               g.max_accel_mps2, g.max_decel_mps2, my_lane, 0.0,
                                               0.0, 0.0, math.inf, v_des, my_reach,
                                               world.speed_cap_mps(gid, ways)),
                            scale, t)
            t_view = clock_ns()
            d = g.policy.decide(view)
            t_decided = clock_ns()
            v_new = max(my_speed + d.accel_mps2 * dt, 0.0)
            world.set_speed(gid, v_new)
            if clock:
                t1 = clock()
                ns["views"] += t_view - t0
                ns["decisions"] += t_decided - t_view
                ns["commands"] += t1 - t_decided
            decisions.append(DecisionSample(gid, t, g.spec.controller, g.spec.role, view, d,
                                            (v_new - my_speed) / dt,
                                            (t_decided - t_view) / 1000.0))
        if clock:
            t0 = clock()
        if active:
            notify(active, StepSnapshot(t, scale, _Samples(world, read, tracks, games),
                                        tuple(decisions), tuple(world.collisions()),
                                        dict(zip(present, speeds))))
        if clock:
            t1 = clock()
            ns["listeners"] += t1 - t0
            t0 = t1
        world.step()
        if phases is not None:
            ns["sumo"] += clock() - t0  # type: ignore[misc]
            phases.steps += 1
            phases.vehicle_steps += len(present)
            phases.game_steps += len(games)
    t_end = world.time_s()
    cleanup(active, t_end)
    return t_end


def _register(world: SumoWorld, vid: str, options: LoopOptions, dt: float,
              share: JunctionModelShare) -> GameVehicle | None:
    """A departing vehicle as a game vehicle (None: SUMO drives it)."""
    if options.assign is not None and not world.parameter(vid, "gt.controller"):
        for key, value in options.assign(vid).items():
            world.set_parameter(vid, key, value)
    limits = world.limits(vid)
    spec = parse_spec(lambda k: world.parameter(vid, k), f"vehicle {vid!r}", options.params,
                      options.policy, limits, options.scale)
    if spec is None:
        share.seen(vid, world.keeps_right_of_way(vid))
        return None
    g = register_game_vehicle(vid, spec, dt, options.scale, limits)
    if policy_kind(spec.policy).junction_model:
        share.join(vid)
    else:
        world.take_control(vid, options.speed_mode)
    return g


def _index(table: PassageTable, tracks: Mapping[str, _Track],
           ahead: dict[str, tuple[Passage, ...]], ids: tuple[str, ...], at: dict[str, int],
           lanes: list[str], lane_pos_m: list[float], speeds: list[float],
           sizes: list[tuple[float, float, float, float]], p: GameParams,
           scale: float) -> tuple[_Read, JunctionIndex]:
    """Every vehicle's place on its path, and the junctions it can reach within the horizon of
    the widest game model ``p`` (one compiled call over ``table``); ``ahead`` gets each
    vehicle's passages not yet left.

    Only the junctions some game vehicle reaches are indexed: a game vehicle looks at no other
    (its look walks the same passages within the same reach), and every vehicle's passages there
    are added in the same order as if all were, so each junction's occupants are the same."""
    # the widest model's reach (``reach_m`` unrolled: v T dt + a_max dt^2 T (T + 1) / 2), plus
    # the collision term's range; a footprint of slack is added per vehicle
    horizon_s = p.horizon_steps * p.dt_s
    fixed = p.interaction_range_m() * scale
    s, reach, moved, entries = table.place_and_reach(ids, lane_pos_m, [z[0] for z in sizes],
                                                     speeds, horizon_s, fixed)
    for i in moved:
        vid = ids[i]
        ahead[vid] = tracks[vid].passages[table.first_of(vid):]
    index = JunctionIndex()
    for i, m, to_start in entries:
        vid = ids[i]
        index.add(vid, tracks[vid].passages[m], to_start)
    return _Read(ids, at, lanes, lane_pos_m, speeds, sizes, s, reach), index
