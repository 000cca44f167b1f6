"""The out-of-domain flag, measured: how often it fires on in-domain pushes, and on pushes a model
cannot serve (real M-Cube recordings, the other engine's pushes).

    python bench/domain_flags.py [--cache /tmp/domain-bench] [--sim-pushes 3000] [--standin-pushes 2000]
    python bench/domain_flags.py --run .        # also a workflow run's predictions (results/)

Builds once into --cache (bench/_domain_data.py): the same random sample of the default plan
pushed in pybullet and in MuJoCo, the M-Cube stand-in, and the real sample as the workflow
reads it. Features at noise 0.05 (the real pushes as recorded, noise 0). Then for each training
set (pybullet cubes, MuJoCo cubes, the stand-in) and each headline configuration (the method's
MORRF on paper72, the best configuration on the physics features, with the default config's
learner blocks), split and folded as the workflow does:

1. in-domain: the training set's pushes in 5 outer folds, the domain score fitted on four
   (its threshold from their 10 inner folds, as train_bundle sets it) flags the fifth: the
   share flagged over all pushes beside the stated share and its binomial band;
2. off-domain: a bundle trained by evaluation.train_bundle predicts every other set; per set
   the share flagged and the 90 % mass interval's coverage over all pushes and the unflagged;
3. the alternatives: the same in-domain and off-domain shares for a k-nearest-neighbour
   distance (k = 5, same standard scores, same out-of-fold threshold) and for the Mahalanobis
   distance without the asinh squash;
4. cost: fit_domain's time at paper scale (36,000 pushes, 10 folds) against the training's.

With --run, the flagged share and coverage of every prediction file of a workflow run
(results/evaluations/**/noise*.csv with an out_of_domain column): the paper protocol's test
pushes and the cross-tests.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from _domain_data import stores
from _variants import headline
from scipy.stats import binom
from sklearn.neighbors import NearestNeighbors

from pushinertia import domain, evaluation, feature_sets, features, protocols, split, store
from pushinertia.model import Variant

CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
NOISE = 0.05
OUTER_FOLDS = 5


def _config() -> dict:
    return yaml.safe_load(CONFIG.read_text())


def variants(config: dict, from_rest: bool) -> dict[str, tuple[Variant, int | None]]:
    """The headline configurations (model, best) and their calibration folds, as the workflow's
    (from_rest: as they fit pushes that start in contact at rest, the stand-in's)."""
    return {name: (h.variant, h.calibration_folds) for name, h in headline(config, from_rest).items()}


def feature_frames(paths: dict[str, Path], cache: Path) -> dict[str, tuple[pd.DataFrame, pd.DataFrame]]:
    """name -> (features, pushes) of each set, the features cached beside the stores."""
    out = {}
    for name, path in paths.items():
        pushes = store.read_store(path, samples=False).pushes
        cached = cache / f"{name}_features.h5"
        if not cached.exists():
            level = 0.0 if name == "real" else NOISE
            store.write_frame(cached, features.store_features(store.read_store(path), level))
        out[name] = (store.read_frame(cached), pushes)
    return out


def folds_of(frame: pd.DataFrame, pushes: pd.DataFrame, config: dict) -> pd.DataFrame:
    """The paper protocol's roles and folds of a set's usable pushes, as rule protocol_folds."""
    s = config["split"]
    usable = pushes[pushes["push_id"].isin(frame["push_id"])]
    splits = split.split_pushes(
        usable, s["test_fraction"], s["extreme_levels"], s["extreme_fraction_per_level"], s["folds"], 0
    )
    return protocols.protocol_folds(splits, usable, "paper", 5, 0)


class Knn:
    """The alternative score: distance to the k-th nearest training push in the same squashed
    standard scores (the whole training cloud kept)."""

    def __init__(self, X: np.ndarray, k: int = 5):
        self.center, self.scale = domain.robust_scale(X)
        self.k = k
        self.nn = NearestNeighbors(n_neighbors=k).fit(self._z(X))

    def _z(self, X):
        return np.arcsinh((X - self.center) / self.scale)

    def score(self, X, exclude_self: bool = False) -> np.ndarray:
        dist, _ = self.nn.kneighbors(self._z(X), n_neighbors=self.k + exclude_self)
        return dist[:, -1]


class Raw:
    """The alternative score: the Mahalanobis distance of the standard scores, unsquashed."""

    def __init__(self, X: np.ndarray):
        from sklearn.covariance import ledoit_wolf

        self.center, self.scale = domain.robust_scale(X)
        cov, _ = ledoit_wolf((X - self.center) / self.scale)
        self.precision = np.linalg.pinv(cov, hermitian=True)

    def score(self, X) -> np.ndarray:
        Z = (X - self.center) / self.scale
        return np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", Z, self.precision, Z), 0))


def fit_alternative(kind, X: np.ndarray, folds: np.ndarray, share: float):
    """(score object, threshold) of an alternative score, its threshold out of fold as fit_domain's."""
    oof = np.concatenate([kind(X[folds != k]).score(X[folds == k]) for k in np.unique(folds)])
    return kind(X), float(np.sort(oof)[domain.threshold_rank(len(oof), share) - 1])


METHODS = {
    "mahalanobis (asinh)": None,  # domain.fit_domain, as shipped
    "mahalanobis (no squash)": Raw,
    "knn k=5": Knn,
}


def _fit(method: str, X: np.ndarray, folds: np.ndarray):
    """(score function, threshold) of a method fitted on X with its out-of-fold threshold."""
    if METHODS[method] is None:
        fitted = domain.fit_domain(X, folds)
        return fitted.score, fitted.threshold
    scorer, threshold = fit_alternative(METHODS[method], X, folds, domain.FLAG_SHARE)
    return scorer.score, threshold


def in_domain_share(method: str, X: np.ndarray, seed: int = 0) -> tuple[int, int]:
    """(flagged, pushes): each outer fold flagged by the score fitted on the other four."""
    outer = np.random.default_rng(seed).permutation(len(X)) % OUTER_FOLDS
    flagged = 0
    for k in range(OUTER_FOLDS):
        inner = np.random.default_rng(seed + 1 + k).permutation((outer != k).sum()) % 10
        score, threshold = _fit(method, X[outer != k], inner)
        flagged += int((~(score(X[outer == k]) <= threshold)).sum())
    return flagged, len(X)


def band(n: int, share: float) -> str:
    lo, hi = binom.ppf([0.025, 0.975], n, share)
    return f"{100 * lo / n:.1f}–{100 * hi / n:.1f}"


def coverage_rows(bundle, name: str, sets, trains_on: str) -> list[dict]:
    rows = []
    for tests_on, (frame, pushes) in sets.items():
        if tests_on == trains_on:
            continue
        preds = evaluation.predict_test(bundle, frame, pushes, frame["push_id"].to_numpy())
        flags = preds["out_of_domain"].to_numpy(dtype=bool)
        covered = (preds["gt_mass"] >= preds["lo_mass"]) & (preds["gt_mass"] <= preds["hi_mass"])
        rows.append(
            {
                "trains_on": trains_on,
                "configuration": name,
                "tests_on": tests_on,
                "n": len(preds),
                "flagged_pct": 100 * flags.mean(),
                "mass_coverage_pct": 100 * covered.mean(),
                "mass_coverage_unflagged_pct": 100 * covered[~flags].mean() if (~flags).any() else np.nan,
                "median_score_over_threshold": float(
                    np.median(preds["domain_score"]) / bundle.domain.threshold
                ),
            }
        )
    return rows


def off_domain_shares(method: str, X: np.ndarray, folds: np.ndarray, others: dict) -> dict[str, float]:
    score, threshold = _fit(method, X, folds)
    return {name: 100 * float((~(score(Y) <= threshold)).mean()) for name, Y in others.items()}


def paper_scale_cost(X: np.ndarray, n: int = 36000) -> float:
    """fit_domain's seconds on n pushes (X's rows drawn with replacement, jittered), 10 folds."""
    rng = np.random.default_rng(0)
    big = X[rng.integers(len(X), size=n)] * (1 + 0.01 * rng.standard_normal((n, X.shape[1])))
    began = time.perf_counter()
    domain.fit_domain(big, np.arange(n) % 10)
    return time.perf_counter() - began


def run_predictions(run: Path) -> pd.DataFrame:
    """The flagged share and mass coverage of every prediction file of a workflow run."""
    rows = []
    for path in sorted((run / "results" / "evaluations").glob("**/noise*.csv")):
        frame = pd.read_csv(path)
        if "out_of_domain" not in frame or frame["out_of_domain"].isna().any():
            continue
        flags = frame["out_of_domain"].astype(bool).to_numpy()
        covered = ((frame["gt_mass"] >= frame["lo_mass"]) & (frame["gt_mass"] <= frame["hi_mass"])).to_numpy()
        rows.append(
            {
                "file": str(path.relative_to(run / "results" / "evaluations")),
                "n": len(frame),
                "flagged": int(flags.sum()),
                "flagged_pct": 100 * flags.mean(),
                "mass_coverage_pct": 100 * covered.mean(),
                "mass_coverage_unflagged_pct": 100 * covered[~flags].mean() if (~flags).any() else np.nan,
            }
        )
    return pd.DataFrame(rows)


def main(cache: Path, n_sim: int, n_standin: int, run: Path | None) -> None:
    pd.set_option("display.width", 200)
    config = _config()
    sets = feature_frames(stores(cache, n_sim, n_standin), cache)
    print("sets (usable pushes):", {k: len(f) for k, (f, _) in sets.items()})
    share = domain.FLAG_SHARE
    in_rows, off_rows, cover_rows, cost = [], [], [], {}
    for trains_on in ("sim_pybullet", "sim_mujoco", "standin"):
        frame, pushes = sets[trains_on]
        folds = folds_of(frame, pushes, config)
        for name, (variant, calibration_folds) in variants(config, trains_on == "standin").items():
            columns = feature_sets.select(list(frame.columns), variant.feature_set)
            trainable = folds.loc[folds["role"] != "test", "push_id"]
            X = evaluation.design(frame, trainable, columns)
            inner = folds.loc[folds["role"] != "test", "fold"].to_numpy()
            others = {
                k: evaluation.design(f, f["push_id"], columns) for k, (f, _) in sets.items() if k != trains_on
            }
            for method in METHODS:
                flagged, n = in_domain_share(method, evaluation.design(frame, frame["push_id"], columns))
                in_rows.append(
                    {
                        "trains_on": trains_on,
                        "features": variant.feature_set,
                        "method": method,
                        "n": n,
                        "flagged_pct": 100 * flagged / n,
                        "band_95": band(n, share),
                    }
                )
                off_rows.append(
                    {"trains_on": trains_on, "features": variant.feature_set, "method": method}
                    | off_domain_shares(method, X, inner, others)
                )
            began = time.perf_counter()
            bundle, _ = evaluation.train_bundle(
                frame,
                pushes,
                folds,
                variant,
                1,
                0,
                0.9,
                calibration_folds,
                interval_groups=4,
                min_calibration=1000,
            )
            cost[(trains_on, name)] = (time.perf_counter() - began, bundle.domain.fit_s)
            test = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
            paper = evaluation.predict_test(bundle, frame, pushes, test)
            cover_rows.append(
                {
                    "trains_on": trains_on,
                    "configuration": name,
                    "tests_on": f"{trains_on} (paper test)",
                    "n": len(paper),
                    "flagged_pct": 100 * paper["out_of_domain"].to_numpy(dtype=bool).mean(),
                }
            )
            cover_rows += coverage_rows(bundle, name, sets, trains_on)
    fmt = {"float_format": lambda v: f"{v:.1f}", "index": False}
    print(f"\n1. in-domain pushes flagged (stated share {share:.0%}; 95 % binomial band), 5 outer folds:")
    print(pd.DataFrame(in_rows).to_string(**fmt))
    print("\n2. pushes of the other sets flagged (%), by the score fitted on the training set's pushes:")
    print(pd.DataFrame(off_rows).to_string(**fmt))
    print("\n3. trained bundles (train_bundle): flagged share and the 90 % mass interval's coverage (%):")
    print(pd.DataFrame(cover_rows).to_string(**fmt))
    print("\n4. cost: train_bundle's seconds, and of them the domain score's:")
    for (trains_on, name), (total, fit_s) in cost.items():
        print(
            f"  {trains_on:<13} {name:<6} {total:7.1f} s, domain {fit_s:.2f} s ({100 * fit_s / total:.1f} %)"
        )
    X = evaluation.design(
        sets["sim_pybullet"][0], sets["sim_pybullet"][0]["push_id"], features.FeatureSettings().names
    )
    print(
        f"  fit_domain at paper scale (36,000 pushes × {X.shape[1]} features, 10 folds): "
        f"{paper_scale_cost(X):.1f} s"
    )
    if run is not None:
        print(f"\n5. the workflow run at {run}: flagged share and mass coverage of its predictions:")
        print(run_predictions(run).to_string(**fmt))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--cache", type=Path, default=Path("/tmp/domain-bench"))
    parser.add_argument("--sim-pushes", type=int, default=3000)
    parser.add_argument("--standin-pushes", type=int, default=2000)
    parser.add_argument("--run", type=Path, default=None, help="a workflow run's folder (holding results/)")
    args = parser.parse_args()
    main(args.cache, args.sim_pushes, args.standin_pushes, args.run)
