"""Noisy synthetic pushes whose physics features tests/data/physics_features_golden.json holds.

The values were written by the physics features' code before its features were declared one by
one (each name beside its computation): the test asserts the declared features give the same
values, in the same order, to the last bit. Re-recorded once since, on purpose, when the late
window moved onto the pusher's plateau (signals.steady_part): only the features it reads changed
(steady_fx, steady_fy, steady_m, their ratios, the levers, mu_estimate and mu_estimate_turning).
"""

from __future__ import annotations

import numpy as np

from pushinertia.signals import SIGNALS

#: (seed, samples, rate Hz, pusher speed m/s, yaw rate rad/s, start_windows, start_s, impulse_s)
CASES = (
    (1, 300, 100.0, 0.04, 0.0, 4, 0.4, 0.05),
    (2, 240, 100.0, 0.02, 0.15, 4, 0.4, 0.05),
    (3, 500, 250.0, 0.06, -0.3, 3, 0.3, 0.03),
    (4, 90, 50.0, 0.01, 0.05, 5, 0.6, 0.08),
    (5, 400, 100.0, 0.05, 0.0, 4, 0.4, 0.05),
)


def golden_push(seed, n, rate_hz, speed_mps, omega_rad_s):
    """(signals, t_s) of a noisy push: a start impulse, a sliding force, turning and drift."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / rate_hz + 0.37 * seed
    ramp = np.minimum(np.arange(n) / max(n // 10, 1), 1.0)
    fx = 0.4 * 2.0 * 9.81 * (1 + 0.05 * rng.standard_normal(n))
    fx[:3] += 2.0 * speed_mps * rate_hz * np.array([1.0, 0.4, 0.1])
    base = {
        "fx": fx,
        "fy": 0.3 * fx * np.sin(0.2 * seed) + 0.05 * rng.standard_normal(n),
        "m": 0.01 * seed + 0.002 * rng.standard_normal(n),
        "ux": speed_mps * ramp * (1 + 0.03 * rng.standard_normal(n)),
        "uy": 0.001 * seed + 0.0005 * rng.standard_normal(n),
        "omega": omega_rad_s * ramp + 0.01 * rng.standard_normal(n),
        "upx": speed_mps * (1 + 0.01 * rng.standard_normal(n)),
        "upy": 0.0002 * rng.standard_normal(n),
    }
    return {name: base[name] for name in SIGNALS}, t
