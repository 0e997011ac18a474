import json
from os.path import dirname, join, realpath

import standin_world as W


class QCar_check:
    """As Quanser's: on a machine that is not the car it asks which virtual car, then writes
    qcar_config.json beside itself."""

    def __init__(self, IS_PHYSICAL):
        answer = input("Would you like to use virtual QCar1 or QCar2? (enter 1 or 2)")
        W.CALLS.append(("QCar_check", IS_PHYSICAL, answer))
        if answer not in ("1", "2"):
            raise SystemExit("Wrong car type")
        with open(join(dirname(realpath(__file__)), "qcar_config.json"), "w") as f:
            json.dump({"cartype": int(answer), "carname": "qcar2" if answer == "2" else "qcar"},
                      f)
