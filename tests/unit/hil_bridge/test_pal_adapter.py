"""PalQCar2 against a fake ``pal`` package that records every call."""

import subprocess
import sys
import textwrap
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from hil_bridge import CarTerminatedError, PalQCar2, QCar2, QCarUnavailableError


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


@pytest.fixture
def fake_pal(no_pal_modules, monkeypatch):
    """Insert fake ``pal``, ``pal.products``, ``pal.products.qcar``; return the call log."""
    calls: list[tuple] = []

    class FakeQCar:
        # pal's signature and its read buffers: 1-element arrays and views into one buffer
        def __init__(self, readMode=0, frequency=500, pwmLimit=0.3, steeringBias=0,
                     hilPort=18960):
            calls.append(("init", dict(readMode=readMode, frequency=frequency,
                                       pwmLimit=pwmLimit, steeringBias=steeringBias,
                                       hilPort=hilPort)))
            self.carType = 2
            self.pwmLimit = pwmLimit
            self.readOtherBuffer = np.zeros(7)
            self.readEncoderBuffer = np.zeros(1, dtype=np.int32)

        def read(self):
            calls.append(("read",))
            self.readOtherBuffer[:] = [0.1, 0.2, 0.3, 1.5, 0.0, 9.81, 4321.0]
            self.readEncoderBuffer[0] = 98765
            self.motorCurrent = np.float64(1.25)
            self.batteryVoltage = np.float64(11.9)
            self.gyroscope = self.readOtherBuffer[0:3]
            self.accelerometer = self.readOtherBuffer[3:6]
            self.motorEncoder = self.readEncoderBuffer
            self.motorTach = self.readOtherBuffer[-1] * 1e-4

        def write(self, throttle, steering, LEDs=None):
            calls.append(("write", throttle, steering, LEDs))

        def terminate(self):
            calls.append(("terminate",))

    pal = ModuleType("pal")
    products = ModuleType("pal.products")
    qcar = ModuleType("pal.products.qcar")
    qcar.QCar = FakeQCar
    pal.products = products
    products.qcar = qcar
    monkeypatch.setitem(sys.modules, "pal", pal)
    monkeypatch.setitem(sys.modules, "pal.products", products)
    monkeypatch.setitem(sys.modules, "pal.products.qcar", qcar)
    return calls


def test_construction_arguments(fake_pal):
    PalQCar2()
    PalQCar2(read_mode=1, frequency_hz=200.0, pwm_limit=0.2, steering_bias_rad=0.01,
             hil_port=18961)
    assert fake_pal == [
        ("init", dict(readMode=0, frequency=500.0, pwmLimit=0.3, steeringBias=0.0,
                      hilPort=18960)),
        ("init", dict(readMode=1, frequency=200.0, pwmLimit=0.2, steeringBias=0.01,
                      hilPort=18961)),
    ]


def test_satisfies_the_protocol(fake_pal):
    car = PalQCar2(pwm_limit=0.25)
    assert isinstance(car, QCar2)
    assert car.pwmLimit == 0.25


def test_write_passes_the_command_through_unclipped(fake_pal):
    car = PalQCar2()
    leds = [0, 0, 0, 0, 1, 0, 1, 1]
    car.write(0.5, -0.9, leds)  # beyond the limits: clipping is pal's job
    car.write(-0.1, 0.2)
    assert fake_pal[1:] == [("write", 0.5, -0.9, leds), ("write", -0.1, 0.2, None)]


def test_non_finite_commands_never_reach_the_car(fake_pal):
    car = PalQCar2()
    with pytest.raises(ValueError, match="throttle"):
        car.write(float("nan"), 0.0)
    with pytest.raises(ValueError, match="steering"):
        car.write(0.0, float("inf"))
    assert [c for c in fake_pal if c[0] == "write"] == []


def test_read_mirrors_pal_readings_as_plain_values(fake_pal):
    car = PalQCar2()
    car.read()
    assert fake_pal[-1] == ("read",)
    assert car.motorTach == pytest.approx(0.4321) and type(car.motorTach) is float
    assert car.motorEncoder == 98765 and type(car.motorEncoder) is int
    assert car.gyroscope.tolist() == [0.1, 0.2, 0.3]
    assert car.accelerometer.tolist() == [1.5, 0.0, 9.81]
    assert (car.motorCurrent, car.batteryVoltage) == (1.25, 11.9)
    # copies: pal overwriting its buffers does not change what we read
    car._car.readOtherBuffer[:] = -1.0
    assert car.gyroscope.tolist() == [0.1, 0.2, 0.3]


def test_exit_writes_zero_then_terminates_even_after_an_exception(fake_pal):
    with pytest.raises(ZeroDivisionError):
        with PalQCar2() as car:
            car.write(0.2, 0.1)
            1 / 0
    assert fake_pal[1:] == [("write", 0.2, 0.1, None), ("write", 0.0, 0.0, None), ("terminate",)]
    assert car.is_terminated


def test_exit_without_exception(fake_pal):
    with PalQCar2() as car:
        car.read()
    assert fake_pal[-2:] == [("write", 0.0, 0.0, None), ("terminate",)]


def test_after_terminate_nothing_reaches_the_car(fake_pal):
    car = PalQCar2()
    car.terminate()
    car.terminate()
    with pytest.raises(CarTerminatedError):
        car.write(0.1, 0.0)
    with pytest.raises(CarTerminatedError):
        car.read()
    with car:  # exiting a terminated car is quiet and terminates once only
        pass
    assert fake_pal[1:] == [("terminate",)]


def test_no_qcar_found(fake_pal):
    class NoCar(sys.modules["pal.products.qcar"].QCar):
        def __init__(self, **kwargs):
            self.carType = 0

    sys.modules["pal.products.qcar"].QCar = NoCar
    with pytest.raises(QCarUnavailableError, match="found no QCar"):
        PalQCar2()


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
