"""PalQCar2 against the stand-in of Quanser's ``pal`` (tests/quanser_standins, the ``quanser``
fixture): pal's signature, shapes, clipping and silent failures, every call recorded."""

import io
import subprocess
import sys
import textwrap
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from hil_bridge import CarTerminatedError, PalQCar2, QCar2, QCarUnavailableError
from hil_bridge.constants import METRES_PER_ENCODER_COUNT
from hil_bridge.pal_adapter import CardNotOpenError


def _forget_pal() -> dict[str, ModuleType]:
    gone = {k: v for k, v in sys.modules.items() if k == "pal" or k.startswith("pal.")}
    for k in gone:
        del sys.modules[k]
    return gone


@pytest.fixture
def no_pal_modules():
    """Run with no pal module loaded, and leave none behind."""
    saved = _forget_pal()
    yield
    _forget_pal()
    sys.modules.update(saved)


class FixedModel:
    """A real-time model serving fixed readings on pal's channels, keeping what it is written."""

    def __init__(self) -> None:
        self.writes: list[tuple[float, float]] = []

    def read(self, analog, encoder, other) -> None:
        analog[:] = (1.25, 11.9)
        encoder[0] = 98765
        other[:] = (0.1, 0.2, 0.3, 1.5, 0.0, 9.81, 4321.0)  # the tach in counts/s

    def write(self, throttle: float, steering: float) -> None:
        self.writes.append((throttle, steering))


@pytest.fixture
def pal(quanser, monkeypatch):
    """The stand-in pal, its qcar module imported once (its question on stdin answered "2"), a
    model serving HIL ports 18960 (pal's default) and 18961; returns (world, the model)."""
    world = quanser.world
    with monkeypatch.context() as m:
        m.setattr(sys, "stdin", io.StringIO("2\n"))
        import pal.products.qcar  # noqa: F401
    model = FixedModel()
    world.serve(18960, model)
    world.serve(18961, model)
    return world, model


def _car_calls(world) -> list[tuple]:
    return [c for c in world.CALLS if c[0] in ("QCar", "write", "terminate")]


def test_construction_arguments(pal):
    world, _ = pal
    PalQCar2()
    PalQCar2(read_mode=1, frequency_hz=200.0, pwm_limit=0.2, steering_bias_rad=0.01,
             hil_port=18961)
    assert _car_calls(world) == [("QCar", 0, 500.0, 0.3, 0.0, 18960),
                                 ("QCar", 1, 200.0, 0.2, 0.01, 18961)]


def test_satisfies_the_protocol(pal):
    car = PalQCar2(pwm_limit=0.25)
    assert isinstance(car, QCar2)
    assert car.pwmLimit == 0.25


def test_write_passes_the_command_through_and_pal_clips_it_to_its_pwm_limit(pal):
    world, model = pal
    car = PalQCar2(pwm_limit=0.2)
    leds = [0, 0, 0, 0, 1, 0, 1, 1]
    car.write(0.5, -0.9, leds)  # beyond the limits: clipping is pal's job
    car.write(-0.1, 0.2)
    assert _car_calls(world)[1:] == [("write", 0.5, -0.9, leds), ("write", -0.1, 0.2, None)]
    assert model.writes == [(0.2, -0.6), (-0.1, 0.2)]  # pal's pwmLimit, its 0.6 rad


def test_non_finite_commands_never_reach_the_car(pal):
    world, model = pal
    car = PalQCar2()
    with pytest.raises(ValueError, match="throttle"):
        car.write(float("nan"), 0.0)
    with pytest.raises(ValueError, match="steering"):
        car.write(0.0, float("inf"))
    assert [c for c in world.CALLS if c[0] == "write"] == [] and model.writes == []


def test_read_mirrors_pal_readings_as_plain_values(pal):
    car = PalQCar2()
    car.read()
    raw = car._car
    # pal's own shapes after a read: numpy scalars, and the encoder's one-element buffer
    assert np.ndim(raw.motorTach) == 0 and np.shape(raw.motorEncoder) == (1,)
    # the tach channel is in counts/s; pal turns it into m/s with the encoder's distance per count
    assert car.motorTach == pytest.approx(4321.0 * METRES_PER_ENCODER_COUNT, rel=1e-12)
    assert type(car.motorTach) is float
    assert car.motorEncoder == 98765 and type(car.motorEncoder) is int
    assert car.gyroscope.tolist() == [0.1, 0.2, 0.3]
    assert car.accelerometer.tolist() == [1.5, 0.0, 9.81]
    assert (car.motorCurrent, car.batteryVoltage) == (1.25, 11.9)
    # copies: pal overwriting its buffers does not change what we read
    raw.readOtherBuffer[:] = -1.0
    assert car.gyroscope.tolist() == [0.1, 0.2, 0.3]


def test_exit_writes_zero_then_terminates_even_after_an_exception(pal):
    world, _ = pal
    with pytest.raises(ZeroDivisionError):
        with PalQCar2() as car:
            car.write(0.2, 0.1)
            1 / 0
    # ours, then pal's own zero write (all 16 LEDs off) as it closes the card
    assert _car_calls(world)[1:] == [("write", 0.2, 0.1, None), ("write", 0.0, 0.0, None),
                                     ("write", 0, 0, [0] * 16), ("terminate",)]
    assert car.is_terminated


def test_exit_without_exception(pal):
    world, _ = pal
    with PalQCar2() as car:
        car.read()
    assert _car_calls(world)[-3:] == [("write", 0.0, 0.0, None), ("write", 0, 0, [0] * 16),
                                      ("terminate",)]


def test_after_terminate_nothing_reaches_the_car(pal):
    world, _ = pal
    car = PalQCar2()
    car.terminate()
    car.terminate()
    with pytest.raises(CarTerminatedError):
        car.write(0.1, 0.0)
    with pytest.raises(CarTerminatedError):
        car.read()
    with car:  # exiting a terminated car is quiet and terminates once only
        pass
    assert _car_calls(world)[1:] == [("write", 0, 0, [0] * 16), ("terminate",)]


def test_no_qcar_found(pal, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules["pal.products.qcar"].QCAR_CONFIG, "cartype", 0)
    with pytest.raises(QCarUnavailableError, match="found no QCar"):
        PalQCar2()
    assert "No QCar found!" in capsys.readouterr().out  # what pal itself says, and carries on


def test_a_port_no_model_serves_is_an_error_where_pal_only_prints(pal, capsys):
    world, _ = pal
    with pytest.raises(CardNotOpenError, match="could not open HIL port 18970") as e:
        PalQCar2(hil_port=18970)
    assert e.value.hil_port == 18970
    assert "18970" in capsys.readouterr().out  # pal printed its HIL error
    # pal itself carries on: its reads print and leave zeros, its writes go nowhere
    raw = sys.modules["pal.products.qcar"].QCar(hilPort=18970)
    raw.read()
    raw.write(0.3, 0.0)
    assert raw.motorTach == 0.0 and int(raw.motorEncoder[0]) == 0
    assert "not open" in capsys.readouterr().out


def test_clear_error_without_pal(no_pal_modules, monkeypatch):
    monkeypatch.setitem(sys.modules, "pal", None)  # "pal" cannot be imported, installed or not
    with pytest.raises(QCarUnavailableError, match="Quanser's pal package is not installed") as e:
        PalQCar2()
    assert isinstance(e.value.__cause__, ImportError)


def test_clear_error_when_pal_fails_at_import(no_pal_modules, tmp_path, monkeypatch):
    # pal's module body calls os.getlogin(), which raises OSError without a login terminal
    pkg = tmp_path / "pal" / "products"
    pkg.mkdir(parents=True)
    (tmp_path / "pal" / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "qcar.py").write_text("raise OSError(6, 'No such device or address')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(QCarUnavailableError, match="failed to import") as e:
        PalQCar2()
    assert isinstance(e.value.__cause__, OSError)


def test_importing_hil_bridge_does_not_import_pal(tmp_path):
    # A pal on the path that fails loudly if anything imports it.
    (tmp_path / "pal").mkdir()
    (tmp_path / "pal" / "__init__.py").write_text("raise SystemExit('pal was imported')\n")
    code = textwrap.dedent("""
        import sys
        import hil_bridge
        car = hil_bridge.SimulatedQCar2(seed=0)
        car.advance(0.1)
        car.read()
        assert not any(m == "pal" or m.startswith("pal.") for m in sys.modules), sys.modules
        print("ok")
    """)
    root = Path(__file__).resolve().parents[3]
    out = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True,
                         env={"PYTHONPATH": f"{tmp_path}:{root}", "PATH": ""}, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
