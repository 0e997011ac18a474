"""As Quanser's pal.products.qcar (Quanser_Academic_Resources, 0_libraries/python/pal/products/
qcar.py), the virtual QCar 2 only.

What it keeps of Quanser's behaviour: importing it runs the configuration check, which asks on
stdin; ``QCar`` opens its HIL card on ``tcpip://localhost:hilPort`` and, when that fails, prints
the error and carries on with a card that is not valid (qcar.py:91-94); ``read`` and ``write``
print a HIL error and carry on (:344-345, :419-420); after ``read`` the readings are pal's shapes,
numpy scalars for the tach, current and voltage and a one-element array for the encoder, views
into its read buffers (:350-355); ``write`` clips throttle to ``pwmLimit`` and steering to 0.6 rad
(:367-368); ``terminate`` writes zeros and closes the card (:273-291).
"""

import json
from os.path import dirname, exists, join, realpath

import numpy as np

import standin_world as W
from pal.products.qcar_config import QCar_check
from quanser.hardware import HIL, MAX_STRING_LENGTH, HILError

IS_PHYSICAL_QCAR = False
QCAR_CONFIG_PATH = join(dirname(realpath(__file__)), "qcar_config.json")
W.CALLS.append(("import pal.products.qcar", exists(QCAR_CONFIG_PATH)))
QCar_check(IS_PHYSICAL_QCAR)
QCAR_CONFIG = json.load(open(QCAR_CONFIG_PATH))


class QCar:
    def __init__(self, readMode=0, frequency=500, pwmLimit=0.3, steeringBias=0, hilPort=18960):
        W.CALLS.append(("QCar", readMode, frequency, pwmLimit, steeringBias, hilPort))
        self.card = HIL()
        self.hardware = IS_PHYSICAL_QCAR
        self.carType = QCAR_CONFIG["cartype"]
        try:
            self.card.open(QCAR_CONFIG["carname"], f"0@tcpip://localhost:{hilPort}?nagle='off'")
        except HILError as e:
            print(e.get_error_message())
        if self.carType == 0:
            print("No QCar found!")
            return
        self.readMode = readMode
        self.pwmLimit = pwmLimit
        self.steeringBias = steeringBias
        self.frequency = frequency
        self.CPS_TO_MPS = (1 / (720.0 * 4) * QCAR_CONFIG["PIN_TO_SPUR_RATIO"] * 2 * np.pi
                           * QCAR_CONFIG["WHEEL_RADIUS"])
        self.readAnalogBuffer = np.zeros(2, dtype=np.float64)
        self.readEncoderBuffer = np.zeros(1, dtype=np.int32)
        self.readOtherBuffer = np.zeros(7, dtype=np.float64)
        if self.card.is_valid():
            try:
                self.card.set_card_specific_options(
                    f"steer_bias={steeringBias};motor_limit={pwmLimit};", MAX_STRING_LENGTH)
            except HILError as e:
                print(e.get_error_message())
            print("QCar configured successfully.")
        self.motorCurrent = np.zeros(1, dtype=np.float64)
        self.batteryVoltage = np.zeros(1, dtype=np.float64)
        self.motorEncoder = np.zeros(1, dtype=np.int32)
        self.motorTach = np.zeros(1, dtype=np.float64)
        self.accelerometer = np.zeros(3, dtype=np.float64)
        self.gyroscope = np.zeros(3, dtype=np.float64)

    def read(self):
        try:
            self.card.read(self.readAnalogBuffer, self.readEncoderBuffer, self.readOtherBuffer)
        except HILError as h:
            print(h.get_error_message())
        finally:
            self.motorCurrent = self.readAnalogBuffer[0]
            self.batteryVoltage = self.readAnalogBuffer[1]
            self.gyroscope = self.readOtherBuffer[0:3]
            self.accelerometer = self.readOtherBuffer[3:6]
            self.motorEncoder = self.readEncoderBuffer
            self.motorTach = self.readOtherBuffer[-1] * self.CPS_TO_MPS

    def write(self, throttle, steering, LEDs=None):
        W.CALLS.append(("write", throttle, steering,
                        None if LEDs is None else np.asarray(LEDs).tolist()))
        u = np.clip(throttle, -self.pwmLimit, self.pwmLimit)
        delta = np.clip(steering, -0.6, 0.6)
        try:
            self.card.write(float(u), float(delta))
        except HILError as h:
            print(h.get_error_message())

    def terminate(self):
        try:
            self.write(0, 0, np.zeros(16, dtype=np.int8))
            self.card.close()
        except HILError as h:
            print(h.get_error_message())
        W.CALLS.append(("terminate",))

    def __enter__(self):
        return self

    def __exit__(self, type, value, traceback):
        self.terminate()
