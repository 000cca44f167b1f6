"""Summarise a run's Snakemake benchmarks (Markdown): the run's span, per-rule jobs, times and
memory, the simulation and M-Cube ingest rates, and each estimator's train job.

    python bench/benchmarks.py [results]                                # print the summary
    python bench/benchmarks.py results --markdown docs/benchmarks.md   # write the measurements page

Wall times of parallel jobs add up, so the simulation rate is given per job (pushes per second
of one shard's wall time, per simulated dataset) and for the whole simulation phase on `--cores`
cores; the M-Cube ingest rate as files per second of ingest-job wall time; each estimator's train
job (the paper protocol's cross-validation plus the final fit) on its own line. The run's span
runs from its first job's start (its benchmark file's time less its wall time) to its last
job's end (its file's time), as the report's whole-run speed check reads it.

`--markdown` writes the same summary as a page of its own, headed by the commit the run was
built from (`--commit`, else the commit checked out in the results' parent directory), so that
docs/benchmarks.md is always generated from one run, never typed.
"""

from __future__ import annotations

import argparse
import subprocess
from datetime import datetime, timezone
from pathlib import Path

import pandas as pd

from pushinertia.checks.speed import benchmark_jobs, benchmark_summary, mcube_ingest_rate, rule_seconds
from pushinertia.store import read_store


def run_span(jobs: pd.DataFrame, cores: int) -> dict[str, float]:
    """The run's extent from its benchmarked jobs (report.benchmark_jobs).

    Returns
    -------
    jobs : number of benchmarked jobs.
    core_s : their summed wall time, s.
    span_min : first job's start to last job's end, min.
    bound_min : the summed wall time over `cores`, min: a lower bound on any run that built them.
    busy_pct : bound_min / span_min, %: how full the cores were (≤ 100 for one run).
    end : the last job's end, s since the epoch.
    """
    core_s = float(jobs["s"].sum())
    span_s = float(jobs["end"].max() - (jobs["end"] - jobs["s"]).min())
    bound_min = core_s / cores / 60
    return {
        "jobs": len(jobs),
        "core_s": core_s,
        "span_min": span_s / 60,
        "bound_min": bound_min,
        "busy_pct": 100 * bound_min / (span_s / 60) if span_s > 0 else float("nan"),
        "end": float(jobs["end"].max()),
    }


def rule_table(jobs: pd.DataFrame) -> pd.DataFrame:
    """Per rule: jobs, wall time summed and median per job (s), CPU time summed (s), peak RSS (MB)."""
    table = benchmark_summary(jobs)
    medians = jobs.groupby("rule")["s"].median().rename("median_s")
    return table.merge(medians, left_on="rule", right_index=True, how="left")


def simulation_rates(results: Path, jobs: pd.DataFrame, cores: int) -> list[dict]:
    """Per simulated dataset with a store: pushes, shard wall time (s), shards, pushes/s per job
    and on `cores` cores."""
    rows = []
    folders = jobs["path"].map(lambda p: Path(p).parent.name)
    for simset in sorted(p.name for p in (results / "benchmarks" / "simulate").glob("*") if p.is_dir()):
        store = results / simset / "pushes.h5"
        wall = rule_seconds(jobs, "simulate", simset)
        if store.exists() and wall > 0:
            pushes = len(read_store(store, samples=False).pushes)
            shards = int(((jobs["rule"] == "simulate") & (folders == simset)).sum())
            rate = pushes / wall
            rows.append(
                {
                    "dataset": simset,
                    "pushes": pushes,
                    "wall_s": wall,
                    "shards": shards,
                    "per_job": rate,
                    "on_cores": cores * rate,
                }
            )
    return rows


def train_rows(results: Path) -> list[tuple[str, float, float]]:
    """(estimator, wall time s, peak RSS MB) of each train job: CV plus the final fit."""
    rows = []
    for path in sorted((results / "benchmarks" / "train").glob("*.tsv")):
        row = pd.read_csv(path, sep="\t").iloc[-1]
        rows.append((path.stem, float(row["s"]), float(row["max_rss"])))
    return rows


def summary_lines(results: Path, cores: int) -> list[str]:
    """The summary as Markdown lines (sections with ## headings)."""
    jobs = benchmark_jobs(sorted(str(p) for p in (results / "benchmarks").glob("**/*.tsv")))
    if not len(jobs):
        return [f"No benchmark files under {results / 'benchmarks'}."]
    span = run_span(jobs, cores)
    ended = datetime.fromtimestamp(span["end"], tz=timezone.utc).strftime("%Y-%m-%d")
    one_run = span["span_min"] >= span["bound_min"]
    lines = [
        "## The run",
        "",
        "| measure | value |",
        "|---|---:|",
        f"| benchmarked jobs | {span['jobs']:,} |",
        f"| first job's start to last job's end (min) | {span['span_min']:.1f} |",
        f"| jobs' wall time summed (core-seconds) | {span['core_s']:,.0f} |",
        f"| the same over {cores} cores (min) | {span['bound_min']:.1f} |",
        f"| jobs' CPU time summed (s) | {float(jobs['cpu_time'].sum()):,.0f} |",
        # well under 100 %: the jobs waited for the CPU, a host shared with other work
        f"| CPU time over wall time (%) | {100 * float(jobs['cpu_time'].sum()) / span['core_s']:.1f} |",
        f"| cores busy over the span (%) | {span['busy_pct']:.1f} |",
        f"| last job ended (UTC date) | {ended} |",
        "",
    ]
    if not one_run:
        lines += [
            "The span is shorter than the jobs' summed wall time over the cores, so these benchmark "
            "files cannot be one run's (copied, pulled or rebuilt files): read the summed time, a "
            "lower bound on a run that builds these results from scratch.",
            "",
        ]
    rates = simulation_rates(results, jobs, cores)
    if rates:
        lines += ["## Simulation", ""]
        for r in rates:
            lines.append(
                f"- {r['dataset']}: {r['pushes']:,} pushes in {r['wall_s']:,.0f} s of shard wall time "
                f"({r['shards']} jobs): {r['per_job']:.1f} pushes/s per job, about {r['on_cores']:.1f} "
                f"pushes/s on {cores} cores."
            )
        host = results / "host_rate.csv"
        if host.exists():  # rule host_rate: one job alone, every core reserved, at one moment
            (probe,) = pd.read_csv(host).to_dict("records")
            lines.append(
                f"- the host's one-job rate (rule host_rate, {probe['pushes']} pushes timed alone): "
                f"{probe['pushes_per_s']:.1f} pushes/s, what the shards' per-job rate is read against."
            )
        lines.append("")
    self_check = results / "mcube" / "self_check.csv"
    if self_check.exists():
        n_files, rate = mcube_ingest_rate(pd.read_csv(self_check), jobs)
        table = benchmark_summary(jobs)
        n_jobs = int(table.loc[table["rule"] == "mcube_ingest", "jobs"].sum())
        lines += [
            "## M-Cube ingest",
            "",
            f"{n_files:,} M-Cube files ingested by {n_jobs} jobs: {rate:.1f} files/s of job wall time "
            "(each job's start-up included; bench/mcube_ingest.py measures the rate per file).",
            "",
        ]
    lines += [
        "## Per rule",
        "",
        "| rule | jobs | wall time, summed (s) | median per job (s) | CPU time, summed (s) | peak RSS (MB) |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for row in rule_table(jobs).itertuples():
        lines.append(
            f"| {row.rule} | {row.jobs} | {row.wall_s:.1f} | {row.median_s:.1f} | {row.cpu_time_s:.1f} "
            f"| {row.max_rss_mb:.0f} |"
        )
    trains = train_rows(results)
    if trains:
        lines += [
            "",
            "## Per estimator",
            "",
            "Each train job: the paper protocol's cross-validation and the final fit, with reading "
            "and writing (`results/benchmarks/train/<dataset>_<variant>_noise<level>.tsv`).",
            "",
            "| estimator | wall time (s) | peak RSS (MB) |",
            "|---|---:|---:|",
        ]
        lines += [f"| {name} | {s:.1f} | {rss:.0f} |" for name, s, rss in trains]
    return lines


def checked_out_commit(results: Path) -> str:
    """The short commit of the checkout holding `results` (its parent), or "unknown"."""
    try:
        done = subprocess.run(
            ["git", "-C", str(results.resolve().parent), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return done.stdout.strip() or "unknown"


def markdown_page(results: Path, cores: int, commit: str) -> str:
    """docs/benchmarks.md: a heading, where the numbers come from, and the summary."""
    head = [
        "# Measurements of one run",
        "",
        "<!-- generated by bench/benchmarks.py from a run's results/benchmarks/; do not edit by hand -->",
        "",
        f"Generated by `python bench/benchmarks.py results --markdown docs/benchmarks.md` from the "
        f"benchmark files of one run of commit `{commit}` (every rule's Snakemake `benchmark:` file "
        f"under `results/benchmarks/`), on {cores} cores. Times are wall-clock seconds on that machine; "
        "a shared machine's load moves them, so compare ratios within one run. "
        "[CHANGELOG.md](../CHANGELOG.md) keeps what earlier runs measured.",
        "",
    ]
    return "\n".join(head + summary_lines(results, cores)) + "\n"


def main(results: Path, cores: int, markdown: Path | None = None, commit: str | None = None) -> None:
    if markdown is None:
        print("\n".join(summary_lines(results, cores)))
        return
    markdown.parent.mkdir(parents=True, exist_ok=True)
    markdown.write_text(
        markdown_page(results, cores, commit or checked_out_commit(results)), encoding="utf-8"
    )
    print(f"wrote {markdown}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("results", nargs="?", type=Path, default=Path("results"))
    parser.add_argument("--cores", type=int, default=2, help="the cores the run had")
    parser.add_argument("--markdown", type=Path, help="write the measurements page here (docs/benchmarks.md)")
    parser.add_argument("--commit", help="the commit the run was built from (default: the results' checkout)")
    args = parser.parse_args()
    main(args.results, args.cores, args.markdown, args.commit)
