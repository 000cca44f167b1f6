"""What transfers: the wrench's level or its fluctuation within a window?

    python bench/wrench_spread.py [--run RUN] [--out wrench_spread.csv]

The method's window statistics give each signal's mean, std and RMS per window. For the wrench
(fx, fy, m) the std and RMS measure how the force fluctuates within a window: in a quasi-static
push that is the contact and the instrument (Bullet's step-to-step force, MuJoCo's soft onset,
the real rod's ringing and the surface's stick-slip), not the object, whose μMg and support
moment set the level. This bench fits each headline configuration (config model and
compare.best, bench/_variants.py) once on its feature set as configured and once with the
wrench's windows by their means only (feature_sets.Columns.without_spread: 18 columns fewer),
and, for the next step, with the onset scalars left out as well (ONSET: what the start of the
push reads, the start impulse and its ratios; a push that starts in contact at rest, as the
M-Cube protocol's do, has no impact there, and the engines' and the rig's onsets differ), and
scores mean |APD| (%) of mass and Izz, CoM y as MAE in mm, on

    in-domain   each dataset's paper split (fit on its non-test pushes, test on its test pushes):
                sim (the cubes), mcube (the stand-in), sim_plates_dr
    engine      sim_plates_dr's pushes of one engine predicted by a fit on the other's only, both
                ways, averaged (the heldout_engine protocol's two folds)
    real        the real sample's usable pushes (mcube_real_sample, noise 0) predicted by a fit on
                all of mcube's or of sim_plates_dr's pushes

RUN is a default run's folder (its results/: features/<dataset>/noise0.05.h5, <dataset>/pushes.h5,
<dataset>/folds/paper.csv, the real sample's noise-0 features and pushes); its
config/config.yaml sets the configurations. One seed, one fit per cell: differences of a point
or two are within a refit's spread. The real pushes only score; nothing is fitted to them.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import pandas as pd
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _variants import headline  # noqa: E402

from pushinertia import evaluation, feature_sets, metrics, store  # noqa: E402
from pushinertia.model import Regressor  # noqa: E402

NOISE = "0.05"
IN_DOMAIN = ("sim", "mcube", "sim_plates_dr")
REAL = "mcube_real_sample"
REAL_FROM = ("mcube", "sim_plates_dr")
SCORED = ("mass", "inertia", "com_y")
#: the set each configured one is compared on with its wrench whole and by means only
WHOLE = {"physics_wrench_means": "physics"}
#: the physics scalars read from the start of the push
ONSET = tuple(f"phys_{name}" for name in feature_sets.ONSET_SCALARS)
#: the feature variants compared: (label, the wrench by its means only, the ONSET scalars left out)
WRENCH = (("all", False, False), ("means", True, False), ("means, no onset", True, True))


def load(results: Path, dataset: str, noise: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(features, pushes) of a dataset's usable pushes, indexed by push_id in the same order."""
    frame = store.read_frame(results / "features" / dataset / f"noise{noise}.h5").set_index("push_id")
    pushes = store.read_store(results / dataset / "pushes.h5", samples=False).pushes.set_index("push_id")
    pushes = pushes.loc[pushes.index.intersection(frame.index)]
    return frame.loc[pushes.index], pushes


def columns(names: list[str], feature_set: str, means_only: bool, no_onset: bool = False) -> list[str]:
    """The configured set's columns, or the same with the wrench's windows by their means only
    (and without the ONSET scalars)."""
    chosen = feature_sets.select(names, feature_set)
    if means_only:
        kept = feature_sets.Columns(chosen, chosen, []).without_spread(feature_sets.FORCE_SIGNALS)
        chosen = [c for c in chosen if c in set(kept)]
    return [c for c in chosen if not (no_onset and c in ONSET)]


def score(variant, train: tuple, test: tuple, cols: list[str]) -> dict[str, float]:
    """Mean |APD| (%) of mass and Izz, CoM y MAE (mm), of one fit on `train` predicting `test`."""
    (xf, xp), (tf, tp) = train, test
    params = variant.parameters
    fit_y = evaluation.targets(xp.reset_index(), xp.index, params)
    model = Regressor(variant, 2, 0).fit(xf[cols].to_numpy(float), fit_y)
    pred = model.predict(tf[cols].to_numpy(float))
    pushes = tp.reset_index()
    truth = evaluation.targets(pushes, tp.index, params)
    stats = metrics.summarize(
        evaluation.prediction_frame(tp.index, params, truth, pred, None, None, pushes), by=[]
    ).set_index("parameter")
    # as the report's tables: mean |APD| for M and Izz, the MAE (mm) for CoM y
    return {p: float(stats.loc[p, "mae" if p == "com_y" else "mean_abs_apd_pct"]) for p in SCORED}


def rows(results: Path, config: dict):
    data = {d: load(results, d, NOISE) for d in {*IN_DOMAIN, *REAL_FROM}}
    real = load(results, REAL, "0")
    for label, head in headline(config).items():
        variant = dataclasses.replace(
            head.variant, feature_set=WHOLE.get(head.variant.feature_set, head.variant.feature_set)
        )
        names = list(data["sim"][0].columns)
        for wrench, means_only, no_onset in WRENCH:
            if no_onset and not set(ONSET) & set(feature_sets.select(names, variant.feature_set)):
                continue  # a set without the physics scalars has no onset to leave out
            cols = columns(names, variant.feature_set, means_only, no_onset)
            what = {"configuration": label, "features": variant.feature_set, "wrench": wrench}
            for dataset in IN_DOMAIN:
                frame, pushes = data[dataset]
                folds = pd.read_csv(results / dataset / "folds" / "paper.csv").set_index("push_id")
                test = (folds.loc[pushes.index, "role"] == "test").to_numpy()
                got = score(variant, (frame[~test], pushes[~test]), (frame[test], pushes[test]), cols)
                yield {**what, "test": f"{dataset} paper split", **got}
            frame, pushes = data["sim_plates_dr"]
            both = []
            for a, b in (("pybullet", "mujoco"), ("mujoco", "pybullet")):
                tr, te = (pushes["engine"] == a).to_numpy(), (pushes["engine"] == b).to_numpy()
                both.append(score(variant, (frame[tr], pushes[tr]), (frame[te], pushes[te]), cols))
            yield {
                **what,
                "test": "sim_plates_dr, one engine → the other",
                **pd.DataFrame(both).mean().to_dict(),
            }
            for source in REAL_FROM:
                got = score(variant, data[source], real, cols)
                yield {**what, "test": f"{source} → {REAL} ({len(real[1])} pushes)", **got}
            print(f"{label}, wrench {wrench}: done", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--run", type=Path, default=Path("."), help="a default run's folder (its results/)")
    parser.add_argument("--out", type=Path, help="write the table as CSV too")
    args = parser.parse_args()
    config = yaml.safe_load((args.run / "config" / "config.yaml").read_text())
    table = pd.DataFrame(list(rows(args.run / "results", config)))
    if args.out:
        table.to_csv(args.out, index=False)
    wide = table.pivot_table(
        index=["test"], columns=["configuration", "wrench"], values=list(SCORED), sort=False
    )
    print(wide.round(2).to_markdown())


if __name__ == "__main__":
    main()
