"""Errors of the estimated parameters: APD (the paper's metric) and absolute errors in physical units."""

from __future__ import annotations

import numpy as np
import pandas as pd

#: parameter -> (push-store column, display unit, factor from SI to the display unit)
PARAMETERS: dict[str, tuple[str, str, float]] = {
    "mass": ("mass_kg", "kg", 1.0),
    "inertia": ("izz_kgm2", "kg·m²", 1.0),
    "com_x": ("rx_m", "mm", 1000.0),
    "com_y": ("ry_m", "mm", 1000.0),
}
TARGET_COLUMNS = [column for column, _, _ in PARAMETERS.values()]
LABELS = {"mass": "Mass", "inertia": "Inertia", "com_x": "CoM x", "com_y": "CoM y"}


def apd(truth, pred) -> np.ndarray:
    """Average percent difference, %: 2 (d_gt - d_pred) / (|d_gt| + |d_pred|) * 100.

    Bounded to [-200, 200]; 0 where both values are 0. Positive means under-estimation.
    Raises on NaN or inf: a missing value must never score as a perfect 0.
    """
    truth = np.asarray(truth, dtype=float)
    pred = np.asarray(pred, dtype=float)
    if not (np.isfinite(truth).all() and np.isfinite(pred).all()):
        raise ValueError("APD of a non-finite value: every truth and prediction must be finite")
    denom = np.abs(truth) + np.abs(pred)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(denom > 0, 200.0 * (truth - pred) / denom, 0.0)
    return np.clip(out, -200.0, 200.0)


def error_frame(predictions: pd.DataFrame) -> pd.DataFrame:
    """Long frame, one row per push and parameter: apd_pct, abs_apd_pct, abs_error (display unit)."""
    rows = []
    keep = [c for c in predictions.columns if not c.startswith(("gt_", "pred_"))]
    for name, (_, unit, factor) in PARAMETERS.items():
        part = predictions[keep].copy()
        part["parameter"] = name
        part["apd_pct"] = apd(predictions[f"gt_{name}"], predictions[f"pred_{name}"])
        part["abs_apd_pct"] = part["apd_pct"].abs()
        part["abs_error"] = (predictions[f"gt_{name}"] - predictions[f"pred_{name}"]).abs() * factor
        part["unit"] = unit
        rows.append(part)
    return pd.concat(rows, ignore_index=True)


def summarize(predictions: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """Mean and std of |APD|, the signed mean (bias) and the mean absolute error, grouped by `by`.

    Parameters
    ----------
    predictions : one row per test push with gt_<parameter> and pred_<parameter> columns (SI units).
    by : grouping columns, e.g. ["dataset", "noise_level"]; "parameter" is always added.
    """
    errors = error_frame(predictions)
    grouped = errors.groupby([*by, "parameter"], sort=False)
    table = grouped.agg(
        n_test=("abs_apd_pct", "size"),
        mean_abs_apd_pct=("abs_apd_pct", "mean"),
        std_abs_apd_pct=("abs_apd_pct", lambda s: s.std(ddof=0)),
        bias_apd_pct=("apd_pct", "mean"),
        mae=("abs_error", "mean"),
        mae_unit=("unit", "first"),
    ).reset_index()
    return table
