"""The paper's train/test split: a 10% test set that over-represents the extreme masses, and folds."""

from __future__ import annotations

import numpy as np
import pandas as pd


def split_pushes(
    pushes: pd.DataFrame,
    test_fraction: float = 0.10,
    extreme_levels: int = 3,
    extreme_fraction_per_level: float = 0.01,
    folds: int = 10,
    seed: int = 0,
) -> pd.DataFrame:
    """Assign every usable push to "train" (with a fold 0..folds-1) or "test" (fold -1).

    Sort by mass; take extreme_fraction_per_level of the dataset from each of the `extreme_levels`
    lightest and heaviest mass levels, and the rest of test_fraction evenly from the other levels.
    Only pushes with status "ok" are split; the split depends on metadata only, so a push has the
    same split at every noise level.

    Returns a frame: push_id, mass_kg, split, fold.
    """
    usable = pushes.loc[pushes["status"] == "ok", ["push_id", "mass_kg"]].sort_values("push_id")
    n = len(usable)
    levels = np.sort(usable["mass_kg"].unique())
    if len(levels) < 2 * extreme_levels + 1:
        raise ValueError(
            f"{len(levels)} mass levels cannot give {extreme_levels} lightest, {extreme_levels} "
            "heaviest and at least one middle level (split.extreme_levels)"
        )
    n_test = int(round(test_fraction * n))
    n_extreme = max(1, int(round(extreme_fraction_per_level * n)))
    extremes = np.concatenate([levels[:extreme_levels], levels[-extreme_levels:]])
    middle = levels[extreme_levels:-extreme_levels]
    n_middle = max(len(middle), n_test - n_extreme * len(extremes))
    per_middle = np.full(len(middle), n_middle // len(middle))
    per_middle[: n_middle % len(middle)] += 1  # the remainder goes to the lighter middle levels

    rng = np.random.default_rng(seed)
    quota = dict(zip(extremes, [n_extreme] * len(extremes), strict=True)) | dict(
        zip(middle, per_middle, strict=True)
    )
    test_ids = []
    for level in levels:
        ids = usable.loc[usable["mass_kg"] == level, "push_id"].to_numpy()
        take = min(int(quota[level]), len(ids) - 1)  # leave every level in training too
        test_ids.append(rng.choice(ids, size=max(take, 0), replace=False))
    test = np.isin(usable["push_id"].to_numpy(), np.concatenate(test_ids))

    out = usable.reset_index(drop=True).copy()
    out["split"] = np.where(test, "test", "train")
    out["fold"] = -1
    train = np.flatnonzero(~test)
    if len(train) < folds:
        raise ValueError(f"{len(train)} training pushes cannot fill {folds} folds (split.folds)")
    out.loc[train, "fold"] = rng.permutation(np.arange(len(train)) % folds)
    return out
