"""How evenly the 90% intervals cover across pusher speeds: one width, the run's, and ideal.

    python bench/interval_groups.py [results] [--variant best] [--noise 0.05] [--out FILE.csv]

The workflow's split-conformal widths are set per group of the pusher's measured speed
(model.interval_groups; the group of each push is the evaluation file's interval_group
column), because one width per output covers slow and fast pushes unevenly. For each held-out
protocol's predictions of a run (results/evaluations/<dataset>/<protocol>/<variant>/
noise<level>.csv) this prints the coverage per commanded pusher speed with three sets of
widths from the other folds' residuals (protocols.fold_intervals): one per output ("pooled"),
the run's own per measured-speed group ("run", recomputed from the file's groups: they must
equal the file's intervals), and per commanded speed ("by_commanded", as if every new push's
command were known), with the mean interval width of each relative to the pooled one. A
commanded speed with too few pushes in the other folds for a 90% width gets an unbounded
interval (width ratio inf), one with none there no interval (not covered; ratio nan): M-Cube's
fastest pushes are that rare, which is why the run's groups are equal-count bins.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from pushinertia.metrics import LABELS, within
from pushinertia.protocols import PROTOCOLS, fold_intervals, residuals


def regroup(frame: pd.DataFrame, coverage: float = 0.9) -> pd.DataFrame:
    """Coverage (%) and relative mean width per output and commanded speed of one evaluation
    file's predictions, pooled, the run's and by commanded speed; raises ValueError if the
    run's intervals recomputed are not the file's."""
    parameters = [c[3:] for c in frame.columns if c.startswith("gt_")]
    truth = frame[[f"gt_{p}" for p in parameters]].to_numpy(float)
    pred = frame[[f"pred_{p}" for p in parameters]].to_numpy(float)
    res, fold, speed = (
        residuals(parameters, truth, pred),
        frame["fold"].to_numpy(),
        frame["speed_mps"].to_numpy(),
    )
    groups = frame["interval_group"].to_numpy() if "interval_group" in frame else None
    run = fold_intervals(parameters, pred, res, fold, coverage, groups)
    if not np.allclose(run[0], frame[[f"lo_{p}" for p in parameters]].to_numpy(float), equal_nan=True):
        raise ValueError("the recomputed intervals differ from the evaluation file's: not this code's run")
    rows = []
    widths = {}
    for mode, (lo, hi) in (
        ("pooled", fold_intervals(parameters, pred, res, fold, coverage)),
        ("run", run),
        ("by_commanded", fold_intervals(parameters, pred, res, fold, coverage, speed)),
    ):
        covered = within(lo, truth, hi)
        widths[mode] = hi - lo
        for j, name in enumerate(parameters):
            for level in [*np.unique(speed), "all"]:
                mine = np.ones(len(speed), bool) if level == "all" else speed == level
                rows.append(
                    {
                        "mode": mode,
                        "parameter": name,
                        "speed_mps": level,
                        "n": int(mine.sum()),
                        "coverage_pct": 100 * float(covered[mine, j].mean()),
                        "width_vs_pooled": float(
                            widths[mode][mine, j].mean() / widths["pooled"][mine, j].mean()
                        ),
                    }
                )
    return pd.DataFrame(rows)


def main(results: Path, variant: str, noise: str, out: Path | None) -> int:
    parts = []
    for path in sorted(results.glob(f"evaluations/*/*/{variant}/noise{noise}.csv")):
        protocol = path.parents[1].name
        if protocol not in PROTOCOLS or protocol == "paper":  # the paper's test set has no folds
            continue
        table = regroup(pd.read_csv(path))
        table.insert(0, "protocol", protocol)
        table.insert(0, "dataset", path.parents[2].name)
        parts.append(table)
    if not parts:
        raise SystemExit(f"no held-out predictions of {variant} at noise {noise} under {results}/evaluations")
    table = pd.concat(parts, ignore_index=True)
    if out:
        table.to_csv(out, index=False)
    speeds = sorted(float(s) for s in table["speed_mps"].unique() if s != "all")
    columns = " | ".join(f"{s} m/s" for s in speeds)
    print(f"| dataset | protocol | output | mode | {columns} | all | width vs pooled |")
    print("|---|---|---|---|" + "---:|" * (len(speeds) + 2))
    for (dataset, protocol, name, mode), part in table.groupby(
        ["dataset", "protocol", "parameter", "mode"], sort=False
    ):
        by = part.set_index(part["speed_mps"].astype(str))
        cells = [f"{by.at[str(s), 'coverage_pct']:.1f}" if str(s) in by.index else "" for s in speeds]
        print(
            f"| {dataset} | {protocol} | {LABELS[name]} | {mode} | {' | '.join(cells)} | "
            f"{by.at['all', 'coverage_pct']:.1f} | {by.at['all', 'width_vs_pooled']:.2f} |"
        )
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("results", nargs="?", type=Path, default=Path("results"))
    parser.add_argument("--variant", default="best")
    parser.add_argument("--noise", default="0.05")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    raise SystemExit(main(args.results, args.variant, args.noise, args.out))
