"""Hardware-in-the-loop bridge to a Quanser QCar 2: the simulator-free part.

``QCar2`` is the car interface (modelled on Quanser's ``pal.products.qcar.QCar``);
``SimulatedQCar2`` is a clock-free plant with encoder, noise and lag; ``PalQCar2`` drives Quanser's
real car when ``pal`` is installed (imported lazily: importing this package never imports pal);
``ScaleMap`` converts between SUMO's full scale and the car's 1/10 scale; ``QCarDriver`` is one
car's side of the control loop (odometry, speed loop, watchdog) and ``HilParams`` its numbers;
``DelayedLink`` carries another vehicle's state with latency and noise.

This package knows the QCar and nothing of the game or of SUMO: it imports nothing from
``gt_plugin`` (the hil *stage* that drives it lives in ``gt_plugin.stages``). The one exception is
``hil_bridge.run``, the command line kept at this name, which only forwards to
``gt_plugin.run_hil``.
"""

from hil_bridge.driver import QCarDriver
from hil_bridge.link import DelayedLink, LinkParams, StateMessage
from hil_bridge.pal_adapter import PalQCar2, QCarUnavailableError
from hil_bridge.params import NOISE_SIGMAS, EstimateBounds, HilParams
from hil_bridge.plant import DrivetrainParams, SensorParams, SimulatedQCar2
from hil_bridge.protocol import CarTerminatedError, QCar2, ZeroOnExit, stop_and_terminate
from hil_bridge.scaling import ScaleMap
from hil_bridge.speed_control import PIGains, SpeedPI
from hil_bridge.watchdog import FAULT_KINDS, Fault, WatchdogParams

__all__ = [
    "HilParams",
    "EstimateBounds",
    "NOISE_SIGMAS",
    "QCarDriver",
    "DelayedLink",
    "LinkParams",
    "StateMessage",
    "PIGains",
    "SpeedPI",
    "Fault",
    "FAULT_KINDS",
    "WatchdogParams",
    "QCar2",
    "CarTerminatedError",
    "ZeroOnExit",
    "stop_and_terminate",
    "DrivetrainParams",
    "SensorParams",
    "SimulatedQCar2",
    "PalQCar2",
    "QCarUnavailableError",
    "ScaleMap",
]
