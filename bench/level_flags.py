"""The coverage per held-out level beside its out-of-domain flags, from a workflow run's files.

    python bench/level_flags.py --run /path/to/run [--config config/config.yaml] [--noise 0.05]
    python bench/level_flags.py --sample /tmp/domain-bench    # bench/domain_flags.py's cache

For every dataset of the run with heldout_friction or heldout_mass predictions of the best
configuration (results/evaluations/<dataset>/<protocol>/best/noise<noise>.csv): each push's
flag as rule evaluate sets it (evaluation.fold_domains on the run's features and
protocol folds, with the config's seed and the best configuration's feature set), or the
predictions' own out_of_domain column where the run wrote one (where the run has its folds and
features but no predictions yet, the flagged share per level alone); then per held-out level and
output the coverage, the flagged share, the coverage of the unflagged pushes and the verdict
against resources/accuracy_targets.csv (checks.coverage.level_summary, as the report shows it).
Reads the run's files only, fits no model: the domain score's fits are the whole cost.

With --sample, no run: bench/domain_flags.py's pybullet sample of the default plan (its cache,
noise 0.05 features) under heldout_friction and heldout_mass, the best configuration of the
config fitted fold by fold by evaluation.heldout as rule evaluate fits it (one job's thread),
with each level's median domain score and median predicted / true mass.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from _variants import headline, starts_at_rest

from pushinertia import evaluation, feature_sets, protocols, split, store
from pushinertia.checks import coverage
from pushinertia.stages.results import HELD_OUT_LEVEL, coverage_rows

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ROOT / "resources" / "accuracy_targets.csv"
CONFIG = ROOT / "config" / "config.yaml"


def fold_flags(run: Path, dataset: str, protocol: str, noise: float, config: dict) -> pd.DataFrame:
    """push_id, the held-out level, domain_score and out_of_domain of each held-out push, as rule
    evaluate sets them (evaluation.fold_domains), from the run's features and protocol folds."""
    root = run / "results"
    frame = store.read_frame(str(root / "features" / dataset / f"noise{noise}.h5"))
    folds = pd.read_csv(root / dataset / "folds" / f"{protocol}.csv")
    best = headline(config, from_rest=starts_at_rest(dataset))["best"].variant
    columns = feature_sets.select(list(frame.columns), best.feature_set)
    ids = folds["push_id"].to_numpy()
    X = evaluation.design(frame, ids, columns)
    role, fold = folds["role"].to_numpy(), folds["fold"].to_numpy(dtype=int)
    began = time.perf_counter()
    score, flag, seconds = evaluation.fold_domains(
        X, role, fold, np.unique(fold[role == "cv"]), config["seed"]
    )
    print(
        f"{dataset} {protocol}: {len(seconds)} folds' domain scores in {time.perf_counter() - began:.1f} s "
        f"({X.shape[0]} pushes × {X.shape[1]} features)"
    )
    flags = pd.DataFrame({"push_id": ids, "domain_score": score, "out_of_domain": flag})[role == "cv"]
    pushes = store.read_store(str(root / dataset / "pushes.h5"), samples=False).pushes
    level = pushes.set_index("push_id").loc[flags["push_id"], HELD_OUT_LEVEL[protocol]].to_numpy()
    return flags.assign(held_out=level)


def flagged_predictions(run: Path, dataset: str, protocol: str, noise: float, config: dict) -> pd.DataFrame:
    """The best configuration's held-out predictions with each push's domain score and flag."""
    path = run / "results" / "evaluations" / dataset / protocol / "best" / f"noise{noise}.csv"
    preds = pd.read_csv(path)
    if "out_of_domain" in preds:
        return preds
    flags = fold_flags(run, dataset, protocol, noise, config).drop(columns="held_out")
    return preds.merge(flags, on="push_id", how="left", validate="one_to_one")


def level_table(preds: pd.DataFrame, protocol: str) -> pd.DataFrame:
    """coverage_by's rows of one prediction frame (by level), as the rule writes them."""
    frame = preds.assign(held_out=preds[HELD_OUT_LEVEL[protocol]])
    return coverage_rows(frame, {"protocol": protocol, "configuration": "best"}, "level")


def sample_tables(cache: Path, config: dict) -> list[pd.DataFrame]:
    """coverage_by's level rows of the best configuration on the cached pybullet sample."""
    pushes = store.read_store(str(cache / "sim_pybullet.h5"), samples=False).pushes
    frame = store.read_frame(str(cache / "sim_pybullet_features.h5"))
    pushes = pushes[pushes["push_id"].isin(frame["push_id"]) & (pushes["status"] == "ok")]
    pushes = pushes.assign(dataset="sim")  # the default plan's cubes, as dataset sim: its targets
    s, model = config["split"], config["model"]
    splits = split.split_pushes(
        pushes,
        s["test_fraction"],
        s["extreme_levels"],
        s["extreme_fraction_per_level"],
        s["folds"],
        config["seed"],
    )
    variant = headline(config)["best"].variant
    tables = []
    for protocol in HELD_OUT_LEVEL:
        folds = protocols.protocol_folds(
            splits, pushes, protocol, config["compare"]["heldout_folds"], config["seed"]
        )
        began = time.perf_counter()
        preds, _ = evaluation.heldout(
            frame,
            pushes,
            folds,
            variant,
            1,
            config["seed"],
            model["interval_coverage"],
            None,
            model["interval_groups"],
        )
        print(f"sample {protocol}: {len(preds)} pushes predicted in {time.perf_counter() - began:.0f} s")
        # whether a level's features or its answer moved: its median score, its mass reading
        level = preds.assign(mass_ratio=preds["pred_mass"] / preds["gt_mass"]).groupby(
            HELD_OUT_LEVEL[protocol]
        )
        print(level[["domain_score", "mass_ratio"]].median().round(3).to_string())
        tables.append(level_table(preds.assign(noise_level=0.05), protocol))
    return tables


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--run", type=Path, help="a workflow run's folder (holding results/)")
    source.add_argument("--sample", type=Path, help="bench/domain_flags.py's cache folder")
    parser.add_argument("--config", type=Path, help="its config (default: <run>/config/config.yaml)")
    parser.add_argument("--noise", type=float, default=0.05)
    args = parser.parse_args()
    default = args.run / "config" / "config.yaml" if args.run else CONFIG
    config = yaml.safe_load((args.config or default).read_text())
    rows = sample_tables(args.sample, config) if args.sample else []
    for dataset in config["datasets"] if args.run else []:
        for protocol in HELD_OUT_LEVEL:
            root = args.run / "results"
            if (root / "evaluations" / dataset / protocol / "best" / f"noise{args.noise}.csv").exists():
                rows.append(
                    level_table(
                        flagged_predictions(args.run, dataset, protocol, args.noise, config), protocol
                    )
                )
            elif (root / dataset / "folds" / f"{protocol}.csv").exists() and (
                root / "features" / dataset / f"noise{args.noise}.h5"
            ).exists():  # no predictions yet: the flags alone
                flags = fold_flags(args.run, dataset, protocol, args.noise, config)
                shares = flags.groupby("held_out")["out_of_domain"].agg(pushes="size", flagged_pct="mean")
                print(f"{dataset} {protocol} (no predictions yet), flagged per held-out level:")
                print(shares.assign(flagged_pct=100 * shares["flagged_pct"]).round(1).to_string())
    if not rows:
        raise SystemExit(f"no held-out-level predictions of the best configuration under {args.run}")
    summary = coverage.level_summary(pd.concat(rows, ignore_index=True), pd.read_csv(TARGETS))
    shown = ["dataset", "protocol", "held_out", "parameter", "n_test", "coverage_pct", "flagged_pct"]
    shown += ["coverage_unflagged_pct", "met", "met_by"]
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        pct = ["coverage_pct", "flagged_pct", "coverage_unflagged_pct"]
        print(summary[shown].round({c: 1 for c in pct} | {"held_out": 4}).to_string(index=False))
    levels = coverage.judged_levels(summary)
    print(
        f"\n{int(levels['met'].sum())} of {len(levels)} levels met for every output, "
        f"{int(levels['by_flags'].sum())} of them by their flags"
    )
    for r in levels[~levels["met"]].itertuples(index=False):
        print(
            f"  missed: {r.dataset} {r.protocol} {r.held_out:g} ({r.flagged_pct:.1f} % flagged): {r.missed}"
        )


if __name__ == "__main__":
    main()
