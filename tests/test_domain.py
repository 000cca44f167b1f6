"""The out-of-domain score (pushinertia.domain) and its flag on a bundle: it fires on pushes far
from the training cloud and on the stated share of pushes drawn like the training pushes, it
survives a save and load, and a bundle saved before it still predicts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import skops.io as sio
from _factories import push_rows

from pushinertia import domain, evaluation, model_file
from pushinertia.domain import FLAG_SHARE, fit_domain, threshold_rank
from pushinertia.evaluation import Bundle, predict_test
from pushinertia.model import Regressor, Variant
from pushinertia.model_file import MODEL_SUFFIX, load_bundle, save_bundle

P = 6


def _cloud(n: int, seed: int) -> np.ndarray:
    """Pushes' features with a physical relation in them: a steady force ≈ μMg and a start
    impulse ∝ M, heavy-tailed masses, the other columns correlated noise; units differ."""
    rng = np.random.default_rng(seed)
    mass = rng.lognormal(0.5, 0.6, n)
    mu = rng.uniform(0.2, 0.6, n)
    steady = mu * mass * 9.81 * (1 + 0.03 * rng.standard_normal(n))
    impulse = 0.06 * mass * (1 + 0.05 * rng.standard_normal(n))
    common = rng.standard_normal(n)
    rest = [1e-3 * (common + 0.3 * rng.standard_normal(n)) for _ in range(P - 3)]
    return np.column_stack([steady, impulse, steady / impulse, *rest])


def test_the_threshold_rank_is_the_conformal_one_and_the_largest_below_its_reach():
    assert threshold_rank(999, 0.01) == 990  # ⌈0.99 × 1000⌉
    assert threshold_rank(1999, 0.01) == 1980
    assert threshold_rank(50, 0.01) == 50  # fewer than 1/share − 1 scores: the largest


def test_the_flag_fires_on_the_stated_share_of_pushes_drawn_like_the_training_ones():
    """The threshold is itself read from n scores, so one fit's share varies as Beta(n + 1 − k, k)
    (k its rank; sd 0.18 points at n = 3000) around the stated share: five independent training
    sets, each flagging 10,000 new pushes, are held to the band of that and of the binomial
    count together."""
    n, m, fits = 3000, 10000, 5
    flagged = 0
    for seed in range(fits):
        fitted = fit_domain(_cloud(n, seed), np.arange(n) % 10)
        assert fitted.n_folds == domain.MAX_FOLDS and fitted.n_calibration == n and fitted.share == FLAG_SHARE
        flagged += int(fitted.flag(_cloud(m, 100 + seed)).sum())
    k = threshold_rank(n, FLAG_SHARE)
    a, b = n + 1 - k, k  # the realised share's Beta law
    p, var_p = a / (a + b), a * b / ((a + b) ** 2 * (a + b + 1))
    sd = np.sqrt(fits * (m * p * (1 - p) + m**2 * var_p))
    assert abs(flagged - fits * m * p) < 3.3 * sd, (
        f"{flagged} of {fits * m} flagged, expected {fits * m * p:.0f} ± {sd:.0f}"
    )
    # and the realised share is the stated one, not merely near it: within half a point of it
    assert abs(flagged / (fits * m) - FLAG_SHARE) < 0.005


def test_pushes_far_from_the_cloud_or_breaking_its_physics_are_flagged():
    train = _cloud(3000, 1)
    fitted = fit_domain(train, np.arange(3000) % 10)
    fresh = _cloud(500, 3)
    heavy = fresh.copy()
    # each push thrice as heavy as the heaviest seen: its force and impulse scaled with its mass
    heavy[:, :2] *= (3 * train[:, 1].max() / fresh[:, 1])[:, None]
    heavy[:, 2] = heavy[:, 0] / heavy[:, 1]
    # each column inside its training range, but the steady force of no mass the impulse says:
    # the steady-force column of other pushes
    broken = fresh.copy()
    broken[:, 0] = np.roll(fresh[:, 0], 1)
    assert fitted.flag(heavy).all()
    assert fitted.flag(broken).mean() > 0.5
    assert fitted.flag(fresh).mean() < 0.05
    nan = fresh[:3].copy()
    nan[0, 1] = np.nan
    assert fitted.flag(nan)[0] and np.isnan(fitted.score(nan)[0])


def test_the_threshold_is_set_out_of_fold_not_in_sample():
    """Scored by the fit that saw them, training pushes look closer than new ones, the more so
    the more features per push: 200 pushes of 40 correlated features, the in-sample threshold
    flags several times the stated share of new pushes, the out-of-fold one no more than it."""
    rng = np.random.default_rng(0)
    mixing = rng.standard_normal((40, 40))
    train, fresh = rng.standard_normal((200, 40)) @ mixing, rng.standard_normal((20000, 40)) @ mixing
    in_sample = fit_domain(train)
    out_of_fold = fit_domain(train, np.arange(200) % 5)
    assert in_sample.n_folds == 0 and out_of_fold.n_folds == 5
    assert in_sample.flag(fresh).mean() > 3 * FLAG_SHARE
    assert out_of_fold.flag(fresh).mean() < 1.5 * FLAG_SHARE


def test_bad_training_features_are_refused_naming_what_is_wrong():
    with pytest.raises(ValueError, match="finite"):
        fit_domain(np.array([[1.0, np.inf], [2.0, 3.0]]))
    with pytest.raises(ValueError, match="two or more"):
        fit_domain(np.ones((1, 3)))
    with pytest.raises(ValueError, match="share"):
        fit_domain(_cloud(50, 1), share=1.5)


def test_a_constant_training_feature_makes_any_other_value_out_of_domain():
    train = _cloud(500, 5)
    train[:, 3] = 0.25
    fitted = fit_domain(train, np.arange(500) % 5)
    fresh = _cloud(200, 6)
    fresh[:, 3] = 0.25
    moved = fresh.copy()
    moved[:, 3] = 0.5
    assert fitted.flag(fresh).mean() < 0.05 and fitted.flag(moved).all()


COLUMNS = [f"f{j}" for j in range(P)]


def _bundle() -> tuple[Bundle, pd.DataFrame]:
    """A random-forest bundle of the cloud's rows with its domain score, and rows to predict."""
    X = _cloud(300, 7)
    mass = X[:, 1] / 0.06
    Y = np.column_stack([mass, 0.01 * mass, 0.05 + 0 * mass, 0 * mass, X[:, 0] / (mass * 9.81)])
    variant = Variant("random_forest", {"n_estimators": 3}, log_targets=True)
    fitted = Regressor(variant, n_jobs=1, seed=1).fit(X[:250], Y[:250]).single_threaded()
    widths = np.full((1, Y.shape[1]), 0.1)
    bundle = Bundle(
        fitted, variant, COLUMNS, 0.9, widths, 250, [], (), fit_domain(X[:250], np.arange(250) % 5)
    )
    far = X[250:].copy()
    far[:5, :2] *= (3 * X[:250, 1].max() / far[:5, 1])[:, None]  # thrice the heaviest push seen
    return bundle, pd.DataFrame(far, columns=COLUMNS)


def test_the_domain_score_survives_a_save_and_load_with_the_trusted_types_only(tmp_path):
    bundle, rows = _bundle()
    path = tmp_path / f"model{MODEL_SUFFIX}"
    save_bundle(bundle, path)
    assert set(sio.get_untrusted_types(file=path)) <= set(model_file.TRUSTED_TYPES)
    loaded = load_bundle(path)
    assert isinstance(loaded.domain, domain.DomainScore) and loaded.has_domain
    assert np.array_equal(loaded.domain_score(rows), bundle.domain_score(rows))
    flags = loaded.out_of_domain(rows)
    assert flags.dtype == "boolean" and list(flags) == list(bundle.out_of_domain(rows))
    assert flags[:5].all() and flags[5:].mean() < 0.2


def test_a_bundle_saved_before_the_score_loads_and_predicts_with_the_flag_empty(tmp_path, caplog):
    bundle, rows = _bundle()
    vars(bundle).pop("domain")  # what an older version saved: no such attribute at all
    path = tmp_path / f"old{MODEL_SUFFIX}"
    save_bundle(bundle, path)
    loaded = load_bundle(path)
    assert not loaded.has_domain
    assert np.array_equal(loaded.predict(rows), bundle.predict(rows))
    assert np.isnan(loaded.domain_score(rows)).all() and loaded.out_of_domain(rows).isna().all()
    pushes = pd.DataFrame(
        {
            "push_id": np.arange(len(rows)),
            **{c: "x" for c in ("dataset", "object", "surface")},
            **{c: 1.0 for c in ("friction", "mass_kg", "izz_kgm2", "rx_m", "ry_m", "speed_mps", "start_m")},
        }
    )
    frame = rows.assign(push_id=np.arange(len(rows)))
    with caplog.at_level("WARNING"):
        preds = predict_test(loaded, frame, pushes, frame["push_id"].to_numpy())
    assert "no out-of-domain score" in caplog.text
    assert preds["out_of_domain"].isna().all() and preds["domain_score"].isna().all()


def test_test_predictions_carry_each_pushs_score_and_flag():
    bundle, rows = _bundle()
    pushes = pd.DataFrame(
        {
            "push_id": np.arange(len(rows)),
            **{c: "x" for c in ("dataset", "object", "surface")},
            **{c: 1.0 for c in ("friction", "mass_kg", "izz_kgm2", "rx_m", "ry_m", "speed_mps", "start_m")},
        }
    )
    frame = rows.assign(push_id=np.arange(len(rows)))
    preds = predict_test(bundle, frame, pushes, frame["push_id"].to_numpy()[::-1])
    assert np.array_equal(preds["domain_score"], bundle.domain_score(rows)[::-1])
    assert preds["out_of_domain"].tolist() == list(bundle.out_of_domain(rows))[::-1]


def test_a_split_threshold_flags_the_stated_share_of_new_pushes_at_one_fit():
    """fit_domain_split: fitted on four fifths, thresholded on the scores of the fifth it did not
    see, five training sets flag the stated share of new pushes within the band of the
    threshold's own Beta law (from n_calibration scores) and of the binomial count."""
    n, m, fits = 3000, 10000, 5
    flagged = 0
    for seed in range(fits):
        calibration = domain.calibration_rows(n, seed)
        fitted = domain.fit_domain_split(_cloud(n, seed), calibration)
        assert fitted.n_folds == 1 and fitted.n_calibration == calibration.sum() == 600
        assert "held out of the fit (split)" in fitted.calibration
        flagged += int(fitted.flag(_cloud(m, 100 + seed)).sum())
    k = threshold_rank(600, FLAG_SHARE)
    a, b = 601 - k, k
    p, var_p = a / (a + b), a * b / ((a + b) ** 2 * (a + b + 1))
    sd = np.sqrt(fits * (m * p * (1 - p) + m**2 * var_p))
    assert abs(flagged - fits * m * p) < 3.3 * sd, (
        f"{flagged} of {fits * m} flagged, expected {fits * m * p:.0f}"
    )


def test_the_split_calibration_takes_a_fifth_or_every_push_beyond_the_fits_reach():
    assert domain.calibration_rows(1000, 0).sum() == 200
    assert domain.calibration_rows(domain.FIT_PUSHES + 5000, 0).sum() == 5000
    assert domain.calibration_rows(3, 0).sum() == 1  # two left to fit
    assert (domain.calibration_rows(1000, 1) != domain.calibration_rows(1000, 2)).any()
    assert (domain.calibration_rows(1000, 1) == domain.calibration_rows(1000, 1)).all()
    with pytest.raises(ValueError, match="three or more training pushes, got 2"):
        domain.calibration_rows(2, 0)
    with pytest.raises(ValueError, match="0 of 50 rows calibrating"):
        domain.fit_domain_split(_cloud(50, 1), np.zeros(50, bool))


def _heldout_problem(friction: np.ndarray, folds: np.ndarray, seed: int):
    """Features (the cloud's physics: steady force μMg, impulse ∝ M) of pushes at the given μ,
    their metadata and protocol folds (every push "cv")."""
    n = len(friction)
    rng = np.random.default_rng(seed)
    mass = rng.lognormal(0.5, 0.6, n)
    steady = friction * mass * 9.81 * (1 + 0.03 * rng.standard_normal(n))
    impulse = 0.06 * mass * (1 + 0.05 * rng.standard_normal(n))
    rest = 1e-3 * rng.standard_normal((n, P - 3))
    X = np.column_stack([steady, impulse, steady / impulse, rest])
    feats = pd.DataFrame(X, columns=COLUMNS).assign(push_id=np.arange(n))
    pushes = push_rows(range(n), masses=mass).assign(friction=friction)
    folds = pd.DataFrame({"push_id": np.arange(n), "role": "cv", "fold": folds})
    return feats, pushes, folds


VARIANT = Variant("random_forest", {"n_estimators": 3}, friction_output=False)


def test_a_held_out_level_far_outside_the_training_levels_is_flagged_out_of_domain():
    """heldout_friction's folds over μ 0.2, 0.25, 0.3 and 0.9: the model of the 0.9 fold saw
    steady forces of μ ≤ 0.3 only, so its pushes (force thrice any seen for their impulse) are
    flagged; the 0.25 fold lies between the training levels and is flagged about as rarely as
    the stated share."""
    levels = np.array([0.2, 0.25, 0.3, 0.9])
    friction = np.repeat(levels, 500)
    feats, pushes, folds = _heldout_problem(friction, np.repeat(np.arange(4), 500), 3)
    preds, fits = evaluation.heldout(feats, pushes, folds, VARIANT, 1, 0, 0.9)
    assert preds["out_of_domain"].dtype == "boolean" and preds["domain_score"].notna().all()
    share = preds.groupby("friction")["out_of_domain"].mean()
    assert share[0.9] > 0.99, share.to_dict()
    assert share[0.25] < 0.05, share.to_dict()
    assert all(f["domain_fit_s"] > 0 for f in fits)


def test_an_in_distribution_held_out_fold_is_flagged_at_about_the_stated_share():
    """Folds drawn at random (every push like every other): each fold's held-out pushes are
    flagged at the stated share, within the band of the split threshold (600 calibration scores
    per fold) and the binomial count of 4000 pushes."""
    rng = np.random.default_rng(8)
    n = 4000
    friction = rng.choice([0.2, 0.3, 0.4, 0.5, 0.6], n)
    feats, pushes, folds = _heldout_problem(friction, rng.permutation(np.arange(n) % 4), 9)
    preds, _ = evaluation.heldout(feats, pushes, folds, VARIANT, 1, 0, 0.9)
    flagged = int(preds["out_of_domain"].sum())
    k = threshold_rank(600, FLAG_SHARE)
    p, var_p = (601 - k) / 601, (601 - k) * k / (601**2 * 602)
    # the four folds' thresholds are nearly independent draws (their training sets overlap)
    sd = np.sqrt(n * p * (1 - p) + n**2 * var_p / 4)
    assert abs(flagged - n * p) < 3.3 * sd, f"{flagged} of {n} flagged, expected {n * p:.0f} ± {sd:.0f}"
