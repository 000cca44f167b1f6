"""Evaluation protocols (who may train on whom) and the split-conformal intervals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _factories import push_rows

from pushinertia import evaluation, protocols
from pushinertia.model import Variant

MASSES = np.linspace(0.5, 5.0, 8)


@pytest.fixture(scope="module")
def pushes():
    """240 pushes: 8 masses × 3 frictions × 10 pushes; one object per mass × friction."""
    rows = push_rows(range(240))
    rows["mass_kg"] = np.repeat(MASSES, 30)
    rows["friction"] = np.tile(np.repeat([0.2, 0.4, 0.6], 10), 8)
    rows["object"] = [f"cube{m:.2f}_{f:.1f}" for m, f in zip(rows["mass_kg"], rows["friction"], strict=True)]
    rows["izz_kgm2"] = rows["mass_kg"] * 0.15**2 / 6
    return rows


@pytest.fixture(scope="module")
def split(pushes):
    rng = np.random.default_rng(0)
    test = np.zeros(len(pushes), bool)
    test[rng.choice(len(pushes), 24, replace=False)] = True
    out = pd.DataFrame({"push_id": pushes["push_id"], "split": np.where(test, "test", "train"), "fold": -1})
    out.loc[~test, "fold"] = np.arange((~test).sum()) % 4
    return out


def _folds(split, pushes, protocol, folds=3):
    return protocols.protocol_folds(split, pushes, protocol, folds, seed=1)


def test_paper_protocol_is_the_methods_split(split, pushes):
    folds = _folds(split, pushes, "paper")
    assert (folds["role"] == np.where(split["split"] == "test", "test", "cv")).all()
    assert (folds["fold"] == split["fold"]).all()


def test_heldout_objects_never_splits_an_object_across_folds(split, pushes):
    folds = _folds(split, pushes, "heldout_objects").merge(pushes[["push_id", "object"]])
    assert (folds["role"] == "cv").all()
    assert folds.groupby("object")["fold"].nunique().max() == 1
    assert sorted(folds["fold"].unique()) == [0, 1, 2]


def test_heldout_friction_leaves_one_level_out_per_fold(split, pushes):
    folds = _folds(split, pushes, "heldout_friction").merge(pushes[["push_id", "friction"]])
    by_fold = folds.groupby("fold")["friction"].unique()
    assert [list(v) for v in by_fold] == [[0.2], [0.4], [0.6]]


def test_heldout_mass_holds_out_interior_levels_and_always_trains_on_the_extremes(split, pushes):
    folds = _folds(split, pushes, "heldout_mass").merge(pushes[["push_id", "mass_kg"]])
    extremes = folds["mass_kg"].isin([MASSES[0], MASSES[-1]])
    assert (folds.loc[extremes, "role"] == "train").all() and (folds.loc[extremes, "fold"] == -1).all()
    interior = folds[~extremes]
    assert (interior["role"] == "cv").all()
    assert interior.groupby("mass_kg")["fold"].nunique().max() == 1  # whole levels
    # round-robin over the sorted levels: every fold spans the range (interpolation)
    levels = interior.groupby("fold")["mass_kg"].agg(["min", "max"])
    assert (levels["min"] < MASSES.mean()).all() and (levels["max"] > MASSES.mean()).all()


def test_heldout_friction_on_mcube_leaves_a_surface_out(split, pushes):
    folds = protocols.protocol_folds(split, pushes, "heldout_friction", 3, 1, friction_group="surface")
    merged = folds.merge(pushes[["push_id", "surface"]])
    assert merged.groupby("surface")["fold"].nunique().max() == 1
    assert merged["fold"].nunique() == pushes["surface"].nunique()


def test_unknown_protocol_and_a_single_group_are_refused(split, pushes):
    with pytest.raises(ValueError, match="unknown protocol 'leave_one_out'"):
        _folds(split, pushes, "leave_one_out")
    one_mu = pushes.assign(friction=0.3)
    with pytest.raises(ValueError, match="heldout_friction: fewer than two groups"):
        _folds(split, one_mu, "heldout_friction")


def test_heldout_engine_holds_out_exactly_one_engines_pushes_per_fold(split, pushes):
    folds = _folds(split, pushes, "heldout_engine").merge(pushes[["push_id", "engine"]])
    assert (folds["role"] == "cv").all() and len(folds) == len(pushes)
    by_fold = folds.groupby("fold")["engine"].unique()
    assert sorted(tuple(v) for v in by_fold) == [("mujoco",), ("pybullet",)]


@pytest.mark.parametrize("engines", [["pybullet"], [""], ["pybullet", ""]])
def test_heldout_engine_on_one_engine_or_on_real_pushes_is_refused_naming_the_engines(split, pushes, engines):
    one = pushes.assign(engine=[engines[i % len(engines)] for i in range(len(pushes))])
    with pytest.raises(protocols.ProtocolNotApplicable, match="heldout_engine needs pushes .* two or more"):
        _folds(split, one, "heldout_engine")


def test_conformal_half_width_is_the_finite_sample_quantile():
    res = np.arange(1, 20, dtype=float)[:, None]  # 19 residuals 1..19
    # ⌈(19 + 1) · 0.9⌉ = 18th smallest
    assert protocols.half_widths(res, 0.9)[0] == 18.0
    assert protocols.half_widths(res[:5], 0.9)[0] == np.inf  # too few for 90%
    assert np.isnan(protocols.half_widths(np.zeros((0, 2)), 0.9)).all()


def test_conformal_intervals_cover_90_percent_of_new_exchangeable_pushes():
    rng = np.random.default_rng(5)
    names = ["mass", "com_x"]
    truth = np.column_stack([rng.uniform(0.5, 5, 20000), rng.uniform(0.05, 0.1, 20000)])
    pred = truth * np.exp(rng.normal(0, 0.1, truth.shape))
    calibration, new = slice(0, 2000), slice(2000, None)
    widths = protocols.half_widths(protocols.residuals(names, truth[calibration], pred[calibration]), 0.9)
    lo, hi = protocols.intervals(names, pred[new], widths)
    covered = ((lo <= truth[new]) & (truth[new] <= hi)).mean(axis=0)
    assert covered == pytest.approx([0.9, 0.9], abs=0.015)
    # relative for the mass: the interval scales with the prediction
    np.testing.assert_allclose(hi[:, 0] / pred[new][:, 0], np.exp(widths[0]))
    np.testing.assert_allclose(hi[:, 1] - pred[new][:, 1], widths[1])


def test_heldout_predicts_every_push_once_with_intervals_from_the_other_folds(split, pushes):
    rng = np.random.default_rng(2)
    feats = pd.DataFrame(
        {"push_id": pushes["push_id"], "f_mass": pushes["mass_kg"] * rng.uniform(0.9, 1.1, 240)}
    )
    folds = _folds(split, pushes, "heldout_objects")
    variant = Variant("random_forest", {"n_estimators": 5}, friction_output=False)
    preds, fits = evaluation.heldout(feats, pushes, folds, variant, 1, 0, 0.9)
    assert sorted(preds["push_id"]) == sorted(pushes["push_id"])
    assert [f["n_train"] + f["n_predicted"] for f in fits] == [240] * 3
    # a fold's interval width is set by the residuals of the other folds alone
    widths = (
        preds.assign(w=np.log(preds["hi_mass"] / preds["pred_mass"]).round(9)).groupby("fold")["w"].unique()
    )
    assert all(len(w) == 1 for w in widths)
    res = np.abs(np.log(preds["gt_mass"] / preds["pred_mass"]))
    for k, w in widths.items():
        expected = protocols.half_widths(res[preds["fold"] != k].to_numpy()[:, None], 0.9)[0]
        assert w[0] == pytest.approx(expected)


def test_heldout_marks_each_estimate_beyond_the_true_values_its_folds_model_trained_on(split, pushes):
    # μ held out one level a fold; the features carry μ·M and M, each within its seen range at
    # an unseen μ: a forest cannot leave the μ range its fold saw ([0.4, 0.6] for the 0.2
    # level), a linear base under the trees can, and the marks say which estimates did,
    # against each fold's own range
    rng = np.random.default_rng(3)
    noise = rng.uniform(0.98, 1.02, (2, 240))
    feats = pd.DataFrame(
        {
            "push_id": pushes["push_id"],
            "f_force": pushes["friction"] * pushes["mass_kg"] * noise[0],
            "f_mass": pushes["mass_kg"] * noise[1],
        }
    )
    folds = _folds(split, pushes, "heldout_friction")
    forest = Variant("random_forest", {"n_estimators": 5})
    linear = Variant(
        "lightgbm", {"n_estimators": 20, "num_leaves": 4, "min_child_samples": 5, "linear_base_alpha": 1e-3}
    )
    marked = {}
    for name, variant in (("forest", forest), ("linear", linear)):
        preds, _ = evaluation.heldout(feats, pushes, folds, variant, 1, 0, 0.9)
        assert {f"extrapolated_{p}" for p in variant.parameters} <= set(preds)
        marked[name] = preds.groupby("friction")["extrapolated_friction"].mean()
        # each fold against the μ its model trained on: the others', with a 5 % slack of 0.6
        for level, part in preds.groupby("friction"):
            seen = pushes.loc[pushes["friction"] != level, "friction"]
            slack = 0.05 * seen.abs().max()
            beyond = (part["pred_friction"] < seen.min() - slack) | (
                part["pred_friction"] > seen.max() + slack
            )
            assert part["extrapolated_friction"].tolist() == beyond.tolist()
    assert (marked["forest"] == 0).all()
    assert marked["linear"][0.2] > 0.5 and marked["linear"][0.6] > 0.5 and marked["linear"][0.4] == 0


def _heteroscedastic(n: int = 6000, seed: int = 4) -> pd.DataFrame:
    """Out-of-fold predictions in 5 folds whose error is 4 times larger at the slow speed."""
    rng = np.random.default_rng(seed)
    speed = rng.choice([0.01, 0.06], n)
    truth = rng.uniform(0.5, 5.0, n)
    pred = truth * np.exp(rng.normal(0, np.where(speed == 0.01, 0.3, 0.03)))
    folds = rng.integers(0, 5, n)
    return pd.DataFrame({"fold": folds, "speed_mps": speed, "gt_mass": truth, "pred_mass": pred})


def test_fold_intervals_by_group_cover_each_group_where_one_width_covers_only_all_together():
    frame = _heteroscedastic()
    names, truth, pred = ["mass"], frame[["gt_mass"]].to_numpy(), frame[["pred_mass"]].to_numpy()
    res, fold, speed = protocols.residuals(names, truth, pred), frame["fold"].to_numpy(), frame["speed_mps"]
    for groups, expected in ((None, {0.01: 0.80, 0.06: 1.0}), (speed.to_numpy(), {0.01: 0.9, 0.06: 0.9})):
        lo, hi = protocols.fold_intervals(names, pred, res, fold, 0.9, groups)
        covered = pd.Series(((lo <= truth) & (truth <= hi))[:, 0]).groupby(speed).mean()
        assert covered.mean() == pytest.approx(0.9, abs=0.015)
        assert covered.to_dict() == pytest.approx(expected, abs=0.03)
        # each fold's widths come from the other folds alone (of its own group, when grouped)
        k, slow = fold == 0, (speed == 0.01).to_numpy()
        mine = slow if groups is not None else np.ones(len(fold), bool)
        width = protocols.half_widths(res[~k & mine], 0.9)[0]
        np.testing.assert_allclose(np.log(hi[k & slow, 0] / pred[k & slow, 0]), width)


def test_the_interval_groups_bench_recomputes_the_runs_intervals_and_widths_per_speed(tmp_path):
    import subprocess
    import sys

    frame = _heteroscedastic(2000)
    res = protocols.residuals(["mass"], frame[["gt_mass"]].to_numpy(), frame[["pred_mass"]].to_numpy())
    # the run's groups: a measured speed a little below the commanded one
    measured = frame["speed_mps"] * np.random.default_rng(5).uniform(0.7, 1.0, len(frame))
    frame["interval_group"] = protocols.assign_groups(measured, protocols.group_edges(measured, 4))
    lo, hi = protocols.fold_intervals(
        ["mass"], frame[["pred_mass"]].to_numpy(), res, frame["fold"], 0.9, frame["interval_group"]
    )
    frame["lo_mass"], frame["hi_mass"] = lo[:, 0], hi[:, 0]
    path = tmp_path / "results" / "evaluations" / "sim" / "heldout_objects" / "best" / "noise0.05.csv"
    path.parent.mkdir(parents=True)
    frame.to_csv(path, index=False)
    bench = Path(__file__).resolve().parents[1] / "bench" / "interval_groups.py"
    out = tmp_path / "groups.csv"
    run = [sys.executable, str(bench), str(tmp_path / "results"), "--out", str(out)]
    assert subprocess.run(run, capture_output=True, text=True, check=True).stdout.count("| sim |") == 3
    table = pd.read_csv(out).set_index(["mode", "speed_mps"])["coverage_pct"]
    assert table[("pooled", "0.01")] < 85 < 95 < table[("pooled", "0.06")]
    for mode in ("run", "by_commanded"):
        assert table[(mode, "0.01")] == pytest.approx(90, abs=3) == table[(mode, "0.06")]
    frame.assign(lo_mass=frame["lo_mass"] * 0.9).to_csv(path, index=False)  # not this code's intervals
    failed = subprocess.run(run, capture_output=True, text=True)
    assert failed.returncode != 0 and "differ from the evaluation file's" in failed.stderr


def test_group_edges_fall_between_speed_clusters_and_keep_every_group_full():
    rng = np.random.default_rng(6)
    commanded = rng.choice([0.01, 0.02, 0.04, 0.06], 4000)
    measured = commanded * rng.uniform(0.7, 1.0, 4000)  # a push is measured a little slow
    edges = protocols.group_edges(measured, 4)
    assert len(edges) == 3
    groups = protocols.assign_groups(measured, edges)
    # every cluster of one commanded speed lies in one group: the edges sit in the gaps
    assert pd.Series(groups).groupby(commanded).nunique().eq(1).all()
    assert pd.Series(commanded).groupby(groups).nunique().eq(1).all()
    # fewer groups when a group would hold under min_pushes; one when too few for two
    assert len(protocols.group_edges(measured[:120], 4)) == 1
    assert len(protocols.group_edges(measured[:99], 4)) == 0
    assert protocols.assign_groups([0.0, edges[0], 1.0], edges).tolist() == [0, 1, 3]


def _speed_problem(n: int = 4000, seed: int = 7):
    """Features of n pushes whose mass reads 10 times worse at 0.01 than at 0.06 m/s, with
    folds: 5 cross-validation folds and a 20% test set."""
    rng = np.random.default_rng(seed)
    pushes = push_rows(range(n), masses=rng.uniform(0.5, 5.0, n))
    speed = rng.choice([0.01, 0.06], n)
    pushes["speed_mps"] = speed
    feats = pd.DataFrame(
        {
            "push_id": pushes["push_id"],
            "f_mass": pushes["mass_kg"] * np.exp(rng.normal(0, np.where(speed == 0.01, 0.3, 0.03))),
            "f_izz": pushes["izz_kgm2"],
            protocols.GROUP_FEATURE: speed * rng.uniform(0.7, 1.0, n),
        }
    )
    test = rng.random(n) < 0.2
    folds = pd.DataFrame(
        {
            "push_id": pushes["push_id"],
            "role": np.where(test, "test", "cv"),
            "fold": np.where(test, -1, rng.integers(0, 5, n)),
        }
    )
    return feats, pushes, folds


def test_a_bundle_sets_its_widths_per_speed_group_and_a_new_push_takes_its_groups():
    feats, pushes, folds = _speed_problem()
    variant = Variant("random_forest", {"n_estimators": 20}, friction_output=False)
    test = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
    speed = pushes.set_index("push_id").loc[test, "speed_mps"].to_numpy()
    covered = {}
    for groups in (1, 4):
        bundle, _ = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, None, None, groups)
        assert np.asarray(bundle.widths).shape == (len(bundle.edges) + 1, len(variant.parameters))
        preds = evaluation.predict_test(bundle, feats, pushes, test)
        hit = (preds["lo_mass"] <= preds["gt_mass"]) & (preds["gt_mass"] <= preds["hi_mass"])
        covered[groups] = hit.groupby(speed).mean()
        # each push's interval is its group's width around its prediction
        rows = evaluation.feature_rows(feats, test)
        np.testing.assert_array_equal(preds["interval_group"], bundle.groups(rows))
        width = np.atleast_2d(bundle.widths)[bundle.groups(rows), 0]
        np.testing.assert_allclose(np.log(preds["hi_mass"] / preds["pred_mass"]), width)
    assert len(bundle.edges) == 3
    assert covered[1][0.01] < 0.86 and covered[1][0.06] > 0.96  # one width: uneven
    assert covered[4].to_numpy() == pytest.approx([0.9, 0.9], abs=0.04)
    with pytest.raises(ValueError, match=protocols.GROUP_FEATURE):
        bundle.predict_interval(feats.drop(columns=[protocols.GROUP_FEATURE]))
    # a bundle of one width (saved before the groups) still predicts
    old = evaluation.Bundle(bundle.estimator, variant, bundle.columns, 0.9, np.asarray(bundle.widths)[0])
    assert np.isfinite(old.predict_interval(feats.drop(columns=[protocols.GROUP_FEATURE]))[1]).all()


def test_heldout_sets_each_folds_widths_per_speed_group():
    feats, pushes, folds = _speed_problem()
    variant = Variant("random_forest", {"n_estimators": 20}, friction_output=False)
    preds, _ = evaluation.heldout(feats, pushes, folds, variant, 1, 0, 0.9, None, 4)
    hit = (preds["lo_mass"] <= preds["gt_mass"]) & (preds["gt_mass"] <= preds["hi_mass"])
    by_speed = hit.groupby(preds["speed_mps"]).mean()
    assert by_speed.to_numpy() == pytest.approx([0.9, 0.9], abs=0.03)
    assert preds["interval_group"].nunique() == 4
    without = feats.drop(columns=[protocols.GROUP_FEATURE])
    with pytest.raises(
        ValueError, match=f"model.interval_groups 4 needs the feature {protocols.GROUP_FEATURE}"
    ):
        evaluation.heldout(without, pushes, folds, variant, 1, 0, 0.9, None, 4)


def test_a_small_calibration_runs_the_next_folds_until_it_holds_min_calibration_pushes():
    feats, pushes, folds = _speed_problem()
    variant = Variant("random_forest", {"n_estimators": 5}, friction_output=False)
    per_fold = folds.loc[folds["role"] == "cv"].groupby("fold").size()  # about 640 each
    for minimum, validated in (
        (0, 1),
        (per_fold.iloc[0], 1),
        (per_fold.iloc[0] + 1, 2),
        (1500, 3),
        (10**6, 5),
    ):
        bundle, cv = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, 1, None, 1, minimum)
        assert sorted(cv["fold"].unique()) == list(range(validated))
        assert bundle.n_calibration == per_fold.iloc[:validated].sum()
    # no calibration asked: none run, whatever the minimum
    bundle, cv = evaluation.train_bundle(feats, pushes, folds, variant, 1, 0, 0.9, 0, None, 1, 1500)
    assert not len(cv) and bundle.n_calibration == 0


def test_group_edges_of_one_repeated_speed_or_a_handful_make_one_group():
    assert len(protocols.group_edges(np.full(500, 0.02), 4)) == 0  # no gap to cut: one group
    assert len(protocols.group_edges([0.01, 0.02, 0.04], 4, min_pushes=1)) == 2
    assert len(protocols.group_edges([np.nan, 0.01, np.inf], 4, min_pushes=1)) == 0


@pytest.mark.parametrize("by", ["surface", "object"])
def test_calibration_folds_hold_out_whole_groups_and_keep_the_test_set(split, pushes, by):
    paper = _folds(split, pushes, "paper")
    folds = protocols.group_calibration_folds(paper, pushes, by, seed=1)
    assert (folds["role"] == paper["role"]).all()
    test = folds["role"] == "test"
    assert (folds.loc[test, "fold"] == paper.loc[test, "fold"]).all()
    cv = folds[~test].merge(pushes[["push_id", by]])
    assert cv.groupby(by)["fold"].nunique().max() == 1  # no group on both sides of a fold
    # as many folds as the paper's four (the groups outnumber them)
    assert cv["fold"].nunique() == paper.loc[~test, "fold"].nunique() == 4


def test_friction_calibration_folds_hold_out_contiguous_mu_ranges(split, pushes):
    paper = _folds(split, pushes, "paper")
    folds = protocols.group_calibration_folds(paper, pushes, "friction", seed=1)
    cv = folds[folds["role"] == "cv"].merge(pushes[["push_id", "friction"]])
    # three μ levels, fewer than the four folds: one level per fold, in the order of μ
    assert cv.groupby("fold")["friction"].unique().map(list).tolist() == [[0.2], [0.4], [0.6]]


def test_friction_bins_of_many_levels_are_contiguous_ranges():
    rows = push_rows(range(120))
    rows["friction"] = np.round(np.linspace(0.1, 0.7, 120), 4)  # every push its own μ
    folds = pd.DataFrame({"push_id": rows["push_id"], "role": "cv", "fold": np.arange(120) % 5})
    out = protocols.group_calibration_folds(folds, rows, "friction", seed=1).merge(
        rows[["push_id", "friction"]]
    )
    ranges = out.groupby("fold")["friction"].agg(["min", "max", "size"])
    assert (ranges["max"].to_numpy()[:-1] < ranges["min"].to_numpy()[1:]).all()
    assert (ranges["size"] == 24).all()


def test_calibration_folds_of_one_group_are_the_folds_as_given(split, pushes):
    paper = _folds(split, pushes, "paper")
    one = pushes.assign(surface="plywood")
    assert protocols.group_calibration_folds(paper, one, "surface", seed=1).equals(paper)
    with pytest.raises(ValueError, match="unknown calibration group 'shape'"):
        protocols.group_calibration_folds(paper, pushes, "shape", seed=1)


def _engine_surface_rows(n: int = 120) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(pushes, random folds): two engines × three surfaces, every combination 20 pushes."""
    rows = push_rows(range(n))
    rows["engine"] = np.array(["pybullet", "mujoco"])[np.arange(n) % 2]
    rows["surface"] = np.array(["abs", "delrin", "plywood"])[(np.arange(n) // 2) % 3]
    folds = pd.DataFrame({"push_id": rows["push_id"], "role": "cv", "fold": np.arange(n) % 5})
    return rows, folds


def test_engine_surface_calibration_folds_hold_out_one_combination_each_and_keep_both_apart():
    rows, folds = _engine_surface_rows()
    grouped = protocols.group_calibration_folds(folds, rows, "engine+surface", seed=1).merge(rows)
    per_fold = grouped.groupby("fold")[["engine", "surface"]].nunique()
    assert len(per_fold) == 6 and (per_fold == 1).all().all()  # six folds, one combination each
    apart = protocols.calibration_apart(folds, rows, "engine+surface")
    assert apart.shape == (120, 2)
    assert (apart[:, 0] == rows["engine"]).all() and (apart[:, 1] == rows["surface"]).all()


def test_a_joint_grouping_of_one_engine_is_the_grouping_by_surface():
    rows, folds = _engine_surface_rows()
    rows["engine"] = "pybullet"
    joint = protocols.group_calibration_folds(folds, rows, "engine+surface", seed=1)
    assert joint.equals(protocols.group_calibration_folds(folds, rows, "surface", seed=1))
    assert protocols.calibration_apart(folds, rows, "engine+surface") is None
    assert protocols.calibration_apart(folds, rows, "surface") is None  # whole surfaces suffice


def test_the_applied_grouping_names_what_the_folds_hold_out():
    rows, folds = _engine_surface_rows()
    assert protocols.applied_grouping(folds, rows, "engine+surface") == "engine+surface"
    assert protocols.applied_grouping(folds, rows, None) is None
    rows["engine"] = "pybullet"
    assert protocols.applied_grouping(folds, rows, "engine+surface") == "surface"
    assert protocols.applied_grouping(folds, rows, "engine") is None  # one engine: folds as given
