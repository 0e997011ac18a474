"""As Quanser's pal.products.qcar: its import runs the configuration check (which asks on stdin)."""

import json
from os.path import dirname, exists, join, realpath

import numpy as np

import standin_world as W
from hil_bridge import SimulatedQCar2
from pal.products.qcar_config import QCar_check

QCAR_CONFIG_PATH = join(dirname(realpath(__file__)), "qcar_config.json")
W.CALLS.append(("import pal.products.qcar", exists(QCAR_CONFIG_PATH)))
QCar_check(False)
QCAR_CONFIG = json.load(open(QCAR_CONFIG_PATH))


class QCar:
    def __init__(self, readMode=0, frequency=500, pwmLimit=0.3, steeringBias=0, hilPort=18960):
        W.CALLS.append(("QCar", readMode, frequency, pwmLimit, steeringBias, hilPort))
        if hilPort not in W.PORTS:
            raise RuntimeError(f"no real-time model serves port {hilPort}")
        self.carType = QCAR_CONFIG["cartype"]
        self.plant = SimulatedQCar2(seed=hilPort, pwm_limit=pwmLimit)
        W.CARS[hilPort] = self
        self.motorTach = np.zeros(1)
        self.motorEncoder = np.zeros(1, dtype=np.int32)
        self.gyroscope = np.zeros(3)
        self.accelerometer = np.zeros(3)
        self.motorCurrent = np.zeros(1)
        self.batteryVoltage = np.zeros(1)

    def read(self):
        W.sync()
        p = self.plant
        p.read()
        self.motorTach[0] = p.motorTach
        self.motorEncoder[0] = p.motorEncoder
        self.batteryVoltage[0] = p.batteryVoltage

    def write(self, throttle, steering, LEDs=None):
        W.CALLS.append(("write", throttle, steering))
        self.plant.write(float(np.clip(throttle, -0.3, 0.3)), float(np.clip(steering, -0.6, 0.6)))

    def terminate(self):
        W.CALLS.append(("terminate",))
