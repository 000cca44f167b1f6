"""Multiplicative Gaussian sensor noise: σ = (level / 3) · |sample|, so ±level is the 3σ spread."""

from __future__ import annotations

import numpy as np


def noise_rng(push_seed: int, level: float, draw: int = 0) -> np.random.Generator:
    """The generator of one push at one noise level: seeded by the push alone, never its neighbours.

    draw > 0: another independent draw of the same push's sensor noise (a training copy); draw 0
    is the push's own, the one it is tested with.
    """
    if draw < 0:
        raise ValueError(f"noise draw {draw} must be >= 0")
    key = [int(push_seed), int(round(level * 1e6))]
    return np.random.default_rng(key + [int(draw)] if draw else key)


def add_noise(signals: dict[str, np.ndarray], level: float, rng: np.random.Generator) -> dict:
    """Every sample of every signal plus zero-mean Gaussian noise with σ = (level/3)·|sample|.

    Signals are drawn in their dict order, so a push's noise is fixed by its seed and the level.
    """
    if level == 0:
        return dict(signals)
    # one draw for all signals (in dict order): cheaper than one call per signal
    stacked = np.stack([np.asarray(v, dtype=float) for v in signals.values()])
    return dict(zip(signals, add_noise_rows(stacked, level, rng), strict=True))


def add_noise_rows(stacked: np.ndarray, level, rng: np.random.Generator) -> np.ndarray:
    """add_noise of signals stacked as the rows of a float array: the same draws, row by row.

    level : one noise level, or one per sample (an array broadcast to stacked's shape): a
        study of where the noise costs accuracy (bench/noise_transient.py) draws the same
        numbers as the scalar level would and scales them sample by sample.
    """
    levels = np.asarray(level, dtype=float)
    if not ((levels >= 0) & (levels < 1)).all():
        raise ValueError(f"noise level {level} must lie in [0, 1)")
    if not levels.any():
        return stacked
    return stacked + (levels / 3.0) * np.abs(stacked) * rng.standard_normal(stacked.shape)
