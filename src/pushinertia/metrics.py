"""Errors of the estimated parameters: APD (the paper's metric) and absolute errors in physical units."""

from __future__ import annotations

import numpy as np
import pandas as pd

#: parameter -> (push-store column, display unit, factor from SI to the display unit); the
#: method's four, then the friction coefficient μ, an optional fifth output (model.friction_output)
PARAMETERS: dict[str, tuple[str, str, float]] = {
    "mass": ("mass_kg", "kg", 1.0),
    "inertia": ("izz_kgm2", "kg·m²", 1.0),
    "com_x": ("rx_m", "mm", 1000.0),
    "com_y": ("ry_m", "mm", 1000.0),
    "friction": ("friction", "", 1.0),
}
METHOD_PARAMETERS = ("mass", "inertia", "com_x", "com_y")
TARGET_COLUMNS = [PARAMETERS[name][0] for name in METHOD_PARAMETERS]
LABELS = {"mass": "Mass", "inertia": "Inertia", "com_x": "CoM x", "com_y": "CoM y", "friction": "Friction μ"}
#: strictly positive parameters: log targets and multiplicative intervals apply to these
LOG_SCALE = ("mass", "inertia", "friction")
#: CoM y is also scored over the pushes with |ry| at least this far from 0 (m): near the face
#: centre ry -> 0 and any error is a large APD
COM_Y_MIN_M = 0.001


def parameter_columns(friction_output: bool) -> list[str]:
    """The estimated parameters, in output order."""
    return [*METHOD_PARAMETERS, "friction"] if friction_output else list(METHOD_PARAMETERS)


def predicted_parameters(predictions: pd.DataFrame) -> list[str]:
    """Parameters a prediction frame holds (gt_ and pred_ columns), in PARAMETERS order."""
    return [p for p in PARAMETERS if f"gt_{p}" in predictions and f"pred_{p}" in predictions]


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


#: relative slack of the coverage check: two runs whose predictions differed in the last bit
#: (a forest summed over threads) once flipped 363 pushes whose lower bound was their μ
TIE_TOLERANCE = 1e-9


def within(lo, truth, hi):
    """Whether each truth lies in its closed interval [lo, hi], a tie within TIE_TOLERANCE
    (relative) counted inside: with discrete targets (μ levels) a bound often equals the truth
    up to rounding. A NaN bound is not inside."""
    tie = TIE_TOLERANCE * np.maximum(np.abs(truth), 1e-12)
    return (lo - tie <= truth) & (truth <= hi + tie)


def chance_band(n, coverage: float, level: float = 0.95) -> tuple[float, float]:
    """(lo, hi) %: the central `level` range of the share of n exchangeable pushes inside
    intervals of exact coverage `coverage` (binomial quantiles). A coverage measured inside it
    cannot be told from exact coverage on that many pushes."""
    # imported here: scipy.stats takes most of a second to import, and most jobs that import
    # this module (every fit, table and check) never call this
    from scipy import stats

    n = int(n)
    if n <= 0:
        return float("nan"), float("nan")
    tail = (1 - level) / 2
    lo, hi = stats.binom.ppf([tail, 1 - tail], n, coverage)
    return 100 * float(lo) / n, 100 * float(hi) / n


def _true_false(values: pd.Series) -> pd.Series:
    """A True/False column of a prediction frame, also as read back from a CSV, as 1.0 / 0.0;
    NaN where a value is neither (a missing flag)."""
    return values.astype(str).str.lower().map({"true": 1.0, "false": 0.0})


def _marks(predictions: pd.DataFrame, column: str) -> np.ndarray:
    """A True/False column of a prediction frame as 1.0 / 0.0 (_true_false); NaN throughout
    where the frame has no such column."""
    if column not in predictions:
        return np.full(len(predictions), np.nan)
    marks = _true_false(predictions[column])
    if marks.isna().any():
        raise ValueError(f"{column}: values other than True / False")
    return marks.to_numpy(dtype=float)


def error_frame(predictions: pd.DataFrame) -> pd.DataFrame:
    """Long frame, one row per push and parameter: apd_pct, abs_apd_pct, abs_error (display
    unit), covered and width (NaN without an interval), extrapolated (1 / 0 from its
    extrapolated_<parameter> mark, card.extrapolated; NaN without)."""
    rows = []
    keep = [
        c for c in predictions.columns if not c.startswith(("gt_", "pred_", "lo_", "hi_", "extrapolated_"))
    ]
    for name in predicted_parameters(predictions):
        _, unit, factor = PARAMETERS[name]
        part = predictions[keep].copy()
        part["parameter"] = name
        part["apd_pct"] = apd(predictions[f"gt_{name}"], predictions[f"pred_{name}"])
        part["abs_apd_pct"] = part["apd_pct"].abs()
        part["abs_error"] = (predictions[f"gt_{name}"] - predictions[f"pred_{name}"]).abs() * factor
        part["unit"] = unit
        if f"lo_{name}" in predictions and f"hi_{name}" in predictions:
            lo, hi, gt = (predictions[f"{k}_{name}"] for k in ("lo", "hi", "gt"))
            # No interval (an uncalibrated variant: NaN bounds) is no coverage, not 0 % coverage
            part["covered"] = within(lo, gt, hi).astype(float).where(lo.notna() & hi.notna())
            part["width"] = (hi - lo) * factor
        else:
            part["covered"] = part["width"] = np.nan
        part["extrapolated"] = _marks(predictions, f"extrapolated_{name}")
        # CoM y's APD is also scored away from ry = 0, where it says little (see COM_Y_MIN_M)
        offcentre = (name != "com_y") | (predictions[f"gt_{name}"].abs() >= COM_Y_MIN_M)
        part["abs_apd_offcentre_pct"] = part["abs_apd_pct"].where(offcentre)
        rows.append(part)
    return pd.concat(rows, ignore_index=True)


def summarize(predictions: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """Mean and std of |APD|, the signed mean (bias) and the mean absolute error, grouped by `by`;
    with intervals (lo_/hi_ columns) their coverage (%) and mean width (display unit); the
    mean |APD| over the pushes with |ry| >= COM_Y_MIN_M (equal to the mean |APD| but for CoM y);
    and extrapolated_pct, the share (%) of estimates outside the true values their model trained
    on (extrapolated_<parameter> marks; NaN for a frame without them).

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
        offcentre_abs_apd_pct=("abs_apd_offcentre_pct", "mean"),
        coverage_pct=("covered", lambda s: 100.0 * s.mean()),
        mean_width=("width", "mean"),
        extrapolated_pct=("extrapolated", lambda s: 100.0 * s.mean()),
    ).reset_index()
    return table


def domain_flags(predictions: pd.DataFrame) -> pd.Series | None:
    """Each push's out_of_domain flag (evaluation.prediction_frame's column, True/False, also as
    read back from a CSV) as booleans, or None where the frame has none (a model saved before
    the flag) or a push lacks it."""
    if "out_of_domain" not in predictions or predictions["out_of_domain"].isna().any():
        return None
    return _true_false(predictions["out_of_domain"]).astype(bool)


def flagged_summary(predictions: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """Per group of `by` (no column: the whole frame) and parameter, as summarize's rows: flagged_pct,
    the share (%) of its pushes flagged out of domain (domain_flags), and
    coverage_unflagged_pct, the intervals' coverage over the others (NaN where every push is
    flagged); both NaN for a frame without the flag."""
    keys = [*by, "parameter"]
    table = summarize(predictions, by)[[*keys, "n_test"]]
    flags = domain_flags(predictions)
    if flags is None:
        return table[keys].assign(flagged_pct=np.nan, coverage_unflagged_pct=np.nan)
    unflagged = predictions[~flags.to_numpy()]
    columns = [*keys, "n_test", "coverage_pct"]
    kept = summarize(unflagged, by)[columns] if len(unflagged) else pd.DataFrame(columns=columns)
    table = table.merge(kept, on=keys, how="left", suffixes=("", "_unflagged"))
    table["flagged_pct"] = 100.0 * (1.0 - table["n_test_unflagged"].fillna(0) / table["n_test"])
    table = table.rename(columns={"coverage_pct": "coverage_unflagged_pct"})
    return table[[*keys, "flagged_pct", "coverage_unflagged_pct"]]
