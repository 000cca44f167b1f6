"""The learner registry and the estimator on a synthetic learnable problem (features = noisy targets)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from _factories import push_rows
from sklearn.preprocessing import StandardScaler

from pushinertia import evaluation, model, protocols
from pushinertia.metrics import PARAMETERS
from pushinertia.model import Regressor, Variant

N = 600
N_TEST = 60
FOLDS = 5
RF = {"n_estimators": 20, "max_features": 0.33, "min_samples_leaf": 1, "max_depth": None}
SMALL = {
    "random_forest": RF,
    "extra_trees": RF,
    "hist_gradient_boosting": {"max_iter": 50},
    "lightgbm": {"n_estimators": 50, "min_child_samples": 5},
    "constant": {},
}


def _problem(seed: int = 0):
    """(features, pushes, folds): independent targets at their physical scales, 10 features."""
    rng = np.random.default_rng(seed)
    pushes = push_rows(range(100, 100 + N))
    pushes["mass_kg"] = rng.uniform(0.5, 5.0, N)
    pushes["izz_kgm2"] = rng.uniform(4e-4, 3e-2, N)  # ~1e-3 kg·m²: tiny next to the mass
    pushes["rx_m"] = rng.uniform(0.05, 0.1, N)
    pushes["ry_m"] = rng.uniform(-0.05, 0.05, N)
    pushes["friction"] = rng.uniform(0.2, 0.6, N)

    def noisy(x, rel):
        return x * (1.0 + rng.normal(0.0, rel, N))

    feats = pd.DataFrame(
        {
            "push_id": pushes["push_id"].to_numpy(),
            "f_mass": noisy(pushes["mass_kg"].to_numpy(), 0.05),
            "f_izz": noisy(pushes["izz_kgm2"].to_numpy() * 1e3, 0.05),
            "f_rx": noisy(pushes["rx_m"].to_numpy(), 0.05),
            "f_ry": pushes["ry_m"].to_numpy() + rng.normal(0.0, 0.002, N),
            "f_mu": noisy(pushes["friction"].to_numpy(), 0.05),
            "f_mass2": noisy(pushes["mass_kg"].to_numpy() ** 2, 0.1),
            "junk1": rng.normal(size=N),
            "junk2": rng.normal(size=N),
            "junk3": rng.normal(size=N),
        }
    )
    test = np.zeros(N, bool)
    test[rng.choice(N, N_TEST, replace=False)] = True
    split = pd.DataFrame({"push_id": pushes["push_id"].to_numpy(), "split": np.where(test, "test", "train")})
    split["fold"] = -1
    split.loc[~test, "fold"] = rng.permutation(np.arange((~test).sum()) % FOLDS)
    folds = protocols.protocol_folds(split, pushes, "paper", FOLDS, seed)
    return feats, pushes, folds


@pytest.fixture(scope="module")
def problem():
    return _problem()


def _variant(learner="random_forest", **kw):
    return Variant(learner, SMALL[learner], **kw)


@pytest.fixture(scope="module")
def trained(problem):
    return evaluation.train_bundle(*problem, _variant(), n_jobs=1, seed=0, coverage=0.9)


def _test_ids(folds):
    return folds.loc[folds["role"] == "test", "push_id"].to_numpy()


def test_cross_validation_gives_one_row_per_fold_and_parameter_with_its_fit_time(trained, problem):
    _, _, folds = problem
    _, cv = trained
    assert len(cv) == FOLDS * 5
    assert sorted(cv["fold"].unique()) == list(range(FOLDS))
    for fold, rows in cv.groupby("fold"):
        assert rows["parameter"].tolist() == list(PARAMETERS)
        assert (rows["n_validation"] == ((folds["fold"] == fold) & (folds["role"] == "cv")).sum()).all()
    assert {"mean_abs_apd_pct", "bias_apd_pct", "mae", "fit_s"} <= set(cv.columns)
    assert (cv["fit_s"] > 0).all()


def test_every_learner_beats_the_constant_guess_on_every_parameter(problem):
    feats, pushes, folds = problem
    test = _test_ids(folds)

    def errors(variant):
        bundle, _ = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, calibration_folds=0)
        preds = evaluation.predict_test(bundle, feats, pushes, test)
        return {p: np.mean(np.abs(preds[f"gt_{p}"] - preds[f"pred_{p}"])) for p in PARAMETERS}

    chance = errors(_variant("constant"))
    for learner in ("random_forest", "extra_trees", "hist_gradient_boosting", "lightgbm"):
        learned = errors(_variant(learner))
        for name in PARAMETERS:
            assert learned[name] < 0.7 * chance[name], (learner, name, learned[name], chance[name])


def test_targets_are_standardised_so_small_targets_are_learned(problem):
    # Shallow trees that see every feature: on raw targets every split would serve the mass
    # (variance ~2 kg²) and Izz (~1e-4) would be predicted no better than chance.
    feats, pushes, folds = problem
    variant = Variant("random_forest", {**RF, "max_features": 1.0, "max_depth": 4})
    bundle, _ = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, calibration_folds=0)
    columns, fitted = bundle.estimator.models_[0]
    scaler = fitted.transformer_[-1]
    assert isinstance(scaler, StandardScaler)
    train = pushes.set_index("push_id").loc[folds.loc[folds["role"] != "test", "push_id"]]
    np.testing.assert_allclose(scaler.mean_, train[["mass_kg", "izz_kgm2", "rx_m", "ry_m"]].mean(), rtol=1e-9)
    preds = evaluation.predict_test(bundle, feats, pushes, _test_ids(folds))
    for name in ("inertia", "com_x", "com_y"):
        corr = np.corrcoef(preds[f"gt_{name}"], preds[f"pred_{name}"])[0, 1]
        assert corr > 0.7, (name, corr)


def test_log_targets_fit_log_mass_inertia_and_friction_only(problem):
    feats, pushes, folds = problem
    variant = _variant("hist_gradient_boosting", log_targets=True)
    bundle, _ = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, calibration_folds=0)
    groups = bundle.estimator.models_
    assert [columns for columns, _ in groups] == [[0], [1], [2], [3], [4]]  # one model per output
    logged = [j for j, (_, fitted) in enumerate(groups) if fitted.transformer_[0].columns == (0,)]
    assert logged == [0, 1, 4]  # mass, inertia, friction
    train = pushes.set_index("push_id").loc[folds.loc[folds["role"] != "test", "push_id"]]
    expected = [np.log(train["mass_kg"]).mean(), np.log(train["izz_kgm2"]).mean(), train["rx_m"].mean()]
    means = [fitted.transformer_[-1].mean_[0] for _, fitted in groups[:3]]
    np.testing.assert_allclose(means, expected, rtol=1e-9)
    preds = evaluation.predict_test(bundle, feats, pushes, _test_ids(folds))
    assert (preds[["pred_mass", "pred_inertia", "pred_friction"]] > 0).all().all()


def test_friction_gets_its_own_forest_so_the_methods_four_outputs_are_unchanged(problem):
    feats, pushes, folds = problem
    test = _test_ids(folds)
    with_mu, _ = evaluation.train_bundle(feats, pushes, folds, _variant(), 1, 0, 0.9, calibration_folds=0)
    without, _ = evaluation.train_bundle(
        feats, pushes, folds, _variant(friction_output=False), 1, 0, 0.9, calibration_folds=0
    )
    assert [c for c, _ in with_mu.estimator.models_] == [[0, 1, 2, 3], [4]]
    forests = [fitted.regressor_ for _, fitted in with_mu.estimator.models_]
    assert [len(f.estimators_) for f in forests] == [RF["n_estimators"], RF["n_estimators"] // 2]
    a = evaluation.predict_test(with_mu, feats, pushes, test)
    b = evaluation.predict_test(without, feats, pushes, test)
    assert "pred_friction" in a and "pred_friction" not in b
    for name in ("mass", "inertia", "com_x", "com_y"):
        np.testing.assert_array_equal(a[f"pred_{name}"], b[f"pred_{name}"])


@pytest.mark.parametrize("learner", ["lightgbm", "hist_gradient_boosting"])
def test_per_output_overrides_change_only_their_output(problem, learner):
    feats, pushes, folds = problem
    test = _test_ids(folds)
    size = "n_estimators" if learner == "lightgbm" else "max_iter"
    fewer = {**SMALL[learner], "outputs": {"com_x": {size: 5}, "friction": {size: 5}}}
    base, _ = evaluation.train_bundle(feats, pushes, folds, _variant(learner, log_targets=True), 1, 0, 0.9, 0)
    split, _ = evaluation.train_bundle(
        feats, pushes, folds, Variant(learner, fewer, log_targets=True), 1, 0, 0.9, 0
    )
    assert [c for c, _ in split.estimator.models_] == [[0], [1], [2], [3], [4]]
    sizes = [fitted.regressor_.estimators_[0].get_params()[size] for _, fitted in split.estimator.models_]
    assert sizes == [SMALL[learner][size], SMALL[learner][size], 5, SMALL[learner][size], 5]
    a = evaluation.predict_test(base, feats, pushes, test)
    b = evaluation.predict_test(split, feats, pushes, test)
    for name in ("mass", "inertia", "com_y"):  # fitted one by one, as before: the same models
        np.testing.assert_allclose(a[f"pred_{name}"], b[f"pred_{name}"], rtol=1e-12)
    for name in ("com_x", "friction"):
        assert not np.allclose(a[f"pred_{name}"], b[f"pred_{name}"]), name


@pytest.mark.parametrize(
    "learner, outputs, message",
    [
        ("lightgbm", {"mas": {"n_estimators": 5}}, "unknown output(s) ['mas']"),
        ("lightgbm", {"mass": 5}, "outputs.mass must be a parameter block"),
        ("lightgbm", [5], "must map outputs to parameter blocks"),
        ("random_forest", {"friction": {"n_estimators": 5}}, "fits its outputs in one model"),
    ],
)
def test_bad_per_output_overrides_name_the_config_key(learner, outputs, message):
    with pytest.raises(ValueError, match=f"model.learners.{learner}.outputs") as err:
        model.split_params(learner, {**SMALL[learner], "outputs": outputs})
    assert message in str(err.value)


@pytest.mark.parametrize("per_output", [False, True], ids=["shared-block", "per-output-overrides"])
def test_a_linear_base_lets_the_trees_extrapolate_beyond_the_training_range(per_output):
    # M = exp(x0 + x1) with log targets is linear in the features. The held-out pushes are an
    # unseen combination, as a held-out μ level is (each feature within its seen range, the
    # target beyond it): trees alone clamp them to the largest mass they saw, the ridge under
    # them carries the trend on. Each output's model fits a single column (where Ridge answers
    # 1-D), with the shared block or with per-output overrides
    rng = np.random.default_rng(0)
    X = rng.random((4000, 6)) * 2
    Y = np.column_stack([np.exp(X[:, 0] + X[:, 1]), np.exp(X[:, 1]), X[:, 2], X[:, 3], 0.2 + 0.1 * X[:, 4]])
    seen = X[:, 0] + X[:, 1] < 3.2
    errors = {}
    for alpha in (None, 10.0):
        params = {"n_estimators": 200, "learning_rate": 0.1, "num_leaves": 15, model.LINEAR_BASE: alpha}
        if per_output:
            params["outputs"] = {"com_x": {"n_estimators": 100}}
        est = Regressor(Variant("lightgbm", params, log_targets=True), n_jobs=1).fit(X[seen], Y[seen])
        pred = est.predict(X[~seen])
        assert pred.shape == (len(X) - seen.sum(), 5)
        errors[alpha] = np.abs(np.log(pred[:, 0] / Y[~seen, 0])).mean()
    assert errors[10.0] < 0.05 < 0.15 < errors[None], errors
    assert len(est.models_) == 5  # one model per output, each a single column
    est.single_threaded()
    for _, fitted in est.models_:
        assert isinstance(fitted.regressor_, model.LinearBase)
        assert all(e.get_params()["n_jobs"] == 1 for e in fitted.regressor_.estimator_.estimators_)


def test_a_linear_base_extrapolates_a_step_not_without_bound():
    # an object unlike any seen (features far outside the training range, as M-Cube's plates
    # are for a cube model) must not be read as exp(100 x0): the ridge reads clipped features
    # and predicts at most LINEAR_MARGIN of the targets' span beyond them
    rng = np.random.default_rng(1)
    X = rng.random((2000, 3))
    Y = np.column_stack([np.exp(3 * X[:, 0]), np.exp(X[:, 1]), X[:, 2], X[:, 2], 0.2 + 0.1 * X[:, 1]])
    params = {"n_estimators": 50, "learning_rate": 0.1, "num_leaves": 15, model.LINEAR_BASE: 1.0}
    est = Regressor(Variant("lightgbm", params, log_targets=True), n_jobs=1).fit(X, Y)
    far = est.predict(np.array([[100.0, 0.5, 0.5], [-100.0, 0.5, 0.5]]))
    top = 3 * (1 + model.LINEAR_MARGIN)  # log M's span is [0, 3], widened by the margin
    assert np.all(np.isfinite(far))
    assert np.log(far[0, 0]) < top + 0.3 and np.log(far[1, 0]) > -3 * model.LINEAR_MARGIN - 0.3, far[:, 0]


def test_a_linear_base_refuses_non_finite_features():
    X = np.ones((40, 2))
    X[3, 1] = np.nan
    est = Regressor(Variant("lightgbm", {"n_estimators": 5, model.LINEAR_BASE: 1.0}), n_jobs=1)
    with pytest.raises(ValueError, match="finite features"):
        est.fit(X, np.ones((40, 5)))


def test_predict_test_gives_one_row_per_test_push_with_truth_and_an_interval(trained, problem):
    feats, pushes, folds = problem
    bundle, _ = trained
    test_ids = _test_ids(folds)
    preds = evaluation.predict_test(bundle, feats, pushes, test_ids)
    assert preds["push_id"].tolist() == test_ids.tolist()
    assert len(preds) == N_TEST
    for name, (column, _, _) in PARAMETERS.items():
        truth = pushes.set_index("push_id").loc[test_ids, column].to_numpy()
        np.testing.assert_array_equal(preds[f"gt_{name}"], truth)
        assert np.isfinite(preds[f"pred_{name}"]).all()
        assert (preds[f"lo_{name}"] < preds[f"pred_{name}"]).all()
        assert (preds[f"pred_{name}"] < preds[f"hi_{name}"]).all()
    for column in evaluation.META_COLUMNS:
        assert column in preds.columns
    assert bundle.n_calibration == int((folds["role"] == "cv").sum())


def test_fit_is_reproducible_for_a_seed(problem):
    feats, pushes, folds = problem
    test = _test_ids(folds)
    runs = [
        evaluation.predict_test(
            evaluation.train_bundle(feats, pushes, folds, _variant(), 1, 3, 0.9, calibration_folds=1)[0],
            feats,
            pushes,
            test,
        )
        for _ in range(2)
    ]
    pd.testing.assert_frame_equal(*runs)


def test_missing_features_for_a_push_raise_naming_it(trained, problem):
    feats, pushes, folds = problem
    victim = int(_test_ids(folds)[3])
    fewer = feats[feats["push_id"] != victim]
    with pytest.raises(ValueError, match=rf"no features for push ids \[{victim}\]"):
        evaluation.predict_test(trained[0], fewer, pushes, _test_ids(folds))
    with pytest.raises(ValueError, match=str(victim)):
        evaluation.train_bundle(fewer, pushes, folds, _variant(), 1, 0, 0.9, calibration_folds=0)


def test_make_estimator_names_an_unknown_learner_and_a_bad_parameter():
    with pytest.raises(ValueError, match=r"unknown learner 'svm' \(config model.learner\)"):
        model.make_estimator("svm", {})
    with pytest.raises(ValueError, match=r"config model.learners.random_forest: .*n_trees"):
        model.make_estimator("random_forest", {"n_trees": 3})


def test_every_registered_learner_is_in_the_default_config():
    import yaml
    from _workflow import ROOT

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert set(config["model"]["learners"]) == set(model.LEARNERS)


def test_a_saved_estimator_runs_on_one_thread():
    rng = np.random.default_rng(0)
    est = Regressor(_variant("lightgbm"), n_jobs=2).fit(rng.random((50, 3)), rng.random((50, 5)) + 0.1)
    est.single_threaded()
    assert est.n_jobs == 1
    for _, fitted in est.models_:
        assert all(e.get_params()["n_jobs"] == 1 for e in fitted.regressor_.estimators_)


@pytest.mark.parametrize("learner", ["lightgbm", "hist_gradient_boosting"])
def test_per_output_models_fit_side_by_side_and_are_the_same_on_any_threads(learner):
    # two threads fit the outputs' models side by side, one thread each: the same models as
    # on one thread, bit for bit (at paper scale a two-thread LightGBM differed in the last bit)
    rng = np.random.default_rng(0)
    X = rng.random((model.SMALL_FIT, 6))
    Y = np.column_stack([X[:, 0] + X[:, 1] ** 2, X[:, 2], X[:, 3] * X[:, 4], X[:, 5], X[:, 0] - X[:, 2]])
    params = {"lightgbm": {"n_estimators": 40, "num_leaves": 31}, "hist_gradient_boosting": {"max_iter": 40}}
    variant = Variant(learner, params[learner])
    one = Regressor(variant, n_jobs=1).fit(X, Y)
    two = Regressor(variant, n_jobs=2).fit(X, Y)
    assert two.threads_ == 2 and len(two.models_) == 5
    if learner == "lightgbm":  # each model was built for one thread
        assert all(f.regressor_.estimators_[0].get_params()["n_jobs"] == 1 for _, f in two.models_)
    np.testing.assert_array_equal(one.predict(X), two.predict(X))


def test_a_forest_predicts_on_one_thread_so_its_sum_is_the_same_every_run():
    # a forest adds its trees' predictions in the order its threads finish; two runs of the
    # paper-scale workflow differed in the last bit (and flipped coverage at ties) until
    # prediction ran on one thread. The fit keeps its threads.
    rng = np.random.default_rng(0)
    X = rng.random((model.SMALL_FIT, 4))
    Y = rng.random((model.SMALL_FIT, 5))
    est = Regressor(Variant("random_forest", SMALL["random_forest"]), n_jobs=2).fit(X, Y)
    assert est.threads_ == 2
    for _, fitted in est.models_:
        assert fitted.regressor_.n_jobs == 1


# ---------------------------------------------------------------------------------------------
# noise copies: extra noise draws of the training pushes


def _copies(feats: pd.DataFrame, draws: int = 1) -> pd.DataFrame:
    """Exact duplicates of every push's features as its draws 1..draws: a memorising learner
    predicts a push it has a copy of exactly, so any copy leaking into a fit shows."""
    frames = [feats.assign(draw=d) for d in range(1, draws + 1)]
    out = pd.concat(frames, ignore_index=True)
    return out[["push_id", "draw", *feats.columns[1:]]]


def test_a_fit_learns_its_pushes_copies_beside_them_and_none_of_the_held_out_ones(problem):
    feats, pushes, folds = problem
    variant = _variant("extra_trees", log_targets=True)  # unpruned, no bootstrap: memorises
    columns, ids, X, Y, role, fold = evaluation._inputs(feats, pushes, folds, variant)
    copies = evaluation._copies(_copies(feats, 2), ids, list(feats.columns[1:]))
    train = (role == "cv") & (fold != 0)
    rows, targets = evaluation._training(X, Y, train, copies)
    assert len(rows) == 3 * train.sum()
    # each copy beside its own push's targets
    np.testing.assert_array_equal(targets[train.sum() :], np.vstack([Y[train]] * 2))
    np.testing.assert_array_equal(rows[train.sum() :], np.vstack([X[train]] * 2))

    # held-out and test pushes are predicted by fits that had no copy of them: duplicates of
    # themselves would make a memorising learner exact (error ~0), as it is on a training push
    out, _ = evaluation.heldout(feats, pushes, folds, variant, 1, 0, 0.9, copies=_copies(feats))
    assert (np.abs(out["pred_mass"] / out["gt_mass"] - 1) > 1e-6).mean() > 0.9
    bundle, _ = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, 0, copies=_copies(feats))
    test = evaluation.predict_test(bundle, feats, pushes, _test_ids(folds))
    assert (np.abs(test["pred_mass"] / test["gt_mass"] - 1) > 1e-6).mean() > 0.9
    trained = folds.loc[folds["role"] != "test", "push_id"].to_numpy()
    seen = bundle.estimator.predict(evaluation.design(feats, trained, bundle.columns))
    np.testing.assert_allclose(seen[:, 0], pushes.set_index("push_id").loc[trained, "mass_kg"], rtol=1e-9)


def test_noise_copies_missing_for_a_push_are_named(problem):
    feats, pushes, folds = problem
    lacking = _copies(feats).iloc[5:]
    with pytest.raises(ValueError, match=r"no extra noise draws for push ids \[100, 101"):
        evaluation.heldout(feats, pushes, folds, _variant(), 1, 0, 0.9, copies=lacking)


def test_every_learner_says_how_it_fits_the_outputs_and_one_is_the_baseline():
    kinds = {name: learner.outputs for name, learner in model.LEARNERS.items()}
    assert set(kinds.values()) <= {model.JOINT, model.PER_OUTPUT, model.TOGETHER}
    assert kinds["random_forest"] == model.JOINT  # the method's MORRF: one forest of M, Izz, rx, ry
    assert [name for name, learner in model.LEARNERS.items() if learner.baseline] == ["constant"]


def _steady_force_problem(seed: int, mu_levels, n: int):
    """(features, pushes): the steady force μMg and a reading of μ, each 2 % noisy, at the
    given μ levels; the mass is read only from their ratio (M = F / μg)."""
    rng = np.random.default_rng(seed)
    pushes = push_rows(range(1000 * seed, 1000 * seed + n))
    pushes["mass_kg"] = rng.uniform(0.5, 5.0, n)
    pushes["friction"] = rng.choice(mu_levels, n)
    force = pushes["friction"] * pushes["mass_kg"] * 9.81
    feats = pd.DataFrame(
        {
            "push_id": pushes["push_id"].to_numpy(),
            "f_force": force * (1 + rng.normal(0, 0.02, n)),
            "f_mu": pushes["friction"] * (1 + rng.normal(0, 0.02, n)),
        }
    )
    return feats, pushes


def test_friction_calibration_widens_the_mass_interval_for_a_surface_of_unseen_mu():
    # a forest reads M = F / μg well on the μ levels it trained on, and a new μ as the nearest
    # one it knows: random folds' residuals miss that, folds holding out μ ranges measure it
    feats, pushes = _steady_force_problem(1, [0.2, 0.3, 0.4, 0.5, 0.6], 500)
    folds = pd.DataFrame({"push_id": pushes["push_id"], "role": "cv", "fold": np.arange(500) % FOLDS})
    new_feats, new_pushes = _steady_force_problem(2, [0.25, 0.7], 200)  # surfaces it never saw
    coverage, width = {}, {}
    for groups in (None, "friction"):
        bundle, _ = evaluation.train_bundle(
            feats, pushes, folds, _variant(), 1, 0, 0.9, calibration_groups=groups
        )
        preds = evaluation.predict_test(bundle, new_feats, new_pushes, new_pushes["push_id"])
        inside = (preds["lo_mass"] <= preds["gt_mass"]) & (preds["gt_mass"] <= preds["hi_mass"])
        coverage[groups], width[groups] = inside.mean(), float(bundle.widths[0, 0])
    assert width["friction"] > 2 * width[None], width
    assert coverage["friction"] > coverage[None] + 0.2, coverage


def _three_mu_problem():
    """(features, pushes, random folds): 500 pushes at three μ levels in FOLDS random folds of
    100, so folds holding out μ ranges (three, of about 167) are told apart from them."""
    feats, pushes = _steady_force_problem(3, [0.2, 0.4, 0.6], 500)
    fold = np.random.default_rng(3).permutation(500) % FOLDS
    return feats, pushes, pd.DataFrame({"push_id": pushes["push_id"], "role": "cv", "fold": fold})


def _per_fold(folds: pd.DataFrame) -> dict[int, int]:
    return folds.loc[folds["role"] == "cv"].groupby("fold").size().to_dict()


def _fit_records(caplog) -> list[str]:
    """The log lines of the cross-validation fits (not the final fit)."""
    return [r.getMessage() for r in caplog.records if "fitted on" in r.getMessage()]


@pytest.mark.parametrize("learner", ["random_forest", "lightgbm"])
def test_folds_fitted_side_by_side_give_the_bundle_and_table_of_one_thread(learner, monkeypatch):
    # a two-thread job fits its folds two at a time, one thread each (evaluation._cross_fit):
    # the table, the widths and every prediction are those of one thread, bit for bit, and the
    # fit records stay in fold order
    pools = []

    class Spy(evaluation.ThreadPoolExecutor):
        def __init__(self, workers):
            pools.append(workers)
            super().__init__(workers)

    monkeypatch.setattr(evaluation, "ThreadPoolExecutor", Spy)
    feats, pushes, folds = _three_mu_problem()
    one, cv_one = evaluation.train_bundle(
        feats, pushes, folds, _variant(learner), 1, 0, 0.9, calibration_groups="friction"
    )
    two, cv_two = evaluation.train_bundle(
        feats, pushes, folds, _variant(learner), 2, 0, 0.9, calibration_groups="friction"
    )
    pd.testing.assert_frame_equal(cv_one.drop(columns="fit_s"), cv_two.drop(columns="fit_s"))
    np.testing.assert_array_equal(one.widths, two.widths)
    rows = evaluation.feature_rows(feats, pushes["push_id"])
    np.testing.assert_array_equal(one.predict(rows), two.predict(rows))
    assert [f["fold"] for f in two.fits] == [f["fold"] for f in one.fits] == [0, 1, 2, -1]
    assert pools == [2, 2]  # the random folds, then the friction calibration folds
    preds_one, _ = evaluation.heldout(feats, pushes, folds, _variant(learner), 1, 0, 0.9)
    preds_two, _ = evaluation.heldout(feats, pushes, folds, _variant(learner), 2, 0, 0.9)
    pd.testing.assert_frame_equal(preds_one, preds_two)
    assert pools == [2, 2, 2]


def test_the_cv_table_holds_the_methods_random_folds_and_the_widths_the_grouped_residuals(caplog):
    feats, pushes, folds = _three_mu_problem()
    grouped = protocols.group_calibration_folds(folds, pushes, "friction", 0)
    assert len(_per_fold(grouped)) == 3  # the leave-μ-out folds differ from the random ones
    with caplog.at_level("INFO", logger="pushinertia.evaluation"):
        bundle, cv = evaluation.train_bundle(
            feats, pushes, folds, _variant(), 1, 0, 0.9, calibration_groups="friction"
        )
    # the table: the random folds as given, each with its validation pushes
    assert {k: int(n) for k, n in cv.groupby("fold")["n_validation"].first().items()} == _per_fold(folds)
    assert (cv.groupby("fold")["n_validation"].nunique() == 1).all()
    random_bundle, random_cv = evaluation.train_bundle(feats, pushes, folds, _variant(), 1, 0, 0.9)
    pd.testing.assert_frame_equal(cv.drop(columns="fit_s"), random_cv.drop(columns="fit_s"))
    # the bundle: what a cross-validation on the grouped folds as given makes, to the bit
    as_given, _ = evaluation.train_bundle(feats, pushes, grouped, _variant(), 1, 0, 0.9)
    np.testing.assert_array_equal(bundle.widths, as_given.widths)
    assert bundle.n_calibration == as_given.n_calibration == 500
    assert bundle.domain.threshold == as_given.domain.threshold
    rows = evaluation.feature_rows(feats, pushes["push_id"])
    np.testing.assert_array_equal(bundle.predict(rows), as_given.predict(rows))
    np.testing.assert_array_equal(bundle.domain_score(rows), as_given.domain_score(rows))
    assert [f["fold"] for f in bundle.fits] == [0, 1, 2, -1]  # the fits behind the bundle
    assert bundle.widths[0, 0] > 1.5 * random_bundle.widths[0, 0]  # the grouping is in effect
    # both cross-fits are logged: the random folds' and the grouped ones'
    fits = _fit_records(caplog)
    assert len(fits) == FOLDS + 3
    assert sum("friction calibration fold" in m for m in fits) == 3


def test_the_cv_table_and_the_grouped_residuals_each_take_calibration_folds_and_the_minimum():
    feats, pushes, folds = _three_mu_problem()
    grouped = protocols.group_calibration_folds(folds, pushes, "friction", 0)
    minimum = 150  # more than a random fold's 100, fewer than a μ range's
    assert _per_fold(folds)[0] < minimum <= _per_fold(grouped)[0]
    bundle, cv = evaluation.train_bundle(
        feats, pushes, folds, _variant(), 1, 0, 0.9, 1, min_calibration=minimum, calibration_groups="friction"
    )
    assert sorted(cv["fold"].unique()) == [0, 1]  # two random folds reach the minimum
    assert bundle.n_calibration == _per_fold(grouped)[0]  # one μ range does
    bundle, cv = evaluation.train_bundle(
        feats, pushes, folds, _variant(), 1, 0, 0.9, 0, calibration_groups="friction"
    )
    assert not len(cv) and bundle.n_calibration == 0


def test_one_cross_fit_serves_table_and_residuals_where_the_groups_leave_the_folds_as_given(caplog):
    feats, pushes, folds = _three_mu_problem()
    pushes = pushes.assign(friction=0.4)  # one μ: no grouping, the folds kept
    for groups in (None, "friction"):
        caplog.clear()
        with caplog.at_level("INFO", logger="pushinertia.evaluation"):
            bundle, cv = evaluation.train_bundle(
                feats, pushes, folds, _variant(), 1, 0, 0.9, calibration_groups=groups
            )
        assert len(_fit_records(caplog)) == FOLDS, groups
        assert sorted(cv["fold"].unique()) == list(range(FOLDS))
        assert [f["fold"] for f in bundle.fits] == [*range(FOLDS), -1]


def test_a_variant_spec_passes_its_calibration_groups_and_an_older_one_none():
    from pushinertia.stages.model import _variant as spec_variant

    spec = {"learner": "random_forest", "params": RF, "calibration_folds": None, "noise_draws": 1}
    assert spec_variant(dict(spec, calibration_groups="friction"))[3] == "friction"
    variant, _, _, groups = spec_variant(spec)  # a card written before the key
    assert groups is None and variant == Variant("random_forest", RF)


def test_engine_surface_calibration_fits_leave_out_every_push_of_the_held_out_engine_or_surface():
    feats, pushes, folds = _three_mu_problem()
    pushes["engine"] = np.array(["pybullet", "mujoco"])[np.arange(len(pushes)) % 2]
    pushes["surface"] = np.array(["abs", "delrin", "plywood"])[(np.arange(len(pushes)) // 2) % 3]
    bundle, _ = evaluation.train_bundle(
        feats, pushes, folds, _variant(), 1, 0, 0.9, calibration_groups="engine+surface"
    )
    calibrated = [f for f in bundle.fits if f["fold"] >= 0]
    grouped = protocols.group_calibration_folds(folds, pushes, "engine+surface", 0).merge(pushes)
    assert len(calibrated) == 6 and bundle.n_calibration == 500
    for fit in calibrated:
        held = grouped[grouped["fold"] == fit["fold"]]
        (engine,), (surface,) = held["engine"].unique(), held["surface"].unique()
        apart = (grouped["engine"] != engine) & (grouped["surface"] != surface)
        assert fit["n_predicted"] == len(held) and fit["n_train"] == apart.sum()


def test_a_joint_fold_that_leaves_nothing_to_train_on_is_an_error_naming_it():
    feats, pushes, folds = _three_mu_problem()
    # mujoco on abs only, pybullet on abs and delrin: holding out (pybullet, abs) leaves no push
    pushes["engine"] = np.where(np.arange(len(pushes)) % 3 == 0, "mujoco", "pybullet")
    pushes["surface"] = np.where(np.arange(len(pushes)) % 3 == 2, "delrin", "abs")
    with pytest.raises(ValueError, match="engine\\+surface calibration fold .*no push to train on"):
        evaluation.train_bundle(
            feats, pushes, folds, _variant(), 1, 0, 0.9, calibration_groups="engine+surface"
        )
