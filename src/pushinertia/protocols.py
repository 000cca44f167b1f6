"""Evaluation protocols and split-conformal intervals.

A protocol says which pushes a model may train on when it predicts a push:

    paper             the method's split: 10% test set (extreme masses over-represented), the
                      rest in k folds for cross-validation.
    heldout_objects   grouped folds by object (a cube of the grid, an M-Cube object): every push
                      of an object is predicted by a model that never saw that object.
    heldout_friction  leave one friction level out (sim: one μ; M-Cube: one surface).
    heldout_mass      whole mass levels held out, interior levels only (interpolation): the
                      lightest and heaviest level always train.
    heldout_engine    leave one physics engine's pushes out (store column engine): the pushes
                      of one engine are predicted by a model trained on the others' only. For
                      a domain-randomised set (mcube.standin.SynthParams.randomise); a dataset
                      of one engine (or real pushes, engine "") has nothing to hold out and
                      raises ProtocolNotApplicable.

Each push gets a role: "cv" (predicted out of fold, in fold `fold`), "test" (the paper's test
set, predicted by the model fitted on every other push) or "train" (trains, never predicted).

Intervals are split-conformal on out-of-fold residuals: the half-width is the ⌈(n+1)(1−α)⌉-th
smallest |residual| of n pushes the model did not train on, which covers a new exchangeable
push with probability ≥ 1 − α for any learner (quantile forests would tie the intervals to one
learner). Residuals are log(truth/prediction) for the positive parameters (M, Izz, μ), so
their intervals are relative, like APD; and truth − prediction (m) for the CoM. Under a
held-out protocol a fold's interval comes from the other folds' residuals only.

One width per output covers all pushes together at the nominal level, but a slow push (a
small start impulse against the same sensor noise) is read worse than a fast one: with one
width the sim's 0.01 m/s pushes were covered 71–84 % and its 0.04–0.06 m/s pushes 93–99 %.
So the widths are per group of the pusher's measured speed (Mondrian split-conformal: each
push's width from the residuals of its own group only), the groups equal-count bins of the
speed over the pushes that set the widths. The speed is measured from the pusher's motion,
which a robot has for every push, new ones too: no ground truth enters.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .metrics import LOG_SCALE

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Protocol:
    """A registered protocol (its folds: protocol_folds).

    held_out : the prediction column whose value each fold holds out, where the folds hold out
        one level each (a μ level or an M-Cube surface's μ, a mass level), so coverage can be
        tabled per held-out level (stages.results.coverage_by); None where they do not (the
        paper's random folds; cubes held out, too many to show one by one)
    level_name, level_unit : what the report calls that level, and its unit's suffix
    by_default : in compare.protocols' default: every dataset can be split by it (not
        heldout_engine, which only a domain-randomised set can)
    """

    held_out: str | None = None
    level_name: str = "level"
    level_unit: str = ""
    by_default: bool = True


#: protocol name -> Protocol, in the order the tables show them. The config schema's
#: $defs/protocol is written from it (python -m pushinertia.registry).
PROTOCOLS: dict[str, Protocol] = {
    "paper": Protocol(),
    "heldout_objects": Protocol(),
    "heldout_friction": Protocol(held_out="friction", level_name="μ"),
    "heldout_mass": Protocol(held_out="mass_kg", level_name="mass", level_unit=" kg"),
    "heldout_engine": Protocol(by_default=False),
}


class ProtocolNotApplicable(ValueError):
    """A protocol that the dataset cannot be split by (heldout_engine on pushes of one engine)."""


#: the feature the interval groups bin: the pusher's measured speed (feature_sets)
GROUP_FEATURE = "phys_speed_mps"
#: fewest pushes a group's widths may come from; fewer make fewer groups (50 pushes: the 90%
#: width is their 46th smallest residual, itself within about ±4 points of coverage)
MIN_GROUP_PUSHES = 50


def _group_folds(groups: pd.Series, n_folds: int, seed: int) -> np.ndarray:
    """Fold of each row: its group's rank in a seeded shuffle of the groups, modulo n_folds."""
    names = np.array(sorted(groups.unique(), key=str), dtype=object)
    order = np.random.default_rng(seed).permutation(len(names))
    fold_of = {names[i]: rank % n_folds for rank, i in enumerate(order)}
    return groups.map(fold_of).to_numpy(dtype=int)


def protocol_folds(
    split: pd.DataFrame,
    pushes: pd.DataFrame,
    protocol: str,
    heldout_folds: int,
    seed: int,
    friction_group: str = "friction",
    object_group: str = "object",
) -> pd.DataFrame:
    """push_id, role and fold of every push in the split (the usable pushes) under `protocol`.

    heldout_folds : folds of heldout_objects and heldout_mass (fewer if there are fewer groups;
        config compare.heldout_folds).
    friction_group : the column whose values heldout_friction leaves out one at a time.
    """
    meta = pushes.set_index("push_id").loc[split["push_id"]]
    out = pd.DataFrame({"push_id": split["push_id"].to_numpy()})
    if protocol == "paper":
        out["role"] = np.where(split["split"].to_numpy() == "test", "test", "cv")
        out["fold"] = split["fold"].to_numpy(dtype=int)
        return out
    if protocol == "heldout_objects":
        groups = meta[object_group].reset_index(drop=True)
        out["role"] = "cv"
        out["fold"] = _group_folds(groups, min(heldout_folds, groups.nunique()), seed)
    elif protocol == "heldout_friction":
        groups = meta[friction_group].reset_index(drop=True)
        levels = sorted(groups.unique(), key=lambda v: (str(type(v)), v))
        out["role"] = "cv"
        out["fold"] = groups.map({v: i for i, v in enumerate(levels)}).to_numpy(dtype=int)
    elif protocol == "heldout_engine":
        engines = meta["engine"].reset_index(drop=True)
        names = sorted(set(engines) - {""})
        if len(names) < 2 or (engines == "").any():
            raise ProtocolNotApplicable(
                f"heldout_engine needs pushes simulated in two or more engines (store column "
                f"engine), found {sorted(set(engines))}: train it on a domain-randomised set"
            )
        out["role"] = "cv"
        out["fold"] = engines.map({name: i for i, name in enumerate(names)}).to_numpy(dtype=int)
    elif protocol == "heldout_mass":
        mass = meta["mass_kg"].to_numpy()
        levels = np.unique(mass)
        if len(levels) < 3:
            raise ValueError(f"heldout_mass needs 3 or more mass levels, found {len(levels)}")
        interior = levels[1:-1]
        # round-robin over the sorted interior levels: each fold spans the whole mass range
        fold_of = {level: i % min(heldout_folds, len(interior)) for i, level in enumerate(interior)}
        inside = np.isin(mass, interior)
        out["role"] = np.where(inside, "cv", "train")
        out["fold"] = [fold_of.get(m, -1) for m in mass]
    else:
        raise ValueError(f"unknown protocol {protocol!r}; known: {list(PROTOCOLS)}")
    if out.loc[out["role"] == "cv", "fold"].nunique() < 2:
        raise ValueError(f"protocol {protocol}: fewer than two groups to hold out")
    return out


#: what group_calibration_folds can group the cross-validated pushes by (config
#: model.calibration_groups): the push-table column each reads (friction in contiguous bins of
#: its levels); "a+b" holds out one combination of a's and b's values a fold, and that fold's
#: fit leaves out every push that shares either (calibration_apart). engine+surface: a real rig
#: is a contact model and a surface the simulation never saw, both at once
CALIBRATION_GROUPS = ("surface", "friction", "object", "engine", "engine+surface")


def _grouping_values(
    folds: pd.DataFrame, pushes: pd.DataFrame, by: str
) -> tuple[np.ndarray, pd.DataFrame | None]:
    """(mask of the "cv" rows, their values of the columns of `by` that take two or more; None
    where no grouping applies: no such column, or one whose groups make fewer than two folds)."""
    if by not in CALIBRATION_GROUPS:
        raise ValueError(f"unknown calibration group {by!r}; known: {list(CALIBRATION_GROUPS)}")
    cv = (folds["role"] == "cv").to_numpy()
    values = pushes.set_index("push_id").loc[folds.loc[cv, "push_id"], by.split("+")].reset_index(drop=True)
    values = values[[c for c in values if values[c].nunique() > 1]]
    n_folds = folds.loc[cv, "fold"].nunique()
    if values.shape[1] == 0 or (values.shape[1] == 1 and min(n_folds, values.iloc[:, 0].nunique()) < 2):
        return cv, None
    return cv, values


def group_calibration_folds(folds: pd.DataFrame, pushes: pd.DataFrame, by: str, seed: int) -> pd.DataFrame:
    """The folds with their "cv" pushes re-folded so that each fold holds out whole groups of
    `by` (CALIBRATION_GROUPS); "test" and "train" rows as they were.

    As many folds as before (fewer if there are fewer groups): surfaces, objects and engines
    assigned to folds as heldout_objects assigns objects, μ in contiguous bins of its sorted
    levels (each fold holds out a range of μ, so its model extrapolates or interpolates in μ).
    A joint grouping ("engine+surface") makes one fold of each combination its pushes show.
    The out-of-fold residuals are then those of pushes whose surface, μ, object or engine the
    fold's model never saw, as a user's push on a surface of its own is: shift-aware
    split-conformal. A column of one value drops out of a joint grouping (a one-engine set is
    grouped by surface, applied_grouping); with no column left there is no shift to measure:
    the folds are returned as they were. Either is logged.
    """
    cv, values = _grouping_values(folds, pushes, by)
    if values is None:
        log.warning("calibration groups %r: one value among the cross-validated pushes, folds kept", by)
        return folds
    if list(values) != by.split("+"):
        log.warning("calibration groups %r: grouped by %s, the others take one value", by, list(values))
    n_folds = folds.loc[cv, "fold"].nunique()
    column = values.iloc[:, 0]
    if values.shape[1] > 1:
        fold = values.groupby(list(values), sort=True).ngroup().to_numpy(dtype=int)
    elif column.name == "friction":
        levels = np.unique(column.to_numpy(dtype=float))
        n = min(n_folds, len(levels))
        bin_of = dict(zip(levels, np.arange(len(levels)) * n // len(levels), strict=True))
        fold = column.astype(float).map(bin_of).to_numpy(dtype=int)
    else:
        fold = _group_folds(column.astype(str), min(n_folds, column.nunique()), seed)
    out = folds.copy()
    out.loc[cv, "fold"] = fold
    return out


def applied_grouping(folds: pd.DataFrame, pushes: pd.DataFrame, by: str | None) -> str | None:
    """The grouping group_calibration_folds applies to these folds: the columns of `by` that
    take two or more values ("engine+surface" on a one-engine set is "surface"), None where
    it keeps the folds as given."""
    values = _grouping_values(folds, pushes, by)[1] if by else None
    return None if values is None else "+".join(values)


def calibration_apart(folds: pd.DataFrame, pushes: pd.DataFrame, by: str) -> np.ndarray | None:
    """(rows of folds, columns) the values a joint grouping's fits keep apart: a fold's fit
    leaves out every push that shares any of them with the fold's held-out pushes (a push of
    the held-out engine on another surface has seen that engine). None where the folds alone
    keep them apart (a grouping of one column, or none)."""
    values = _grouping_values(folds, pushes, by)[1]
    if values is None or values.shape[1] < 2:
        return None
    return pushes.set_index("push_id").loc[folds["push_id"], list(values)].astype(str).to_numpy()


def residuals(parameters: list[str], truth: np.ndarray, pred: np.ndarray) -> np.ndarray:
    """Conformity residuals per column: log ratio for the positive parameters, else difference."""
    out = np.empty_like(np.asarray(truth, dtype=float))
    for j, name in enumerate(parameters):
        if name in LOG_SCALE:
            out[:, j] = np.log(truth[:, j]) - np.log(np.maximum(pred[:, j], 1e-12))
        else:
            out[:, j] = truth[:, j] - pred[:, j]
    return out


def half_widths(res: np.ndarray, coverage: float) -> np.ndarray:
    """Split-conformal half-width per column from out-of-fold residuals; inf if too few."""
    res = np.abs(np.asarray(res, dtype=float))
    n = len(res)
    if n == 0:
        return np.full(res.shape[1], np.nan)
    k = int(np.ceil((n + 1) * coverage))
    if k > n:
        return np.full(res.shape[1], np.inf)
    return np.sort(res, axis=0)[k - 1]


def group_edges(values, n_groups: int, min_pushes: int = MIN_GROUP_PUSHES) -> np.ndarray:
    """Edges (ascending; empty: one group) of up to `n_groups` near-equal-count groups of
    `values`, as many as leave every group at least `min_pushes` values.

    Each edge sits in the widest gap of log(value) within a quarter of a group's count of its
    equal-count quantile: commanded speeds make clusters of measured speed, and a plain
    quantile would cut through one (a 0.04 m/s push measured at 0.0401 in the next group).
    """
    values = np.sort(np.asarray(values, dtype=float)[np.isfinite(values)])
    logs = np.log(np.maximum(values, 1e-9))
    for n in range(min(int(n_groups), len(values) // max(int(min_pushes), 1)), 1, -1):
        edges = []
        for i in range(1, n):
            lo = int(len(values) * (i - 0.25) / n)
            hi = max(int(len(values) * (i + 0.25) / n), lo + 1)
            j = lo + int(np.argmax(np.diff(logs[lo : hi + 1])))
            edges.append(float(np.exp((logs[j] + logs[j + 1]) / 2)))
        edges = np.unique(edges)
        if np.bincount(assign_groups(values, edges), minlength=len(edges) + 1).min() >= min_pushes:
            return edges
    return np.zeros(0)


def assign_groups(values, edges) -> np.ndarray:
    """Group of each value: how many edges lie at or below it (0 .. len(edges))."""
    return np.searchsorted(np.asarray(edges, dtype=float), np.asarray(values, dtype=float), side="right")


def group_widths(res: np.ndarray, groups: np.ndarray, n_groups: int, coverage: float) -> np.ndarray:
    """(n_groups, parameters) split-conformal half-widths, each from its group's residuals."""
    res, groups = np.asarray(res, dtype=float), np.asarray(groups)
    return np.stack([half_widths(res[groups == g], coverage) for g in range(n_groups)])


def fold_intervals(
    parameters: list[str],
    pred: np.ndarray,
    res: np.ndarray,
    fold: np.ndarray,
    coverage: float,
    groups: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) of every push predicted out of fold: each fold's widths from the other folds'
    residuals (held-out protocols).

    groups : optional label per push (e.g. the pusher's speed level, which a robot knows);
        then each push's widths come from the other folds' pushes of its own group only
        (Mondrian split-conformal), which covers each group at the nominal level, not only all
        pushes together.
    """
    pred, res, fold = np.asarray(pred, dtype=float), np.asarray(res, dtype=float), np.asarray(fold)
    groups = np.zeros(len(fold)) if groups is None else np.asarray(groups)
    lo, hi = np.full(pred.shape, np.nan), np.full(pred.shape, np.nan)
    for k in np.unique(fold):
        for g in np.unique(groups):
            mine = groups == g
            held = (fold == k) & mine
            lo[held], hi[held] = intervals(
                parameters, pred[held], half_widths(res[(fold != k) & mine], coverage)
            )
    return lo, hi


def intervals(parameters: list[str], pred: np.ndarray, widths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) of each prediction: relative for the positive parameters, absolute otherwise."""
    pred = np.asarray(pred, dtype=float)
    lo, hi = np.empty_like(pred), np.empty_like(pred)
    for j, name in enumerate(parameters):
        if name in LOG_SCALE:
            base = np.maximum(pred[:, j], 1e-12)
            lo[:, j], hi[:, j] = base * np.exp(-widths[..., j]), base * np.exp(widths[..., j])
        else:
            lo[:, j], hi[:, j] = pred[:, j] - widths[..., j], pred[:, j] + widths[..., j]
    return lo, hi
