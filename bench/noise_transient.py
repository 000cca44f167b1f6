"""Where sensor noise costs the best configuration its accuracy: the contact transient.

    python bench/noise_transient.py [results] [--dataset sim] [--low 0.05] [--high 0.12]
                                    [--samples 2] [--starts K ...] [--out noise_transient.csv]

At a constant pushing speed the mass shows, free of μ, only in the start impulse, which lies in
the first samples of the wrench at 100 Hz. This refits the run's best configuration (its model
card's variant, feature settings and seed) on the paper protocol's training pushes, final fit
only, with the noise of each push at one level but the first `--samples` samples of the wrench
(fx, fy, m) at another, and scores its test pushes as Table I does. Each plan draws the random
numbers of the workflow's features at its base level (noise.noise_rng); a plan at one level
throughout is checked against the run's own features file, to the bit.

--starts K adds, at both levels, a push whose transient carries the noise of K independent
readings averaged (its level over √K): what a protocol that restarts the push K times could at
best give a learner that averages the K impulses. It emulates only that averaging, not the
pauses and restarts themselves, so it bounds such a protocol from above.

Takes about 40 s per plan on 2 cores at paper scale.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from pushinertia import card as cards
from pushinertia import evaluation, metrics, store
from pushinertia.features import FeatureSettings, push_signals, signal_features
from pushinertia.model_file import MODEL_SUFFIX, load_bundle
from pushinertia.noise import add_noise_rows, noise_rng
from pushinertia.signals import SIGNALS, tracked_centre

WRENCH = [SIGNALS.index(s) for s in ("fx", "fy", "m")]
FX = [SIGNALS.index("fx")]
_STORE: store.PushStore | None = None


def plans(low: float, high: float, starts: tuple[int, ...] = ()) -> list[tuple[str, float, float, list[int]]]:
    """(name, level of the push, level of the transient, its signal rows)."""
    named = [
        (f"{low:g} throughout", low, low, WRENCH),
        (f"{high:g} throughout", high, high, WRENCH),
        (f"{high:g}, the wrench's transient at {low:g}", high, low, WRENCH),
        (f"{low:g}, the wrench's transient at {high:g}", low, high, WRENCH),
        (f"{high:g}, the wrench's transient noise-free", high, 0.0, WRENCH),
        (f"{high:g}, fx's transient alone at {low:g}", high, low, FX),
    ]
    for k in starts:
        if k < 2:
            raise ValueError(f"--starts {k}: a restarted push has at least 2 starts")
        named += [(f"{level:g}, {k} starts averaged", level, level / k**0.5, WRENCH) for level in (low, high)]
    return named


def _open(path: str) -> None:
    global _STORE
    _STORE = store.read_store(path)


def _features(job: tuple) -> list[np.ndarray]:
    """Features of some of the store's pushes under every plan (in a worker process): each
    push's signals are derived once for all plans."""
    rows, settings, plan_levels, samples = job
    pushes = _STORE.pushes
    out = [[] for _ in plan_levels]
    for i, recording in zip(rows, _STORE.recordings(rows), strict=True):
        push = pushes.iloc[i]
        signals = push_signals(recording, push.face_angle_rad, settings)
        centre = tracked_centre(recording, push.face_angle_rad)
        first = range(min(samples, signals.shape[1]))
        for k, (base, level, signal_rows) in enumerate(plan_levels):
            levels = np.full(signals.shape, base)
            levels[np.ix_(signal_rows, first)] = level
            noisy = add_noise_rows(signals, levels, noise_rng(int(push.seed), base))
            out[k].append(signal_features(noisy, recording["t_s"], settings, centre))
    return [np.asarray(part) for part in out]


def main(
    results: Path, dataset: str, low: float, high: float, samples: int, out: Path | None, starts=()
) -> int:
    model_path = results / "models" / dataset / "best" / f"noise{low:g}{MODEL_SUFFIX}"
    card = cards.read_card(cards.card_path(model_path))
    settings: FeatureSettings = cards.feature_settings(card, model_path)
    variant = load_bundle(model_path).variant
    store_path = results / dataset / "pushes.h5"
    pushes = store.read_store(store_path, samples=False).pushes
    folds = pd.read_csv(results / dataset / "folds" / "paper.csv")
    usable = np.flatnonzero(pushes["status"].to_numpy() == "ok")
    chunks = np.array_split(usable, 16)
    named = plans(low, high, tuple(starts))
    levels = [(base, transient, signal_rows) for _, base, transient, signal_rows in named]
    with ProcessPoolExecutor(2, initializer=_open, initargs=(str(store_path),)) as pool:
        parts = list(pool.map(_features, [(c, settings, levels, samples) for c in chunks]))
    rows = []
    for k, (name, base, transient, _) in enumerate(named):
        values = np.concatenate([part[k] for part in parts])
        frame = pd.DataFrame(values, columns=settings.names)
        frame.insert(0, "push_id", pushes["push_id"].to_numpy()[usable])
        workflow = results / "features" / dataset / f"noise{base:g}.h5"
        if base == transient and workflow.exists():
            same = store.read_frame(workflow).equals(frame)
            print(f"{name}: the run's {workflow.name} {'to the bit' if same else '**differs**'}")
        bundle, _ = evaluation.train_bundle(frame, pushes, folds, variant, 2, card["seed"], 0.9, 0)
        test = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
        table = metrics.summarize(evaluation.predict_test(bundle, frame, pushes, test), by=[])
        scores = table.set_index("parameter")["mean_abs_apd_pct"]
        rows.append({"plan": name, **scores.to_dict()})
        print(f"{name}: mass {scores['mass']:.2f} %, inertia {scores['inertia']:.2f} %", flush=True)
    summary = pd.DataFrame(rows)
    print(
        f"\nbest configuration, paper split, final fit, mean |APD| %; transient: the first {samples} samples"
    )
    print("| plan | mass | inertia | CoM x | CoM y |\n|---|---:|---:|---:|---:|")
    for r in summary.itertuples():
        print(f"| {r.plan} | {r.mass:.2f} | {r.inertia:.2f} | {r.com_x:.2f} | {r.com_y:.2f} |")
    if out:
        summary.to_csv(out, index=False)
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("results", nargs="?", type=Path, default=Path("results"))
    parser.add_argument("--dataset", default="sim")
    parser.add_argument("--low", type=float, default=0.05)
    parser.add_argument("--high", type=float, default=0.12)
    parser.add_argument("--samples", type=int, default=2, help="samples of the transient (default 2)")
    parser.add_argument("--starts", type=int, nargs="+", default=[], help="restarted pushes' starts")
    parser.add_argument("--out", type=Path, help="also write the table as CSV")
    args = parser.parse_args()
    raise SystemExit(
        main(args.results, args.dataset, args.low, args.high, args.samples, args.out, args.starts)
    )
