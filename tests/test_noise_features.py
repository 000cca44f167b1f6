"""Multiplicative sensor noise and the window-statistic features of a push store."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from _factories import make_store

from pushinertia import features, noise
from pushinertia.feature_sets import CENTRE_NAMES, physics_names
from pushinertia.signals import SIGNALS

# ---------------------------------------------------------------------------------------------
# noise


def test_noise_is_zero_mean_with_sigma_level_over_three_times_abs_sample():
    n = 200_000
    level = 0.12
    rng = np.random.default_rng(3)
    x = rng.uniform(0.5, 4.0, n) * rng.choice([-1.0, 1.0], n)  # signs and magnitudes mixed
    signals = {"a": x, "small": np.full(n, 1.0), "large": np.full(n, -3.0)}
    out = noise.add_noise(signals, level, noise.noise_rng(99, level))
    sigma = level / 3.0

    # Standardised noise is N(0, 1): mean within 5 standard errors, std within 5 of its own.
    z = (out["a"] - x) / (sigma * np.abs(x))
    assert abs(z.mean()) < 5 / math.sqrt(n)
    assert abs(z.std() - 1.0) < 5 / math.sqrt(2 * n)

    # The spread scales with |sample| (sign does not matter): σ = 0.04 at 1 and 0.12 at -3.
    for name, magnitude in [("small", 1.0), ("large", 3.0)]:
        e = out[name] - signals[name]
        expected = sigma * magnitude
        assert abs(e.mean()) < 5 * expected / math.sqrt(n), name
        assert abs(e.std() / expected - 1.0) < 5 / math.sqrt(2 * n), name


def test_noise_leaves_zero_samples_at_zero():
    out = noise.add_noise({"a": np.zeros(1000)}, 0.1, noise.noise_rng(1, 0.1))
    np.testing.assert_array_equal(out["a"], 0.0)


def test_noise_is_fixed_by_push_seed_and_level():
    signals = {"a": np.linspace(1, 2, 500), "b": np.linspace(-3, 1, 500)}
    first = noise.add_noise(signals, 0.08, noise.noise_rng(1234, 0.08))
    again = noise.add_noise(signals, 0.08, noise.noise_rng(1234, 0.08))
    other_push = noise.add_noise(signals, 0.08, noise.noise_rng(1235, 0.08))
    other_level = noise.add_noise(signals, 0.05, noise.noise_rng(1234, 0.05))
    for name in signals:
        np.testing.assert_array_equal(first[name], again[name])
        assert not np.allclose(first[name], other_push[name]), name
        # Not merely a rescaled copy of the same draw: the level enters the seed.
        z_first = (first[name] - signals[name]) / 0.08
        z_other = (other_level[name] - signals[name]) / 0.05
        assert not np.allclose(z_first, z_other), name


def test_zero_level_returns_signals_unchanged():
    signals = {"a": np.array([1.0, -2.0, 3.5]), "b": np.array([0.0, 7.0, -1e-3])}
    out = noise.add_noise(signals, 0.0, noise.noise_rng(5, 0.0))
    assert list(out) == list(signals)
    for name in signals:
        np.testing.assert_array_equal(out[name], signals[name])


@pytest.mark.parametrize("level", [1.0, 1.5, -0.01])
def test_level_outside_zero_to_one_raises(level):
    with pytest.raises(ValueError, match="must lie in"):
        noise.add_noise({"a": np.ones(3)}, level, noise.noise_rng(1, 0.5))


def test_per_sample_levels_scale_the_draws_of_the_base_level_sample_by_sample():
    # bench/noise_transient.py: the push at 0.12, its first two samples of row 0 at 0.05 and
    # of row 1 noise-free, with the random numbers of the push at 0.12
    rng = np.random.default_rng(4)
    stacked = rng.uniform(0.5, 3.0, (3, 50))
    levels = np.full(stacked.shape, 0.12)
    levels[0, :2], levels[1, :2] = 0.05, 0.0
    mixed = noise.add_noise_rows(stacked, levels, noise.noise_rng(8, 0.12))
    whole = noise.add_noise_rows(stacked, 0.12, noise.noise_rng(8, 0.12))
    np.testing.assert_array_equal(mixed[:, 2:], whole[:, 2:])
    np.testing.assert_array_equal(mixed[2], whole[2])
    np.testing.assert_array_equal(mixed[1, :2], stacked[1, :2])
    np.testing.assert_allclose(mixed[0, :2] - stacked[0, :2], (whole[0, :2] - stacked[0, :2]) * 0.05 / 0.12)
    with pytest.raises(ValueError, match="must lie in"):
        noise.add_noise_rows(stacked, np.where(levels == 0.0, 1.0, levels), noise.noise_rng(8, 0.12))
    np.testing.assert_array_equal(noise.add_noise_rows(stacked, np.zeros(3)[:, None], rng), stacked)


# ---------------------------------------------------------------------------------------------
# feature names and window statistics


def test_default_feature_names_are_72_unique_in_signal_window_statistic_order():
    names = features.feature_names(3, ["mean", "std", "rms"])
    assert len(names) == 72
    assert len(set(names)) == 72
    assert names[:4] == ["fx_w1_mean", "fx_w1_std", "fx_w1_rms", "fx_w2_mean"]
    assert names[-1] == "upy_w3_rms"
    assert [n.split("_w")[0] for n in names[::9]] == list(SIGNALS)


@pytest.mark.parametrize(
    "windows, stats", [(1, ["mean"]), (2, ["mean", "max"]), (5, ["std", "rms", "min", "max"])]
)
def test_feature_count_is_8_times_windows_times_statistics(windows, stats):
    names = features.feature_names(windows, stats)
    assert len(names) == len(set(names)) == 8 * windows * len(stats)


def _ramps(n: int = 10) -> dict[str, np.ndarray]:
    # Signal k is the ramp 0..n-1 shifted by 10 k.
    return {name: np.arange(n, dtype=float) + 10.0 * k for k, name in enumerate(SIGNALS)}


def test_window_features_of_a_ramp_are_exact():
    # 10 samples in 3 windows: bounds round(0, 3.33, 6.67, 10) = 0, 3, 7, 10.
    stats = ["mean", "std", "rms", "min", "max"]
    got = features.window_features(_ramps(), 3, stats).reshape(8, 3, len(stats))
    windows = [np.array([0.0, 1, 2]), np.array([3.0, 4, 5, 6]), np.array([7.0, 8, 9])]
    base_std = [math.sqrt(2 / 3), math.sqrt(1.25), math.sqrt(2 / 3)]
    for k in range(8):
        for w, part in enumerate(windows):
            part = part + 10.0 * k
            mean, std, rms, lo, hi = got[k, w]
            assert mean == pytest.approx(part.mean(), rel=1e-12)
            assert std == pytest.approx(base_std[w], rel=1e-12)
            assert rms == pytest.approx(math.sqrt(np.mean(part**2)), rel=1e-12)
            assert (lo, hi) == (part[0], part[-1])
    # Hand values for the unshifted ramp.
    assert got[0, :, 0].tolist() == [1.0, 4.5, 8.0]
    assert got[0, 1, 2] == pytest.approx(math.sqrt(21.5), rel=1e-12)


def test_window_features_order_matches_feature_names():
    stats = ["mean", "rms"]
    values = features.window_features(_ramps(12), 2, stats)
    named = dict(zip(features.feature_names(2, stats), values, strict=True))
    assert named["fx_w1_mean"] == pytest.approx(2.5)  # 0..5
    assert named["fy_w2_mean"] == pytest.approx(18.5)  # 16..21
    assert named["upy_w1_mean"] == pytest.approx(72.5)  # 70..75


def test_window_features_reject_unknown_statistic_and_too_few_samples():
    with pytest.raises(ValueError, match="unknown feature statistic.*median"):
        features.window_features(_ramps(), 3, ["mean", "median"])
    with pytest.raises(ValueError, match="2 samples cannot fill 3 windows"):
        features.window_features(_ramps(2), 3, ["mean"])


# ---------------------------------------------------------------------------------------------
# store features


@pytest.fixture(scope="module")
def mixed_store():
    ids = [0, 1, 2, 3, 4, 5, 6]
    statuses = ["ok", "tilted", "ok", "ok", "no_contact", "lost_contact", "ok"]
    lengths = [40, 30, 45, 50, 0, 35, 60]
    return make_store(ids, statuses=statuses, lengths=lengths)


def test_store_features_have_one_row_per_ok_push(mixed_store):
    frame = features.store_features(mixed_store, 0.05)
    assert frame["push_id"].tolist() == [0, 2, 3, 6]
    assert frame["push_id"].dtype == np.int64
    window_names = features.feature_names(3, ["mean", "std", "rms"])
    assert list(frame.columns) == ["push_id", *window_names, *physics_names(4), *CENTRE_NAMES]
    assert np.isfinite(frame.drop(columns="push_id").to_numpy()).all()
    # without physics (start_windows None) exactly the method's 72
    plain = features.store_features(mixed_store, 0.05, features.FeatureSettings(start_windows=None))
    assert list(plain.columns) == ["push_id", *window_names]


def test_store_features_of_a_store_without_ok_pushes_are_empty():
    only_bad = make_store([0, 1], statuses=["tilted", "no_contact"], lengths=[30, 0])
    frame = features.store_features(only_bad, 0.05)
    assert len(frame) == 0
    assert frame.shape[1] == 73 + len(physics_names(4)) + len(CENTRE_NAMES)


def test_noiseless_features_of_a_constant_velocity_push(mixed_store):
    frame = features.store_features(mixed_store, 0.0).set_index("push_id")
    for push_id in frame.index:
        row = mixed_store.pushes.index[mixed_store.pushes["push_id"] == push_id][0]
        speed = float(mixed_store.pushes["speed_mps"].iat[row])
        for w in (1, 2, 3):
            # Tip and object move at the push speed along the face normal (small yaw only).
            assert frame.at[push_id, f"upx_w{w}_mean"] == pytest.approx(speed, rel=1e-3)
            assert frame.at[push_id, f"ux_w{w}_mean"] == pytest.approx(speed, rel=1e-3)
        # The moment is not rotated: window 1 mean is the raw mean over the first third.
        mz = mixed_store.recording(row)["mz_nm"].astype(float)
        lo, hi = np.linspace(0, len(mz), 4).round().astype(int)[:2]
        assert frame.at[push_id, "m_w1_mean"] == pytest.approx(mz[lo:hi].mean(), rel=1e-12)


def test_noise_changes_the_features(mixed_store):
    clean = features.store_features(mixed_store, 0.0).drop(columns="push_id").to_numpy()
    noisy = features.store_features(mixed_store, 0.12).drop(columns="push_id").to_numpy()
    assert not np.allclose(clean, noisy)
    # Noise is zero mean: window means move by a few percent at most.
    names = features.feature_names(3, ["mean", "std", "rms"])
    means = [i for i, n in enumerate(names) if n.startswith("fx_") and n.endswith("_mean")]
    assert len(means) == 3
    np.testing.assert_allclose(noisy[:, means], clean[:, means], rtol=0.05)
    # ... while the within-window spread grows.
    stds = [i for i, n in enumerate(names) if n.startswith("fx_") and n.endswith("_std")]
    assert (noisy[:, stds] > clean[:, stds]).all()


def test_a_pushs_features_do_not_depend_on_the_other_pushes(mixed_store):
    together = features.store_features(mixed_store, 0.08).set_index("push_id")
    for push_id, length in [(3, 50), (6, 60)]:
        alone = features.store_features(make_store([push_id], lengths=[length]), 0.08)
        assert alone["push_id"].tolist() == [push_id]
        np.testing.assert_array_equal(
            alone.set_index("push_id").loc[push_id].to_numpy(), together.loc[push_id].to_numpy()
        )
    # ... but they do depend on the push: two pushes never share noise draws.
    assert not np.allclose(together.loc[3].to_numpy(), together.loc[2].to_numpy())


def test_check_finite_names_the_offending_push_ids():
    frame = pd.DataFrame(
        {"push_id": [11, 17, 23, 42], "a": [1.0, np.nan, 2.0, 3.0], "b": [0.0, 1.0, 2.0, np.inf]}
    )
    with pytest.raises(ValueError, match=r"2 push\(es\) have non-finite features, push ids: \[17, 42\]"):
        features.check_finite(frame)
    assert features.check_finite(frame.iloc[[0, 2]]) is None  # finite rows pass


# ---------------------------------------------------------------------------------------------
# noise draws: training copies of a push with noise of their own


def test_draw_zero_is_the_pushs_own_noise_and_other_draws_are_independent():
    signals = {"a": np.linspace(1, 2, 500)}
    own = noise.add_noise(signals, 0.05, noise.noise_rng(7, 0.05))
    zero = noise.add_noise(signals, 0.05, noise.noise_rng(7, 0.05, draw=0))
    one = noise.add_noise(signals, 0.05, noise.noise_rng(7, 0.05, draw=1))
    two = noise.add_noise(signals, 0.05, noise.noise_rng(7, 0.05, draw=2))
    np.testing.assert_array_equal(own["a"], zero["a"])
    errors = [d["a"] - signals["a"] for d in (own, one, two)]
    # independent draws: their errors uncorrelated (|r| < 5/sqrt(n))
    for i, j in [(0, 1), (0, 2), (1, 2)]:
        assert abs(np.corrcoef(errors[i], errors[j])[0, 1]) < 5 / math.sqrt(500)
    with pytest.raises(ValueError, match="noise draw -1"):
        noise.noise_rng(7, 0.05, draw=-1)


def test_store_features_of_several_draws_keep_draw_zero_and_add_copies(mixed_store):
    own = features.store_features(mixed_store, 0.08)
    drawn = features.store_features(mixed_store, 0.08, draws=(0, 1, 2))
    assert list(drawn.columns[:2]) == ["push_id", "draw"]
    assert drawn["push_id"].tolist() == [p for p in own["push_id"] for _ in range(3)]
    assert drawn["draw"].tolist() == [0, 1, 2] * len(own)
    values = drawn.drop(columns=["push_id", "draw"]).to_numpy()
    np.testing.assert_array_equal(values[drawn["draw"] == 0], own.drop(columns="push_id").to_numpy())
    stds = [k for k, name in enumerate(own.columns[1:]) if name.endswith("_std")]
    for draw in (1, 2):
        assert not np.allclose(values[drawn["draw"] == draw][:, stds], values[drawn["draw"] == 0][:, stds])
    # the copies alone (as rule feature_draws writes them) are the same rows
    copies = features.store_features(mixed_store, 0.08, draws=(1, 2))
    np.testing.assert_array_equal(
        copies.drop(columns=["push_id", "draw"]).to_numpy(), values[drawn["draw"] > 0]
    )


@pytest.mark.parametrize(
    ("level", "draws", "message"),
    [
        (0.0, (0, 1), "at noise level 0"),
        (0.05, (1, 1), "distinct"),
        (0.05, (), "distinct"),
        (0.05, (-1,), ">= 0"),
    ],
)
def test_bad_noise_draws_are_refused(mixed_store, level, draws, message):
    with pytest.raises(ValueError, match=message):
        features.store_features(mixed_store, level, draws=draws)
