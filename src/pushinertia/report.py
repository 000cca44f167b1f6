"""One self-contained HTML report: results vs the paper, cross-validation, figures, run health.

Everything shown is read from the workflow's output files (and the paper's numbers from
resources/paper_results.csv); nothing is typed in here. Images are embedded as base64 data
URIs and the CSS is inline, so the file can be mailed or archived on its own.
"""

from __future__ import annotations

import base64
import html
import importlib.metadata
import mimetypes
import platform
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from pushinertia import tables as tables_module
from pushinertia.metrics import LABELS, LOG_SCALE, PARAMETERS, chance_band, parameter_columns
from pushinertia.model import linear_base_outputs
from pushinertia.tables import HEADERS, comparison_with_paper, fixed2, format_value

#: distributions whose versions the report lists
PACKAGES = [
    "snakemake",
    "pybullet",
    "numpy",
    "scipy",
    "scikit-learn",
    "h5py",
    "pandas",
    "seaborn",
    "matplotlib",
    "dvc",
    "lightgbm",
]

#: the symbols of the log-scale targets, as a configuration's description names them
SYMBOLS = {"mass": "M", "inertia": "Izz", "friction": "μ"}
#: the report's names of the estimator variants (workflow/rules/common.smk variant_spec)
CONFIGURATION_LABELS = {
    "model": "configured model",
    "best": "best configuration",
    "baseline": "constant guess (training mean)",
}

_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.4; }
h1 { border-bottom: 2px solid #446; } h2 { border-bottom: 1px solid #ccd; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccd; padding: 0.25em 0.6em; }
th { background: #eef; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.worse { background: #fde0dc; } tr.total td { font-weight: bold; }
.warn { color: #a00; } pre { background: #f6f6f9; padding: 0.8em; overflow-x: auto; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-style: italic; }
nav ol { columns: 2; } .summary { background: #f7f8fc; padding: 0.2em 1em 0.8em; border: 1px solid #ccd; }
"""


def esc(value) -> str:
    """HTML-escaped text of any value."""
    return html.escape(str(value), quote=True)


def _table(
    header: list[str],
    body: list[list[str]],
    *,
    group_header: list[tuple[str, int]] | None = None,
    numeric: list[bool] | None = None,
    cell_classes: list[list[str]] | None = None,
    row_classes: list[str] | None = None,
) -> str:
    """HTML table from plain-text cells (escaped here); optional spanning header row above."""
    out = ["<table>"]
    if group_header:
        spans = "".join(f'<th colspan="{span}">{esc(text)}</th>' for text, span in group_header)
        out.append(f"<tr>{spans}</tr>")
    out.append("<tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>")
    for i, row in enumerate(body):
        row_class = f' class="{row_classes[i]}"' if row_classes and row_classes[i] else ""
        cells = []
        for j, text in enumerate(row):
            classes = []
            if numeric and numeric[j]:
                classes.append("num")
            if cell_classes and cell_classes[i][j]:
                classes.append(cell_classes[i][j])
            attr = f' class="{" ".join(classes)}"' if classes else ""
            cells.append(f"<td{attr}>{esc(text)}</td>")
        out.append(f"<tr{row_class}>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def _frame_table(frame: pd.DataFrame) -> str:
    """HTML table of a CSV-like frame with the number formats of `tables.format_value`."""
    header = [HEADERS.get(c, c) for c in frame.columns]
    body = [
        [format_value(c, v) for c, v in zip(frame.columns, row, strict=True)]
        for row in frame.itertuples(index=False, name=None)
    ]
    numeric = [pd.api.types.is_numeric_dtype(frame[c]) for c in frame.columns]
    return _table(header, body, numeric=numeric)


def _noise(value) -> str:
    return format_value("noise_level", value)


def paper_table_name(key: str, available) -> str | None:
    """Paper table matching a report heading: "table1", "Table 1" or "Table I" -> "table1"."""
    available = list(available)
    if key in available:
        return key
    match = re.search(r"table\s*([0-9]+|[ivx]+)\b", key, flags=re.IGNORECASE)
    if not match:
        return None
    number = match.group(1).lower()
    roman = {"i": 1, "ii": 2, "iii": 3, "iv": 4, "v": 5, "vi": 6}
    number = str(roman.get(number, number))
    name = f"table{number}"
    return name if name in available else None


# --------------------------------------------------------------------------- sections


def _overview(statuses: pd.DataFrame, tables: dict[str, pd.DataFrame]) -> str:
    """Datasets, pushes per status, exclusions and test-set sizes."""
    parts = []
    datasets = list(dict.fromkeys(statuses["dataset"].tolist() if len(statuses) else []))
    for frame in tables.values():
        datasets += [d for d in dict.fromkeys(frame["dataset"]) if d not in datasets]
    parts.append(f"<p>Datasets: {esc(', '.join(map(str, datasets)) or 'none')}.</p>")
    for dataset in datasets:
        parts.append(f"<h3>Dataset {esc(dataset)}</h3>")
        sub = statuses[statuses["dataset"] == dataset] if len(statuses) else statuses
        n_ok = None
        if len(sub):
            keys = ["status", "reason"] if "reason" in sub else ["status"]
            counts = sub.groupby(keys, sort=False, dropna=False)["n_pushes"].sum().reset_index()
            total = int(counts["n_pushes"].sum())
            n_ok = int(counts.loc[counts["status"] == "ok", "n_pushes"].sum())
            excluded = counts[counts["status"] != "ok"]
            text = (
                f"Pushes simulated or loaded (all statuses): {total}. "
                f"Used (status ok): {n_ok}. Excluded: {total - n_ok}"
            )
            if len(excluded):
                why = ", ".join(f"{r.status}: {int(r.n_pushes)}" for r in excluded.itertuples())
                text += f" ({why})"
            parts.append(f"<p>{esc(text)}.</p>")
            body = [
                [str(r[k]) for k in keys]
                + [str(int(r["n_pushes"])), "used" if r["status"] == "ok" else "excluded"]
                for _, r in counts.iterrows()
            ]
            body.append(["total"] + [""] * (len(keys) - 1) + [str(total), ""])
            header = [k.capitalize() for k in keys] + ["Pushes", "Role"]
            numeric = [False] * len(keys) + [True, False]
            row_classes = [""] * (len(body) - 1) + ["total"]
            parts.append(_table(header, body, numeric=numeric, row_classes=row_classes))
        else:
            parts.append("<p>No status summary was given for this dataset.</p>")
        parts.append(_test_sizes(dataset, tables, n_ok))
    return "\n".join(parts)


def _test_sizes(dataset, tables: dict[str, pd.DataFrame], n_ok: int | None) -> str:
    """Test-set size per table and noise level (from n_test), and ok pushes not in it."""
    body = []
    for name, frame in tables.items():
        sub = frame[frame["dataset"] == dataset]
        if "n_test" not in sub or not len(sub):
            continue
        for level, group in sub.groupby("noise_level", sort=True):
            # n_test is per parameter; they are equal unless a parameter had missing values.
            n_test = int(group["n_test"].max())
            rest = str(n_ok - n_test) if n_ok is not None else ""
            body.append([name, _noise(level), str(n_test), rest])
    if not body:
        return ""
    header = ["Table", "Noise level", "Test pushes (n_test)", "Used pushes not in the test set"]
    return _table(header, body, numeric=[False, True, True, True])


def _comparison_section(
    name: str, table: pd.DataFrame, paper: pd.DataFrame, anchor: str, coverage: float = 0.9
) -> str:
    """Measured |APD|, bias and MAE per configuration and noise level beside the paper's numbers."""
    paper_name = paper_table_name(name, paper["table"].unique())
    compared = comparison_with_paper(table, paper, paper_name or "")
    parts = [f'<h2 id="{anchor}">{esc(name)}</h2>']
    if paper_name:
        source = paper.loc[paper["table"] == paper_name, "source"]
        ref = f" Source: {source.iloc[0]}." if "source" in paper and len(source) else ""
        parts.append(f"<p>Compared with the paper's {esc(paper_name)}.{esc(ref)}</p>")
    else:
        parts.append("<p>No paper table matches this heading; measured values only.</p>")
    parts.append(
        "<p>|APD|: absolute average percent difference per test push, mean ± std (ddof 0) "
        "over the test pushes. Bias: mean signed APD (positive = under-estimation). "
        "Δ: measured − paper mean |APD| in percentage points; red cells are worse than "
        f"the paper. Coverage: share of test pushes inside their {coverage:.0%} interval.</p>"
    )
    n_worse = 0
    configurations = compared["configuration"].unique() if "configuration" in compared else [None]
    for configuration in configurations:
        sub = compared if configuration is None else compared[compared["configuration"] == configuration]
        for dataset, by_dataset in sub.groupby("dataset", sort=False):
            html_table, worse = _paper_table(by_dataset)
            n_worse += worse
            label = f" — {CONFIGURATION_LABELS.get(configuration, configuration)}" if configuration else ""
            parts.append(f"<h3>Dataset {esc(dataset)}{esc(label)}</h3>")
            parts.append(html_table)
    if paper_name:
        parts.append(
            f'<p class="{"warn" if n_worse else ""}">{n_worse} cell(s) worse than the paper (red).</p>'
        )
    return "\n".join(parts)


def _paper_table(by_dataset: pd.DataFrame) -> tuple[str, int]:
    levels = sorted(by_dataset["noise_level"].unique())
    group_header = [("", 1)] + [(f"Noise level {_noise(lv)}", 5) for lv in levels]
    group_header.append(("Paper", 1))
    header = ["Parameter"] + ["|APD| (%)", "Bias (%)", "MAE", "Δ (pp)", "Coverage (%)"] * len(levels)
    header.append("|APD| (%)")
    body, classes, n_worse = [], [], 0
    for parameter in PARAMETERS:
        rows = by_dataset[by_dataset["parameter"] == parameter]
        if not len(rows):
            continue
        row, cls = [LABELS[parameter]], [""]
        for level in levels:
            hit = rows[rows["noise_level"] == level]
            if not len(hit):
                row += [""] * 5
                cls += [""] * 5
                continue
            r = hit.iloc[0]
            worse = bool(r["worse_than_paper"])
            n_worse += worse
            coverage = r.get("coverage_pct", float("nan"))
            row += [
                f"{r['mean_abs_apd_pct']:.2f} ± {r['std_abs_apd_pct']:.2f}",
                fixed2(r["bias_apd_pct"]),
                # μ's unit is empty, which a CSV reads back as NaN
                f"{format_value('mae', r['mae'])} {'' if pd.isna(r['mae_unit']) else r['mae_unit']}".strip(),
                "" if pd.isna(r["difference_pp"]) else f"{r['difference_pp']:+.2f}",
                "" if pd.isna(coverage) else f"{coverage:.1f}",
            ]
            cls += ["worse" if worse else "", "", "", "worse" if worse else "", ""]
        first = rows.iloc[0]
        has_paper = not pd.isna(first["paper_mean_abs_apd_pct"])
        row.append(
            f"{first['paper_mean_abs_apd_pct']:.2f} ± {first['paper_std_abs_apd_pct']:.2f}"
            if has_paper
            else "—"
        )
        cls.append("")
        body.append(row)
        classes.append(cls)
    numeric = [False] + [True] * (len(header) - 1)
    return _table(header, body, group_header=group_header, numeric=numeric, cell_classes=classes), n_worse


def cv_summary(cv: pd.DataFrame) -> pd.DataFrame:
    """Mean, std (ddof 1) over folds of the fold mean |APD| (%) per noise level, parameter."""
    keys = ["dataset", "variant", "noise_level"] if "variant" in cv else ["dataset", "noise_level"]
    grouped = cv.groupby([*keys, "parameter"], sort=True)
    summary = grouped.agg(
        folds=("fold", "nunique"),
        n_validation=("n_validation", "sum"),
        fold_mean_abs_apd_pct=("mean_abs_apd_pct", "mean"),
        fold_std_abs_apd_pct=("mean_abs_apd_pct", lambda s: s.std(ddof=1)),
        fold_mean_bias_apd_pct=("bias_apd_pct", "mean"),
    ).reset_index()
    order = {name: i for i, name in enumerate(PARAMETERS)}
    summary["_o"] = summary["parameter"].map(order)
    return summary.sort_values([*keys, "_o"]).drop(columns="_o")


def _cv_section(cv_csvs: list[str]) -> str:
    parts = ['<h2 id="cv">Cross-validation</h2>']
    if not cv_csvs:
        return parts[0] + "\n<p>No cross-validation results were given.</p>"
    summary = cv_summary(pd.concat([pd.read_csv(p) for p in cv_csvs], ignore_index=True))
    parts.append(
        "<p>k-fold cross-validation on the training pushes: for each fold the mean |APD| over "
        "its validation pushes; shown is the mean and the standard deviation (ddof 1) of that "
        "value over the folds. n validation: validation pushes summed over folds. A configuration "
        "with compare.best.calibration_folds runs only that many folds (for its intervals), or "
        "more where they validate fewer than model.min_calibration_pushes pushes.</p>"
    )
    header = [
        "Dataset",
        "Configuration",
        "Noise level",
        "Parameter",
        "Folds",
        "n validation",
        "Mean over folds of mean |APD| (%)",
        "Std over folds (%)",
        "Mean bias APD (%)",
    ]
    body = [
        [
            str(r.dataset),
            CONFIGURATION_LABELS.get(getattr(r, "variant", ""), getattr(r, "variant", "")),
            _noise(r.noise_level),
            LABELS.get(r.parameter, r.parameter),
            str(int(r.folds)),
            str(int(r.n_validation)),
            f"{r.fold_mean_abs_apd_pct:.2f}",
            "" if pd.isna(r.fold_std_abs_apd_pct) else f"{r.fold_std_abs_apd_pct:.2f}",
            fixed2(r.fold_mean_bias_apd_pct),
        ]
        for r in summary.itertuples()
    ]
    parts.append(_table(header, body, numeric=[False, False, True, False] + [True] * 5))
    return "\n".join(parts)


def _extra_section(extra_tables: dict[str, str]) -> str:
    parts = []
    for heading, path in extra_tables.items():
        parts.append(f"<h2>{esc(heading)}</h2>")
        parts.append(_frame_table(pd.read_csv(path)))
    return "\n".join(parts)


def mcube_ingest_rate(self_check: pd.DataFrame, jobs: pd.DataFrame) -> tuple[int, float]:
    """(files read, files per second of ingest-shard wall time) from the self-check table and the
    benchmarked jobs (benchmark_jobs); NaN rate without mcube_ingest benchmarks."""
    n_files = int((self_check["n_files"] + self_check["n_skipped"]).sum())
    # the M-Cube dataset's own jobs, results/benchmarks/mcube_ingest/mcube/<shard>.tsv, not the
    # simulated plates' (mcube_ingest/sim_plates/), which the same rule reads
    seconds = rule_seconds(jobs, "mcube_ingest", "mcube")
    return n_files, (n_files / seconds if seconds > 0 else float("nan"))


def _mcube_section(self_check_csv: str | None, jobs: pd.DataFrame) -> str:
    """The M-Cube ingest's self-check: first-contact gap, force sign, tracker flips, rate."""
    if not self_check_csv:
        return ""
    checks = pd.read_csv(self_check_csv)
    parts = ['<h2 id="mcube">M-Cube ingest self-check</h2>']
    if not len(checks):
        return parts[0] + "\n<p>No M-Cube file was found.</p>"
    n_files, rate = mcube_ingest_rate(checks, jobs)
    checked = checks[checks["n_checked"] > 0]
    n_checked = int(checks["n_checked"].sum())
    sign = int(checks["n_force_sign"].sum())
    gaps = checked["median_gap_mm"]
    text = (
        f"{n_files} file(s) read in {len(checks)} surface × shape group(s)"
        + (
            f" at {rate:.1f} files/s of ingest-job wall time (job start-up included)"
            if np.isfinite(rate)
            else ""
        )
        + ". First-contact gap (rod centre at the start of the push against the contact the file "
        f"name and outline give, plus the rod radius): median of the groups' medians {gaps.median():.2f} mm, "
        f"largest group median {gaps.max():.2f} mm, largest single file "
        f"{checked['max_gap_mm'].max():.2f} mm; {int(checks['n_contact_gap'].sum())} file(s) excluded for "
        f"their gap. Force sign: {sign} of {n_checked} checked file(s) push with the force against the "
        f"rod's motion. Tracker flips corrected: {int(checks['n_flips'].sum())} sample(s) in "
        f"{int(checks['n_files_flipped'].sum())} file(s); {int(checks['n_tracker_jump'].sum())} file(s) "
        "skipped for a yaw jump no flip explains."
    )
    parts.append(f"<p>{esc(text)}</p>")
    parts.append(_frame_table(checks))
    return "\n".join(parts)


def _physics_section(engine_checks_csv: str | None, engine: str) -> str:
    """Both engines' checks against the quasi-static model, and which one simulated this run."""
    if not engine_checks_csv:
        return ""
    checks = pd.read_csv(engine_checks_csv)
    parts = ['<h2 id="physics">Physics engines</h2>']
    missed = checks[~checks["meets"].astype(bool)]
    text = (
        f"This run simulated its pushes with {engine}. Both engines were measured on the pushes "
        "below (simulate.engine picks one). "
        + (
            "Missed: "
            + "; ".join(
                f"{r.engine} {r.check} = {r.value:.3g} (target {r.target})" for r in missed.itertuples()
            )
            + "."
            if len(missed)
            else "Every check met its target."
        )
    )
    parts.append(f"<p>{esc(text)}</p>")
    parts.append(_frame_table(checks))
    return "\n".join(parts)


def _figure_section(figures: dict[str, str]) -> str:
    if not figures:
        return ""
    parts = ["<h2>Figures</h2>"]
    for caption, path in figures.items():
        mime = mimetypes.guess_type(str(path))[0] or "image/png"
        data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
        parts.append(
            f'<figure><img src="data:{mime};base64,{data}" alt="{esc(caption)}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>"
        )
    return "\n".join(parts)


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
        return pd.DataFrame(columns=["rule", "jobs", "wall_s", "cpu_time_s", "max_rss_mb"])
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


def speed_checks(
    targets: pd.DataFrame,
    jobs: pd.DataFrame,
    statuses: pd.DataFrame,
    cores: int,
) -> pd.DataFrame:
    """Each speed target (resources/speed_targets.csv) beside what the run's benchmarked jobs
    (benchmark_jobs) measured.

    simulation_rate : a simulated dataset's pushes (its status counts) over its shards' summed
        wall time, times `cores`: the rate with every core simulating.
    cv_final_fit : the slowest noise level's train job of the configured model (its benchmark:
        the paper protocol's cross-validation and final fit, with reading and writing).
    whole_run : the span from the first job's start (its benchmark file's time less its wall
        time) to the last job's end (its file's time), in minutes: every job of these results
        ran within it (the report's own seconds and Snakemake's DAG build are not counted, and
        a report rebuilt later reads the same span). It is the run's length only if one run
        built them all; jobs of an earlier run, or benchmark files copied or `dvc pull`ed, move
        the first start (longer: the gap counts) or the file times (shorter). A span shorter
        than the jobs' summed wall time over `cores` cannot be one run's, so then that sum is
        shown instead, a lower bound on a run that builds these results from scratch. `met`:
        True when the span is one run's and within the target, False when the lower bound
        exceeds it, else None.
    Rows whose dataset did not run are left out. `met` is measured against the target as a
    floor (rates) or a ceiling (times). The targets are the issues', at paper scale: `at_scale`
    is False where the run has fewer pushes than the target's min_pushes (its dataset's, or
    all datasets' for a target without one), and the report then shows the row unchecked.
    """
    missing = sorted({"check", "dataset", "target", "unit", "min_pushes", "source"} - set(targets.columns))
    if missing:
        raise ValueError(f"the speed targets (resources/speed_targets.csv) lack the column(s) {missing}")
    if not len(jobs):
        return pd.DataFrame()  # no benchmark measured anything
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
    checks = pd.DataFrame(rows)
    if len(checks):
        checks["at_scale"] = checks["pushes"] >= checks["min_pushes"]
    return checks


def _verdict(check) -> str:
    if not check.at_scale:
        return f"not checked: {check.pushes:,.0f} of {check.min_pushes:,.0f} pushes"
    return {True: "yes", False: "no", None: "not known"}[None if pd.isna(check.met) else bool(check.met)]


def _speed_section(checks: pd.DataFrame, cores: int) -> str:
    if not len(checks):
        return "<p>No speed target applies to the benchmarks of this run.</p>"
    header = ["Check", "Dataset", "Target", "Unit", "Measured", "Met", "Source"]
    body, classes = [], []
    for r in checks.itertuples():
        dataset = r.dataset if isinstance(r.dataset, str) else ""
        body.append([r.check, dataset, f"{r.target:g}", r.unit, f"{r.measured:.1f}", _verdict(r), r.source])
        missed = r.at_scale and not pd.isna(r.met) and not r.met
        classes.append([""] * 4 + ["worse" if missed else ""] * 2 + [""])
    return (
        f"<p>Speed targets against this run's benchmarks, on {cores} cores "
        "(resources/speed_targets.csv). They hold at paper scale: a run with fewer pushes than a "
        "target names is measured, not checked. The whole run's row is the time from its first job's "
        "start to its last job's end, the run's length when one run built these results; if the "
        "benchmark files' times cannot be one run's, it is the jobs' summed wall time over the "
        "cores, a lower bound that can show the target missed, not met. A resumed or "
        "DVC-pulled build counts its earlier jobs. On a shared machine these times vary with "
        "its load.</p>\n"
        + _table(header, body, numeric=[False, False, True, False, True, False, False], cell_classes=classes)
    )


def _health_section(jobs: pd.DataFrame, speed: pd.DataFrame | None = None, cores: int = 2) -> str:
    parts = ['<h2 id="health">Run health (Snakemake benchmarks)</h2>']
    summary = benchmark_summary(jobs)
    if not len(summary):
        return parts[0] + "\n<p>No benchmark files were given.</p>"
    if speed is not None:
        parts.append(_speed_section(speed, cores))
    header = ["Rule", "Jobs", "Total wall time (s)", "Summed CPU time (s)", "Max RSS (MB)"]
    body = [
        [
            str(r.rule),
            str(int(r.jobs)),
            f"{r.wall_s:.2f}",
            "" if pd.isna(r.cpu_time_s) else f"{r.cpu_time_s:.2f}",
            "" if pd.isna(r.max_rss_mb) else f"{r.max_rss_mb:.2f}",
        ]
        for r in summary.itertuples()
    ]
    parts.append(_table(header, body, numeric=[False, True, True, True, True]))
    return "\n".join(parts)


def _plain(value):
    """Config as plain Python types so yaml.safe_dump accepts it (numpy scalars, Mappings)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def software_versions() -> dict[str, str]:
    """Python and package versions; "not installed" where a distribution is missing."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def describe(variant: dict, learners: dict | None = None, friction_output: bool = True) -> str:
    """One line naming a configuration: learner, feature set, targets, any linear base (from
    the learner's block in `learners`, config model.learners), over the outputs it fits (μ only
    with model.friction_output), and its noise draws if more than one."""
    fitted = parameter_columns(friction_output)
    logged = [SYMBOLS[p] for p in LOG_SCALE if p in fitted]
    targets = ", ".join(f"log {s}" for s in logged) if variant.get("log_targets") else "raw targets"
    text = f"{variant['learner']}, {variant['features']} features, {targets}"
    learner = variant["learner"]
    under = [p for p in linear_base_outputs(learner, (learners or {}).get(learner)) if p in fitted]
    if under:
        text += f", a ridge regression under {', '.join(LABELS[p] for p in under)}"
    draws = int(variant.get("noise_draws", 1))
    if draws > 1:
        text += f", {draws} noise draws of each training push"
    return text


def _pivot(frame: pd.DataFrame, keys: list[str]) -> tuple[list[str], list[list[str]]]:
    """One row per label: mean |APD| per parameter, CoM y MAE and off-centre |APD|, coverage."""
    parameters = [p for p in PARAMETERS if p in set(frame["parameter"])]
    header = [HEADERS.get(k, k) for k in keys] + [f"{LABELS[p]} |APD| (%)" for p in parameters]
    header += [
        "CoM y MAE (mm)",
        "CoM y |APD|, |ry| ≥ 1 mm (%)",
        "Coverage (%) " + "/".join(LABELS[p] for p in parameters),
    ]
    if "fit_s" in frame:
        header.append("Fit time (s)")
    body = []
    for values, part in frame.groupby(keys, sort=False):
        values = values if isinstance(values, tuple) else (values,)
        by = part.set_index("parameter")
        row = [format_value(k, v) for k, v in zip(keys, values, strict=True)]
        row += [f"{by.at[p, 'mean_abs_apd_pct']:.2f} ± {by.at[p, 'std_abs_apd_pct']:.2f}" for p in parameters]
        row.append(f"{by.at['com_y', 'mae']:.3f}" if "com_y" in by.index else "")
        row.append(f"{by.at['com_y', 'offcentre_abs_apd_pct']:.2f}" if "com_y" in by.index else "")
        cover = [by.at[p, "coverage_pct"] for p in parameters]
        row.append("/".join("–" if pd.isna(c) else f"{c:.0f}" for c in cover))
        if "fit_s" in frame:
            row.append(f"{part['fit_s'].iloc[0]:.1f}")
        body.append(row)
    return header, body


def _headline(protocols: pd.DataFrame, paper: pd.DataFrame, level: float, keys: Mapping[str, str]) -> str:
    """The headline table of each dataset: its protocols' configurations, and the paper's row
    where the paper has a table of the dataset's key (keys: dataset -> table key)."""
    parts = []
    table = protocols[protocols["noise_level"].round(6) == round(level, 6)].copy()
    table["configuration"] = table["configuration"].map(lambda c: CONFIGURATION_LABELS.get(c, c))
    for dataset, sub in table.groupby("dataset", sort=False):
        header, body = _pivot(sub, ["protocol", "configuration"])
        ref = paper[paper["table"] == keys.get(dataset)].set_index("parameter")
        if len(ref):
            row = ["paper", "the method's MORRF, as published"]
            for h in header[2:]:
                name = next((p for p in PARAMETERS if h == f"{LABELS[p]} |APD| (%)"), None)
                hit = name is not None and name in ref.index
                row.append(
                    f"{ref.at[name, 'mean_abs_apd_pct']:.2f} ± {ref.at[name, 'std_abs_apd_pct']:.2f}"
                    if hit
                    else "—"
                )
            body.append(row)
        parts.append(f"<h3>Dataset {esc(dataset)}</h3>")
        parts.append(_table(header, body, numeric=[False, False] + [True] * (len(header) - 2)))
    return "\n".join(parts)


def _summary_section(
    protocol_csvs: list[str],
    paper: pd.DataFrame,
    figure: str | None,
    config: dict,
    checks: pd.DataFrame,
    headline_tables: Mapping[str, str],
    speed: pd.DataFrame | None = None,
) -> str:
    parts = ['<section class="summary"><h2 id="summary">Summary</h2>']
    if not protocol_csvs:
        return parts[0] + "<p>No protocol comparison was run.</p></section>"
    protocols = pd.concat([pd.read_csv(p) for p in protocol_csvs], ignore_index=True)
    level = float(protocols["noise_level"].min())
    model = dict(config.get("model", {}), features=config.get("features", {}).get("set", "paper72"))
    best = (config.get("compare") or {}).get("best")
    learners = model.get("learners")
    with_mu = bool(model.get("friction_output", True))
    text = f"Noise ±{level:.0%}. Configured model: {describe(model, learners, with_mu)}"
    if model.get("learner") == "random_forest" and model["features"] == "paper72":
        text += " (the method's MORRF)"
    if best:
        text += f". Best configuration (compare.best): {describe(best, learners, with_mu)}"
    text += (
        ". Mean |APD| ± std over the pushes each protocol tests; the constant guess predicts the "
        "training mean and shows what the estimators add beyond it."
    )
    parts.append(f"<p>{esc(text)}</p>")
    nominal = float(config.get("model", {}).get("interval_coverage", 0.9))
    for label, part in _target_kinds(checks):
        met = int(part["met"].sum())
        coverage = (part["metric"] == "coverage_pct").all()
        missed = _with_chance(part, nominal).query("~met") if coverage else part[:0]
        chance = (
            f"; {int(missed['by_chance'].sum())} of the {len(missed)} misses lie within the "
            "chance band of their test pushes"
            if len(missed)
            else ""
        )
        parts.append(
            f'<p class="{"" if met == len(part) else "warn"}">{label}: {met} of {len(part)} met{chance} '
            '(see <a href="#targets">Accuracy targets</a>).</p>'
        )
    checked = speed[speed["at_scale"]] if speed is not None and len(speed) else pd.DataFrame()
    if len(checked):
        met = int(checked["met"].eq(True).sum())  # None (not known) is not met
        unknown = int(checked["met"].isna().sum())
        below = len(speed) - len(checked)
        parts.append(
            f'<p class="{"" if met == len(checked) else "warn"}">Speed targets: {met} of {len(checked)} met'
            + (f", {unknown} not known from the benchmarks" if unknown else "")
            + (f", {below} not checked below paper scale" if below else "")
            + ' (see <a href="#health">Run health</a>).</p>'
        )
    elif speed is not None and len(speed):
        parts.append(
            "<p>Speed targets: none checked, this run is smaller than paper scale "
            '(see <a href="#health">Run health</a>).</p>'
        )
    parts.append(_headline(protocols, paper, level, headline_tables))
    if figure:
        data = base64.b64encode(Path(figure).read_bytes()).decode("ascii")
        parts.append(
            f'<figure><img src="data:image/png;base64,{data}" alt="summary">'
            "<figcaption>Mean |APD| per parameter by protocol and configuration.</figcaption></figure>"
        )
    parts.append("</section>")
    return "\n".join(parts)


def _split_coverage(checks: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(the accuracy targets, the intervals' coverage targets) of the checks."""
    coverage = checks["metric"] == "coverage_pct"
    return checks[~coverage], checks[coverage]


def _target_kinds(checks: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """The accuracy targets and the intervals' coverage targets, each where any applies."""
    if not len(checks):
        return []
    kinds = zip(("Accuracy targets", "Interval coverage targets"), _split_coverage(checks), strict=True)
    return [(label, part) for label, part in kinds if len(part)]


def _with_chance(checks: pd.DataFrame, coverage: float) -> pd.DataFrame:
    """The coverage checks with chance_lo / chance_hi (metrics.chance_band of each row's test
    pushes around the nominal coverage) and by_chance: missed, yet inside that band."""
    out = checks.copy()
    bands = [chance_band(n, coverage) if pd.notna(n) else (np.nan, np.nan) for n in out["n_test"]]
    out["chance_lo"], out["chance_hi"] = [b[0] for b in bands], [b[1] for b in bands]
    out["by_chance"] = ~out["met"].astype(bool) & out["measured"].between(out["chance_lo"], out["chance_hi"])
    return out


def _coverage_targets(checks: pd.DataFrame, coverage: float = 0.9) -> str:
    """The coverage targets as one row per dataset and protocol, red where outside the band,
    with the band chance alone spans on the row's test pushes; coverage: the intervals'
    nominal coverage (model.interval_coverage)."""
    band = f"{checks['target_min'].iloc[0]:g}–{checks['target'].iloc[0]:g}"
    checks = _with_chance(checks, coverage)
    parameters = [p for p in PARAMETERS if p in set(checks["parameter"])]
    header = ["Dataset", "Protocol", "Test pushes", "Chance, 95% (%)"] + [
        f"{LABELS[p]} (%)" for p in parameters
    ]
    body, classes = [], []
    for (dataset, protocol), part in checks.groupby(["dataset", "protocol"], sort=False):
        by = part.set_index("parameter")
        n = part["n_test"].max()
        lo, hi = part["chance_lo"].min(), part["chance_hi"].max()
        row = [
            dataset,
            protocol,
            "" if pd.isna(n) else f"{int(n)}",
            "" if pd.isna(lo) else f"{lo:.1f}–{hi:.1f}",
        ]
        cls = ["", "", "", ""]
        for p in parameters:
            row.append(f"{by.at[p, 'measured']:.1f}" if p in by.index else "")
            cls.append("" if p not in by.index or by.at[p, "met"] else "worse")
        body.append(row)
        classes.append(cls)
    n = checks["n_test"].dropna()
    var = coverage * (1 - coverage)
    missed = checks[~checks["met"].astype(bool)]
    chance = (
        f" By chance alone a share of n pushes inside a {coverage:.0%} interval scatters by "
        f"√({var:.2g} / n): {100 * (var / n.max()) ** 0.5:.1f} points over {int(n.max())} pushes, "
        f"{100 * (var / n.min()) ** 0.5:.1f} over {int(n.min())}; the chance column is the range "
        f"that holds 95% of such shares (binomial). A miss inside its row's range cannot be told "
        f"from exact {coverage:.0%} coverage on that many pushes; one outside it is the intervals' "
        "own."
        + (
            f" Here {int(missed['by_chance'].sum())} of the {len(missed)} misses lie inside."
            if len(missed)
            else ""
        )
        if len(n)
        else ""
    )
    return (
        f"<p>Coverage of the best configuration's {coverage:.0%} intervals on the pushes each "
        "protocol tests, "
        f"noise ±{float(checks['noise_level'].iloc[0]):.0%}; the target is {band}% for every output "
        f"(red: outside it).{chance}</p>"
        + _table(header, body, numeric=[False, False] + [True] * (2 + len(parameters)), cell_classes=classes)
    )


#: the fewest tested pushes a speed's or held-out level's coverage must rest on to be named in
#: the sentence under the coverage targets
MIN_NAMED_PUSHES = 100


def _best_coverage(paths: dict[str, str]) -> pd.DataFrame:
    """The rows of the best configuration at the lowest noise level of coverage tables
    (stages.results.coverage_by), those with a coverage."""
    frames = [pd.read_csv(p) for p in paths.values()]
    frame = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    if not len(frame):
        return frame
    frame = frame[(frame["configuration"] == "best") & frame["coverage_pct"].notna()]
    return frame[frame["noise_level"] == frame["noise_level"].min()]


def _coverage_cells(rows: pd.DataFrame, column: str, values) -> list[str]:
    """ "coverage (tested pushes)" of coverage-table rows at each of `values` of `column`,
    "" where none."""
    by = rows.set_index(column)
    return [
        f"{by.at[v, 'coverage_pct']:.1f} ({int(by.at[v, 'n_test'])})" if v in by.index else "" for v in values
    ]


def _speed_coverage(paths: dict[str, str], groups: int = 1) -> str:
    """The best configuration's interval coverage per commanded pusher speed (a table per
    dataset: one row per protocol and output), with the sentence naming its extremes;
    groups: model.interval_groups, how the widths were set."""
    frame = _best_coverage(paths)
    if not len(frame):
        return ""
    blocks = []
    for dataset, of_dataset in frame.groupby("dataset", sort=False):
        speeds = sorted(of_dataset["speed_mps"].unique())
        body = []
        for (protocol, parameter), part in of_dataset.groupby(["protocol", "parameter"], sort=False):
            body.append([protocol, LABELS[parameter], *_coverage_cells(part, "speed_mps", speeds)])
        header = ["Protocol", "Output"] + [f"{s:g} m/s" for s in speeds]
        blocks.append(
            f"<details><summary>Coverage (%) per speed, {esc(dataset)}, best configuration "
            "(tested pushes)</summary>"
            + _table(header, body, numeric=[False] * 2 + [True] * len(speeds))
            + "</details>"
        )
    named = frame[frame["n_test"] >= MIN_NAMED_PUSHES]
    sentence = ""
    if len(named):
        lo, hi = named.loc[named["coverage_pct"].idxmin()], named.loc[named["coverage_pct"].idxmax()]

        def where(r):
            return f"{r['dataset']}, {r['protocol']}, {LABELS[r['parameter']]} at {r['speed_mps']:g} m/s"

        sentence = (
            f" Over the speeds with at least {MIN_NAMED_PUSHES} tested pushes it ranges from "
            f"{lo['coverage_pct']:.1f}% ({where(lo)}) to {hi['coverage_pct']:.1f}% ({where(hi)})."
        )
    how = (
        f"Their widths are set per group of the pusher's measured speed (up to {groups} "
        "equal-count groups, <code>model.interval_groups</code>): a slow push is read worse "
        "than a fast one, and one width per output would cover slow pushes too rarely and fast "
        "ones too often."
        if groups > 1
        else "Their one width per output is set by all pushes together (model.interval_groups 1)."
    )
    return (
        f"<p>Coverage per commanded pusher speed. {how}{sentence} <code>python "
        "bench/interval_groups.py</code> sets the run's intervals beside one width per output "
        "and widths per commanded speed.</p>" + "".join(blocks)
    )


#: what a held-out protocol's level is, by protocol (stages.results.HELD_OUT_LEVEL)
LEVEL_NAMES = {"heldout_friction": ("μ", ""), "heldout_mass": ("mass", " kg")}


def _level_coverage(paths: dict[str, str]) -> str:
    """The best configuration's interval coverage per held-out level (heldout_friction,
    heldout_mass; a table per dataset and protocol), with the sentence naming its extremes."""
    frame = _best_coverage(paths)
    if not len(frame):
        return ""
    blocks = []
    for (dataset, protocol), part in frame.groupby(["dataset", "protocol"], sort=False):
        name, unit = LEVEL_NAMES.get(protocol, ("level", ""))
        levels = sorted(part["held_out"].unique())
        body = []
        for parameter, rows in part.groupby("parameter", sort=False):
            body.append([LABELS[parameter], *_coverage_cells(rows, "held_out", levels)])
        header = ["Output"] + [f"{name} {v:.3g}{unit}" for v in levels]
        blocks.append(
            f"<details><summary>Coverage (%) per held-out level, {esc(dataset)}, {esc(protocol)}, "
            "best configuration (tested pushes)</summary>"
            + _table(header, body, numeric=[False] + [True] * len(levels))
            + "</details>"
        )

    def where(r):
        name, unit = LEVEL_NAMES.get(r["protocol"], ("level", ""))
        return f"{r['protocol']}, {LABELS[r['parameter']]} at {name} {r['held_out']:.3g}{unit}"

    ranges = []
    named = frame[frame["n_test"] >= MIN_NAMED_PUSHES]
    for dataset, part in named.groupby("dataset", sort=False):
        lo, hi = part.loc[part["coverage_pct"].idxmin()], part.loc[part["coverage_pct"].idxmax()]
        ranges.append(
            f"{dataset} from {lo['coverage_pct']:.1f}% ({where(lo)}) to "
            f"{hi['coverage_pct']:.1f}% ({where(hi)})"
        )
    sentence = (
        f" Over the levels with at least {MIN_NAMED_PUSHES} tested pushes it ranges, on "
        + "; on ".join(ranges)
        + "."
        if ranges
        else ""
    )
    return (
        "<p>Coverage per held-out level: under heldout_friction and heldout_mass a fold's widths "
        "come from the other levels' residuals, most of them interpolations, so an extrapolated "
        "level (the lowest or highest), or on M-Cube an object unlike the others (each of its "
        "mass levels is one object), can be covered far less than the nominal share."
        + sentence
        + "</p>"
        + "".join(blocks)
    )


def _pooled(rows: pd.DataFrame) -> tuple[float, int]:
    """(coverage %, n) of rows of a coverage table pooled over their groups."""
    n = int(rows["n_test"].sum())
    return (float((rows["coverage_pct"] * rows["n_test"]).sum() / n) if n else float("nan")), n


def _mass_coverage(paths: dict[str, str], extreme_levels: int) -> str:
    """The best configuration's interval coverage on the paper split's test pushes at its
    `extreme_levels` lightest and heaviest mass levels (split.extreme_levels) and at the others:
    the split over-represents the first, the calibration pushes hold them as the data do."""
    frame = _best_coverage(paths)
    if not len(frame):
        return ""
    body, sentences = [], []
    for dataset, part in frame.groupby("dataset", sort=False):
        levels = np.sort(part["mass_kg"].unique())
        if len(levels) < 2 * extreme_levels + 1:
            continue
        part = part.assign(
            extreme=part["mass_kg"].isin(np.r_[levels[:extreme_levels], levels[-extreme_levels:]])
        )
        pooled = []
        for parameter, rows in part.groupby("parameter", sort=False):
            (a, n_a), (b, n_b) = _pooled(rows[rows["extreme"]]), _pooled(rows[~rows["extreme"]])
            pooled.append((parameter, a, b))
            body.append([esc(dataset), LABELS[parameter], f"{a:.1f} ({n_a})", f"{b:.1f} ({n_b})"])
        share = 100 * n_a / (n_a + n_b)
        worst = min(pooled, key=lambda r: r[1] - r[2])
        sentences.append(
            f"on {dataset} {share:.0f}% of its {n_a + n_b} test pushes lie at these levels "
            f"({2 * extreme_levels} of {len(levels)}), and {LABELS[worst[0]]} is covered "
            f"{worst[1]:.1f}% there against {worst[2]:.1f}% at the others"
        )
    if not body:
        return ""
    header = ["Dataset", "Output", "Extreme levels (%, pushes)", "Other levels (%, pushes)"]
    return (
        f"<p>Coverage on the paper split by mass level: its test set over-represents the "
        f"{extreme_levels} lightest and {extreme_levels} heaviest mass levels (split.extreme_levels), "
        "while the widths are set on cross-validation pushes spread over the levels as the data "
        "are (less the test set); where those levels' residuals differ from the rest's, the test "
        "set's coverage departs from the nominal with them. The largest shortfall at those levels: "
        + "; ".join(sentences)
        + ".</p><details><summary>Coverage (%) on the paper split's test pushes by mass level, best "
        "configuration</summary>" + _table(header, body, numeric=[False, False, True, True]) + "</details>"
    )


def _targets_section(checks: pd.DataFrame, coverage: float = 0.9) -> str:
    parts = ['<h2 id="targets">Accuracy targets</h2>']
    if not len(checks):
        return parts[0] + "\n<p>No target applies to the datasets and noise levels of this run.</p>"
    checks, bands = _split_coverage(checks)
    parts.append(
        "<p>Targets of the estimator issue, read from this run's own tables "
        "(resources/accuracy_targets.csv); increase_pp is the mean |APD| at this noise level "
        "minus the lowest level's.</p>"
    )
    header = ["Dataset", "Protocol", "Noise level", "Parameter", "Metric", "Target", "Measured", "Met"]
    body, classes = [], []
    for r in checks.itertuples(index=False):
        body.append(
            [
                r.dataset,
                r.protocol,
                _noise(r.noise_level),
                LABELS[r.parameter],
                r.metric,
                f"{r.target:g}",
                f"{r.measured:.2f}",
                "yes" if r.met else "no",
            ]
        )
        classes.append([""] * 6 + ["" if r.met else "worse"] * 2)
    if len(body):
        parts.append(_table(header, body, numeric=[False] * 5 + [True, True, False], cell_classes=classes))
    if len(bands):
        parts.append(_coverage_targets(bands, coverage))
    if ((checks["metric"] == "increase_pp") & ~checks["met"].astype(bool)).any():
        parts.append(
            "<p>Where a noise target is missed, <code>python bench/noise_transient.py</code> "
            "measures on this run's push store how much of the increase the noise on the first "
            "samples of the wrench (the start's impulse) accounts for; the README's section "
            '"Noise" gives its reading and what a faster F/T rate changes.</p>'
        )
    return "\n".join(parts)


def _comparisons_section(
    comparison_tables: dict[str, str], noise_draws: int = 1, coverage: float = 0.9
) -> str:
    """noise_draws: the best configuration's (compare.best.noise_draws), which the learner and
    ablation variants inherit; the method's MORRF and the constant guess train on one.
    coverage: the intervals' nominal coverage (model.interval_coverage)."""
    parts = ['<h2 id="comparisons">Comparisons: protocols, learners, feature ablation</h2>']
    drawn = f" and its {noise_draws} noise draws of each training push" if noise_draws > 1 else ""
    kinds = {
        "Learners": f"Learners: the best configuration's features and targets{drawn}, one fit on the "
        "paper split, fit time of that fit. ",
        "Feature ablation": f"Ablation: the best configuration's learner{drawn} on each feature set. ",
    }
    run = {kind for kind in kinds for heading in comparison_tables if heading.startswith(kind)}
    skipped = ", ".join(kind.lower() for kind in kinds if kind not in run)
    if skipped:
        skipped = f" Not compared in this run (config compare: empty list): {skipped}."
    parts.append(
        "<p>Protocols: paper (the method's split), heldout_objects (grouped folds by object), "
        "heldout_friction (one μ level / M-Cube surface left out), heldout_mass (interior mass levels held "
        "out). "
        + "".join(text for kind, text in kinds.items() if kind in run)
        + f"Coverage: share of tested pushes inside their {coverage:.0%} split-conformal interval "
        "(– where not calibrated)." + skipped + "</p>"
    )
    for heading, path in comparison_tables.items():
        frame = pd.read_csv(path)
        keys = [c for c in ("protocol", "configuration", "learner", "feature_set") if c in frame]
        frame = frame.assign(**{c: frame[c].map(lambda v: CONFIGURATION_LABELS.get(v, v)) for c in keys})
        for level, sub in frame.groupby("noise_level", sort=True):
            header, body = _pivot(sub, keys)
            parts.append(f"<h3>{esc(heading)}, noise ±{float(level):.0%}</h3>")
            parts.append(
                _table(header, body, numeric=[False] * len(keys) + [True] * (len(header) - len(keys)))
            )
            if "protocol" in keys:
                parts.append(_intervals_table(sub, keys, coverage))
            detail = [*keys, "parameter", "n_test", "mean_abs_apd_pct", "std_abs_apd_pct", "bias_apd_pct"]
            detail += ["mae", "mae_unit", "offcentre_abs_apd_pct", "coverage_pct", "mean_width"]
            detail += ["fit_s"] if "fit_s" in sub else []
            parts.append(
                "<details><summary>Every column: bias, MAE, coverage and width per parameter</summary>"
                + _frame_table(sub[[c for c in detail if c in sub]])
                + "</details>"
            )
    return "\n".join(parts)


def _intervals_table(frame: pd.DataFrame, keys: list[str], coverage: float = 0.9) -> str:
    """Coverage (%) and mean width of the intervals per parameter, one row per label."""
    parameters = [p for p in PARAMETERS if p in set(frame["parameter"])]
    header = [HEADERS.get(k, k) for k in keys]
    for p in parameters:
        unit = PARAMETERS[p][1]
        header += [f"{LABELS[p]} coverage (%)", f"{LABELS[p]} mean width" + (f" ({unit})" if unit else "")]
    body = []
    for values, part in frame.groupby(keys, sort=False):
        by = part.set_index("parameter")
        row = [format_value(k, v) for k, v in zip(keys, values, strict=True)]
        for p in parameters:
            cover, width = by.at[p, "coverage_pct"], by.at[p, "mean_width"]
            row += ["–" if pd.isna(cover) else f"{cover:.1f}", "–" if pd.isna(width) else f"{width:.3g}"]
        body.append(row)
    caption = (
        f"<p>Prediction intervals: the share of tested pushes inside their interval (nominal {coverage:.0%}) "
        "and its mean width.</p>"
    )
    numeric = [False] * len(keys) + [True] * (len(header) - len(keys))
    return caption + _table(header, body, numeric=numeric)


def _toc(sections: list[tuple[str, str]]) -> str:
    items = "".join(f'<li><a href="#{anchor}">{esc(title)}</a></li>' for anchor, title in sections)
    return f"<nav><h2>Contents</h2><ol>{items}</ol></nav>"


# --------------------------------------------------------------------------- entry point


def build_report(
    out_html,
    *,
    title: str,
    tables: dict[str, str],
    paper_csv,
    headline_tables: dict[str, str] | None = None,
    figures: dict[str, str] | None = None,
    status_csvs: list[str] | None = None,
    cv_csvs: list[str] | None = None,
    extra_tables: dict[str, str] | None = None,
    comparison_tables: dict[str, str] | None = None,
    coverage_by: dict[str, dict[str, str]] | None = None,
    summary_figure: str | None = None,
    targets_csv: str | None = None,
    benchmarks: list[str] | None = None,
    config: dict | None = None,
    notes: list[str] | None = None,
    mcube_self_check: str | None = None,
    engine_checks: str | None = None,
    speed_targets_csv: str | None = None,
    cores: int | None = None,
) -> None:
    """Write one self-contained HTML report: a one-screen summary, contents, then the detail.

    Parameters
    ----------
    out_html : output file.
    title : page title.
    tables : heading -> Table I / II / cross-test CSV (per configuration, noise level,
        parameter). A heading naming a paper table ("Table I") is compared with that table.
    paper_csv : resources/paper_results.csv.
    headline_tables : dataset -> its table key (the dataset sheet's table column); the summary
        sets each dataset beside the paper's table of that key ("table1", "table2").
    figures : caption -> PNG, embedded as base64.
    status_csvs : per-dataset push status summaries (dataset, status, n_pushes[, reason]).
    cv_csvs : per-fold cross-validation summaries.
    extra_tables : heading -> CSV shown as is (numbers formatted).
    comparison_tables : heading -> comparison CSV (protocols, learners, ablation); the
        headings containing "Protocols" feed the summary.
    coverage_by : "speed" / "level" / "mass" -> dataset -> its protocols' coverage per
        commanded pusher speed / held-out level / the paper split's mass level
        (stages.results.coverage_by), shown under the coverage
        targets.
    summary_figure : the opening figure (PNG).
    targets_csv : resources/accuracy_targets.csv, checked against the best configuration.
    benchmarks : Snakemake benchmark TSVs under results/benchmarks/<rule>/.
    config : the Snakemake config, shown as YAML.
    notes : free-text remarks on the data.
    mcube_self_check : results/mcube/self_check.csv (one row per surface × shape), if M-Cube ran.
    engine_checks : results/sim/engine_checks.csv (engine_checks.engine_checks), if sim ran.
    speed_targets_csv : resources/speed_targets.csv, checked against the benchmarks.
    cores : the run's cores (Snakemake's --cores), for the rates and the whole run's bound;
        None (a cluster run) checks no speed target.
    """
    paper = pd.read_csv(paper_csv)
    table_frames = {name: pd.read_csv(path) for name, path in tables.items()}
    status_list = [pd.read_csv(p) for p in status_csvs or []]
    statuses = (
        pd.concat(status_list, ignore_index=True)
        if status_list
        else pd.DataFrame(columns=["dataset", "status", "n_pushes"])
    )
    comparison_tables = dict(comparison_tables or {})
    protocol_csvs = [p for h, p in comparison_tables.items() if "Protocols" in h]
    checks = pd.DataFrame()
    if targets_csv and protocol_csvs:
        protocols = pd.concat([pd.read_csv(p) for p in protocol_csvs], ignore_index=True)
        paper_tables = [f for f in table_frames.values() if "configuration" in f]
        combined = pd.concat(paper_tables, ignore_index=True) if paper_tables else pd.DataFrame()
        checks = tables_module.target_check(pd.read_csv(targets_csv), protocols, combined, "best")
    jobs = benchmark_jobs(list(benchmarks or []))  # read once: the speed checks, ingest, health
    speed = (
        speed_checks(pd.read_csv(speed_targets_csv), jobs, statuses, cores)
        if speed_targets_csv and cores
        else None
    )
    sections = [(f"table-{i}", name) for i, name in enumerate(table_frames)]
    anchors = [
        ("targets", "Accuracy targets"),
        *sections,
        ("comparisons", "Comparisons: protocols, learners, feature ablation"),
        ("cv", "Cross-validation"),
        ("data", "Data: pushes used and excluded"),
        ("physics", "Physics engines"),
        ("mcube", "M-Cube ingest self-check"),
        ("extra", "Further tables"),
        ("figures", "Figures"),
        ("health", "Run health"),
        ("config", "Configuration and software"),
    ]
    config = config or {}
    body = [f"<h1>{esc(title)}</h1>"]
    body.append(
        _summary_section(protocol_csvs, paper, summary_figure, config, checks, headline_tables or {}, speed)
    )
    absent = {"mcube"} if not mcube_self_check else set()
    absent |= {"physics"} if not engine_checks else set()
    body.append(_toc([a for a in anchors if a[0] not in absent]))
    model = config.get("model", {})
    nominal = float(model.get("interval_coverage", 0.9))
    groups = int(model.get("interval_groups", 1))
    coverage_by = coverage_by or {}
    body.append(
        _targets_section(checks, nominal)
        + _speed_coverage(coverage_by.get("speed", {}), groups)
        + _level_coverage(coverage_by.get("level", {}))
        + _mass_coverage(coverage_by.get("mass", {}), int(config.get("split", {}).get("extreme_levels", 3)))
    )
    body += [
        _comparison_section(name, frame, paper, anchor, nominal)
        for (anchor, _), (name, frame) in zip(sections, table_frames.items(), strict=True)
    ]
    draws = int(config.get("compare", {}).get("best", {}).get("noise_draws", 1))
    body.append(_comparisons_section(comparison_tables, draws, nominal))
    body.append(_cv_section(list(cv_csvs or [])))
    data = ['<h2 id="data">Data: pushes used and excluded</h2>']
    if notes:
        data.append("<ul>" + "".join(f"<li>{esc(n)}</li>" for n in notes) + "</ul>")
    data.append(_overview(statuses, table_frames))
    body.append("\n".join(data))
    engine = config.get("simulate", {}).get("engine", "pybullet")
    body.append(_physics_section(engine_checks, engine))
    body.append(_mcube_section(mcube_self_check, jobs))
    body.append('<div id="extra"></div>' + _extra_section(dict(extra_tables or {})))
    body.append('<div id="figures"></div>' + _figure_section(dict(figures or {})))
    body.append(_health_section(jobs, speed, cores or 0))
    config_yaml = yaml.safe_dump(_plain(config), sort_keys=False, allow_unicode=True)
    body.append(f'<h2 id="config">Configuration</h2>\n<pre>{esc(config_yaml)}</pre>')
    versions = software_versions()
    body.append("<h2>Software versions</h2>")
    body.append(_table(["Package", "Version"], [[k, v] for k, v in versions.items()]))
    page = (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{esc(title)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        + "\n".join(part for part in body if part)
        + "\n</body>\n</html>\n"
    )
    Path(out_html).parent.mkdir(parents=True, exist_ok=True)
    Path(out_html).write_text(page, encoding="utf-8")
