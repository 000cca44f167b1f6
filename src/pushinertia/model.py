"""The multi-output random forest (MORRF): features -> θ = [M, Izz, rx, ry]."""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
from sklearn.compose import TransformedTargetRegressor
from sklearn.ensemble import RandomForestRegressor
from sklearn.preprocessing import StandardScaler

from .metrics import PARAMETERS, TARGET_COLUMNS, summarize

log = logging.getLogger(__name__)


def make_forest(params: dict, n_jobs: int, seed: int) -> TransformedTargetRegressor:
    """A multi-output RandomForestRegressor on standardised targets.

    Standardising matters: the forest's squared-error criterion sums over outputs, and unscaled
    the mass (kg) would swamp Izz (~1e-3 kg·m²) and r (~0.05 m).
    """
    forest = RandomForestRegressor(
        n_estimators=params["n_estimators"],
        max_features=params["max_features"],
        min_samples_leaf=params["min_samples_leaf"],
        max_depth=params["max_depth"],
        n_jobs=n_jobs,
        random_state=seed,
    )
    return TransformedTargetRegressor(regressor=forest, transformer=StandardScaler())


def training_data(features: pd.DataFrame, pushes: pd.DataFrame, split: pd.DataFrame, which: str):
    """(push ids, X, Y) of the `which` split ("train" or "test"), rows in push-id order."""
    ids = split.loc[split["split"] == which, "push_id"]
    feats = features.set_index("push_id")
    missing = ids[~ids.isin(feats.index)]
    if len(missing):
        raise ValueError(f"no features for {which} push ids {missing.tolist()[:20]}")
    meta = pushes.set_index("push_id").loc[ids]
    return ids.to_numpy(), feats.loc[ids].to_numpy(), meta[TARGET_COLUMNS].to_numpy(dtype=float)


def prediction_frame(ids, truth, pred, pushes: pd.DataFrame) -> pd.DataFrame:
    """One row per push: push id, its grouping metadata, gt_<parameter> and pred_<parameter>."""
    meta = pushes.set_index("push_id").loc[ids]
    out = pd.DataFrame({"push_id": ids})
    for column in ("dataset", "object", "surface", "friction", "mass_kg", "start_m"):
        out[column] = meta[column].to_numpy()
    for j, name in enumerate(PARAMETERS):
        out[f"gt_{name}"] = truth[:, j]
        out[f"pred_{name}"] = pred[:, j]
    return out


def cross_validate(features, pushes, split, params: dict, n_jobs: int, seed: int) -> pd.DataFrame:
    """k-fold CV on the training set (folds from the split); one row per fold × parameter."""
    ids, X, Y = training_data(features, pushes, split, "train")
    folds = split.set_index("push_id").loc[ids, "fold"].to_numpy()
    rows = []
    for fold in np.unique(folds):
        held = folds == fold
        model = make_forest(params, n_jobs, seed).fit(X[~held], Y[~held])
        preds = prediction_frame(ids[held], Y[held], model.predict(X[held]), pushes)
        stats = summarize(preds, by=[]).rename(columns={"n_test": "n_validation"})
        stats.insert(0, "fold", int(fold))
        rows.append(stats)
        log.info("fold %d: mean |APD| %s", fold, stats["mean_abs_apd_pct"].round(2).tolist())
    return pd.concat(rows, ignore_index=True)


def fit(features, pushes, split, params: dict, n_jobs: int, seed: int) -> TransformedTargetRegressor:
    """The final MORRF, fitted on the whole training set."""
    _, X, Y = training_data(features, pushes, split, "train")
    return make_forest(params, n_jobs, seed).fit(X, Y)


def predict_test(model, features, pushes, split) -> pd.DataFrame:
    """Predictions for every test push, with ground truth (SI units)."""
    ids, X, Y = training_data(features, pushes, split, "test")
    return prediction_frame(ids, Y, model.predict(X), pushes)
