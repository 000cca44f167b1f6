"""The headline configurations (the method's MORRF, the best configuration) of a config as the
workflow builds them (workflow/rules/common.smk, `variant_spec`), for the bench scripts: one
place, so that a config key reaches every bench alike."""

from __future__ import annotations

from dataclasses import dataclass

from pushinertia.model import Variant


@dataclass(frozen=True)
class Headline:
    """A configuration as the workflow trains it: its Variant and how its intervals calibrate."""

    variant: Variant
    calibration_folds: int | None
    calibration_groups: str | None


def headline(config: dict) -> dict[str, Headline]:
    """ "model" and "best" of a parsed config/config.yaml, each as its Headline."""
    model, best = config["model"], config["compare"]["best"]
    blocks = model["learners"]

    def build(learner: str, feature_set: str, log_targets: bool, spec: dict) -> Headline:
        params = dict(blocks.get(learner) or {})  # no block: the learner class's defaults
        variant = Variant(learner, params, feature_set, log_targets, model["friction_output"])
        return Headline(variant, spec["calibration_folds"], spec.get("calibration_groups"))

    return {
        "model": build(model["learner"], config["features"]["set"], model["log_targets"], model),
        "best": build(best["learner"], best["features"], best["log_targets"], best),
    }
