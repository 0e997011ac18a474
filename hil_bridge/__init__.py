"""Hardware-in-the-loop bridge to a Quanser QCar 2: the simulator-free part.

``QCar2`` is the car interface (modelled on Quanser's ``pal.products.qcar.QCar``);
``SimulatedQCar2`` is a clock-free plant with encoder, noise and lag; ``PalQCar2`` drives Quanser's
real car when ``pal`` is installed (imported lazily: importing this package never imports pal);
``ScaleMap`` converts between SUMO's full scale and the car's 1/10 scale.
"""

from hil_bridge.pal_adapter import PalQCar2, QCarUnavailableError
from hil_bridge.plant import DrivetrainParams, SensorParams, SimulatedQCar2
from hil_bridge.protocol import CarTerminatedError, QCar2, ZeroOnExit, stop_and_terminate
from hil_bridge.scaling import ScaleMap

__all__ = [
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
