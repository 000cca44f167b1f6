"""Each headline configuration described in one line, from its variant spec (the dict
workflow/rules/common.smk `variant_spec` gives every fitting rule)."""

from __future__ import annotations

import pandas as pd

from pushinertia.metrics import LABELS, LOG_SCALE, parameter_columns
from pushinertia.model import linear_base_outputs

#: the symbols of the log-scale targets, as a configuration's description names them
SYMBOLS = {"mass": "M", "inertia": "Izz", "friction": "μ"}
#: the report's names of the estimator variants (workflow/rules/common.smk variant_spec)
LABELS_OF = {
    "model": "configured model",
    "best": "best configuration",
    "baseline": "constant guess (training mean)",
}
#: the method's estimator (the paper's MORRF): its learner and feature set
METHOD = ("random_forest", "paper72")


#: how a configuration's description names the folds its intervals calibrate on
CALIBRATION_FOLDS = {
    None: "random folds",
    "surface": "folds that hold out whole surfaces",
    "friction": "folds that hold out whole μ ranges",
    "object": "folds that hold out whole objects",
    "engine": "folds that hold out whole engines",
    "engine+surface": "folds that hold out an engine and a surface at once",
}


def from_rest(variant: dict) -> dict:
    """The feature set and calibration groups a configuration has on pushes that start in
    contact at rest (the spec's *_from_rest keys; without them, its own everywhere)."""
    return {
        "feature_set": variant.get("feature_set_from_rest") or variant["feature_set"],
        "calibration_groups": variant.get("calibration_groups_from_rest", variant.get("calibration_groups")),
    }


def describe(variant: dict) -> str:
    """One line naming a configuration: learner, feature set, targets, any linear base (from
    the learner's parameters, the spec's `params`), over the outputs it fits (μ only with
    friction_output), its noise draws if more than one, and what differs on pushes that start
    in contact at rest."""
    fitted = parameter_columns(bool(variant.get("friction_output", True)))
    logged = [SYMBOLS[p] for p in LOG_SCALE if p in fitted]
    targets = ", ".join(f"log {s}" for s in logged) if variant.get("log_targets") else "raw targets"
    learner = variant["learner"]
    text = f"{learner}, {variant['feature_set']} features, {targets}"
    under = [p for p in linear_base_outputs(learner, variant.get("params")) if p in fitted]
    if under:
        text += f", a ridge regression under {', '.join(LABELS[p] for p in under)}"
    draws = int(variant.get("noise_draws", 1))
    if draws > 1:
        text += f", {draws} noise draws of each training push"
    rest = from_rest(variant)
    differs = []
    if rest["feature_set"] != variant["feature_set"]:
        differs.append(f"{rest['feature_set']} features")
    if rest["calibration_groups"] != variant.get("calibration_groups"):
        differs.append(f"intervals from {CALIBRATION_FOLDS[rest['calibration_groups']]}")
    if differs:
        text += f"; on pushes that start in contact at rest, {' and '.join(differs)}"
    return text


def configurations(variants: dict[str, dict]) -> pd.DataFrame:
    """One row per configuration (variant name -> spec): its name, the report's label, the
    one-line description, whether it is the method's estimator, and the spec's learner,
    feature sets (with an impact, from rest), calibration groups from rest, log targets and noise
    draws."""
    rows = [
        {
            "configuration": name,
            "label": LABELS_OF.get(name, name),
            "description": describe(spec),
            "is_method": (spec["learner"], spec["feature_set"]) == METHOD,
            "learner": spec["learner"],
            "feature_set": spec["feature_set"],
            "feature_set_from_rest": from_rest(spec)["feature_set"],
            "calibration_groups_from_rest": from_rest(spec)["calibration_groups"],
            "log_targets": bool(spec.get("log_targets")),
            "noise_draws": int(spec.get("noise_draws", 1)),
        }
        for name, spec in variants.items()
    ]
    return pd.DataFrame(rows)
