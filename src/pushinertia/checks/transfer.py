"""Sim → real: estimators trained on simulated pushes predicting real recordings that no model
trained on, one row per test set × training set × configuration × parameter, beside the share
of the real files that were usable and the targets they are held to."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pushinertia.metrics import METHOD_PARAMETERS, chance_band, flagged_summary, summarize

#: the columns of the sim → real check, also when no real set was run
COLUMNS = [
    "tests_on",
    "trains_on",
    "configuration",
    "noise_level",
    "parameter",
    "n_files",
    "n_usable",
    "n_justified",
    "usable_pct",
    "n_test",
    "mean_abs_apd_pct",
    "std_abs_apd_pct",
    "bias_apd_pct",
    "mae",
    "mae_unit",
    "coverage_pct",
    "chance_lo",
    "chance_hi",
    "flagged_pct",
    "coverage_unflagged_pct",
    "extrapolated_pct",
    "metric",
    "target",
    "target_min",
    "measured",
    "met",
    "source",
]


def usable_files(
    status: pd.DataFrame, skipped: pd.DataFrame, evidence: pd.DataFrame | None = None
) -> tuple[int, int, int]:
    """(files found, files usable, rejections justified) of one M-Cube-format dataset: its push
    status counts (every file written to the store, usable or with the status that excludes it)
    plus the files the reader skipped before the store (skipped_counts); and the rejected files
    whose reason the data corroborate (mcube.evidence: its justified column; none without it)."""
    n_store = int(status["n_pushes"].sum())
    n_ok = int(status.loc[status["status"] == "ok", "n_pushes"].sum())
    n_files = n_store + int(skipped["n_files"].sum()) if len(skipped) else n_store
    n_justified = int(evidence["justified"].astype(bool).sum()) if evidence is not None else 0
    if n_justified > n_files - n_ok:
        raise ValueError(f"{n_justified} justified rejections but only {n_files - n_ok} rejected files")
    return n_files, n_ok, n_justified


def _target_of(targets: pd.DataFrame, parameter: str) -> list[dict]:
    """The target rows of a parameter: its own, and those of every parameter ("*")."""
    rows = targets[targets["parameter"].isin([parameter, "*"])]
    return rows.to_dict("records")


def _verdict(row: dict, target: dict) -> dict:
    measured = float(row.get(target["metric"], np.nan))
    hi, lo = target.get("target"), target.get("target_min")
    met = (
        bool(np.isfinite(measured))
        and not (pd.notna(hi) and measured > hi)
        and not (pd.notna(lo) and measured < lo)
    )
    return {
        "metric": target["metric"],
        "target": hi,
        "target_min": lo,
        "measured": measured,
        "met": met,
        "source": target.get("source", ""),
    }


def sim_to_real(
    predictions: list[pd.DataFrame],
    labels: list[dict],
    files: dict[str, tuple[int, int]],
    targets: pd.DataFrame,
    coverage: float,
) -> pd.DataFrame:
    """Each cross-test's errors on the real pushes, per parameter of the method, with its target.

    predictions : rule cross_test's frames, one per (cross-test, configuration, noise level).
    labels : per frame its tests_on, trains_on, configuration and noise_level.
    files : test set -> usable_files of it (found, usable, rejections justified).
    targets : resources/transfer_targets.csv, its rows of check sim_to_real (parameter or "*",
        metric, target, target_min, source): a metric of this table (mean_abs_apd_pct, mae,
        coverage_pct) or, for parameter "files", usable_or_justified_pct (the share of the test
        set's files usable or rejected for a reason the data corroborate) or usable_pct (usable
        only); each files row reports both shares.
    coverage : the intervals' nominal coverage, a fraction: each row's chance band
        (metrics.chance_band of its test pushes) says how far chance alone moves coverage.

    flagged_pct is the share of the frame's pushes its model flags out of domain (the
    out_of_domain column; NaN for a model without the flag) and coverage_unflagged_pct the
    coverage over the others; the targets count every usable push, flagged or not.
    extrapolated_pct is the share of the pushes whose estimate of the row's parameter lies
    outside the true values its model trained on (metrics.summarize; NaN for a frame without
    the marks).

    One row per (frame, parameter), and per target that applies to it (none: NaN target,
    met NaN); the files' target is a row with parameter "files".
    """
    targets = targets[targets["check"] == "sim_to_real"]
    rows = []
    for frame, label in zip(predictions, labels, strict=True):
        n_files, n_usable, n_justified = files[label["tests_on"]]
        summary = summarize(frame, by=[]).set_index("parameter") if len(frame) else pd.DataFrame()
        domain = flagged_summary(frame, by=[]).set_index("parameter") if len(frame) else pd.DataFrame()
        for parameter in METHOD_PARAMETERS:
            base = {**label, "parameter": parameter, "n_files": n_files, "n_usable": n_usable}
            base["n_justified"] = n_justified
            for column in ("flagged_pct", "coverage_unflagged_pct"):
                base[column] = domain[column].get(parameter, np.nan) if len(domain) else np.nan
            if parameter in summary.index:
                stats = summary.loc[parameter]
                base |= {
                    k: stats[k] for k in ("n_test", "mean_abs_apd_pct", "std_abs_apd_pct", "bias_apd_pct")
                }
                base |= {
                    "mae": stats["mae"],
                    "mae_unit": stats["mae_unit"],
                    "coverage_pct": stats["coverage_pct"],
                    "extrapolated_pct": stats["extrapolated_pct"],
                }
                base["chance_lo"], base["chance_hi"] = chance_band(stats["n_test"], coverage)
            else:
                base["n_test"] = 0
            checks = _target_of(targets, parameter)
            rows += [base | _verdict(base, t) for t in checks]
            rows += [] if checks else [base]
        shares = {
            "usable_pct": 100.0 * n_usable / n_files if n_files else np.nan,
            "usable_or_justified_pct": 100.0 * (n_usable + n_justified) / n_files if n_files else np.nan,
        }
        for target in targets[targets["parameter"] == "files"].to_dict("records"):
            rows.append(
                {**label, "parameter": "files", "n_files": n_files, "n_usable": n_usable}
                | {"n_justified": n_justified, "usable_pct": shares["usable_pct"]}
                | _verdict(shares, target)
            )
    out = pd.DataFrame(rows)
    for column in COLUMNS:
        if column not in out:
            out[column] = np.nan
    return out[COLUMNS]


def known_surface_targets(table: pd.DataFrame, targets: pd.DataFrame) -> pd.DataFrame:
    """The known-surface table (surface.known_surface_table) with, per target of check
    known_surface (resources/transfer_targets.csv: its metric a column of the table), the
    columns <metric>_target and <metric>_met (NaN where the estimate served no push)."""
    out = table.copy()
    for target in targets[targets["check"] == "known_surface"].to_dict("records"):
        metric = target["metric"]
        if metric not in out:
            raise ValueError(f"transfer target {metric!r}: no such column of the known-surface table")
        out[f"{metric}_target"] = target["target"]
        measured = out[metric].astype(float)
        out[f"{metric}_met"] = (measured <= target["target"]).where(measured.notna())
    return out


#: the parameters whose mean |APD| on real pushes ranks the estimators' transfer (CoM y's is
#: scored as a MAE, in another unit, and its APD is meaningless near ry = 0)
RANK_BY = ("mass", "inertia", "com_x")


def _rounded(value) -> float | None:
    return round(float(value), 2) if pd.notna(value) else None


def best_transfer(check: pd.DataFrame) -> dict:
    """The estimator that transfers best to real pushes, from the sim → real check: of the
    configured models and best configurations (the constant guess estimates nothing of a push),
    the lowest mean over RANK_BY of the mean |APD| on the first real test set, ties to the
    earlier row. Returns its labels (tests_on, trains_on, configuration, noise_level), `score`,
    and `accuracy`: per method parameter its n_test, mean |APD|, MAE (unit), coverage (%) and the
    share of its estimates extrapolated (%; None where unknown or not measured).

    Raises ValueError when no candidate predicted a real push.
    """
    keys = ["tests_on", "trains_on", "configuration", "noise_level"]
    rows = check[(check["configuration"] != "baseline") & (check["parameter"].isin(METHOD_PARAMETERS))]
    rows = rows[rows["tests_on"] == rows["tests_on"].iloc[0]] if len(rows) else rows
    ranked = rows[rows["parameter"].isin(RANK_BY)].drop_duplicates([*keys, "parameter"])
    scores = ranked.groupby(keys, sort=False)["mean_abs_apd_pct"].agg(["mean", "count"])
    scores = scores[scores["count"] == len(RANK_BY)]["mean"].dropna()
    if not len(scores):
        raise ValueError("no estimator predicted a real push: the sim → real check has no candidate")
    best = scores.index[int(np.argmin(scores.to_numpy()))]
    label = dict(zip(keys, best, strict=True))
    mine = rows[(rows[keys] == pd.Series(best, index=keys)).all(axis=1)].drop_duplicates("parameter")
    accuracy = {
        r["parameter"]: {
            "n_test": int(r["n_test"]),
            "mean_abs_apd_pct": round(float(r["mean_abs_apd_pct"]), 3),
            "mae": round(float(r["mae"]), 6),
            "mae_unit": r["mae_unit"],
            "coverage_pct": _rounded(r["coverage_pct"]),
            "extrapolated_pct": _rounded(r.get("extrapolated_pct")),
        }
        for r in mine.to_dict("records")
    }
    files = mine.iloc[0]
    return label | {
        "noise_level": float(label["noise_level"]),
        "score": round(float(scores[best]), 3),
        "n_files": int(files["n_files"]),
        "n_usable": int(files["n_usable"]),
        "accuracy": accuracy,
    }
