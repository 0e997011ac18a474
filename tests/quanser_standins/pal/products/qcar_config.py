"""As Quanser's pal.products.qcar_config: on a machine that is not the car, ``QCar_check`` asks
which virtual car (at every import of pal.products.qcar), then writes ``qcar_config.json`` beside
itself with that car's figures (qcar_config.py:39-51, :78-84, :112-118)."""

import json
from os.path import dirname, join, realpath

import standin_world as W


class QCar_check:
    def __init__(self, IS_PHYSICAL):
        answer = input("Would you like to use virtual QCar1 or QCar2? (enter 1 or 2)")
        W.CALLS.append(("QCar_check", IS_PHYSICAL, answer))
        if answer not in ("1", "2"):
            raise SystemExit("Wrong car type")
        config = {"cartype": int(answer), "carname": "qcar2" if answer == "2" else "qcar",
                  "WHEEL_RADIUS": 0.066 / 2, "WHEEL_BASE": 0.256,
                  "PIN_TO_SPUR_RATIO": (13.0 * 19.0) / (70.0 * 37.0)}
        with open(join(dirname(realpath(__file__)), "qcar_config.json"), "w") as f:
            json.dump(config, f)
