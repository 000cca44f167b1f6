"""The accuracy targets (resources/accuracy_targets.csv) checked against the run's tables, with
the band chance alone spans around the intervals' nominal coverage on each row's test pushes."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pushinertia.checks.coverage import LEVEL_METRIC
from pushinertia.metrics import chance_band
from pushinertia.tables import target_check

#: the columns of the target checks (accuracy_targets), also when no target applies
COLUMNS = [
    "dataset",
    "protocol",
    "noise_level",
    "parameter",
    "metric",
    "target",
    "target_min",
    "source",
    "configuration",
    "measured",
    "met",
    "n_test",
    "chance_lo",
    "chance_hi",
    "by_chance",
]


def with_chance(checks: pd.DataFrame, coverage: float) -> pd.DataFrame:
    """Coverage checks with chance_lo / chance_hi (%, metrics.chance_band of each row's test
    pushes around the nominal `coverage`, a fraction) and by_chance: missed, yet inside that band."""
    out = checks.copy()
    bands = [chance_band(n, coverage) if pd.notna(n) else (np.nan, np.nan) for n in out["n_test"]]
    out["chance_lo"], out["chance_hi"] = [b[0] for b in bands], [b[1] for b in bands]
    out["by_chance"] = ~out["met"].astype(bool) & out["measured"].between(out["chance_lo"], out["chance_hi"])
    return out


def accuracy_targets(
    targets: pd.DataFrame,
    protocols: pd.DataFrame,
    table: pd.DataFrame,
    coverage: float,
    configuration: str = "best",
) -> pd.DataFrame:
    """Each target beside what the run measured for `configuration` (tables.target_check); the
    coverage targets (metric coverage_pct) also carry their chance band (with_chance; NaN and
    by_chance False on the other rows).

    targets : resources/accuracy_targets.csv. A coverage target without bounds (target and
        target_min empty) is the chance band itself: met when the coverage lies inside the band
        chance alone spans on that row's test pushes, which then are its target and target_min.
    protocols : the datasets' protocol tables; table : their Tables I / II (the rows with a
        configuration column), for the noise targets (increase_pp).
    coverage : the intervals' nominal coverage, a fraction (model.interval_coverage).
    The per-held-out-level targets (checks.coverage.LEVEL_METRIC) are the coverage_summary
    check's, not these.
    """
    checks = target_check(targets[targets["metric"] != LEVEL_METRIC], protocols, table, configuration)
    if not len(checks):
        return pd.DataFrame(columns=COLUMNS)
    is_coverage = checks["metric"] == "coverage_pct"
    checks["chance_lo"], checks["chance_hi"], checks["by_chance"] = np.nan, np.nan, False
    if is_coverage.any():
        banded = with_chance(checks[is_coverage], coverage)
        checks.loc[is_coverage, ["chance_lo", "chance_hi", "by_chance"]] = banded[
            ["chance_lo", "chance_hi", "by_chance"]
        ]
        band = is_coverage & checks["target"].isna() & checks["target_min"].isna()
        checks.loc[band, "target"], checks.loc[band, "target_min"] = checks["chance_hi"], checks["chance_lo"]
        inside = checks["measured"].between(checks["chance_lo"], checks["chance_hi"])
        checks.loc[band, "met"] = inside[band]
        checks.loc[band, "by_chance"] = False
    return checks[[c for c in COLUMNS if c in checks] + [c for c in checks if c not in COLUMNS]]
