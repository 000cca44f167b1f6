"""The multi-output random forest on a synthetic learnable problem (features = noisy targets)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from _factories import push_rows
from sklearn.compose import TransformedTargetRegressor
from sklearn.preprocessing import StandardScaler

from pushinertia import model
from pushinertia.metrics import PARAMETERS, TARGET_COLUMNS

N = 600
N_TEST = 60
FOLDS = 5
PARAMS = {"n_estimators": 20, "max_features": 0.33, "min_samples_leaf": 1, "max_depth": None}


def _problem(seed: int = 0):
    """(features, pushes, split): independent targets at their physical scales, 8 features."""
    rng = np.random.default_rng(seed)
    pushes = push_rows(range(100, 100 + N))
    pushes["mass_kg"] = rng.uniform(0.5, 5.0, N)
    pushes["izz_kgm2"] = rng.uniform(4e-4, 3e-2, N)  # ~1e-3 kg·m²: tiny next to the mass
    pushes["rx_m"] = rng.uniform(0.05, 0.1, N)
    pushes["ry_m"] = rng.uniform(-0.05, 0.05, N)

    def noisy(x, rel):
        return x * (1.0 + rng.normal(0.0, rel, N))

    feats = pd.DataFrame(
        {
            "push_id": pushes["push_id"].to_numpy(),
            "f_mass": noisy(pushes["mass_kg"].to_numpy(), 0.05),
            "f_izz": noisy(pushes["izz_kgm2"].to_numpy() * 1e3, 0.05),
            "f_rx": noisy(pushes["rx_m"].to_numpy(), 0.05),
            "f_ry": pushes["ry_m"].to_numpy() + rng.normal(0.0, 0.002, N),
            "f_mass2": noisy(pushes["mass_kg"].to_numpy() ** 2, 0.1),
            "junk1": rng.normal(size=N),
            "junk2": rng.normal(size=N),
            "junk3": rng.normal(size=N),
        }
    )
    test = np.zeros(N, bool)
    test[rng.choice(N, N_TEST, replace=False)] = True
    split = pd.DataFrame(
        {
            "push_id": pushes["push_id"].to_numpy(),
            "split": np.where(test, "test", "train"),
            "fold": -1,
        }
    )
    split.loc[~test, "fold"] = rng.permutation(np.arange((~test).sum()) % FOLDS)
    return feats, pushes, split


@pytest.fixture(scope="module")
def problem():
    return _problem()


@pytest.fixture(scope="module")
def cv(problem):
    return model.cross_validate(*problem, PARAMS, n_jobs=1, seed=0)


def test_cross_validate_gives_one_row_per_fold_and_parameter(cv, problem):
    _, _, split = problem
    assert len(cv) == FOLDS * 4
    assert sorted(cv["fold"].unique()) == list(range(FOLDS))
    for fold, rows in cv.groupby("fold"):
        assert rows["parameter"].tolist() == list(PARAMETERS)
        assert (rows["n_validation"] == (split["fold"] == fold).sum()).all()
    assert {"mean_abs_apd_pct", "bias_apd_pct", "mae"} <= set(cv.columns)


def test_cross_validation_beats_a_shuffled_target_baseline(cv, problem):
    feats, pushes, split = problem
    rng = np.random.default_rng(42)
    shuffled = pushes.copy()
    for column in TARGET_COLUMNS:
        shuffled[column] = pushes[column].to_numpy()[rng.permutation(N)]
    baseline = model.cross_validate(feats, shuffled, split, PARAMS, n_jobs=1, seed=0)
    learned = cv.groupby("parameter")["mean_abs_apd_pct"].mean()
    chance = baseline.groupby("parameter")["mean_abs_apd_pct"].mean()
    for name in PARAMETERS:
        assert learned[name] < 0.7 * chance[name], (name, learned[name], chance[name])
    assert learned["mass"] < 20.0


def test_targets_are_standardised_so_small_targets_are_learned(problem):
    # Shallow trees that see every feature: on raw targets every split would serve the mass
    # (variance ~2 kg²) and Izz (~1e-4) would be predicted no better than chance.
    feats, pushes, split = problem
    params = {**PARAMS, "max_features": 1.0, "max_depth": 4}
    forest = model.fit(feats, pushes, split, params, n_jobs=1, seed=0)
    assert isinstance(forest, TransformedTargetRegressor)
    assert isinstance(forest.transformer_, StandardScaler)
    train = pushes.set_index("push_id").loc[split.loc[split["split"] == "train", "push_id"]]
    np.testing.assert_allclose(forest.transformer_.mean_, train[TARGET_COLUMNS].mean(), rtol=1e-9)

    preds = model.predict_test(forest, feats, pushes, split)
    assert preds["pred_inertia"].std() > 0.2 * preds["gt_inertia"].std()
    for name in ("inertia", "com_x", "com_y"):
        corr = np.corrcoef(preds[f"gt_{name}"], preds[f"pred_{name}"])[0, 1]
        assert corr > 0.7, (name, corr)


def test_predict_test_gives_one_row_per_test_push_with_truth(problem):
    feats, pushes, split = problem
    forest = model.fit(feats, pushes, split, PARAMS, n_jobs=1, seed=0)
    preds = model.predict_test(forest, feats, pushes, split)
    test_ids = split.loc[split["split"] == "test", "push_id"].tolist()
    assert preds["push_id"].tolist() == test_ids
    assert len(preds) == N_TEST
    for name, (column, _, _) in PARAMETERS.items():
        truth = pushes.set_index("push_id").loc[test_ids, column].to_numpy()
        np.testing.assert_array_equal(preds[f"gt_{name}"], truth)
        assert np.isfinite(preds[f"pred_{name}"]).all()
    for column in ("dataset", "object", "surface", "friction", "mass_kg", "start_m"):
        assert column in preds.columns
    np.testing.assert_array_equal(preds["mass_kg"], preds["gt_mass"])


def test_fit_is_reproducible_for_a_seed(problem):
    feats, pushes, split = problem
    a = model.predict_test(model.fit(feats, pushes, split, PARAMS, 1, 3), feats, pushes, split)
    b = model.predict_test(model.fit(feats, pushes, split, PARAMS, 1, 3), feats, pushes, split)
    pd.testing.assert_frame_equal(a, b)


@pytest.mark.parametrize("which", ["train", "test"])
def test_missing_features_for_a_push_raise_naming_it(problem, which):
    feats, pushes, split = problem
    victim = int(split.loc[split["split"] == which, "push_id"].iloc[3])
    fewer = feats[feats["push_id"] != victim]
    with pytest.raises(ValueError, match=rf"no features for {which} push ids \[{victim}\]"):
        model.training_data(fewer, pushes, split, which)
    if which == "train":
        with pytest.raises(ValueError, match=str(victim)):
            model.cross_validate(fewer, pushes, split, PARAMS, n_jobs=1, seed=0)
    else:
        forest = model.fit(feats, pushes, split, PARAMS, n_jobs=1, seed=0)
        with pytest.raises(ValueError, match=str(victim)):
            model.predict_test(forest, fewer, pushes, split)
