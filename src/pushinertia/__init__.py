"""pushinertia: estimate 2D inertial parameters (M, Izz, rx, ry) from one quasi-static push."""

__version__ = "0.1.0"

__all__ = ["Estimator", "__version__"]


def __getattr__(name):
    # imported on use: the workflow's scripts import the package without the estimator tool
    if name == "Estimator":
        from .estimator import Estimator

        return Estimator
    raise AttributeError(f"module 'pushinertia' has no attribute {name!r}")
