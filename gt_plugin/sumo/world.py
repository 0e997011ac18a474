"""The port to SUMO: start, observe, actuate, step, close. Nothing else imports libsumo or traci.

libsumo holds one simulation per process (use processes, never threads, to run several).
SUMO prints the reason for a failed start only on stderr, so the session logs to a file and puts
the log's error lines into the exception it raises.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Callable, Iterable, Iterator, NamedTuple, Sequence

__all__ = ["SumoStartError", "GuiUnavailableError", "VehicleObservation", "SumoWorld",
           "sumo_binary_env", "has_display", "SPEED_MODE", "SIGNAL_STATES"]

# Speed mode 55 = 0b0110111: SUMO keeps its safe speed (car-following: no game vehicle runs into
# the vehicle ahead on its lane), the vType's accel and decel, and braking for red lights; it does
# not give way at junctions (bit 3 off) nor to foes inside them (bit 5 on), which is the game's job.
# Measured (docs/sumo.md): the paper's two-car cases come out the same as under mode 0 (where SUMO
# applies the command exactly and ignores everything), and modes 23 / 31 override the game there.
SPEED_MODE = 55
SIGNAL_STATES = frozenset("GgrRyYuoO")  # link states of a link a traffic light controls


class SumoStartError(Exception):
    """SUMO refused the configuration; the message carries SUMO's own reason."""


class VehicleObservation(NamedTuple):
    """One vehicle after a step, in SUMO units (m, m/s, degrees: 0 = north, clockwise)."""

    vehicle_id: str
    lane_id: str
    lane_pos_m: float
    speed_mps: float
    accel_mps2: float
    front_x_m: float
    front_y_m: float
    angle_deg: float
    length_m: float
    width_m: float

    def centre_pose(self) -> tuple[float, float, float]:
        """Centre (x, y) and heading [rad, math convention] of the footprint."""
        a = math.radians(self.angle_deg)
        hx, hy = math.sin(a), math.cos(a)
        half = self.length_m / 2
        return self.front_x_m - half * hx, self.front_y_m - half * hy, math.atan2(hy, hx)


def sumo_binary_env() -> None:
    """Point SUMO_HOME at the eclipse-sumo wheel if unset (call where the process starts)."""
    if "SUMO_HOME" not in os.environ:
        try:
            import sumo  # the eclipse-sumo wheel
        except ImportError:
            return
        os.environ["SUMO_HOME"] = sumo.SUMO_HOME


def _option(args: Sequence[str], *names: str) -> str | None:
    """The value given to option ``names`` in a SUMO command line, or None."""
    for i, a in enumerate(args):
        for n in names:
            if a == n and i + 1 < len(args):
                return args[i + 1]
            if a.startswith(n + "="):
                return a[len(n) + 1:]
    return None


def _read(path: Path) -> str:
    try:
        return path.read_text(errors="replace")
    except OSError:
        return ""


# what sumo-gui (FOX) prints, and nothing else, when it cannot open the display it is given
_NO_DISPLAY = "unable to open display"


def _split(text: str) -> tuple[list[str], list[str]]:
    """SUMO's error messages in ``text`` (an ``Error`` line with its indented continuation lines,
    each one line; sumo-gui's display that cannot be opened) and the other lines."""
    errors: list[str] = []
    rest: list[str] = []
    in_error = False
    for ln in text.splitlines(keepends=True):
        if ln.strip().startswith("Error") or _NO_DISPLAY in ln:
            errors.append(ln.strip())
            in_error = True
        elif in_error and ln[:1].isspace() and ln.strip():
            errors[-1] += " " + ln.strip()
        else:
            in_error = False
            if ln.strip() not in ("Quitting (on error).", ""):
                rest.append(ln)
    return errors, rest


def _errors(text: str) -> str:
    """SUMO's error messages in ``text``, joined into one line ('' if none)."""
    return " | ".join(_split(text)[0])


@contextlib.contextmanager
def _stderr_captured() -> Iterator[Callable[[], str]]:
    """Capture what SUMO writes to file descriptor 2 while starting; what it wrote is passed on
    afterwards but for the error lines, which the caller turns into its one-line message."""
    sys.stderr.flush()
    saved = os.dup(2)
    buf = tempfile.TemporaryFile()
    text = ""
    os.dup2(buf.fileno(), 2)
    try:
        yield lambda: text
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        buf.seek(0)
        text = buf.read().decode(errors="replace")
        buf.close()
        rest = _split(text)[1]
        if rest:
            sys.stderr.write("".join(rest))
            sys.stderr.flush()


class GuiUnavailableError(SumoStartError):
    """``sumo-gui`` cannot open a window here (no display)."""


def has_display() -> bool:
    """Whether a window can open (an X or Wayland display on Linux; assumed elsewhere)."""
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def _free_port() -> int:
    """A TCP port free on this machine now (the TraCI server's)."""
    import socket

    with socket.socket() as sock:
        sock.bind(("localhost", 0))
        return int(sock.getsockname()[1])


def _binary(name: str) -> str:
    """The path of SUMO's binary ``name`` (from SUMO_HOME, else the PATH)."""
    home = os.environ.get("SUMO_HOME")
    if home:
        exe = Path(home) / "bin" / name
        for cand in (exe, exe.with_suffix(".exe")):
            if cand.exists():
                return str(cand)
    return name


class _HotCalls(NamedTuple):
    """The calls the loop makes for every vehicle or game vehicle each step: libsumo's compiled
    functions themselves where the module has them (its Python wrappers are about half of a
    read's cost: docs/performance.md), else the API's own (TraCI); the same calls either way."""

    lane: Callable[[str], str]
    lane_position: Callable[[str], float]
    speed: Callable[[str], float]
    position: Callable[[str], tuple[float, float]]
    angle: Callable[[str], float]
    leader: Callable[[str, float], tuple[str, float] | None]
    allowed_speed: Callable[[str], float]
    set_speed: Callable[[str, float], None]
    links: Callable[[str], Sequence[tuple]]

    @classmethod
    def of(cls, api: object) -> "_HotCalls":
        raw = getattr(api, "_libsumo", None)
        v, ln = api.vehicle, api.lane  # type: ignore[attr-defined]
        if raw is None or not hasattr(raw, "vehicle_getLanePosition"):
            return cls(v.getLaneID, v.getLanePosition, v.getSpeed, v.getPosition, v.getAngle,
                       v.getLeader, v.getAllowedSpeed, v.setSpeed, ln.getLinks)
        position = raw.vehicle_getPosition
        return cls(raw.vehicle_getLaneID, raw.vehicle_getLanePosition, raw.vehicle_getSpeed,
                   lambda vid: position(vid, False), raw.vehicle_getAngle, raw.vehicle_getLeader,
                   raw.vehicle_getAllowedSpeed, raw.vehicle_setSpeed, raw.lane_getLinks)


class SumoWorld:
    """A running SUMO simulation (one per process): libsumo by default; through TraCI, SUMO's
    socket protocol, with ``traci`` (the ``sumo`` binary) or ``gui`` (``sumo-gui``). The calls
    are the same on both, so a run gives the same rows either way."""

    def __init__(self, config: Path, extra_args: Sequence[str] = (), traci: bool = False,
                 gui: bool = False) -> None:
        if gui and not has_display():
            raise GuiUnavailableError("--gui: no display to open sumo-gui on (DISPLAY is not "
                                      "set); leave out --gui for the headless run")
        if traci or gui:
            import traci as api  # the socket client; sumo or sumo-gui runs as a child process
        else:
            import libsumo as api  # imported here: the pure parts of the plugin never need it

        self._ls = api
        self._gui = gui
        exe = _binary("sumo-gui") if gui else (_binary("sumo") if traci else "sumo")
        user_log = _option(extra_args, "--error-log", "-l")
        own_log = user_log is None
        if own_log:
            fd, log = tempfile.mkstemp(prefix="gt_sumo_", suffix=".log")
            os.close(fd)
            self._log: Path | None = Path(log)
            logging = ["--error-log", log]
        else:
            self._log, logging = None, []  # the user's log is theirs: read, never deleted
        cmd = [exe, "-c", str(config), "--no-step-log", "true", "--duration-log.disable", "true",
               *logging, *extra_args]
        if gui:
            cmd += ["--start", "true", "--quit-on-end", "true"]  # runs at once, closes at the end
        with _stderr_captured() as said:
            try:
                if api.__name__ == "traci":  # a port of our own: a failed start is not retried
                    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
                        warnings.simplefilter("ignore")  # its retry chatter while SUMO loads
                        api.start(cmd, port=_free_port())
                else:
                    api.start(cmd)
                failed: BaseException | None = None
            except (api.TraCIException, api.FatalTraCIError) as exc:
                failed = exc
        if failed is not None:
            # some reasons reach only stderr (bad options, end before begin), others the log
            logs = [p for p in (self._log, Path(user_log) if user_log else None) if p]
            reason = _errors(said()) or next(filter(None, (_errors(_read(p)) for p in logs)),
                                             "") or str(failed)
            if self._log is not None:
                self._log.unlink(missing_ok=True)
            if gui and _NO_DISPLAY in reason:
                shown = os.environ.get("DISPLAY", "")
                raise GuiUnavailableError(
                    f"--gui: sumo-gui cannot open the display DISPLAY={shown} (no X server "
                    "answers there); start one or set DISPLAY to one, or leave out --gui for "
                    "the headless run") from None
            raise SumoStartError(reason) from None
        self._types: dict[str, tuple[float, float, float, float]] = {}
        self._vehicle_types: dict[str, tuple[float, float, float, float]] = {}
        self._speed_limits: dict[str, tuple[float, float]] = {}  # vehicle: (factor, max speed)
        self._lane_speeds: dict[str, float] = {}
        self._lane_cache: dict[str, tuple] = {}
        self._edge_lanes: dict[str, tuple[str, ...]] = {}  # a network's lanes do not change
        self._keeps: dict[str, bool] = {}
        self._copies: set[str] = set()
        self._poses: dict[str, tuple[float, float, float]] = {}  # this step's, read on demand
        self._calls = _HotCalls.of(api)
        self._link_lights: dict[tuple[str, str], tuple[str, int] | None] | None = None
        self._controlled: dict[str, dict[str, tuple[str, int]]] = {}
        self._light_states: dict[str, str] = {}  # this step's, read on demand

    # --- time -------------------------------------------------------------------------------
    def step(self) -> None:
        self._poses.clear()
        self._light_states.clear()
        self._ls.simulationStep()

    def time_s(self) -> float:
        return self._ls.simulation.getTime()

    def step_length_s(self) -> float:
        return self._ls.simulation.getDeltaT()

    def end_time_s(self) -> float:
        return self._ls.simulation.getEndTime()

    def min_expected(self) -> int:
        return self._ls.simulation.getMinExpectedNumber()

    def close(self) -> None:
        try:
            self._ls.close()
        finally:
            if self._log is not None:
                self._log.unlink(missing_ok=True)

    # --- vehicles -----------------------------------------------------------------------------
    def vehicle_ids(self) -> tuple[str, ...]:
        return self._ls.vehicle.getIDList()

    def departed_ids(self) -> tuple[str, ...]:
        return self._ls.simulation.getDepartedIDList()

    def arrived_ids(self) -> tuple[str, ...]:
        return self._ls.simulation.getArrivedIDList()

    def parameter(self, vehicle_id: str, key: str) -> str:
        """A generic parameter of the vehicle, else of its vType; '' if neither has it."""
        v = self._ls.vehicle.getParameter(vehicle_id, key)
        if v:
            return v
        return self._ls.vehicletype.getParameter(self._ls.vehicle.getTypeID(vehicle_id), key)

    def set_parameter(self, vehicle_id: str, key: str, value: str) -> None:
        """Set a generic parameter of the vehicle (e.g. ``gt.controller``)."""
        self._ls.vehicle.setParameter(vehicle_id, key, value)

    def route_ahead(self, vehicle_id: str) -> tuple[str, ...]:
        route = self._ls.vehicle.getRoute(vehicle_id)
        return tuple(route[self._ls.vehicle.getRouteIndex(vehicle_id):])

    def limits(self, vehicle_id: str) -> tuple[float, float]:
        """(max acceleration, max deceleration) of the vehicle's type [m/s^2]."""
        t = self._type(vehicle_id)
        return t[2], t[3]

    def _type(self, vehicle_id: str) -> tuple[float, float, float, float]:
        """(length, width, accel, decel) of the vehicle's type, read once per vehicle."""
        t = self._vehicle_types.get(vehicle_id)
        if t is None:
            tid = self._ls.vehicle.getTypeID(vehicle_id)
            t = self._types.get(tid)
            if t is None:
                vt = self._ls.vehicletype
                t = (vt.getLength(tid), vt.getWidth(tid), vt.getAccel(tid), vt.getDecel(tid))
                self._types[tid] = t
            self._vehicle_types[vehicle_id] = t
        return t

    def observe(self, vehicle_id: str, poses: bool = True) -> VehicleObservation:
        """One vehicle's state, read with individual calls (without ``poses``: lane, position on
        it and speed only; acceleration and pose NaN)."""
        v = self._ls.vehicle
        length, width, _, _ = self._type(vehicle_id)
        if not poses:
            return VehicleObservation(vehicle_id, v.getLaneID(vehicle_id),
                                      v.getLanePosition(vehicle_id), v.getSpeed(vehicle_id),
                                      math.nan, math.nan, math.nan, math.nan, length, width)
        x, y = v.getPosition(vehicle_id)
        return VehicleObservation(vehicle_id, v.getLaneID(vehicle_id), v.getLanePosition(vehicle_id),
                                  v.getSpeed(vehicle_id), v.getAcceleration(vehicle_id), x, y,
                                  v.getAngle(vehicle_id), length, width)

    def pose(self, vehicle_id: str) -> tuple[float, float, float]:
        """The centre (x, y) [m] and heading [rad, math convention] of the vehicle's footprint
        (read once a step: the scene and the listeners ask for the same vehicles)."""
        got = self._poses.get(vehicle_id)
        if got is None:
            c = self._calls
            length = self._type(vehicle_id)[0]
            x, y = c.position(vehicle_id)
            a = math.radians(c.angle(vehicle_id))
            hx, hy = math.sin(a), math.cos(a)
            half = length / 2
            got = self._poses[vehicle_id] = (x - half * hx, y - half * hy, math.atan2(hy, hx))
        return got

    def acceleration(self, vehicle_id: str) -> float:
        """The vehicle's acceleration in the last step [m/s^2]."""
        return self._ls.vehicle.getAcceleration(vehicle_id)

    def observe_all(self, vehicle_ids: Sequence[str],
                    poses: bool = True) -> dict[str, VehicleObservation]:
        """Every listed vehicle's state (see :meth:`observe`).

        Direct reads, not subscriptions: they measured no faster here, and a subscribed vehicle
        that someone else removes makes libsumo's next step raise.
        """
        if poses:
            return {vid: self.observe(vid) for vid in vehicle_ids}
        nan = math.nan
        return {vid: VehicleObservation(vid, lane, place, speed, nan, nan, nan, nan, t[0], t[1])
                for vid, lane, place, speed, t in zip(vehicle_ids,
                                                      *self.observe_columns(vehicle_ids))}

    def observe_columns(self, vehicle_ids: Sequence[str]
                        ) -> tuple[list[str], list[float], list[float],
                                   list[tuple[float, float, float, float]]]:
        """Every listed vehicle's lane, place on it [m] and speed [m/s], and its type's (length,
        width, accel, decel), as columns in the listed order (the loop's read, without a tuple
        per vehicle; ``observe_all(ids, False)`` is these, a tuple per vehicle)."""
        c = self._calls
        types, typ = self._vehicle_types, self._type
        return ([*map(c.lane, vehicle_ids)], [*map(c.lane_position, vehicle_ids)],
                [*map(c.speed, vehicle_ids)], [types.get(v) or typ(v) for v in vehicle_ids])

    def keeps_right_of_way(self, vehicle_id: str) -> bool:
        """Whether SUMO's junction model makes the vehicle give way by the rules (its vType does
        not set jmIgnoreFoeProb or jmIgnoreJunctionFoeProb), read once per vType."""
        tid = self._ls.vehicle.getTypeID(vehicle_id)
        keeps = self._keeps.get(tid)
        if keeps is None:
            vt = self._ls.vehicletype
            keeps = all(float(vt.getParameter(tid, f"junctionModel.{k}") or 0.0) <= 0.0
                        for k in ("jmIgnoreFoeProb", "jmIgnoreJunctionFoeProb"))
            self._keeps[tid] = keeps
        return keeps

    def leader(self, vehicle_id: str, range_m: float) -> tuple[str, float] | None:
        """The vehicle ahead within ``range_m`` and the gap to its rear (less the ego's minGap)."""
        r = self._calls.leader(vehicle_id, range_m)
        return (r[0], r[1]) if r and r[0] else None

    def speeds(self) -> dict[str, float]:
        """Every vehicle's speed [m/s]."""
        v = self._ls.vehicle
        return {vid: v.getSpeed(vid) for vid in v.getIDList()}

    def type_of(self, vehicle_id: str) -> str:
        """The vehicle's vType id."""
        return self._ls.vehicle.getTypeID(vehicle_id)

    def retype(self, vehicle_id: str, type_id: str, copy_of: str) -> None:
        """Give the vehicle the vType ``type_id``, a copy of ``copy_of`` made on first use; its
        chosen speed factor is kept (the copy would draw a new one)."""
        if type_id not in self._copies:
            self._ls.vehicletype.copy(copy_of, type_id)
            self._copies.add(type_id)
        factor = self._ls.vehicle.getSpeedFactor(vehicle_id)
        self._ls.vehicle.setType(vehicle_id, type_id)
        self._ls.vehicle.setSpeedFactor(vehicle_id, factor)
        self._vehicle_types.pop(vehicle_id, None)
        self._speed_limits.pop(vehicle_id, None)
        self._poses.pop(vehicle_id, None)  # a new length moves the centre

    def take_control(self, vehicle_id: str, speed_mode: int = SPEED_MODE) -> None:
        """Command the vehicle's speed from now on, under ``speed_mode`` (see ``SPEED_MODE``)."""
        self._ls.vehicle.setSpeedMode(vehicle_id, speed_mode)

    def lane_change_mode(self, vehicle_id: str) -> int:
        """The vehicle's lane-change mode (SUMO's bit set; 1621 by default)."""
        return self._ls.vehicle.getLaneChangeMode(vehicle_id)

    def set_lane_change_mode(self, vehicle_id: str, mode: int) -> None:
        self._ls.vehicle.setLaneChangeMode(vehicle_id, mode)

    def speed_cap_mps(self, vehicle_id: str, lanes: Iterable[str]) -> float:
        """The fastest SUMO lets the vehicle drive on any of ``lanes`` [m/s]: the lowest lane
        limit times its speed factor, or its type's top speed if lower (both read once per
        vehicle, the limits once per lane); inf for no lane."""
        f = self._speed_limits.get(vehicle_id)
        if f is None:
            v = self._ls.vehicle
            f = self._speed_limits[vehicle_id] = (v.getSpeedFactor(vehicle_id),
                                                  v.getMaxSpeed(vehicle_id))
        speeds, lowest = self._lane_speeds, math.inf
        for lane in lanes:
            m = speeds.get(lane)
            if m is None:
                m = speeds[lane] = self._ls.lane.getMaxSpeed(lane)
            lowest = min(lowest, m)
        return min(lowest * f[0], f[1]) if lowest < math.inf else math.inf

    def allowed_speed(self, vehicle_id: str) -> float:
        """The vehicle's lane's speed limit times its speed factor [m/s] (SUMO's desired speed)."""
        return self._calls.allowed_speed(vehicle_id)

    def set_speed(self, vehicle_id: str, speed_mps: float) -> None:
        self._calls.set_speed(vehicle_id, speed_mps)

    def collisions(self) -> list[tuple[str, str, str]]:
        """(collider, victim, type) of the collisions SUMO detected in the last step."""
        return [(c.collider, c.victim, c.type) for c in self._ls.simulation.getCollisions()]

    # --- what sumo-gui and SUMO's outputs show (nothing of it moves a vehicle) -------------------
    def set_colour(self, vehicle_id: str, rgba: tuple[int, int, int, int]) -> None:
        """Paint the vehicle (sumo-gui; the ``color`` of SUMO's outputs)."""
        self._ls.vehicle.setColor(vehicle_id, rgba)

    def show_area(self, x_min: float, y_min: float, x_max: float, y_max: float,
                  view: str = "View #0") -> None:
        """Zoom sumo-gui's view onto this rectangle of the network [m] (``gui=True`` only)."""
        if not self._gui:
            raise RuntimeError("a view to zoom needs sumo-gui (SumoWorld(..., gui=True))")
        self._ls.gui.setBoundary(view, x_min, y_min, x_max, y_max)

    def screenshot(self, path: Path, width: int = -1, height: int = -1,
                   view: str = "View #0") -> None:
        """Save sumo-gui's view to ``path`` (PNG by its extension; -1: the view's own size).

        SUMO writes the file during the next step. Only through ``sumo-gui`` (``gui=True``).
        """
        if not self._gui:
            raise RuntimeError("a screenshot needs sumo-gui (SumoWorld(..., gui=True))")
        self._ls.gui.screenshot(view, str(path), width, height)

    # --- lanes (the paths.LaneSource protocol) ----------------------------------------------------
    def lane_shape(self, lane_id: str) -> Sequence[tuple[float, float]]:
        return self._lane(lane_id)[0]

    def lane_length(self, lane_id: str) -> float:
        return self._lane(lane_id)[1]

    def lane_edge(self, lane_id: str) -> str:
        return self._lane(lane_id)[2]

    def lane_links(self, lane_id: str) -> Sequence[tuple[str, str]]:
        return self._lane(lane_id)[3]

    def link_info(self, from_lane: str, to_lane: str) -> tuple[bool, bool]:
        """(major: SUMO's link has priority, signalised: a traffic light controls it)."""
        return self._lane(from_lane)[4].get(to_lane, (False, False))

    def link_foes(self, from_lane: str, to_lane: str) -> tuple[str, ...]:
        """The lanes before the links with right of way over the link between two lanes
        (``lane.getFoes``: their approach lanes, lane by lane, and the first internal lane of one
        that waits inside; for a link with an internal junction, that junction's ``incLanes``;
        read once per link); none where SUMO has no connection between them (a way rebuilt
        inside a junction after a lane change there names the approach lane it left)."""
        try:
            return tuple(self._ls.lane.getFoes(from_lane, to_lane))
        except self._ls.TraCIException:
            return ()

    def internal_foes(self, internal_lane: str) -> tuple[str, ...]:
        """The internal lanes SUMO takes for foes of the link that leaves an internal lane
        (``lane.getInternalFoes``; for the lane after an internal junction, that junction's
        ``intLanes`` in the network file; read once per link, the table interns its links); none
        for a lane SUMO does not know."""
        try:
            return tuple(self._ls.lane.getInternalFoes(internal_lane))
        except self._ls.TraCIException:
            return ()

    def approach_lanes(self, junction: str) -> tuple[str, ...]:
        """The lanes of the edges (not internal ones) that lead into a junction
        (``junction.getIncomingEdges``); none for a junction SUMO does not know."""
        try:
            edges = self._ls.junction.getIncomingEdges(junction)
        except self._ls.TraCIException:
            return ()
        return tuple(lane for e in edges if not e.startswith(":") for lane in self.edge_lanes(e))

    def link_states(self, from_lane: str) -> dict[str, str]:
        """The current state of each signalised link leaving a lane (to lane -> SUMO's state
        letter; links no light controls may be left out).

        Read from each light's state string (once a step a light) at the link's index: the
        letter SUMO gives the link itself (``lane.getLinks``; checked equal at every step of
        300 s on the eight signalised RESCO networks), for a fraction of the cost; a lane with a
        signalised link no light lists is read link by link."""
        controlled = self._controlled.get(from_lane)
        if controlled is None:
            controlled = self._controlled[from_lane] = self._lights_of(from_lane)
        if not controlled:
            return {link[0]: link[5] for link in self._calls.links(from_lane)}
        states = self._light_states
        out = {}
        for to_lane, (tls, index) in controlled.items():
            state = states.get(tls)
            if state is None:
                state = states[tls] = self._ls.trafficlight.getRedYellowGreenState(tls)
            out[to_lane] = state[index]
        return out

    def _lights_of(self, from_lane: str) -> dict[str, tuple[str, int]]:
        """Each signalised link leaving a lane -> (its light, its index there); empty if one of
        them is not in a light's controlled links (then the lane is read link by link)."""
        if self._link_lights is None:
            tl = self._ls.trafficlight
            lights: dict[tuple[str, str], tuple[str, int] | None] = {}
            for tls in tl.getIDList():
                for index, group in enumerate(tl.getControlledLinks(tls)):
                    for link in group:
                        pair = (link[0], link[1])
                        # a pair at two places is not one letter: read such lanes link by link
                        lights[pair] = None if lights.get(pair, (tls, index)) != (tls, index) \
                            else (tls, index)
            self._link_lights = lights
        out = {}
        for to_lane, (_, signalised) in self._lane(from_lane)[4].items():
            if signalised:
                where = self._link_lights.get((from_lane, to_lane))
                if where is None:
                    return {}
                out[to_lane] = where
        return out

    def edge_lanes(self, edge_id: str) -> Sequence[str]:
        got = self._edge_lanes.get(edge_id)
        if got is None:
            got = self._edge_lanes[edge_id] = tuple(
                f"{edge_id}_{i}" for i in range(self._ls.edge.getLaneNumber(edge_id)))
        return got

    def _lane(self, lane_id: str) -> tuple:
        c = self._lane_cache.get(lane_id)
        if c is None:
            ln = self._ls.lane
            links = ln.getLinks(lane_id)
            c = (tuple(ln.getShape(lane_id)), ln.getLength(lane_id), ln.getEdgeID(lane_id),
                 tuple((link[0], link[4]) for link in links),
                 {link[0]: (bool(link[1]), link[5] in SIGNAL_STATES) for link in links})
            self._lane_cache[lane_id] = c
        return c
