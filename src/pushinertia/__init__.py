"""pushinertia: estimate 2D inertial parameters (M, Izz, rx, ry) from one quasi-static push."""

__version__ = "0.1.0"
