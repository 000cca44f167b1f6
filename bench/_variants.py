"""The headline configurations (the method's MORRF, the best configuration) of a config as the
workflow builds them (workflow/rules/common.smk, `variant_spec`), for the bench scripts: one
place, so that a config key reaches every bench alike."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from pushinertia.model import Variant

SHEET = Path(__file__).resolve().parents[1] / "config" / "datasets.tsv"


@dataclass(frozen=True)
class Headline:
    """A configuration as the workflow trains it: its Variant and how its intervals calibrate."""

    variant: Variant
    calibration_folds: int | None
    calibration_groups: str | None


def starts_at_rest(dataset: str) -> bool:
    """Whether a dataset's pushes start in contact at rest: the M-Cube reader reads it (the
    sheet's reader column; workflow/rules/common.smk FROM_REST)."""
    sheet = pd.read_csv(SHEET, sep="\t", dtype=str, keep_default_na=False).set_index("dataset")
    if dataset not in sheet.index:
        raise ValueError(f"{SHEET}: no dataset {dataset!r}")
    return sheet.at[dataset, "reader"] == "mcube"


def headline(config: dict, from_rest: bool = False) -> dict[str, Headline]:
    """ "model" and "best" of a parsed config/config.yaml, each as its Headline, as they fit
    pushes that start with an impact or (from_rest) in contact at rest (compare.best's
    from_rest keys)."""
    model, best = config["model"], config["compare"]["best"]
    # a run's config from before from_rest fitted one way everywhere
    best = best | (best.get("from_rest") or {}) if from_rest else best
    blocks = model["learners"]

    def build(learner: str, feature_set: str, log_targets: bool, spec: dict) -> Headline:
        params = dict(blocks.get(learner) or {})  # no block: the learner class's defaults
        variant = Variant(learner, params, feature_set, log_targets, model["friction_output"])
        return Headline(variant, spec["calibration_folds"], spec.get("calibration_groups"))

    return {
        "model": build(model["learner"], config["features"]["set"], model["log_targets"], model),
        "best": build(best["learner"], best["features"], best["log_targets"], best),
    }
