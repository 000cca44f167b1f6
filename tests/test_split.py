"""The paper's split: 10% test over-representing extreme masses, balanced folds, metadata only."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushinertia.split import split_pushes

MASSES = np.linspace(0.5, 5.0, 20)
N_OK = 36_000
N_BAD = 500


def metadata(seed: int = 0) -> pd.DataFrame:
    """36,000 ok pushes, 1800 per mass level, plus 500 failed pushes at random masses."""
    rng = np.random.default_rng(seed)
    ok = pd.DataFrame({"push_id": np.arange(N_OK), "mass_kg": np.repeat(MASSES, N_OK // 20), "status": "ok"})
    bad = pd.DataFrame(
        {
            "push_id": np.arange(N_OK, N_OK + N_BAD),
            "mass_kg": rng.choice(MASSES, N_BAD),
            "status": rng.choice(["tilted", "no_contact", "lost_contact", "left_table"], N_BAD),
        }
    )
    frame = pd.concat([ok, bad], ignore_index=True)
    frame["friction"] = 0.4  # extra columns are ignored
    return frame


@pytest.fixture(scope="module")
def pushes():
    return metadata()


@pytest.fixture(scope="module")
def split(pushes):
    return split_pushes(pushes, seed=7)


def test_output_has_one_row_per_ok_push_in_id_order(split):
    assert list(split.columns) == ["push_id", "mass_kg", "split", "fold"]
    assert split["push_id"].tolist() == list(range(N_OK))
    assert set(split["split"]) == {"train", "test"}


def test_failed_pushes_are_in_neither_set(split):
    assert not split["push_id"].isin(range(N_OK, N_OK + N_BAD)).any()


def test_test_set_is_ten_percent(split):
    n_test = int((split["split"] == "test").sum())
    assert abs(n_test - 0.10 * N_OK) <= 1


def test_extreme_levels_give_one_percent_each_and_middle_levels_share_the_rest(split):
    per_level = split[split["split"] == "test"].groupby("mass_kg").size().reindex(MASSES, fill_value=0)
    extremes = np.r_[per_level.to_numpy()[:3], per_level.to_numpy()[-3:]]
    middle = per_level.to_numpy()[3:-3]
    assert extremes.tolist() == [360] * 6  # 1% of 36,000 from each
    assert len(middle) == 14
    assert middle.sum() == 3600 - 6 * 360  # the other 4%
    assert middle.max() - middle.min() <= 1
    assert middle.min() >= 102


def test_folds_are_balanced_and_minus_one_exactly_for_test(split):
    test = split["split"] == "test"
    assert (split.loc[test, "fold"] == -1).all()
    train_folds = split.loc[~test, "fold"]
    assert set(train_folds) == set(range(10))
    sizes = train_folds.value_counts()
    assert sizes.max() - sizes.min() <= 1
    assert sizes.sum() == (~test).sum()


def test_every_mass_level_stays_in_training(split):
    train = split[split["split"] == "train"]
    assert sorted(train["mass_kg"].unique()) == sorted(MASSES)


def test_split_is_deterministic_for_a_seed(pushes, split):
    pd.testing.assert_frame_equal(split_pushes(pushes, seed=7), split)
    other = split_pushes(pushes, seed=8)
    assert not other["split"].equals(split["split"])
    assert not other["fold"].equals(split["fold"])


def test_split_does_not_depend_on_row_order(pushes, split):
    shuffled = pushes.sample(frac=1.0, random_state=3).reset_index(drop=True)
    assert not shuffled["push_id"].equals(pushes["push_id"])
    pd.testing.assert_frame_equal(split_pushes(shuffled, seed=7), split)


def test_split_respects_folds_argument(pushes):
    table = split_pushes(pushes, folds=3, seed=1)
    sizes = table.loc[table["split"] == "train", "fold"].value_counts()
    assert sorted(sizes.index) == [0, 1, 2]
    assert sizes.max() - sizes.min() <= 1


def test_too_few_mass_levels_raise_naming_extreme_levels():
    few = pd.DataFrame(
        {"push_id": np.arange(60), "mass_kg": np.repeat(np.arange(6.0) + 1, 10), "status": "ok"}
    )
    with pytest.raises(ValueError, match="extreme_levels"):
        split_pushes(few, extreme_levels=3)
    # Seven levels are enough: one middle level.
    seven = pd.DataFrame(
        {"push_id": np.arange(70), "mass_kg": np.repeat(np.arange(7.0) + 1, 10), "status": "ok"}
    )
    assert (split_pushes(seven, extreme_levels=3, folds=3)["split"] == "test").sum() >= 7
