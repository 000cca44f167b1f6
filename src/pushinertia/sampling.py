"""How a simulated push is sampled: the engine steps of one F/T sample.

Free of the engines' imports, so the workflow checks a config with it before any job starts.
"""

from __future__ import annotations


def steps_per_sample(sample_rate_hz: float, step_s: float, key: str) -> int:
    """The whole number k of engine steps per sample at config key simulate.<key>'s step.

    Raises ValueError naming the key when the step is not 1/k of the sample period.
    """
    steps = 1.0 / (sample_rate_hz * step_s)
    if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
        raise ValueError(
            f"config key simulate.{key}: a step of {step_s} s is not 1/k of the sample period "
            f"of simulate.sample_rate_hz {sample_rate_hz} Hz"
        )
    return int(round(steps))
