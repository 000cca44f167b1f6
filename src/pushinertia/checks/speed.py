"""The run's speed from its Snakemake benchmarks: per-rule times and the speed targets.

A benchmark file is results/benchmarks/<rule>/... (every rule's `benchmark:` follows it); a
file holds one row per repeat of its job, with wall time `s`, `cpu_time` (s) and `max_rss`
(MB), and Snakemake writes it as the job ends.
"""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd

#: the columns of the speed checks (speed_checks), also when no target applies
CHECK_COLUMNS = [
    "check",
    "dataset",
    "target",
    "unit",
    "min_pushes",
    "source",
    "measured",
    "met",
    "pushes",
    "at_scale",
    "verdict",
]
#: the columns of the per-rule times (benchmark_summary)
SUMMARY_COLUMNS = ["rule", "jobs", "wall_s", "cpu_time_s", "max_rss_mb"]


def benchmark_rule(path) -> str:
    """Rule of a benchmark file: the directory right under results/benchmarks."""
    parts = Path(path).parts
    if "benchmarks" in parts[:-1]:
        index = len(parts) - 1 - parts[::-1].index("benchmarks")
        if index + 1 < len(parts) - 1:
            return parts[index + 1]
    return Path(path).parent.name


def benchmark_jobs(benchmarks: list[str]) -> pd.DataFrame:
    """One row per benchmark file (a job): path, rule, wall time s, cpu_time (s), max_rss (MB),
    and end: the file's modification time (s since the epoch), when Snakemake wrote it as the
    job ended."""
    rows = []
    for path in benchmarks:
        frame = pd.read_csv(path, sep="\t")
        numbers = frame[["s", "cpu_time", "max_rss"]].apply(pd.to_numeric, errors="coerce")
        # A file holds one row per benchmark repeat; average repeats so they count as one job.
        rows.append(
            {
                "path": str(path),
                "rule": benchmark_rule(path),
                "s": numbers["s"].mean(),
                "cpu_time": numbers["cpu_time"].mean(),
                "max_rss": numbers["max_rss"].max(),
                "end": Path(path).stat().st_mtime,
            }
        )
    return pd.DataFrame(rows, columns=["path", "rule", "s", "cpu_time", "max_rss", "end"])


def rule_seconds(jobs: pd.DataFrame, rule: str, folder: str) -> float:
    """Summed wall time (s) of a rule's benchmarked jobs in one folder under the rule's
    (results/benchmarks/<rule>/<folder>/: a dataset's simulation shards or ingest jobs)."""
    folders = jobs["path"].map(lambda p: Path(p).parent.name)
    return float(jobs.loc[(jobs["rule"] == rule) & (folders == folder), "s"].sum())


def benchmark_summary(frame: pd.DataFrame) -> pd.DataFrame:
    """Per rule of the benchmarked jobs (benchmark_jobs): jobs (files), total wall time (s),
    summed cpu_time (s), max max_rss (MB)."""
    if not len(frame):
        return pd.DataFrame(columns=SUMMARY_COLUMNS)
    return (
        frame.groupby("rule", sort=True)
        .agg(
            jobs=("s", "size"),
            wall_s=("s", "sum"),
            cpu_time_s=("cpu_time", "sum"),
            max_rss_mb=("max_rss", "max"),
        )
        .reset_index()
    )


def mcube_ingest_rate(
    self_check: pd.DataFrame, jobs: pd.DataFrame, dataset: str = "mcube"
) -> tuple[int, float]:
    """(files read, files per second of ingest-shard wall time) from the self-check table and the
    benchmarked jobs (benchmark_jobs); NaN rate without mcube_ingest benchmarks."""
    n_files = int((self_check["n_files"] + self_check["n_skipped"]).sum())
    # the dataset's own jobs, results/benchmarks/mcube_ingest/<dataset>/<shard>.tsv, not another
    # M-Cube-format set's (the simulated plates'), which the same rule reads
    seconds = rule_seconds(jobs, "mcube_ingest", dataset)
    return n_files, (n_files / seconds if seconds > 0 else float("nan"))


def verdict(check) -> str:
    """A speed check's word: yes / no / not known, or "not checked" below paper scale."""
    if not check.at_scale:
        return f"not checked: {check.pushes:,.0f} of {check.min_pushes:,.0f} pushes"
    return {True: "yes", False: "no", None: "not known"}[None if pd.isna(check.met) else bool(check.met)]


def speed_checks(
    targets: pd.DataFrame,
    jobs: pd.DataFrame,
    statuses: pd.DataFrame,
    cores: int,
    host: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """Each speed target (resources/speed_targets.csv) beside what the run's benchmarked jobs
    (benchmark_jobs) measured.

    simulation_rate : a simulated dataset's pushes (its status counts) over its shards' summed
        wall time, times `cores`: the rate with every core simulating.
    host_rate : how fast this host simulates in one job alone (`host`: rule host_rate's
        measurement, simulate.one_job_rate, as bench/cores.py's "one job alone"), the figure
        the whole run's time is to be read beside (a slow or shared host stretches every job
        alike). Not the run's simulate jobs: two side by side share the host's memory and
        caches (bench/cores.py: 1.7 times one job's throughput on 2 cores, not 2), so a job
        there runs slower than the host's one-job rate. Left out without `host`.
    cv_final_fit : the slowest noise level's train job of the configured model (its benchmark:
        the paper protocol's cross-validation and final fit, with reading and writing).
    whole_run : the span from the first job's start (its benchmark file's time less its wall
        time) to the last job's end (its file's time), in minutes: every job of these results
        ran within it (the report stage's own jobs and Snakemake's DAG build are not counted,
        and checks rebuilt later read the same span). It is the run's length only if one run
        built them all; jobs of an earlier run, or benchmark files copied or `dvc pull`ed, move
        the first start (longer: the gap counts) or the file times (shorter). A span shorter
        than the jobs' summed wall time over `cores` cannot be one run's, so then that sum is
        shown instead, a lower bound on a run that builds these results from scratch. `met`:
        True when the span is one run's and within the target, False when the lower bound
        exceeds it, else None.
    Rows whose dataset did not run are left out. `met` is measured against the target as a
    floor (rates) or a ceiling (times). The targets are the issues', at paper scale: `at_scale`
    is False where the run has fewer pushes than the target's min_pushes (its dataset's, or
    all datasets' for a target without one), and `verdict` then says the row is unchecked.
    """
    missing = sorted({"check", "dataset", "target", "unit", "min_pushes", "source"} - set(targets.columns))
    if missing:
        raise ValueError(f"the speed targets (resources/speed_targets.csv) lack the column(s) {missing}")
    if not len(jobs):
        return pd.DataFrame(columns=CHECK_COLUMNS)  # no benchmark measured anything
    names = jobs["path"].map(lambda p: Path(p).stem)
    counts = statuses.groupby("dataset")["n_pushes"].sum() if len(statuses) else pd.Series(dtype=float)
    rows = []
    for t in targets.itertuples(index=False):
        met = None
        if t.check == "simulation_rate":
            seconds = rule_seconds(jobs, "simulate", t.dataset)
            if not seconds > 0 or t.dataset not in counts.index:
                continue
            measured = float(counts[t.dataset]) / seconds * cores
            met = measured >= t.target
        elif t.check == "host_rate":
            if host is None or not len(host) or t.dataset not in counts.index:
                continue
            measured = float(host["pushes_per_s"].iloc[0])
            met = measured >= t.target
        elif t.check == "cv_final_fit":
            pattern = rf"^{re.escape(str(t.dataset))}_model_noise[0-9.]+$"
            trains = jobs.loc[(jobs["rule"] == "train") & names.str.match(pattern), "s"]
            if not len(trains):
                continue
            measured = float(trains.max())
            met = measured <= t.target
        elif t.check == "whole_run":
            bound = float(jobs["s"].sum()) / cores / 60
            span = float(jobs["end"].max() - (jobs["end"] - jobs["s"]).min()) / 60
            one_run = span >= bound
            measured = span if one_run else bound
            met = True if one_run and span <= t.target else (False if bound > t.target else None)
        else:
            raise ValueError(f"unknown speed check {t.check!r} in the speed targets")
        named = isinstance(t.dataset, str) and t.dataset in counts.index
        pushes = float(counts[t.dataset]) if named else float(counts.sum())
        rows.append({**t._asdict(), "measured": measured, "met": met, "pushes": pushes})
    checks = pd.DataFrame(rows, columns=CHECK_COLUMNS[:-2])
    checks["at_scale"] = checks["pushes"] >= checks["min_pushes"]
    checks["verdict"] = [verdict(r) for r in checks.itertuples()]
    return checks
