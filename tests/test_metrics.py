"""APD (the paper's metric) and the per-group error summary, against hand-computed values."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushinertia import metrics
from pushinertia.metrics import apd, summarize


def test_apd_is_bounded_by_200():
    rng = np.random.default_rng(0)
    truth = rng.normal(0, 1, 10_000) * 10.0 ** rng.integers(-4, 3, 10_000)
    pred = rng.normal(0, 1, 10_000) * 10.0 ** rng.integers(-4, 3, 10_000)
    values = apd(truth, pred)
    assert values.shape == (10_000,)
    assert np.isfinite(values).all()
    assert values.min() >= -200.0 and values.max() <= 200.0
    # Opposite signs reach the bound exactly.
    assert apd(1.0, -3.0) == pytest.approx(200.0)
    assert apd(-0.5, 0.25) == pytest.approx(-200.0)
    assert apd(0.0, 5.0) == pytest.approx(-200.0)
    assert apd(5.0, 0.0) == pytest.approx(200.0)


def test_apd_is_zero_where_both_are_zero_or_equal():
    np.testing.assert_array_equal(apd([0.0, 0.0, 2.5, -1e-3], [0.0, -0.0, 2.5, -1e-3]), [0, 0, 0, 0])


def test_apd_is_positive_for_under_estimation():
    assert apd(2.0, 1.0) == pytest.approx(200.0 / 3.0)  # 2 (2 - 1) / 3 * 100
    assert apd(1.0, 2.0) == pytest.approx(-200.0 / 3.0)
    assert apd(1e-3, 0.9e-3) == pytest.approx(200 * 0.1 / 1.9)


def test_apd_magnitude_is_symmetric():
    rng = np.random.default_rng(1)
    a, b = rng.uniform(-5, 5, 1000), rng.uniform(-5, 5, 1000)
    np.testing.assert_allclose(apd(a, b), -apd(b, a), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.abs(apd(a, b)), np.abs(apd(b, a)), rtol=0, atol=1e-12)


def test_apd_is_scale_invariant():
    a, b = np.array([1.0, 2.0, -3.0]), np.array([1.5, 1.0, -2.0])
    np.testing.assert_allclose(apd(a * 1e-3, b * 1e-3), apd(a, b), rtol=1e-12)


def _hand_predictions() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "dataset": ["sim", "sim", "real"],
            "push_id": [1, 2, 3],
            "gt_mass": [2.0, 1.0, 1.0],
            "pred_mass": [1.0, 1.5, 1.0],
            "gt_inertia": [1e-3, 2e-3, 4e-3],
            "pred_inertia": [1e-3, 3e-3, 4e-3],
            "gt_com_x": [0.05, 0.06, 0.07],
            "pred_com_x": [0.04, 0.06, 0.07],
            "gt_com_y": [0.0, -0.01, 0.0],
            "pred_com_y": [0.0, 0.01, 0.0],
        }
    )


def test_summarize_matches_hand_computed_values():
    table = summarize(_hand_predictions(), by=["dataset"])
    assert list(table.columns) == [
        "dataset",
        "parameter",
        "n_test",
        "mean_abs_apd_pct",
        "std_abs_apd_pct",
        "bias_apd_pct",
        "mae",
        "mae_unit",
        "offcentre_abs_apd_pct",
        "coverage_pct",
        "mean_width",
        "extrapolated_pct",
    ]
    sim = table[table["dataset"] == "sim"].set_index("parameter")
    assert sim.index.tolist() == ["mass", "inertia", "com_x", "com_y"]
    assert (sim["n_test"] == 2).all()
    # mass: APD 66.67 (2 -> 1) and -40 (1 -> 1.5); |errors| 1 and 0.5 kg
    # inertia: 0 and -40; |errors| 0 and 1e-3 kg·m²
    # com_x: 22.22 (50 -> 40 mm) and 0; |errors| 10 and 0 mm
    # com_y: 0 (both zero) and -200 (-10 -> +10 mm); |errors| 0 and 20 mm
    expected = {
        "mass": (160 / 3, 40 / 3, 40 / 3, 0.75, "kg"),
        "inertia": (20.0, 20.0, -20.0, 0.5e-3, "kg·m²"),
        "com_x": (100 / 9, 100 / 9, 100 / 9, 5.0, "mm"),
        "com_y": (100.0, 100.0, -100.0, 10.0, "mm"),
    }
    for name, (mean_abs, std_abs, bias, mae, unit) in expected.items():
        row = sim.loc[name]
        assert row["mean_abs_apd_pct"] == pytest.approx(mean_abs, rel=1e-9), name
        assert row["std_abs_apd_pct"] == pytest.approx(std_abs, rel=1e-9), name
        assert row["bias_apd_pct"] == pytest.approx(bias, rel=1e-9), name
        assert row["mae"] == pytest.approx(mae, rel=1e-9), name
        assert row["mae_unit"] == unit, name

    real = table[table["dataset"] == "real"].set_index("parameter")
    assert (real["n_test"] == 1).all()
    np.testing.assert_array_equal(real[["mean_abs_apd_pct", "std_abs_apd_pct", "bias_apd_pct", "mae"]], 0.0)


def test_com_y_is_also_scored_over_the_pushes_at_least_1_mm_off_centre():
    table = summarize(_hand_predictions(), by=["dataset"]).set_index(["dataset", "parameter"])
    # sim: ry = 0 (APD 0) and ry = -10 mm (APD -200): only the second counts off-centre
    assert table.loc[("sim", "com_y"), "offcentre_abs_apd_pct"] == pytest.approx(200.0)
    assert table.loc[("sim", "com_y"), "mean_abs_apd_pct"] == pytest.approx(100.0)
    # the other parameters score every push either way
    assert (
        table.loc[("sim", "mass"), "offcentre_abs_apd_pct"] == table.loc[("sim", "mass"), "mean_abs_apd_pct"]
    )
    assert np.isnan(table.loc[("real", "com_y"), "offcentre_abs_apd_pct"])  # no push off-centre


def test_the_extrapolated_share_comes_from_each_parameters_marks_and_is_unknown_without():
    preds = _hand_predictions()
    assert summarize(preds, by=[])["extrapolated_pct"].isna().all()  # no marks: unknown, not 0
    # as card.mark_extrapolated writes them, and as a CSV reads them back
    preds["extrapolated_mass"] = [True, False, False]
    preds["extrapolated_com_x"] = ["False", "True", "True"]
    table = summarize(preds, by=["dataset"]).set_index(["dataset", "parameter"])
    assert table.at[("sim", "mass"), "extrapolated_pct"] == 50.0
    assert table.at[("real", "mass"), "extrapolated_pct"] == 0.0
    assert table.at[("sim", "com_x"), "extrapolated_pct"] == 50.0
    assert table.at[("real", "com_x"), "extrapolated_pct"] == 100.0
    assert np.isnan(table.at[("sim", "inertia"), "extrapolated_pct"])
    with pytest.raises(ValueError, match="extrapolated_mass: values other than True / False"):
        summarize(preds.assign(extrapolated_mass=[True, None, False]), by=[])


def test_coverage_and_width_come_from_the_interval_columns():
    preds = _hand_predictions()
    preds["lo_mass"], preds["hi_mass"] = [1.5, 0.5, 1.2], [2.5, 0.9, 1.4]  # covers 2.0; misses 1.0 twice
    table = summarize(preds, by=[]).set_index("parameter")
    assert table.at["mass", "coverage_pct"] == pytest.approx(100 / 3)
    assert table.at["mass", "mean_width"] == pytest.approx((1.0 + 0.4 + 0.2) / 3)
    assert np.isnan(table.at["inertia", "coverage_pct"])  # no interval given
    preds["lo_inertia"] = preds["hi_inertia"] = np.nan  # a variant without calibration
    assert np.isnan(summarize(preds, by=[]).set_index("parameter").at["inertia", "coverage_pct"])


def test_friction_is_scored_when_predicted():
    preds = _hand_predictions().assign(gt_friction=[0.2, 0.4, 0.6], pred_friction=[0.2, 0.4, 0.6])
    table = summarize(preds, by=[])
    assert table["parameter"].tolist() == ["mass", "inertia", "com_x", "com_y", "friction"]
    assert table.set_index("parameter").at["friction", "mean_abs_apd_pct"] == 0.0


def test_summarize_groups_only_by_parameter_when_by_is_empty():
    table = summarize(_hand_predictions(), by=[])
    assert table["parameter"].tolist() == ["mass", "inertia", "com_x", "com_y"]
    assert (table["n_test"] == 3).all()
    mass = table.set_index("parameter").loc["mass"]
    assert mass["mae"] == pytest.approx(0.5)  # (1 + 0.5 + 0) / 3


def test_parameters_map_to_store_columns_and_display_units():
    assert metrics.TARGET_COLUMNS == ["mass_kg", "izz_kgm2", "rx_m", "ry_m"]
    assert metrics.PARAMETERS["com_x"][1:] == ("mm", 1000.0)
    assert metrics.PARAMETERS["com_y"][1:] == ("mm", 1000.0)
    assert metrics.PARAMETERS["mass"][1:] == ("kg", 1.0)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_apd_refuses_non_finite_values_rather_than_scoring_them_zero(bad):
    with pytest.raises(ValueError, match="non-finite"):
        apd([1.0, bad], [1.0, 1.0])
    with pytest.raises(ValueError, match="non-finite"):
        apd([1.0, 1.0], [bad, 1.0])


def test_a_bound_that_equals_the_truth_up_to_rounding_covers_it():
    # μ takes grid levels, so a conformal bound is often exactly a push's μ: computed as
    # pred · exp(−w) it lands a bit either side, and a last-bit change must not flip coverage
    preds = _hand_predictions()
    gt = preds["gt_mass"].to_numpy()
    preds["lo_mass"] = np.nextafter(gt, np.inf)  # one ulp above the truth
    preds["hi_mass"] = gt + 1.0
    assert summarize(preds, by=[]).set_index("parameter").at["mass", "coverage_pct"] == 100.0
    preds["lo_mass"] = gt * (1 + 1e-6)  # a real miss is still a miss
    assert summarize(preds, by=[]).set_index("parameter").at["mass", "coverage_pct"] == 0.0


def test_the_chance_band_holds_95_percent_of_binomial_shares_and_narrows_with_n():
    rng = np.random.default_rng(3)
    widths = []
    for n in (113, 1132, 35994):
        lo, hi = metrics.chance_band(n, 0.9)
        shares = 100 * rng.binomial(n, 0.9, size=20000) / n
        inside = ((shares >= lo) & (shares <= hi)).mean()
        assert 0.95 <= inside <= 0.975, (n, inside)
        assert lo < 90 < hi
        widths.append(hi - lo)
    assert widths == sorted(widths, reverse=True)
    assert np.isnan(metrics.chance_band(0, 0.9)).all()
