"""The estimator issue's accuracy targets against a run's own tables.

    python bench/accuracy.py [results]

Reads resources/accuracy_targets.csv and the run's protocol tables and Tables I / II, and prints
each target beside what the best configuration measured (the report's "Accuracy targets"),
the intervals' coverage per output and protocol among them, with the range chance alone gives
a share of that many test pushes around the nominal coverage (--coverage, 0.9 by default).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from pushinertia.metrics import chance_band
from pushinertia.tables import target_check

ROOT = Path(__file__).resolve().parents[1]


def main(results: Path, coverage: float) -> int:
    protocols = pd.concat([pd.read_csv(p) for p in sorted((results / "tables").glob("*_protocols.csv"))])
    paper_tables = [results / "tables" / f"table{k}.csv" for k in (1, 2)]
    tables = pd.concat([pd.read_csv(p) for p in paper_tables if p.exists()])
    checks = target_check(pd.read_csv(ROOT / "resources" / "accuracy_targets.csv"), protocols, tables, "best")
    print("| dataset | protocol | noise | parameter | metric | target | measured | met | chance, 95% |")
    print("|---|---|---:|---|---|---:|---:|---|---:|")
    for r in checks.itertuples():
        met = "yes" if r.met else "**no**"
        band, chance = pd.isna(r.target_min), ""
        target = f"{r.target:g}" if band else f"{r.target_min:g}–{r.target:g}"
        if not band and pd.notna(r.n_test):
            chance = "{:.1f}–{:.1f}".format(*chance_band(r.n_test, coverage))
        print(
            f"| {r.dataset} | {r.protocol} | {r.noise_level:g} | {r.parameter} | {r.metric} | "
            f"{target} | {r.measured:.2f} | {met} | {chance} |"
        )
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("results", nargs="?", type=Path, default=Path("results"))
    parser.add_argument("--coverage", type=float, default=0.9, help="the intervals' nominal coverage")
    args = parser.parse_args()
    raise SystemExit(main(args.results, args.coverage))
