"""Engine transfer on the M-Cube plates: one engine's stand-in against the domain-randomised mix.

Simulates the same stand-in plan (mcube.standin.synth_plan, the recorded protocol) in pybullet
and in MuJoCo, and a plan twice as long domain-randomised (SynthParams.randomise: each push's engine and rod
friction drawn); reads each back with the M-Cube reader (mcube.ingest.build_group) and fits the
best configuration's learner (config compare.best: lightgbm, physics features, log targets,
the learner block of config/config.yaml) at compare's noise level. Prints, per row, mass, Izz
and CoM x mean |APD| and the 90 % intervals' coverage of the pushes predicted:

    pybullet → mujoco      trained on every pybullet push, tested on every MuJoCo push (and back);
                           the intervals from the training set's own out-of-fold residuals
    heldout_engine         the randomised mix, each engine's pushes predicted by a model trained
                           on the other's only (protocols.protocol_folds "heldout_engine")
    the constant guess     heldout_engine's folds, the training pushes' mean (model "constant")
    within the mix         the randomised mix in random folds (both engines in training)

    python bench/engine_transfer.py [--pushes 500] [--out /tmp/engine_transfer]

The simulated roots are kept under --out and reused when there.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from _variants import headline

from pushinertia import evaluation, metrics, protocols
from pushinertia.features import FeatureSettings, store_features
from pushinertia.mcube import standin
from pushinertia.mcube.ingest import IngestSettings, build_group
from pushinertia.mcube.protocol import GROUPS
from pushinertia.model import Variant
from pushinertia.store import merge_stores

CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
PARAMETERS = ("mass", "inertia", "com_x")
COVERAGE = 0.9


def simulated_store(root: Path, n_pushes: int, seed: int, params: standin.SynthParams):
    """The stand-in of n_pushes under root (simulated unless already there), as a push store."""
    if not (root / "engines.csv").is_file():
        standin.synthesize(root, n_pushes, seed, params=params)
    stores = [build_group(root, g, IngestSettings(), dataset="sim_plates")[0] for g in range(len(GROUPS))]
    return merge_stores([s for s in stores if len(s)])


def best_variant(config: dict) -> Variant:
    """The best configuration as it fits the M-Cube plates (pushes that start at rest)."""
    return headline(config, from_rest=True)["best"].variant


def ok_pushes(store) -> pd.DataFrame:
    return store.pushes[store.pushes["status"] == "ok"].reset_index(drop=True)


def random_folds(pushes: pd.DataFrame, n_folds: int, seed: int) -> pd.DataFrame:
    fold = np.random.default_rng(seed).permutation(len(pushes)) % n_folds
    return pd.DataFrame({"push_id": pushes["push_id"].to_numpy(), "role": "cv", "fold": fold})


def transfer(train, test, variant: Variant, seed: int, groups: int) -> pd.DataFrame:
    """Predictions of every usable test push by a model fitted on every usable training push."""
    train_pushes, test_pushes = ok_pushes(train["store"]), ok_pushes(test["store"])
    folds = random_folds(train_pushes, 5, seed)
    bundle, _ = evaluation.train_bundle(
        train["features"], train_pushes, folds, variant, 1, seed, COVERAGE, 5, interval_groups=groups
    )
    return evaluation.predict_test(bundle, test["features"], test_pushes, test_pushes["push_id"])


def row(name: str, predictions: pd.DataFrame) -> dict:
    table = metrics.summarize(predictions, []).set_index("parameter")
    out = {"trained → tested": name, "pushes": len(predictions)}
    for p in PARAMETERS:
        out[f"{p} |APD| %"] = table.loc[p, "mean_abs_apd_pct"]
        out[f"{p} covered %"] = table.loc[p, "coverage_pct"]
    return out


def feature_settings(config: dict) -> FeatureSettings:
    """The features as config's `features` and `signals` sections make them in the workflow."""
    features, signals = config["features"], config["signals"]
    return FeatureSettings(
        windows=features["windows"],
        statistics=tuple(features["statistics"]),
        savgol_window_s=signals["savgol_window_s"],
        savgol_polyorder=signals["savgol_polyorder"],
        **features["physics"],
    )


def main(n_pushes: int, out: Path, seed: int) -> None:
    config = yaml.safe_load(CONFIG.read_text())
    variant = best_variant(config)
    groups = config["model"]["interval_groups"]  # the intervals' speed groups, as the workflow's
    noise = float(config["compare"]["noise_levels"][0])
    settings = feature_settings(config)
    sets = {}
    # the randomised mix twice as large, so that each engine's half is as large as one engine's set
    for name, n, params in (
        ("pybullet", n_pushes, standin.SynthParams(engine="pybullet")),
        ("mujoco", n_pushes, standin.SynthParams(engine="mujoco")),
        ("randomised", 2 * n_pushes, standin.SynthParams(randomise=True)),
    ):
        store = simulated_store(out / name, n, seed, params)
        sets[name] = {"store": store, "features": store_features(store, noise, settings)}
        counts = ok_pushes(store)["engine"].value_counts().to_dict()
        print(f"{name}: {len(store)} pushes, usable per engine {counts}", flush=True)
    rows = [
        row("pybullet → mujoco", transfer(sets["pybullet"], sets["mujoco"], variant, seed, groups)),
        row("mujoco → pybullet", transfer(sets["mujoco"], sets["pybullet"], variant, seed, groups)),
    ]
    mix = sets["randomised"]
    pushes = ok_pushes(mix["store"])
    split = pd.DataFrame({"push_id": pushes["push_id"]})
    folds = protocols.protocol_folds(split, pushes, "heldout_engine", 0, seed)
    held, _ = evaluation.heldout(
        mix["features"], pushes, folds, variant, 1, seed, COVERAGE, interval_groups=groups
    )
    held["engine"] = pushes.set_index("push_id").loc[held["push_id"], "engine"].to_numpy()
    for engine, part in held.groupby("engine"):
        rows.append(row(f"randomised, heldout_engine: {engine} held out", part))
    rows.append(row("randomised, heldout_engine: both", held))
    constant = Variant("constant", {}, variant.feature_set, variant.log_targets)
    guess, _ = evaluation.heldout(
        mix["features"], pushes, folds, constant, 1, seed, COVERAGE, interval_groups=groups
    )
    rows.append(row("randomised, heldout_engine: the constant guess", guess))
    within, _ = evaluation.heldout(
        mix["features"],
        pushes,
        random_folds(pushes, 5, seed),
        variant,
        1,
        seed,
        COVERAGE,
        interval_groups=groups,
    )
    rows.append(row("randomised, within the mix (5 random folds)", within))
    print(pd.DataFrame(rows).to_string(index=False, float_format=lambda v: f"{v:.1f}"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--pushes", type=int, default=500)
    parser.add_argument("--out", type=Path, default=Path("/tmp/engine_transfer"))
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    main(args.pushes, args.out, args.seed)
