"""Fitting and scoring one estimator configuration under one protocol, with conformal intervals.

The same functions serve every learner, feature set, protocol and dataset: the paper's
cross-validation and final fit (train_bundle), and the held-out protocols (heldout).
"""

from __future__ import annotations

import logging
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from threadpoolctl import threadpool_limits

from . import card as cards
from . import feature_sets
from .domain import DomainScore, calibration_rows, fit_domain, fit_domain_split
from .metrics import PARAMETERS, summarize
from .model import Regressor, Variant
from .protocols import (
    GROUP_FEATURE,
    assign_groups,
    calibration_apart,
    fold_intervals,
    group_calibration_folds,
    group_edges,
    group_widths,
    intervals,
    residuals,
)

log = logging.getLogger(__name__)

#: push-table columns carried into every prediction frame (for grouping and figures)
META_COLUMNS = ("dataset", "object", "surface", "friction", "mass_kg", "speed_mps", "start_m")


@dataclass
class Bundle:
    """A fitted configuration: the estimator, the feature columns it reads, and its intervals.

    Shaped as a scikit-learn regressor with conformal intervals: `predict` and
    `predict_interval` on a feature frame; `train_bundle` fits one (cross-validation for the
    intervals' residuals, then the final fit).

    widths : (groups, parameters) conformal half-widths (log ratio for M, Izz, μ; m for the
        CoM), from the out-of-fold residuals of the cross-validation (the paper's folds, or
        folds holding out calibration groups: train_bundle), one row per group
        of the pusher's measured speed; NaN if not calibrated. A bundle saved before the
        groups holds one row's worth (parameters,).
    edges : the groups' edges on protocols.GROUP_FEATURE (empty: one group).
    domain : the out-of-domain score of the training features (domain.DomainScore); None in a
        bundle saved before it, whose domain_score is NaN and out_of_domain NA.
    """

    estimator: Regressor
    variant: Variant
    columns: list[str]
    coverage: float
    widths: np.ndarray
    n_calibration: int = 0
    fits: list[dict] = field(default_factory=list)
    edges: tuple[float, ...] = ()
    domain: DomainScore | None = None

    @property
    def parameters(self) -> list[str]:
        return self.variant.parameters

    def groups(self, features: pd.DataFrame) -> np.ndarray:
        """The interval group of each row of a feature frame."""
        if not self.edges:
            return np.zeros(len(features), dtype=int)
        if GROUP_FEATURE not in features:
            raise ValueError(f"features lack {GROUP_FEATURE}, which sets the intervals' group")
        return assign_groups(features[GROUP_FEATURE].to_numpy(dtype=float), self.edges)

    def _design(self, features: pd.DataFrame) -> np.ndarray:
        missing = [c for c in self.columns if c not in features]
        if missing:
            raise ValueError(f"features lack {len(missing)} column(s) the model needs: {missing[:5]}")
        return features[self.columns].to_numpy(dtype=float)

    def predict(self, features: pd.DataFrame) -> np.ndarray:
        """(n, parameters) estimates, in SI units, for each row of a feature frame holding
        this bundle's columns."""
        return self.estimator.predict(self._design(features))

    @property
    def has_domain(self) -> bool:
        """Whether the bundle holds an out-of-domain score (one saved before it does not)."""
        return getattr(self, "domain", None) is not None

    def domain_score(self, features: pd.DataFrame) -> np.ndarray:
        """(n,) how far each row's features lie from the training pushes' (domain.DomainScore:
        a Mahalanobis distance); NaN throughout for a bundle without the score."""
        X = self._design(features)
        return self.domain.score(X) if self.has_domain else np.full(len(X), np.nan)

    def out_of_domain(self, features: pd.DataFrame) -> pd.arrays.BooleanArray:
        """(n,) whether each row's domain score exceeds the threshold, which flags the share
        domain.share of pushes drawn as the training pushes were; NA throughout for a bundle
        without the score."""
        if not self.has_domain:
            return pd.array([pd.NA] * len(features), dtype="boolean")
        return pd.array(self.domain.flag(self._design(features)), dtype="boolean")

    def predict_interval(self, features: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi), each (n, parameters): the conformal interval of each row's estimate (NaN
        where not calibrated); the rows need the group feature for grouped intervals."""
        return self.predict_with_interval(features)[1:]

    def predict_with_interval(self, features: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(estimate, lo, hi) from one prediction: what predict and predict_interval give."""
        pred = self.predict(features)
        lo, hi = intervals(self.parameters, pred, np.atleast_2d(self.widths)[self.groups(features)])
        return pred, lo, hi


def targets(pushes: pd.DataFrame, ids, parameters: list[str]) -> np.ndarray:
    """Ground truth of `parameters` for the pushes `ids`, in SI units."""
    meta = pushes.set_index("push_id").loc[ids]
    return meta[[PARAMETERS[p][0] for p in parameters]].to_numpy(dtype=float)


def feature_rows(features: pd.DataFrame, ids) -> pd.DataFrame:
    """The feature rows of the pushes `ids`, in that order; ValueError naming any without."""
    feats = features.set_index("push_id")
    missing = pd.Index(ids).difference(feats.index)
    if len(missing):
        raise ValueError(f"no features for push ids {missing.tolist()[:20]}")
    return feats.loc[ids]


def design(features: pd.DataFrame, ids, columns: list[str]) -> np.ndarray:
    return feature_rows(features, ids)[columns].to_numpy(dtype=float)


def _speed_groups(features: pd.DataFrame, ids, n_groups: int) -> tuple[np.ndarray, np.ndarray]:
    """(edges, group of each push) of up to n_groups groups of the pushes `ids` by the group
    feature (protocols.group_edges); no edges and group 0 throughout for one group."""
    if n_groups <= 1:
        return np.zeros(0), np.zeros(len(ids), dtype=int)
    if GROUP_FEATURE not in features:
        raise ValueError(
            f"model.interval_groups {n_groups} needs the feature {GROUP_FEATURE}, which the features lack"
        )
    speeds = design(features, ids, [GROUP_FEATURE])[:, 0]
    edges = group_edges(speeds, n_groups)
    return edges, assign_groups(speeds, edges)


def prediction_frame(
    ids, parameters, truth, pred, lo, hi, pushes: pd.DataFrame, groups=None, domain=None
) -> pd.DataFrame:
    """One row per push: push id, grouping metadata, gt_/pred_/lo_/hi_<parameter> (SI units);
    without lo_/hi_ if lo is None; with the interval group of each push if groups is given, and
    its domain_score and out_of_domain flag if domain (score, flag) is."""
    meta = pushes.set_index("push_id").loc[ids]
    out = pd.DataFrame({"push_id": np.asarray(ids)})
    for column in META_COLUMNS:
        out[column] = meta[column].to_numpy()
    if groups is not None:
        out["interval_group"] = np.asarray(groups, dtype=int)
    if domain is not None:
        out["domain_score"], out["out_of_domain"] = np.asarray(domain[0], dtype=float), domain[1]
    for j, name in enumerate(parameters):
        out[f"gt_{name}"] = truth[:, j]
        out[f"pred_{name}"] = pred[:, j]
        if lo is not None:
            out[f"lo_{name}"] = lo[:, j]
            out[f"hi_{name}"] = hi[:, j]
    return out


def _copies(copies: pd.DataFrame | None, ids, columns: list[str]):
    """(design rows, row of each one's push in ids) of the extra noise draws, or None.

    Every push of ids needs its copies: a push without them would weigh less in the fit than
    its neighbours, silently.
    """
    if copies is None:
        return None
    lacking = pd.Index(ids).difference(pd.Index(copies["push_id"].unique()))
    if len(lacking):
        raise ValueError(f"no extra noise draws for push ids {lacking.tolist()[:20]}")
    copies = copies[copies["push_id"].isin(ids)]
    return copies[columns].to_numpy(dtype=float), pd.Index(ids).get_indexer(copies["push_id"])


def _training(X, Y, train: np.ndarray, copies):
    """The rows a fit on the pushes `train` learns from: theirs, then their extra noise draws
    (a held-out push's draws stay out with it)."""
    if copies is None:
        return X[train], Y[train]
    rows, of = copies
    keep = train[of]
    return np.vstack([X[train], rows[keep]]), np.vstack([Y[train], Y[of[keep]]])


def _fold_rows(role: np.ndarray, fold: np.ndarray, k, apart=None) -> tuple[np.ndarray, np.ndarray]:
    """(the pushes fold k's model trains on, the pushes it predicts), as bool masks; apart
    (rows, columns; protocols.calibration_apart) leaves out of the training every push that
    shares a column's value with a predicted push."""
    train, held = (role == "train") | ((role == "cv") & (fold != k)), (role == "cv") & (fold == k)
    for column in () if apart is None else apart.T:
        train &= ~np.isin(column, column[held])
    return train, held


def _cross_fit(X, Y, role, fold, variant, use_folds, n_jobs, seed, copies=None, label="fold", apart=None):
    """Out-of-fold predictions of the "cv" rows in `use_folds` (NaN elsewhere), and fit records;
    label names the folds in the log; apart as _fold_rows'.

    With n_jobs > 1 the folds fit side by side, n_jobs at a time on one thread each, rather than
    one after another on n_jobs threads: a forest's trees split unevenly over its threads and its
    predictions run on one, so a two-thread fit keeps both cores busy only part of the time. A
    fold's fit and predictions are the same to the last bit either way (a forest's trees draw
    their seeds before they are fitted; pushinertia.model fixes the predictions' thread), so only
    the recorded fit seconds differ.
    """
    side_by_side = n_jobs > 1 and len(use_folds) > 1
    threads = 1 if side_by_side else n_jobs

    def fit_fold(k):
        train, held = _fold_rows(role, fold, k, apart)
        if not train.any():
            raise ValueError(f"{label} {k}: no push to train on without those sharing its held-out groups")
        rows, targets = _training(X, Y, train, copies)
        est = Regressor(variant, threads, seed).fit(rows, targets)
        log.info(
            "%s %s: fitted on %d pushes (%d rows) in %.1f s",
            label,
            k,
            train.sum(),
            len(rows),
            est.fit_seconds_,
        )
        record = {
            "fold": int(k),
            "n_train": int(train.sum()),
            "n_predicted": int(held.sum()),
            "fit_s": est.fit_seconds_,
        }
        return held, est.predict(X[held]), record

    oof = np.full(Y.shape, np.nan)
    if side_by_side:
        # the OpenMP cap is process-wide: one for the whole pool, so no fold's exit lifts another's
        with threadpool_limits(1), ThreadPoolExecutor(n_jobs) as pool:
            done = list(pool.map(fit_fold, use_folds))
    else:
        done = [fit_fold(k) for k in use_folds]
    for held, predicted, _ in done:
        oof[held] = predicted
    return oof, [record for _, _, record in done]


def _validated_folds(role, fold, calibration_folds: int | None, min_calibration: int) -> np.ndarray:
    """The "cv" folds to cross-validate: the first calibration_folds (None: all, 0: none), and
    where those validate fewer than min_calibration pushes, the next ones too (up to all)."""
    cv_folds = np.unique(fold[role == "cv"])
    use = cv_folds if calibration_folds is None else cv_folds[: max(int(calibration_folds), 0)]
    if len(use):  # calibrated: enough residuals for a stable quantile per speed group
        validated = np.cumsum([((role == "cv") & (fold == k)).sum() for k in cv_folds])
        enough = int(np.searchsorted(validated, min_calibration)) + 1
        use = cv_folds[: max(len(use), min(enough, len(cv_folds)))]
    return use


def _fold_table(fits, ids, role, fold, Y, oof, parameters, pushes) -> pd.DataFrame:
    """metrics.summarize of each cross-validated fold's out-of-fold predictions, with the
    fold's fit seconds (empty if no fold was)."""
    rows = []
    for record in fits:
        held = (role == "cv") & (fold == record["fold"])
        preds = prediction_frame(ids[held], parameters, Y[held], oof[held], None, None, pushes)
        stats = summarize(preds, by=[]).rename(columns={"n_test": "n_validation"})
        stats = stats.drop(columns=["coverage_pct", "mean_width"])
        stats.insert(0, "fold", record["fold"])
        stats["fit_s"] = record["fit_s"]
        rows.append(stats)
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def _inputs(features, pushes, folds, variant):
    columns = feature_sets.select(list(features.columns), variant.feature_set)
    ids = folds["push_id"].to_numpy()
    X, Y = design(features, ids, columns), targets(pushes, ids, variant.parameters)
    return columns, ids, X, Y, folds["role"].to_numpy(), folds["fold"].to_numpy(dtype=int)


def train_bundle(
    features: pd.DataFrame,
    pushes: pd.DataFrame,
    folds: pd.DataFrame,
    variant: Variant,
    n_jobs: int,
    seed: int,
    coverage: float,
    calibration_folds: int | None = None,
    copies: pd.DataFrame | None = None,
    interval_groups: int = 1,
    min_calibration: int = 0,
    calibration_groups: str | None = None,
) -> tuple[Bundle, pd.DataFrame]:
    """Cross-validate on the paper protocol's "cv" pushes in its folds (and, for the intervals'
    residuals, in folds of whole calibration_groups), then fit on all but its test pushes.

    calibration_folds : how many of the folds to cross-validate (None: all, as the method;
        0: none, so no intervals). Their out-of-fold residuals set the intervals.
    interval_groups : how many groups of the pusher's measured speed the intervals' widths
        are set per (protocols.group_edges: fewer if the residuals are too few).
    min_calibration : the fewest residuals the intervals are set from: where the
        calibration_folds validate fewer pushes, the next folds are cross-validated too (up
        to all); 0 keeps calibration_folds as given.
    copies : extra noise draws of the pushes (store_features with draws other than 0, a
        `draw` column), added to every fit beside their push; pushes are validated and
        tested with their own draw only.
    calibration_groups : None (the folds as given: random under the paper protocol) or a
        grouping of protocols.CALIBRATION_GROUPS: the cross-validation's folds then hold out
        whole groups (protocols.group_calibration_folds; a joint one's fits also leave out the
        pushes that share a held-out value, protocols.calibration_apart), so the residuals that
        set the intervals are of pushes on a surface, μ, object or engine the fold's model
        never saw, as a user's are (and the domain score's threshold is set on their
        out-of-fold scores). That is a second cross-fit beside the folds as given, which keep
        the per-fold table the method's; the bundle's fits are those behind it (calibration
        folds, final fit). The final fit is the same either way.

    Returns the bundle and the per-fold table of the folds as given (metrics.summarize of each
    validated fold, with the fold's fit time); calibration_folds and min_calibration choose its
    folds as they choose the residuals'.
    """
    columns, ids, X, Y, role, fold = _inputs(features, pushes, folds, variant)
    extra = _copies(copies, ids, columns)
    # the method's folds (random under the paper protocol): the per-fold table, and without
    # calibration groups the residuals too
    use = _validated_folds(role, fold, calibration_folds, min_calibration)
    oof, fits = _cross_fit(X, Y, role, fold, variant, use, n_jobs, seed, extra)
    table = _fold_table(fits, ids, role, fold, Y, oof, variant.parameters, pushes)
    calibration, apart = fold, None
    if calibration_groups:
        grouped = group_calibration_folds(folds, pushes, calibration_groups, seed)
        calibration = grouped["fold"].to_numpy(dtype=int)
        apart = calibration_apart(folds, pushes, calibration_groups)
    if not np.array_equal(calibration, fold):  # a second cross-fit, on folds of whole groups
        use = _validated_folds(role, calibration, calibration_folds, min_calibration)
        log.info(
            "calibration groups %s: %d more fits, on folds that hold them out, for the residuals",
            calibration_groups,
            len(use),
        )
        label = f"{calibration_groups} calibration fold"
        oof, fits = _cross_fit(X, Y, role, calibration, variant, use, n_jobs, seed, extra, label, apart)
    done = ~np.isnan(oof).any(axis=1)
    res = residuals(variant.parameters, Y[done], oof[done])
    edges, groups = _speed_groups(features, ids[done], interval_groups)
    widths = group_widths(res, groups, len(edges) + 1, coverage)
    trainable = role != "test"
    fit_rows, fit_targets = _training(X, Y, trainable, extra)
    final = Regressor(variant, n_jobs, seed).fit(fit_rows, fit_targets)
    fits.append({"fold": -1, "n_train": int(trainable.sum()), "n_predicted": 0, "fit_s": final.fit_seconds_})
    log.info("final fit on %d pushes (%d rows) in %.1f s", trainable.sum(), len(fit_rows), final.fit_seconds_)
    # the pushes as they are, not their noise copies: the threshold counts pushes
    domain = fit_domain(X[trainable], np.where(role[trainable] == "cv", calibration[trainable], -1))
    log.info(
        "domain score: threshold %.3g (%s), in %.2f s", domain.threshold, domain.calibration, domain.fit_s
    )
    edges = tuple(map(float, edges))
    bundle = Bundle(final, variant, columns, coverage, widths, int(done.sum()), fits, edges, domain)
    return bundle, table


def predict_test(bundle: Bundle, features: pd.DataFrame, pushes: pd.DataFrame, ids) -> pd.DataFrame:
    """The bundle's predictions and intervals for the pushes `ids`, with their ground truth and
    each push's domain_score and out_of_domain flag (NaN / NA for a bundle without the score)."""
    rows = feature_rows(features, ids)
    pred, lo, hi = bundle.predict_with_interval(rows)
    truth = targets(pushes, ids, bundle.parameters)
    if not bundle.has_domain:
        log.warning("the model holds no out-of-domain score (saved before it): out_of_domain is empty")
    domain = bundle.domain_score(rows), bundle.out_of_domain(rows)
    return prediction_frame(ids, bundle.parameters, truth, pred, lo, hi, pushes, bundle.groups(rows), domain)


def heldout(
    features: pd.DataFrame,
    pushes: pd.DataFrame,
    folds: pd.DataFrame,
    variant: Variant,
    n_jobs: int,
    seed: int,
    coverage: float,
    copies: pd.DataFrame | None = None,
    interval_groups: int = 1,
) -> tuple[pd.DataFrame, list[dict]]:
    """Every "cv" push predicted by a model that did not see its fold; intervals from the other
    folds' residuals of the push's own speed group (the groups binned over all the predicted
    pushes). Returns the prediction frame (with a fold column) and the fit records.
    copies, interval_groups: as for train_bundle. Each push's domain_score and out_of_domain
    flag are its fold's (fold_domains)."""
    columns, ids, X, Y, role, fold = _inputs(features, pushes, folds, variant)
    cv_folds = np.unique(fold[role == "cv"])
    oof, fits = _cross_fit(X, Y, role, fold, variant, cv_folds, n_jobs, seed, _copies(copies, ids, columns))
    score, flag, seconds = fold_domains(X, role, fold, cv_folds, seed)
    for record in fits:
        record["domain_fit_s"] = seconds[record["fold"]]
    tested = role == "cv"
    res = residuals(variant.parameters, Y[tested], oof[tested])
    _, groups = _speed_groups(features, ids[tested], interval_groups)
    lo, hi = fold_intervals(variant.parameters, oof[tested], res, fold[tested], coverage, groups)
    domain = score[tested], pd.array(flag[tested], dtype="boolean")
    out = prediction_frame(
        ids[tested], variant.parameters, Y[tested], oof[tested], lo, hi, pushes, groups, domain
    )
    out.insert(1, "fold", fold[tested])
    return _fold_extrapolated(out, pushes, ids, role, fold, cv_folds, variant.parameters), fits


def _fold_extrapolated(out, pushes, ids, role, fold, cv_folds, parameters) -> pd.DataFrame:
    """The held-out predictions `out` with extrapolated_<parameter>: each estimate outside the
    true values its fold's model trained on (card.extrapolated), as `predict` would warn."""
    meta = pushes.set_index("push_id")
    marks = {}
    for k in cv_folds:
        train, _ = _fold_rows(role, fold, k)
        rows = (out["fold"] == k).to_numpy()
        targets = cards.training_targets(meta.loc[ids[train]], parameters)
        for name, beyond in cards.extrapolated(out[rows], targets).items():
            marks.setdefault(name, np.zeros(len(out), bool))[rows] = beyond
    return out.assign(**{f"extrapolated_{name}": m for name, m in marks.items()})


def fold_domains(X, role, fold, cv_folds, seed: int) -> tuple[np.ndarray, np.ndarray, dict]:
    """Each held-out push's domain score and out-of-domain flag by the score of its fold's
    training pushes (as they are, not their noise copies, as train_bundle's), NaN / False on
    the rows no fold predicts; and each fold's fit seconds.

    The threshold is split-conformal within the training pushes (domain.fit_domain_split, the
    calibration rows a seeded random draw of them): it flags the stated share of pushes drawn
    as the training pushes were, as the bundle's flag, at one fit per fold. Not train_bundle's
    out-of-fold rule over the training pushes' own folds: under a held-out protocol those are
    the other held-out levels, and a threshold set on scores of whole unseen levels would call
    level-to-level extrapolation in domain, the very thing the flag is to tell.
    """
    score, flag, seconds = np.full(len(X), np.nan), np.zeros(len(X), bool), {}
    for k in cv_folds:
        train, held = _fold_rows(role, fold, k)
        fitted = fit_domain_split(X[train], calibration_rows(int(train.sum()), [seed, int(k)]))
        score[held], flag[held] = fitted.score(X[held]), fitted.flag(X[held])
        seconds[int(k)] = fitted.fit_s
        log.info(
            "fold %s: domain threshold %.3g (%s), %d of %d held-out pushes flagged, in %.2f s",
            k,
            fitted.threshold,
            fitted.calibration,
            flag[held].sum(),
            held.sum(),
            fitted.fit_s,
        )
    return score, flag, seconds
