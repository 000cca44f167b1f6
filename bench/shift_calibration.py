"""Intervals calibrated for a shift: random-fold residuals against folds that hold out whole groups.

    python bench/shift_calibration.py [--run RUN] [--engines /tmp/engine_transfer] [--cache /tmp/shiftcal]
    python bench/shift_calibration.py --run RUN --dataset sim --schemes random friction --no-engine

The 90 % intervals are split-conformal on out-of-fold residuals (evaluation.train_bundle). From
random folds (the paper protocol's) those are residuals of pushes on surfaces, μ levels and
objects the fold's model saw; a user's push is on a surface of its own. Here the same final
fit gets its intervals' residuals from these folds (protocols.group_calibration_folds), all else
equal (the speed groups, calibration_folds, min_calibration_pushes of the config), as
train_bundle's calibration_groups (config model.calibration_groups) sets them:

    random      the paper protocol's folds, as the workflow today
    surface     each fold holds out whole surfaces
    friction    each fold holds out a contiguous bin of μ levels
    object      each fold holds out whole objects
    engine      each fold holds out a whole engine (a set of one engine: the folds as random)
    engine+surface  each fold holds out one engine × surface, and its fit leaves out every push
                of that engine or that surface (one engine: as surface)

for the method's MORRF (config model) and the best configuration (config compare.best). Each
row gives, per output (mass, Izz, CoM x), the coverage (%) of the 90 % intervals and their mean
half-width (log ratio for M and Izz, mm for CoM x) on

    real        the real M-Cube sample's usable pushes (trained on RUN's --dataset, the stand-in
                mcube by default; sim: the cubes)
    in-domain   the dataset's own paper test pushes, with their binomial chance band
    engine      pybullet → MuJoCo: trained on bench/engine_transfer.py's pybullet stand-in (5 random
                folds, or the grouped ones), tested on every usable push of its MuJoCo twin

RUN is a workflow run's folder (its results/ are read: features/<dataset>/noise<noise>.h5,
<dataset>/pushes.h5, <dataset>/folds/paper.csv, and the real sample's noise-0 features and pushes);
its config/config.yaml sets the variants. The engine roots are bench/engine_transfer.py's,
simulated there if missing; their features are cached under --cache.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _variants import headline, starts_at_rest  # noqa: E402
from engine_transfer import feature_settings, ok_pushes, random_folds, simulated_store  # noqa: E402

from pushinertia import evaluation, metrics, protocols, store  # noqa: E402
from pushinertia.features import store_features  # noqa: E402
from pushinertia.mcube import standin  # noqa: E402
from pushinertia.metrics import LOG_SCALE  # noqa: E402
from pushinertia.model import Variant  # noqa: E402

PARAMETERS = ("mass", "inertia", "com_x")
SCHEMES = ("random", *protocols.CALIBRATION_GROUPS)
#: this bench's names of the headline configurations
LABELS = {"MORRF": "model", "best": "best"}


def variants(config: dict, from_rest: bool) -> dict[str, tuple[Variant, int | None]]:
    """name -> (Variant, calibration_folds) of the method's MORRF and the best configuration,
    as they fit pushes that start with an impact or (from_rest) in contact at rest."""
    found = headline(config, from_rest)
    return {label: (found[name].variant, found[name].calibration_folds) for label, name in LABELS.items()}


def scores(predictions: pd.DataFrame) -> dict:
    """Coverage (%) and mean half-width per output of a prediction frame with intervals."""
    covered = metrics.within(
        *(predictions[[f"{k}_{p}" for p in PARAMETERS]].to_numpy(float) for k in ("lo", "gt", "hi"))
    )
    out = {"n": len(predictions)}
    for j, p in enumerate(PARAMETERS):
        pred, hi = predictions[f"pred_{p}"].to_numpy(float), predictions[f"hi_{p}"].to_numpy(float)
        half = np.log(hi / pred) if p in LOG_SCALE else 1000 * (hi - pred)
        out[f"{p} cov"], out[f"{p} hw"] = 100 * covered[:, j].mean(), float(np.mean(half))
    return out


def groups_of(scheme: str) -> str | None:
    """train_bundle's calibration_groups of a scheme (None: the folds as given)."""
    return None if scheme == "random" else scheme


def standin_rows(run: Path, dataset: str, noise: str, config: dict, names, schemes) -> list[dict]:
    """Real-sample and in-domain scores of each variant × calibration scheme, trained on RUN's dataset."""
    root = run / "results"
    frame = store.read_frame(str(root / "features" / dataset / f"noise{noise}.h5"))
    pushes = store.read_store(str(root / dataset / "pushes.h5"), samples=False).pushes
    folds = pd.read_csv(root / dataset / "folds" / "paper.csv")
    real_frame = store.read_frame(str(root / "features" / "mcube_real_sample" / "noise0.h5"))
    real = store.read_store(str(root / "mcube_real_sample" / "pushes.h5"), samples=False).pushes
    real_ids = real.loc[real["push_id"].isin(real_frame["push_id"]) & (real["status"] == "ok"), "push_id"]
    test_ids = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
    model, seed = config["model"], config["seed"]
    rows = []
    for name, (variant, calibration) in variants(config, starts_at_rest(dataset)).items():
        for scheme in schemes if name in names else ():
            bundle, _ = evaluation.train_bundle(
                frame,
                pushes,
                folds,
                variant,
                1,
                seed,
                model["interval_coverage"],
                calibration,
                interval_groups=model["interval_groups"],
                min_calibration=model["min_calibration_pushes"],
                calibration_groups=groups_of(scheme),
            )
            real_preds = evaluation.predict_test(bundle, real_frame, real, real_ids)
            test_preds = evaluation.predict_test(bundle, frame, pushes, test_ids)
            row = {"variant": name, "calibration": scheme, "residuals": bundle.n_calibration}
            row |= {f"real {k}": v for k, v in scores(real_preds).items()}
            row |= {f"in-domain {k}": v for k, v in scores(test_preds).items()}
            rows.append(row)
            print(f"{dataset} {name} {scheme}: {bundle.n_calibration} residuals", flush=True)
    return rows


def engine_sets(engines: Path, cache: Path, n_pushes: int, seed: int, noise: float, config: dict) -> dict:
    """pushes and features of bench/engine_transfer.py's pybullet and MuJoCo stand-ins (cached)."""
    cache.mkdir(parents=True, exist_ok=True)
    sets = {}
    for engine in ("pybullet", "mujoco"):
        pushes_csv, features_h5 = cache / f"{engine}_pushes.csv", cache / f"{engine}_features.h5"
        if not features_h5.exists():
            built = simulated_store(engines / engine, n_pushes, seed, standin.SynthParams(engine=engine))
            ok_pushes(built).to_csv(pushes_csv, index=False)
            store.write_frame(features_h5, store_features(built, noise, feature_settings(config)))
        pushes = pd.read_csv(pushes_csv, keep_default_na=False)
        sets[engine] = {"pushes": pushes, "features": store.read_frame(str(features_h5))}
    return sets


def engine_rows(sets: dict, config: dict, seed: int, names, schemes) -> list[dict]:
    """pybullet → MuJoCo scores of each variant × calibration scheme (5 folds, all validated)."""
    train, test = sets["pybullet"], sets["mujoco"]
    folds = random_folds(train["pushes"], 5, seed)
    rows = []
    # the M-Cube plates in both engines (bench/engine_transfer.py): pushes from rest
    for name, (variant, _) in variants(config, True).items():
        for scheme in schemes if name in names else ():
            bundle, _ = evaluation.train_bundle(
                train["features"],
                train["pushes"],
                folds,
                variant,
                1,
                seed,
                config["model"]["interval_coverage"],
                None,
                interval_groups=config["model"]["interval_groups"],
                calibration_groups=groups_of(scheme),
            )
            preds = evaluation.predict_test(
                bundle, test["features"], test["pushes"], test["pushes"]["push_id"]
            )
            row = {"variant": name, "calibration": scheme}
            rows.append(row | {f"engine {k}": v for k, v in scores(preds).items()})
            print(f"engine {name} {scheme}: {bundle.n_calibration} residuals", flush=True)
    return rows


def main(args: argparse.Namespace) -> None:
    run, noise, out = args.run, args.noise, args.out
    config = yaml.safe_load((run / "config" / "config.yaml").read_text())
    table = pd.DataFrame(standin_rows(run, args.dataset, noise, config, args.variants, args.schemes))
    if args.engine:
        sets = engine_sets(args.engines, args.cache, args.pushes, 1, float(noise), config)
        engine = engine_rows(sets, config, config["seed"], args.variants, args.schemes)
        table = table.merge(pd.DataFrame(engine), on=["variant", "calibration"])
    if out:
        table.to_csv(out, index=False)
    n_test = int(table["in-domain n"].iat[0])
    lo, hi = metrics.chance_band(n_test, config["model"]["interval_coverage"])
    print(
        f"\ncoverage % / mean half-width (M, Izz: log ratio; CoM x: mm) of the 90 % intervals. real: "
        f"{int(table['real n'].iat[0])} usable real pushes; in-domain: {n_test} {args.dataset} test pushes "
        f"(chance band {lo:.1f}–{hi:.1f} %)"
        + (f"; engine: pybullet → MuJoCo, {int(table['engine n'].iat[0])} pushes" if args.engine else "")
        + "\n"
    )
    shown = table.drop(columns=[c for c in table if c.endswith(" n")])
    print(shown.to_string(index=False, float_format=lambda v: f"{v:.3f}" if abs(v) < 1 else f"{v:.1f}"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--run", type=Path, default=Path(__file__).resolve().parents[1])
    parser.add_argument("--engines", type=Path, default=Path("/tmp/engine_transfer"))
    parser.add_argument("--cache", type=Path, default=Path("/tmp/shiftcal"))
    parser.add_argument("--pushes", type=int, default=500, help="per engine, as bench/engine_transfer.py's")
    parser.add_argument("--noise", default="0.05")
    parser.add_argument("--dataset", default="mcube", help="the run's training set (mcube: the stand-in)")
    parser.add_argument("--schemes", nargs="+", choices=SCHEMES, default=list(SCHEMES))
    parser.add_argument("--variants", nargs="+", choices=["MORRF", "best"], default=["MORRF", "best"])
    parser.add_argument("--no-engine", dest="engine", action="store_false", help="skip pybullet → MuJoCo")
    parser.add_argument("--out", type=Path, help="the table as CSV")
    main(parser.parse_args())
