"""The intervals' coverage per commanded speed, held-out level and mass level, as the report
shows it: the best configuration's rows at the lowest noise level of the coverage-by tables
(stages.results.coverage_by), with the extremes the report names, each held-out level's
verdict against its target, and the paper split's mass levels pooled into its extreme and
other levels."""

from __future__ import annotations

import numpy as np
import pandas as pd

#: the fewest tested pushes a speed's or held-out level's coverage must rest on to be named
#: as the lowest or highest (the sentence under the coverage targets)
MIN_NAMED_PUSHES = 100

#: the metric of the per-held-out-level targets (resources/accuracy_targets.csv, target_min:
#: the least coverage, %), which level_summary checks and checks.targets leaves to it
LEVEL_METRIC = "level_coverage_pct"

#: the columns of the pooled mass-level coverage (mass_summary)
MASS_COLUMNS = [
    "dataset",
    "parameter",
    "extreme_coverage_pct",
    "extreme_n_test",
    "other_coverage_pct",
    "other_n_test",
    "levels",
    "extreme_levels",
    "extreme_share_pct",
    "largest_shortfall",
]


def best_coverage(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows of the best configuration at the lowest noise level of coverage tables
    (concatenated over datasets), those with a coverage."""
    if not len(frame):
        return frame
    frame = frame[(frame["configuration"] == "best") & frame["coverage_pct"].notna()]
    return frame[frame["noise_level"] == frame["noise_level"].min()]


def _mark_extremes(frame: pd.DataFrame, named: pd.DataFrame) -> pd.DataFrame:
    """lowest / highest: the rows of `named` (a subset of `frame`) whose coverage is the least
    / the most (the first such row)."""
    frame = frame.assign(lowest=False, highest=False)
    if len(named):
        frame.loc[named["coverage_pct"].idxmin(), "lowest"] = True
        frame.loc[named["coverage_pct"].idxmax(), "highest"] = True
    return frame


def speed_summary(frame: pd.DataFrame, min_named: int = MIN_NAMED_PUSHES) -> pd.DataFrame:
    """The best configuration's coverage per commanded speed (best_coverage), lowest / highest
    marking the extremes over every dataset's speeds with at least `min_named` tested pushes."""
    frame = best_coverage(frame).reset_index(drop=True)
    return _mark_extremes(frame, frame[frame["n_test"] >= min_named]) if len(frame) else frame


def level_summary(
    frame: pd.DataFrame, targets: pd.DataFrame | None = None, min_named: int = MIN_NAMED_PUSHES
) -> pd.DataFrame:
    """The best configuration's coverage per held-out level (best_coverage), lowest / highest
    marking each dataset's extremes over its levels with at least `min_named` tested pushes,
    and each row's verdict (level_verdicts) against the targets of metric LEVEL_METRIC."""
    frame = best_coverage(frame).reset_index(drop=True)
    if not len(frame):
        return frame
    frame = frame.assign(lowest=False, highest=False)
    named = frame[frame["n_test"] >= min_named]
    for _, part in named.groupby("dataset", sort=False):
        frame.loc[part["coverage_pct"].idxmin(), "lowest"] = True
        frame.loc[part["coverage_pct"].idxmax(), "highest"] = True
    return level_verdicts(frame, targets)


def level_verdicts(frame: pd.DataFrame, targets: pd.DataFrame | None) -> pd.DataFrame:
    """Rows of a coverage-by-level table with target_min (the target row of their dataset,
    protocol, noise level and output, or "*"; NaN where none applies), met and met_by.

    A held-out level's output meets its target when the intervals cover at least target_min %
    of the level's pushes (met_by "coverage"), or of those its model does not flag out of
    domain, the flagged ones set aside as the model's own "I cannot serve these" (met_by
    "flags"; also where every push is flagged). So a level whose uncovered pushes go unflagged
    fails, and flagging covered pushes helps nothing. Without the flag (flagged_pct NaN: a
    model saved before it) only the coverage counts. met is NA where no target applies.
    """
    out = frame.assign(target_min=np.nan, met=pd.NA, met_by="")
    if targets is None or not len(out):
        return out
    rows = targets[targets["metric"] == LEVEL_METRIC]
    for t in rows.itertuples(index=False):
        hit = (
            (out["dataset"] == t.dataset)
            & (out["protocol"] == t.protocol)
            & (out["noise_level"].round(6) == round(float(t.noise_level), 6))
            & ((out["parameter"] == t.parameter) | (t.parameter == "*"))
        )
        out.loc[hit, "target_min"] = float(t.target_min)
    judged = out["target_min"].notna()
    by_coverage = out["coverage_pct"] >= out["target_min"]
    flagged = out.get("flagged_pct", pd.Series(np.nan, index=out.index))
    unflagged = out.get("coverage_unflagged_pct", pd.Series(np.nan, index=out.index))
    by_flags = ~by_coverage & ((unflagged >= out["target_min"]) | (flagged >= 100.0))
    out["met"] = (by_coverage | by_flags).astype(object).where(judged, pd.NA)
    out["met_by"] = np.where(judged & by_coverage, "coverage", np.where(judged & by_flags, "flags", ""))
    return out


def pooled(rows: pd.DataFrame) -> tuple[float, int]:
    """(coverage %, n) of rows of a coverage table pooled over their groups."""
    n = int(rows["n_test"].sum())
    return (float((rows["coverage_pct"] * rows["n_test"]).sum() / n) if n else float("nan")), n


def mass_summary(frame: pd.DataFrame, extreme_levels: int) -> pd.DataFrame:
    """The best configuration's coverage on the paper split's test pushes pooled over its
    `extreme_levels` lightest and heaviest mass levels (split.extreme_levels) and over the
    others, one row per dataset and output: the split over-represents the first, the
    calibration pushes hold them as the data do. A dataset with fewer than
    2 × extreme_levels + 1 levels is left out. extreme_share_pct: the share of the dataset's
    test pushes at the extreme levels; largest_shortfall: the output whose coverage at them
    falls furthest below the others'."""
    frame = best_coverage(frame)
    rows = []
    for dataset, part in frame.groupby("dataset", sort=False) if len(frame) else []:
        levels = np.sort(part["mass_kg"].unique())
        if len(levels) < 2 * extreme_levels + 1:
            continue
        part = part.assign(
            extreme=part["mass_kg"].isin(np.r_[levels[:extreme_levels], levels[-extreme_levels:]])
        )
        of_dataset = []
        for parameter, group in part.groupby("parameter", sort=False):
            (a, n_a), (b, n_b) = pooled(group[group["extreme"]]), pooled(group[~group["extreme"]])
            of_dataset.append(
                {
                    "dataset": dataset,
                    "parameter": parameter,
                    "extreme_coverage_pct": a,
                    "extreme_n_test": n_a,
                    "other_coverage_pct": b,
                    "other_n_test": n_b,
                    "levels": len(levels),
                    "extreme_levels": extreme_levels,
                }
            )
        # the share of the last output's pushes: every output is tested on the same pushes
        last = of_dataset[-1]
        share = 100 * last["extreme_n_test"] / (last["extreme_n_test"] + last["other_n_test"])
        worst = min(
            range(len(of_dataset)),
            key=lambda i: of_dataset[i]["extreme_coverage_pct"] - of_dataset[i]["other_coverage_pct"],
        )
        for i, row in enumerate(of_dataset):
            rows.append({**row, "extreme_share_pct": share, "largest_shortfall": i == worst})
    return pd.DataFrame(rows, columns=MASS_COLUMNS)


def judged_levels(frame: pd.DataFrame) -> pd.DataFrame:
    """One row per judged held-out level (dataset, protocol, held_out) of a level_summary:
    n_test, flagged_pct, met (every judged output met), by_flags (met, one or more outputs
    only by the flags) and missed (the outputs that miss, in the frame's order)."""
    columns = ["dataset", "protocol", "held_out", "n_test", "flagged_pct", "met", "by_flags", "missed"]
    if not len(frame) or "met" not in frame:
        return pd.DataFrame(columns=columns)
    judged = frame[frame["met"].notna()]
    rows = []
    for (dataset, protocol, level), part in judged.groupby(["dataset", "protocol", "held_out"], sort=False):
        met = part["met"].astype(str).str.lower() == "true"
        rows.append(
            {
                "dataset": dataset,
                "protocol": protocol,
                "held_out": level,
                "n_test": int(part["n_test"].max()),
                "flagged_pct": float(part["flagged_pct"].iloc[0]) if "flagged_pct" in part else np.nan,
                "met": bool(met.all()),
                "by_flags": bool(met.all() and (part["met_by"] == "flags").any()),
                "missed": list(part.loc[~met.to_numpy(), "parameter"]),
            }
        )
    return pd.DataFrame(rows, columns=columns)
