"""Entry points of workflow/rules/checks.smk: the analyses the report shows, as CSVs."""

from __future__ import annotations

import pandas as pd

from . import read_csv
from .results import COVERAGE_BY


def _concat(paths: list[str], what: str) -> pd.DataFrame:
    frames = [read_csv(p, what) for p in paths]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def speed_checks(
    benchmarks: list[str],
    status_csvs: list[str],
    targets_csv: str,
    cores: int | None,
    out_checks: str,
    out_times: str,
    host_csv: str | None = None,
) -> None:
    """The run's per-rule times (checks.speed.benchmark_summary) and its speed targets' verdicts
    (checks.speed.speed_checks, the host's one-job rate from rule host_rate's host_csv); no
    verdicts (an empty table) without `cores`, a cluster run's, whose jobs' times say nothing
    of one machine's targets."""
    from ..checks import speed

    jobs = speed.benchmark_jobs(list(benchmarks))
    speed.benchmark_summary(jobs).to_csv(out_times, index=False)
    statuses = _concat(status_csvs, "push status")
    if not len(statuses):
        statuses = pd.DataFrame(columns=["dataset", "status", "n_pushes"])
    checks = (
        speed.speed_checks(
            read_csv(targets_csv, "speed targets"),
            jobs,
            statuses,
            cores,
            read_csv(host_csv, "host rate") if host_csv else None,
        )
        if cores
        else pd.DataFrame(columns=speed.CHECK_COLUMNS)
    )
    checks.to_csv(out_checks, index=False)


def ingest_summary(self_check_csv: str, benchmarks: list[str], out_csv: str, dataset: str) -> None:
    """An M-Cube-format dataset's ingest self-check totalled, with its rate
    (checks.mcube.ingest_summary)."""
    from ..checks import mcube, speed

    summary = mcube.ingest_summary(
        read_csv(self_check_csv, "M-Cube self-check"), speed.benchmark_jobs(list(benchmarks)), dataset
    )
    summary.to_csv(out_csv, index=False)


def accuracy_targets(
    targets_csv: str, protocol_csvs: list[str], table_csvs: list[str], coverage: float, out_csv: str
) -> None:
    """The best configuration against resources/accuracy_targets.csv (checks.targets)."""
    from ..checks import targets

    tables = [read_csv(p, "results table") for p in table_csvs]
    with_configuration = [t for t in tables if "configuration" in t]
    combined = pd.concat(with_configuration, ignore_index=True) if with_configuration else pd.DataFrame()
    checks = targets.accuracy_targets(
        read_csv(targets_csv, "accuracy targets"),
        _concat(protocol_csvs, "protocol table"),
        combined,
        coverage,
        configuration="best",
    )
    checks.to_csv(out_csv, index=False)


def coverage_summary(
    coverage_csvs: list[str], by: str, extreme_levels: int, out_csv: str, targets_csv: str | None = None
) -> None:
    """The coverage-by tables of every dataset summarised as the report shows them
    (checks.coverage: per speed, per held-out level with its verdict against targets_csv's
    per-level targets, pooled over the mass levels)."""
    from ..checks import coverage

    frame = _concat(coverage_csvs, "coverage table")
    if by == "speed":
        out = coverage.speed_summary(frame)
    elif by == "level":
        targets = read_csv(targets_csv, "accuracy targets") if targets_csv else None
        out = coverage.level_summary(frame, targets)
    elif by == "mass":
        out = coverage.mass_summary(frame, extreme_levels)
    else:
        raise ValueError(f"coverage by {by!r}: known {sorted(COVERAGE_BY)}")
    if not len(out.columns):  # no table had a row: keep a header the report can read
        out = pd.DataFrame(columns=["dataset", "protocol", "parameter", "coverage_pct", "n_test"])
    out.to_csv(out_csv, index=False)


def configurations(variants: dict[str, dict], out_csv: str) -> None:
    """The headline configurations described (checks.configurations) from their variant specs."""
    from ..checks.configurations import configurations as describe_all

    describe_all({name: dict(spec) for name, spec in variants.items()}).to_csv(out_csv, index=False)


def cv_summary(cv_csvs: list[str], out_csv: str) -> None:
    """The cross-validation folds summarised (checks.cv.cv_summary)."""
    from ..checks.cv import cv_summary as summarise

    frame = _concat(cv_csvs, "cross-validation table")
    out = summarise(frame) if len(frame) else pd.DataFrame(columns=["dataset", "noise_level", "parameter"])
    out.to_csv(out_csv, index=False)


def sim_to_real(
    prediction_csvs: list[str],
    labels: list[dict],
    tests_on: list[str],
    status_csvs: list[str],
    skipped_csvs: list[str],
    targets_csv: str,
    coverage: float,
    out_csv: str,
    evidence_csvs: list[str] | None = None,
) -> None:
    """The cross-tests on real recordings against resources/transfer_targets.csv
    (checks.transfer.sim_to_real); status_csvs, skipped_csvs, evidence_csvs: the push status,
    skipped-file counts and rejection evidence (rule mcube_evidence; none: no rejection counts as
    justified) of each real test set of tests_on, in its order."""
    from ..checks import transfer

    evidence = (
        [read_csv(p, "rejection evidence") for p in evidence_csvs]
        if evidence_csvs
        else [None] * len(tests_on)
    )
    files = {
        name: transfer.usable_files(
            read_csv(status, "push status"), read_csv(skipped, "skipped files"), proof
        )
        for name, status, skipped, proof in zip(tests_on, status_csvs, skipped_csvs, evidence, strict=True)
    }
    frames = [read_csv(p, "cross-test predictions") for p in prediction_csvs]
    out = transfer.sim_to_real(
        frames, [dict(label) for label in labels], files, read_csv(targets_csv, "transfer targets"), coverage
    )
    out.to_csv(out_csv, index=False)


def same_objects(
    real_csvs: list[str],
    labels: list[dict],
    simulated_csvs: list[str],
    simulated_labels: list[dict],
    out_csv: str,
) -> None:
    """The real cross-tests object by object beside the same objects in their training sets'
    own protocols (checks.objects.same_objects); labels as the sim → real check's, and per
    simulated frame its training set, configuration, noise level and protocol."""
    from ..checks import objects

    out = objects.same_objects(
        [read_csv(p, "cross-test predictions") for p in real_csvs],
        [dict(label) for label in labels],
        [read_csv(p, "predictions") for p in simulated_csvs],
        [dict(label) for label in simulated_labels],
    )
    out.to_csv(out_csv, index=False)
