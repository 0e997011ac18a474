"""As Quanser's ``quanser.hardware`` (the Quanser SDK), the part pal's QCar uses: a HIL card opened
on ``0@tcpip://localhost:PORT`` (what serves that port: ``standin_world.serve``); every failure a
``HILError``, which pal catches and prints. Simplified: ``read`` and ``write`` take the buffers
pal's QCar 2 reads and the throttle and steering it writes, not the SDK's channel lists."""

import re

import standin_world as W


class HILError(Exception):
    def __init__(self, message: str) -> None:
        super().__init__(message)
        self._message = message

    def get_error_message(self) -> str:
        return self._message


MAX_STRING_LENGTH = 2048


class HIL:
    def __init__(self) -> None:
        self._port: int | None = None

    def open(self, card_type: str, card_identifier: str) -> None:
        m = re.search(r"tcpip://localhost:(\d+)", card_identifier)
        port = int(m.group(1)) if m else None
        W.CALLS.append(("HIL.open", card_type, card_identifier))
        if port is None or W.server(port) is None:
            raise HILError(f"the HIL card {card_type} at {card_identifier} could not be opened: "
                           "nothing serves it")
        self._port = port

    def is_valid(self) -> bool:
        return self._port is not None

    def _model(self):
        if self._port is None:
            raise HILError("the HIL card is not open")
        model = W.server(self._port)
        if model is None:
            raise HILError(f"the HIL card on port {self._port} stopped answering")
        return model

    def set_card_specific_options(self, options: str, max_length: int) -> None:
        W.CALLS.append(("set_card_specific_options", self._port, options))
        self._model()

    def read(self, analog, encoder, other) -> None:
        self._model().read(analog, encoder, other)

    def write(self, throttle: float, steering: float) -> None:
        self._model().write(throttle, steering)

    def close(self) -> None:
        self._port = None
