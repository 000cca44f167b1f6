"""The default config's push plan, sampled: the pushes the benchmarks time."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import yaml

from pushinertia import profiles

CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"


def paper_plan(n_pushes: int, seed: int = 0) -> pd.DataFrame:
    """n_pushes of config/config.yaml's plan (cube grid × push profiles), drawn at random."""
    config = yaml.safe_load(CONFIG.read_text())
    return profiles.plan_sample(config["cube_grid"], config["push_profiles"], n_pushes, seed)
