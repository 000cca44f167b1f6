"""build_report: read the report's inputs (one mapping the rule builds) and assemble the page."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from pushinertia.card import versions as software_versions

from .accuracy import comparison_section, comparisons_section, cv_section
from .coverage import level_coverage, mass_coverage, speed_coverage, targets_section
from .kit import CSS, esc
from .run import (
    config_section,
    data_section,
    extra_section,
    figure_section,
    health_section,
    mcube_section,
    physics_section,
)
from .summary import summary_section
from .transfer import known_surface_section, same_objects_section, transfer_section

#: the check tables build_report renders (inputs["checks"]: name -> CSV), by the rule that writes them
CHECKS = {
    "speed": "speed_checks: the speed targets' verdicts",
    "rule_times": "speed_checks: per-rule times of the benchmarked jobs",
    "targets": "accuracy_targets: the targets against the best configuration",
    "configurations": "configurations: the headline configurations described",
    "cv": "cv_summary: the cross-validation folds summarised",
    "coverage_speed": "coverage_summary: coverage per commanded speed",
    "coverage_level": "coverage_summary: coverage per held-out level",
    "coverage_mass": "coverage_summary: coverage pooled over the mass levels",
}


def _read(path: str | None) -> pd.DataFrame | None:
    return pd.read_csv(path) if path else None


def build_report(out_html, inputs: Mapping, config: Mapping) -> None:
    """Write one self-contained HTML report: a one-screen summary, contents, then the detail.

    Parameters
    ----------
    out_html : output file.
    inputs : what the report rule gives (workflow/rules/common.smk report_inputs), by name:
        title : page title.
        paper : resources/paper_results.csv.
        tables : Table I / II / cross-test CSVs, each {heading, path, paper_table}: the paper's
            table it is compared with (None or a key the paper lacks: measured values only).
        headline_tables : dataset -> the paper's table its headline sits beside.
        comparisons : comparison CSVs, each {heading, path, comparison}: protocols (the
            summary's headline reads them), learners or ablation.
        figures : caption -> PNG, embedded as base64; summary_figure : the opening figure.
        status : per-dataset push status summaries (dataset, status, n_pushes[, reason]).
        extra : heading -> CSV shown as is (numbers formatted).
        checks : name -> CSV of the check rules (CHECKS).
        sim_to_real : the sim → real check (real recordings no model trained on), or None.
        same_objects : its real pushes object by object beside the same objects in
            simulation (the same_objects check), or None.
        known_surface : each real test set's known-surface table (rule known_surface).
        evidence : each real test set's rejected files with the evidence for each (rule
            mcube_evidence), by dataset.
        mcube_self_check, mcube_ingest : the M-Cube ingest's self-check and its totals and
            rate (the ingest_summary check), or None.
        engine_checks : both engines against the quasi-static model, or None.
        notes : free-text remarks on the data.
        facts : cores (the run's --cores; None: a cluster run, no speed target checked),
            interval_coverage (model.interval_coverage, a fraction), interval_groups
            (model.interval_groups), engine (simulate.engine), stand_ins (the datasets
            simulated in a real dataset's format: their headings say stand-in).
    config : the Snakemake config, shown as YAML.
    """
    facts = inputs["facts"]
    checks = {name: pd.read_csv(path) for name, path in inputs["checks"].items()}
    missing = sorted(set(CHECKS) - set(checks))
    if missing:
        raise ValueError(f"the report lacks the check table(s) {missing}")
    paper = pd.read_csv(inputs["paper"])
    known = set(paper["table"].unique())
    tables = [(entry, pd.read_csv(entry["path"])) for entry in inputs["tables"]]
    comparisons = [(entry, pd.read_csv(entry["path"])) for entry in inputs["comparisons"]]
    protocol_frames = [frame for entry, frame in comparisons if entry["comparison"] == "protocols"]
    protocols = pd.concat(protocol_frames, ignore_index=True) if protocol_frames else pd.DataFrame()
    status_list = [pd.read_csv(p) for p in inputs["status"]]
    statuses = (
        pd.concat(status_list, ignore_index=True)
        if status_list
        else pd.DataFrame(columns=["dataset", "status", "n_pushes"])
    )
    cores = facts.get("cores")
    speed = checks["speed"] if cores else None
    nominal = float(facts["interval_coverage"])
    configurations = checks["configurations"]
    labels = dict(zip(configurations["configuration"], configurations["label"], strict=True))
    by = configurations.set_index("configuration")
    draws = int(by.at["best", "noise_draws"]) if "best" in by.index else 1
    targets = checks["targets"]

    sections = [(f"table-{i}", entry["heading"]) for i, (entry, _) in enumerate(tables)]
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
    absent = {"mcube"} if not inputs.get("mcube_self_check") else set()
    absent |= {"physics"} if not inputs.get("engine_checks") else set()
    items = "".join(f'<li><a href="#{a}">{esc(t)}</a></li>' for a, t in anchors if a not in absent)

    stand_ins = frozenset(facts.get("stand_ins", ()))
    check = _read(inputs.get("sim_to_real"))
    transfer = transfer_section(check, paper, labels, stand_ins, nominal)
    transfer += same_objects_section(_read(inputs.get("same_objects")), check, labels, stand_ins)
    surfaces = {
        Path(p).name.removesuffix("_known_surface.csv"): pd.read_csv(p)
        for p in inputs.get("known_surface", [])
    }
    transfer += known_surface_section(surfaces)
    body = [f"<h1>{esc(inputs['title'])}</h1>"]
    body.append(
        summary_section(
            protocols,
            paper,
            inputs.get("summary_figure"),
            configurations,
            targets,
            inputs["headline_tables"],
            speed,
            transfer,
            stand_ins,
            checks["coverage_level"],
        )
    )
    body.append(f"<nav><h2>Contents</h2><ol>{items}</ol></nav>")
    body.append(
        targets_section(targets, nominal)
        + speed_coverage(checks["coverage_speed"], int(facts["interval_groups"]))
        + level_coverage(checks["coverage_level"])
        + mass_coverage(checks["coverage_mass"])
    )
    body += [
        comparison_section(
            entry["heading"],
            frame,
            paper,
            entry["paper_table"] if entry.get("paper_table") in known else None,
            anchor,
            labels,
            nominal,
        )
        for (anchor, _), (entry, frame) in zip(sections, tables, strict=True)
    ]
    body.append(comparisons_section(comparisons, labels, draws, nominal))
    body.append(cv_section(checks["cv"], labels))
    frames = {entry["heading"]: frame for entry, frame in tables}
    evidence = {name: pd.read_csv(path) for name, path in inputs.get("evidence", {}).items()}
    body.append(data_section(list(inputs.get("notes", [])), statuses, frames, evidence))
    body.append(physics_section(_read(inputs.get("engine_checks")), facts["engine"]))
    body.append(mcube_section(_read(inputs.get("mcube_self_check")), _read(inputs.get("mcube_ingest"))))
    extra = {heading: pd.read_csv(path) for heading, path in inputs.get("extra", {}).items()}
    body.append('<div id="extra"></div>' + extra_section(extra))
    body.append('<div id="figures"></div>' + figure_section(dict(inputs.get("figures", {}))))
    body.append(health_section(checks["rule_times"], speed, cores or 0))
    body.append(config_section(config, software_versions()))
    page = (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{esc(inputs['title'])}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
        + "\n".join(part for part in body if part)
        + "\n</body>\n</html>\n"
    )
    Path(out_html).parent.mkdir(parents=True, exist_ok=True)
    Path(out_html).write_text(page, encoding="utf-8")
