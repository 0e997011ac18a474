"""gt-sumo: game-theoretic intersection controllers for SUMO and the Quanser QCar 2."""

__version__ = "0.1.0"
