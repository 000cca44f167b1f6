"""Window statistics of the eight signals: by default 8 signals × 3 windows × (mean, std, RMS) = 72."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .feature_sets import CENTRE_NAMES, min_push_samples, physics_features, physics_names, window_slices
from .noise import add_noise_rows, noise_rng
from .signals import SIGNALS, derive_signals, mean, savgol_samples, stack_signals, tracked_centre
from .store import PushStore

log = logging.getLogger(__name__)

#: bumped whenever a feature's definition changes: a model card from another version is refused
FEATURES_VERSION = 1

#: each maps a (signal, sample) array to one value per signal, bit for bit as numpy's mean, std,
#: min and max would (signals.mean: numpy's sum and division without their per-call overhead)
STATISTICS = {
    "mean": mean,
    "std": lambda x: np.sqrt(mean(np.square(x - mean(x)[..., None]))),
    "rms": lambda x: np.sqrt(mean(np.square(x))),
    "min": lambda x: np.min(x, axis=-1),
    "max": lambda x: np.max(x, axis=-1),
}


def feature_names(windows: int, statistics: list[str]) -> list[str]:
    """Names in feature order: <signal>_w<window>_<statistic>, windows counted from 1."""
    return [f"{s}_w{w + 1}_{stat}" for s in SIGNALS for w in range(windows) for stat in statistics]


def window_features(
    signals: dict[str, np.ndarray] | np.ndarray, windows: int, statistics: list[str]
) -> np.ndarray:
    """The feature vector of one push: each signal cut into `windows` near-equal time windows.

    Ordered as feature_names: signal, then window, then statistic. Signals may also come
    stacked in SIGNALS order (signals.stack_signals).
    """
    unknown = sorted(set(statistics) - set(STATISTICS))
    if unknown:
        raise ValueError(f"unknown feature statistic(s) {unknown}; known: {sorted(STATISTICS)}")
    stacked = stack_signals(signals)
    n = stacked.shape[1]
    if n < windows:
        raise ValueError(f"{n} samples cannot fill {windows} windows")
    out = np.empty((len(SIGNALS), windows, len(statistics)))
    for w, part in enumerate(window_slices(n, windows)):
        values = stacked[:, part]
        for k, stat in enumerate(statistics):
            out[:, w, k] = STATISTICS[stat](values)
    return out.ravel()


@dataclass(frozen=True)
class FeatureSettings:
    """How a recording becomes features: config signals.savgol_* and features.* (not the set:
    one pass computes every set's columns). A model card stores these; predict recomputes them."""

    windows: int = 3
    statistics: tuple[str, ...] = ("mean", "std", "rms")
    savgol_window_s: float = 0.1
    savgol_polyorder: int = 2
    start_windows: int | None = 4
    start_s: float = 0.4
    impulse_s: float = 0.05

    def __post_init__(self):
        unknown = sorted(set(self.statistics) - set(STATISTICS))
        if unknown:
            raise ValueError(f"unknown feature statistic(s) {unknown}; known: {sorted(STATISTICS)}")

    @classmethod
    def from_dict(cls, raw: dict) -> FeatureSettings:
        """From config / model-card form (statistics a list); TypeError on an unknown key."""
        raw = dict(raw)
        raw["statistics"] = tuple(raw.get("statistics", cls.statistics))
        return cls(**raw)

    @property
    def names(self) -> list[str]:
        names = feature_names(self.windows, list(self.statistics))
        if self.start_windows is not None:
            names += physics_names(self.start_windows) + list(CENTRE_NAMES)
        return names

    def min_samples(self, sample_rate_hz: float) -> int:
        """The fewest samples a push at `sample_rate_hz` (Hz) needs for these features: one
        smoothing window, two samples per feature window, what the physics features need
        (feature_sets.min_push_samples), and never under 11. The one rule: the M-Cube reader
        (mcube.ingest.IngestSettings) refuses a shorter push before the store, and
        `pushinertia predict` before the features."""
        window = savgol_samples(self.savgol_window_s, 1.0 / sample_rate_hz, self.savgol_polyorder)
        physics = min_push_samples(self.start_windows) if self.start_windows else 0
        return max(window, 2 * self.windows, physics, 11)


def push_features(
    recording: dict[str, np.ndarray],
    face_angle_rad: float,
    settings: FeatureSettings,
    noise_level: float = 0.0,
    seed: int = 0,
    draws: tuple[int, ...] = (0,),
) -> np.ndarray:
    """The feature vector of one recording (store sample columns), in settings.names order; with
    several noise draws, one row per draw.

    Noise of `noise_level` is drawn from the push's seed and the draw (noise.noise_rng), as for
    training; a real recording already carries its sensors' noise, so it takes noise_level 0.
    """
    signals = push_signals(recording, face_angle_rad, settings)
    centre = tracked_centre(recording, face_angle_rad)
    rows = [_features(signals, recording["t_s"], settings, centre, noise_level, seed, draw) for draw in draws]
    return rows[0] if tuple(draws) == (0,) else np.asarray(rows)


def push_signals(recording: dict[str, np.ndarray], face_angle_rad: float, settings: FeatureSettings):
    """The eight signals of one recording, stacked in SIGNALS order, before any noise."""
    return stack_signals(
        derive_signals(recording, face_angle_rad, settings.savgol_window_s, settings.savgol_polyorder)
    )


def _features(signals, t_s, settings: FeatureSettings, centre, noise_level: float, seed: int, draw: int):
    if noise_level:
        signals = add_noise_rows(signals, noise_level, noise_rng(int(seed), noise_level, draw))
    return signal_features(signals, t_s, settings, centre)


def signal_features(
    signals: np.ndarray, t_s: np.ndarray, settings: FeatureSettings, centre: tuple[float, float] | None = None
) -> np.ndarray:
    """The features (settings.names order) of one push's signals, stacked in SIGNALS order, as
    they are: noise, if any, is already on them. centre: the push's tracked centre from the tip
    (signals.tracked_centre), which the physics features end with; needed with them. The noise
    levels are the signals' (the tracker's position noise, 1–3 µm rms over the real rests, is left
    as the recording has it)."""
    out = window_features(signals, settings.windows, list(settings.statistics))
    if settings.start_windows is not None:
        if centre is None:
            raise ValueError("the physics features need the push's tracked centre (signals.tracked_centre)")
        extra = physics_features(signals, t_s, settings.start_windows, settings.start_s, settings.impulse_s)
        out = np.concatenate([out, extra, np.asarray(centre, dtype=float)])
    return out


def store_features(
    store: PushStore,
    noise_level: float,
    settings: FeatureSettings = FeatureSettings(),
    draws: tuple[int, ...] = (0,),
) -> pd.DataFrame:
    """Features of every usable push (status "ok") of a store, with noise applied to the signals.

    Returns a frame with push_id and one column per feature of settings.names: the window
    statistics, then (unless settings.start_windows is None) the physics features of
    feature_sets. Noise is drawn per push from its stored seed, so a push's features do not
    depend on the other pushes in the store.

    draws : the noise draws to compute; other than (0,), the draws of one push follow each other
        and a `draw` column follows push_id. Draw 0 is the push's own noise (the frame of
        draws=(0,)); the others are training copies (noise_draws of an estimator variant).
    """
    draws = tuple(int(d) for d in draws)
    if not draws or len(set(draws)) != len(draws) or min(draws) < 0:
        raise ValueError(f"noise draws {draws}: need distinct draws >= 0")
    if draws != (0,) and not noise_level:
        raise ValueError(f"noise draws {draws} at noise level 0 would be copies of one push")
    began = time.perf_counter()
    pushes = store.pushes
    usable = np.flatnonzero(pushes["status"].to_numpy() == "ok")
    faces = pushes["face_angle_rad"].to_numpy(float)[usable]
    seeds = pushes["seed"].to_numpy()[usable]
    ids = pushes["push_id"].to_numpy()[usable]
    rows = [
        push_features(recording, float(face), settings, noise_level, int(seed), draws)
        for recording, face, seed in zip(store.recordings(usable), faces, seeds, strict=True)
    ]
    log.info(
        "features of %d pushes × %d draw(s) in %.1f s", len(ids), len(draws), time.perf_counter() - began
    )
    names = settings.names
    frame = pd.DataFrame(np.asarray(rows).reshape(len(ids) * len(draws), len(names)), columns=names)
    if draws != (0,):
        frame.insert(0, "draw", np.tile(np.asarray(draws, dtype=np.int64), len(ids)))
    frame.insert(0, "push_id", np.repeat(np.asarray(ids, dtype=np.int64), len(draws)))
    return frame


def check_finite(features: pd.DataFrame) -> None:
    """Raise, naming the push ids, if any feature is NaN or infinite: none may reach the model."""
    values = features.drop(columns="push_id").to_numpy()
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        ids = features.loc[bad, "push_id"].tolist()
        raise ValueError(f"{len(ids)} push(es) have non-finite features, push ids: {ids[:20]}")
