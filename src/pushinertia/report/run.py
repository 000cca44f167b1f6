"""The run's own record: the data used and excluded, the physics engines, the M-Cube ingest's
self-check, further tables, figures, run health, the configuration and the software."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .kit import esc, frame_table, image, noise, table


def overview(statuses: pd.DataFrame, tables: dict[str, pd.DataFrame]) -> str:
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
            parts.append(table(header, body, numeric=numeric, row_classes=row_classes))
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
            body.append([name, noise(level), str(n_test), rest])
    if not body:
        return ""
    header = ["Table", "Noise level", "Test pushes (n_test)", "Used pushes not in the test set"]
    return table(header, body, numeric=[False, True, True, True])


def data_section(
    notes: list[str],
    statuses: pd.DataFrame,
    tables: dict[str, pd.DataFrame],
    evidence: Mapping[str, pd.DataFrame] | None = None,
) -> str:
    """The data used and excluded; evidence: per real dataset its rejected files with the
    evidence for each reason (rule mcube_evidence)."""
    data = ['<h2 id="data">Data: pushes used and excluded</h2>']
    if notes:
        data.append("<ul>" + "".join(f"<li>{esc(n)}</li>" for n in notes) + "</ul>")
    data.append(overview(statuses, tables))
    for dataset, frame in (evidence or {}).items():
        data.append(rejection_evidence(dataset, frame))
    return "\n".join(data)


def rejection_evidence(dataset: str, frame: pd.DataFrame) -> str:
    """One dataset's rejected files: status, whether the data corroborate it, and the evidence."""
    parts = [f"<h3>Rejected files of {esc(dataset)} and the evidence for each</h3>"]
    if not len(frame):
        return parts[0] + "<p>No file was rejected.</p>"
    justified = frame["justified"].astype(bool)
    counts = ", ".join(
        f"{status}: {int(group['justified'].astype(bool).sum())} of {len(group)}"
        for status, group in frame.groupby("status", sort=True)
    )
    parts.append(
        f"<p>{esc(f'{int(justified.sum())} of {len(frame)} rejections justified ({counts})')}: each "
        "reason measured again from the raw file by another quantity than the reader's rule "
        "(pushinertia.mcube.evidence); a status with no corroboration is not justified.</p>"
    )
    body = [
        [Path(str(r["path"])).name, str(r["status"]), "yes" if r["justified"] else "no", str(r["evidence"])]
        for r in frame.to_dict("records")
    ]
    classes = [["", "", "" if r["justified"] else "worse", ""] for r in frame.to_dict("records")]
    parts.append(table(["file", "status", "justified", "evidence"], body, cell_classes=classes))
    return "\n".join(parts)


def mcube_section(checks: pd.DataFrame | None, summary: pd.DataFrame | None) -> str:
    """The M-Cube ingest's self-check (one row per surface × shape) and its totals and rate
    (the ingest_summary check): first-contact gap, force sign, tracker flips."""
    if checks is None:
        return ""
    parts = ['<h2 id="mcube">M-Cube ingest self-check</h2>']
    if not len(checks):
        return parts[0] + "\n<p>No M-Cube file was found.</p>"
    s = summary.iloc[0]
    rate = float(s["files_per_s"])
    text = (
        f"{int(s['n_files'])} file(s) read in {int(s['n_groups'])} surface × shape group(s)"
        + (
            f" at {rate:.1f} files/s of ingest-job wall time (job start-up included)"
            if np.isfinite(rate)
            else ""
        )
        + ". First-contact gap (rod centre at the start of the push against the contact the file "
        "name and outline give, plus the rod radius): median of the groups' medians "
        f"{s['median_gap_mm']:.2f} mm, "
        f"largest group median {s['max_group_gap_mm']:.2f} mm, largest single file "
        f"{s['max_file_gap_mm']:.2f} mm; {int(s['n_contact_gap'])} file(s) excluded for "
        f"their gap. Force sign: {int(s['n_force_sign'])} of {int(s['n_checked'])} checked file(s) push "
        "with the force against the "
        f"rod's motion. Tracker flips corrected: {int(s['n_flips'])} sample(s) in "
        f"{int(s['n_files_flipped'])} file(s); {int(s['n_tracker_jump'])} file(s) "
        "skipped for a yaw jump no flip explains."
    )
    parts.append(f"<p>{esc(text)}</p>")
    parts.append(frame_table(checks))
    return "\n".join(parts)


def physics_section(checks: pd.DataFrame | None, engine: str) -> str:
    """Both engines' checks against the quasi-static model, and which one simulated this run."""
    if checks is None:
        return ""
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
    parts.append(frame_table(checks))
    return "\n".join(parts)


def extra_section(extra: Mapping[str, pd.DataFrame]) -> str:
    parts = []
    for heading, frame in extra.items():
        parts.append(f"<h2>{esc(heading)}</h2>")
        parts.append(frame_table(frame))
    return "\n".join(parts)


def figure_section(figures: Mapping[str, str]) -> str:
    if not figures:
        return ""
    return "\n".join(
        ["<h2>Figures</h2>"] + [image(path, caption, caption) for caption, path in figures.items()]
    )


def _speed_section(checks: pd.DataFrame, cores: int) -> str:
    if not len(checks):
        return "<p>No speed target applies to the benchmarks of this run.</p>"
    header = ["Check", "Dataset", "Target", "Unit", "Measured", "Met", "Source"]
    body, classes = [], []
    for r in checks.itertuples():
        dataset = r.dataset if isinstance(r.dataset, str) else ""
        body.append([r.check, dataset, f"{r.target:g}", r.unit, f"{r.measured:.1f}", r.verdict, r.source])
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
        + table(header, body, numeric=[False, False, True, False, True, False, False], cell_classes=classes)
    )


def health_section(times: pd.DataFrame, speed: pd.DataFrame | None, cores: int) -> str:
    """Run health: the speed checks (None: not checked, a run without --cores) and the per-rule
    times (the speed_checks rule's rule_times)."""
    parts = ['<h2 id="health">Run health (Snakemake benchmarks)</h2>']
    if not len(times):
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
        for r in times.itertuples()
    ]
    parts.append(table(header, body, numeric=[False, True, True, True, True]))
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


def config_section(config: Mapping, versions: Mapping[str, str]) -> str:
    """The run's config as YAML, and the software versions (pushinertia.card.versions)."""
    config_yaml = yaml.safe_dump(_plain(config), sort_keys=False, allow_unicode=True)
    return "\n".join(
        [
            f'<h2 id="config">Configuration</h2>\n<pre>{esc(config_yaml)}</pre>',
            "<h2>Software versions</h2>",
            table(["Package", "Version"], [[k, v] for k, v in versions.items()]),
        ]
    )
