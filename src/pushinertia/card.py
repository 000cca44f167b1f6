"""The model card: what a saved estimator was trained on and how its features are computed.

A card is JSON beside the bundle (<model>.json next to <model>.skops). `pushinertia predict`
reads it to recompute features exactly as in training, to refuse a bundle this code cannot
reproduce, and to warn when a new push lies outside the training domain: the coarse ranges of
DOMAIN below, and the bundle's feature-space out-of-domain score (pushinertia.domain), whose
threshold and how it was set the card records under "out_of_domain".
"""

from __future__ import annotations

import hashlib
import json
import platform
import re
from dataclasses import asdict
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd

from . import __version__
from .features import FEATURES_VERSION, FeatureSettings
from .metrics import PARAMETERS
from .protocols import GROUP_FEATURE

CARD_VERSION = 1

#: what pyproject.toml cannot name but a fitted model or a figure depends on
INDIRECT = ("joblib", "matplotlib")

#: training-domain quantity -> what it is; each is measured the same way on a new push
DOMAIN = {
    "speed_mps": "pusher speed along the face normal (median), m/s",
    "duration_s": "push duration, s",
    "force_n": "mean normal force over the push, N",
    "sample_rate_hz": "sample rate, Hz",
    "size_m": "object size (cube edge, M-Cube characteristic size), m",
}

#: a push this far outside the training range (relative) is flagged; the range is min..max
DOMAIN_TOLERANCE = 0.05


class CardError(ValueError):
    """A model card this code cannot honour (names the file and the reason)."""


def sha256_of(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for chunk in iter(lambda: handle.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def domain_values(features: pd.DataFrame, n_samples, size_m=None) -> pd.DataFrame:
    """The DOMAIN quantities of each row of a feature frame (window statistics + physics)."""
    duration = features["phys_duration_s"].to_numpy(dtype=float)
    force = features[[c for c in features.columns if c.startswith("fx_w") and c.endswith("_mean")]]
    out = pd.DataFrame(
        {
            "speed_mps": features["phys_speed_mps"].to_numpy(dtype=float),
            "duration_s": duration,
            "force_n": force.mean(axis=1).to_numpy(dtype=float),
            "sample_rate_hz": (np.asarray(n_samples, dtype=float) - 1)
            / np.where(duration > 0, duration, np.nan),
        }
    )
    out["size_m"] = np.nan if size_m is None else np.asarray(size_m, dtype=float)
    return out


def training_domain(values: pd.DataFrame) -> dict[str, list[float]]:
    """[min, max] of each DOMAIN quantity over the training pushes (NaN-free ones)."""
    return {
        key: [float(np.nanmin(values[key])), float(np.nanmax(values[key]))]
        for key in DOMAIN
        if key in values and np.isfinite(values[key]).any()
    }


def _beyond(value, lo: float, hi: float) -> np.ndarray:
    """Whether each finite value lies outside [lo, hi] by more than DOMAIN_TOLERANCE of the
    larger bound's size: the one rule for a push's domain quantities and its estimates."""
    value = np.asarray(value, dtype=float)
    slack = DOMAIN_TOLERANCE * max(abs(lo), abs(hi))
    return np.isfinite(value) & ((value < lo - slack) | (value > hi + slack))


def training_targets(meta: pd.DataFrame, parameters) -> dict[str, dict]:
    """Each estimated parameter's [min, max] true value over the training pushes (push-store
    rows), in its display unit: the values the model learned from. A user's object outside them
    is one it never saw (a forest cannot estimate beyond them; a linear base extrapolates)."""
    out = {}
    for name in parameters:
        column, unit, factor = PARAMETERS[name]
        values = meta[column].to_numpy(dtype=float) * factor
        if np.isfinite(values).any():
            out[name] = {"range": [float(np.nanmin(values)), float(np.nanmax(values))], "unit": unit}
    return out


def training_objects(meta: pd.DataFrame) -> dict:
    """What the training pushes were pushed with (push-store rows): how many objects of each
    shape, in which engines and on which surfaces. A user's object of another shape, or a
    surface it never saw, is outside the domain even where its features are not."""
    objects = meta.drop_duplicates("object")
    shapes = objects["shape"].value_counts(sort=False)
    return {
        "n_objects": int(len(objects)),
        "shapes": {str(k): int(v) for k, v in shapes.items()},
        "engines": sorted(str(e) for e in meta["engine"].unique()),
        "surfaces": sorted(str(s) for s in meta["surface"].unique()),
    }


def outside_targets(card: dict, estimates: dict[str, float]) -> list[str]:
    """One message per estimate (parameter -> SI value) outside the true values the card's
    training pushes span, by more than DOMAIN_TOLERANCE of the bound: an extrapolation (a
    linear base under a forest can read an unseen object far too light), not a measurement."""
    messages = []
    for name, row in card.get("targets", {}).items():
        value = estimates.get(name)
        if value is None:
            continue
        value *= PARAMETERS[name][2]
        lo, hi = row["range"]
        if bool(_beyond(value, lo, hi)):
            unit = f" {row['unit']}" if row["unit"] else ""
            messages.append(
                f"{name} estimate {value:.4g}{unit} outside the true values it trained on "
                f"[{lo:.4g}, {hi:.4g}]{unit}: extrapolated"
            )
    return messages


def extrapolated(predictions: pd.DataFrame, targets: dict) -> dict[str, np.ndarray]:
    """Per parameter of `targets` (a card's: training_targets) that the frame predicts
    (pred_<parameter>, SI), whether each estimate lies outside the true values the model trained
    on, by outside_targets' rule: what `pushinertia predict` warns of, for a whole frame."""
    out = {}
    for name, row in targets.items():
        if f"pred_{name}" in predictions:
            values = predictions[f"pred_{name}"].to_numpy(dtype=float) * PARAMETERS[name][2]
            out[name] = _beyond(values, *row["range"])
    return out


def mark_extrapolated(predictions: pd.DataFrame, targets: dict) -> pd.DataFrame:
    """A prediction frame (evaluation.prediction_frame) with extrapolated_<parameter> for each
    parameter of `targets` it predicts (extrapolated); no targets (a card saved before them)
    add none."""
    out = predictions.copy()
    for name, marks in extrapolated(predictions, targets).items():
        out[f"extrapolated_{name}"] = marks
    return out


def outside_domain(card: dict, values: dict) -> list[str]:
    """One message per DOMAIN quantity of a push outside the card's training range."""
    messages = []
    for key, (lo, hi) in card.get("domain", {}).items():
        value = values.get(key)
        if value is not None and bool(_beyond(value, lo, hi)):
            messages.append(f"{key} {value:.4g} outside the training range [{lo:.4g}, {hi:.4g}]")
    return messages


def declared_dependencies() -> list[str]:
    """The runtime dependencies pyproject.toml declares, by name, as the installed metadata
    holds them: one list for the model card and the report (empty if pushinertia is not
    installed, only importable)."""
    try:
        requires = metadata.requires("pushinertia") or []
    except metadata.PackageNotFoundError:
        return []
    names = [re.split(r"[<>=!~;\[ ]", r, maxsplit=1)[0] for r in requires if "extra ==" not in r]
    return list(dict.fromkeys(names))


def versions() -> dict[str, str]:
    """Python's, pushinertia's and each installed dependency's version: what a fitted model
    may not load without, and what a run's report states."""
    found = {"python": platform.python_version(), "pushinertia": __version__}
    for name in [*declared_dependencies(), *INDIRECT]:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return found


def model_card(
    *,
    dataset: str,
    store_path: str | Path,
    protocol: str,
    noise_level: float,
    settings: FeatureSettings,
    variant: dict,
    columns: list[str],
    coverage: float,
    widths,
    cv: pd.DataFrame,
    domain: dict,
    n_train: int,
    seed: int,
    edges=(),
    out_of_domain: dict | None = None,
    targets: dict | None = None,
    objects: dict | None = None,
) -> dict:
    """The card of a bundle trained on `dataset` under `protocol` at `noise_level`.

    widths, edges : the bundle's half-widths, one row per group of the pusher's measured speed
        (protocols.GROUP_FEATURE), and the groups' edges on it.
    out_of_domain : the bundle's domain score as domain.DomainScore.describe gives it (method,
        threshold, share, how it was set); None: the card says the model has none.
    targets : training_targets of the training pushes (None: not recorded).
    objects : training_objects of the training pushes (None: not recorded).
    """
    scores = {}
    if len(cv) and "parameter" in cv:
        scores = cv.groupby("parameter", sort=False)["mean_abs_apd_pct"].mean().round(3).to_dict()
    return {
        "card_version": CARD_VERSION,
        "dataset": dataset,
        "store": {"path": str(store_path), "sha256": sha256_of(store_path)},
        "protocol": protocol,
        "noise_level": float(noise_level),
        "features": {"version": FEATURES_VERSION, "settings": asdict(settings), "columns": list(columns)},
        "variant": variant,
        "n_train": int(n_train),
        "seed": int(seed),
        "intervals": {
            "coverage": float(coverage),
            "group_feature": GROUP_FEATURE,
            "group_edges": [float(e) for e in edges],
            "half_widths": np.atleast_2d(np.asarray(widths, dtype=float)).tolist(),
        },
        "cv_mean_abs_apd_pct": scores,
        "domain": domain,
        "targets": targets or {},
        "objects": objects or {},
        "out_of_domain": out_of_domain,
        "versions": versions(),
    }


def write_card(path: str | Path, card: dict) -> None:
    Path(path).write_text(json.dumps(card, indent=2, sort_keys=False) + "\n")


def card_path(model_path: str | Path) -> Path:
    return Path(model_path).with_suffix(".json")


def read_card(path: str | Path) -> dict:
    """The card at `path`, checked: raises CardError naming the file if this code cannot
    recompute the features the model was trained on."""
    path = Path(path)
    try:
        card = json.loads(path.read_text())
    except FileNotFoundError:
        raise CardError(f"{path}: no model card beside the model (train it with the workflow)") from None
    except (OSError, json.JSONDecodeError) as err:
        raise CardError(f"{path}: not a readable model card: {err}") from None
    if card.get("card_version") != CARD_VERSION:
        raise CardError(f"{path}: card version {card.get('card_version')!r}, this code reads {CARD_VERSION}")
    feats = card.get("features", {})
    if feats.get("version") != FEATURES_VERSION:
        raise CardError(
            f"{path}: features version {feats.get('version')!r}, this code computes version "
            f"{FEATURES_VERSION}: retrain the model with this code"
        )
    settings = feature_settings(card, path)
    missing = sorted(set(feats.get("columns", [])) - set(settings.names))
    if missing:
        raise CardError(f"{path}: this code cannot compute the model's feature(s) {missing[:5]}")
    return card


def sample_rate_hz(card: dict) -> float:
    """The rate the card's training pushes were sampled at, to the hertz (the domain holds the
    measured range, which float32 time stamps blur in the last digits)."""
    lo, hi = card.get("domain", {}).get("sample_rate_hz", [100.0, 100.0])
    return float(round((lo + hi) / 2))


def feature_settings(card: dict, path: str | Path = "<card>") -> FeatureSettings:
    raw = dict(card.get("features", {}).get("settings", {}))
    if "savgol_window" in raw:  # a card from before the window was set in seconds: samples at its rate
        samples = int(raw.pop("savgol_window"))
        samples -= 1 - samples % 2  # an even count fitted one sample fewer
        raw["savgol_window_s"] = (samples - 1) / sample_rate_hz(card)
    try:
        settings = FeatureSettings.from_dict(raw)
    except (TypeError, ValueError) as err:
        raise CardError(f"{path}: feature settings this code cannot reproduce: {err}") from None
    return settings
