"""Stages of workflow/rules/results.smk."""

from __future__ import annotations

import pandas as pd

from .. import tables
from ..metrics import flagged_summary, summarize
from ..protocols import PROTOCOLS
from . import read_csv


def _predictions(prediction_csvs: list[str]) -> pd.DataFrame:
    return pd.concat([read_csv(p, "predictions") for p in prediction_csvs], ignore_index=True)


def results_table(
    prediction_csvs: list[str], labels: list[dict], out_csv: str, out_md: str, out_tex: str
) -> None:
    """Table I / II / a cross-test: per configuration, noise level and parameter."""
    frames = [_predictions([p]) for p in prediction_csvs]
    table = tables.labelled_summary(frames, labels, by=["dataset", "noise_level"])
    tables.write_table(table, out_csv, out_md, out_tex)


def comparison_table(
    prediction_csvs: list[str],
    fits_csvs: list[str],
    labels: list[dict],
    out_csv: str,
    out_md: str,
    out_tex: str,
) -> None:
    """A comparison (protocols, learners, ablation): per label, noise level and parameter, with
    the seconds of the fit that made the predictions (mean over folds under a held-out protocol)."""
    frames = [_predictions([p]) for p in prediction_csvs]
    fits = [read_csv(p, "fit times") for p in fits_csvs] if fits_csvs else None
    table = tables.labelled_summary(frames, labels, by=["dataset", "noise_level"], fits=fits)
    tables.write_table(table, out_csv, out_md, out_tex)


#: the column each held-out protocol's folds share: the level it holds out (protocols.Protocol)
HELD_OUT_LEVEL = {name: p.held_out for name, p in PROTOCOLS.items() if p.held_out}

#: what rule coverage_by groups the intervals' coverage by ({by} wildcard) -> prediction column
COVERAGE_BY = {"speed": "speed_mps", "level": "held_out", "mass": "mass_kg"}


def coverage_by(prediction_csvs: list[str], labels: list[dict], out_csv: str, by: str) -> None:
    """The protocols' interval coverage (%), mean width and n_test per commanded pusher speed
    (by "speed": the widths are set per measured-speed group, bench/interval_groups.py), per
    held-out level of heldout_friction and heldout_mass (by "level", column held_out: there a
    fold's widths come from the other levels' residuals, mostly interpolations, which can
    understate an extrapolated level's), or per mass level of the paper protocol's test pushes
    (by "mass": split.split_pushes over-represents the extreme levels in them, while the
    calibration pushes hold the levels as the data do, less the test set). With each group's
    flagged_pct and coverage_unflagged_pct (metrics.flagged_summary: the pushes its model flags
    out of domain, the coverage of the others; NaN for predictions without the flag) and
    extrapolated_pct (metrics.summarize: its estimates outside the true values their model
    trained on)."""
    if by not in COVERAGE_BY:
        raise ValueError(f"coverage by {by!r}: known {sorted(COVERAGE_BY)}")
    parts, keys = [], set()
    for path, label in zip(prediction_csvs, labels, strict=True):
        if by == "mass" and label.get("protocol") != "paper":
            continue
        frame = _predictions([path])
        if by == "level":
            column = HELD_OUT_LEVEL.get(label.get("protocol"))
            if column is None:
                continue
            frame = frame.assign(held_out=frame[column])
        parts.append(coverage_rows(frame, label, by))
        keys |= set(label)
    columns = [k for k in ("protocol", "configuration") if k in keys]
    columns += ["dataset", "noise_level", COVERAGE_BY[by]]
    columns += ["parameter", "n_test", "coverage_pct", "mean_width", "flagged_pct", "coverage_unflagged_pct"]
    columns += ["extrapolated_pct"]
    if not parts:  # no held-out level (or no paper protocol) among this run's protocols
        pd.DataFrame(columns=columns).to_csv(out_csv, index=False)
        return
    pd.concat(parts, ignore_index=True)[columns].to_csv(out_csv, index=False)


def coverage_rows(frame: pd.DataFrame, label: dict, by: str) -> pd.DataFrame:
    """coverage_by's rows of one prediction frame (with its held_out column for by "level")."""
    group = ["dataset", "noise_level", COVERAGE_BY[by]]
    table = tables.labelled_summary([frame], [label], by=group)
    return table.merge(flagged_summary(frame, group), on=[*group, "parameter"], how="left")


def figure_summary(protocol_csvs: list[str], out_png: str, out_pdf: str) -> None:
    from .. import figures  # on use: matplotlib and seaborn cost seconds per job

    frames = pd.concat([read_csv(p, "protocol table") for p in protocol_csvs], ignore_index=True)
    figures.plot_summary(frames, out_png, out_pdf)


def error_by_start(prediction_csvs: list[str], out_csv: str) -> None:
    """CoM y error broken down by the push's start point: the face-centre start has ry = 0."""
    preds = _predictions(prediction_csvs)
    preds["start_mm"] = (preds["start_m"] * 1000).round(1)
    table = summarize(preds, by=["dataset", "noise_level", "start_mm"])
    table[table["parameter"] == "com_y"].to_csv(out_csv, index=False)


def figure_by_group(
    prediction_csv: str, out_png: str, out_pdf: str, title: str, group_label: str, group_column: str
) -> None:
    from .. import figures

    figures.plot_by_group(
        read_csv(prediction_csv, "predictions"),
        out_png,
        out_pdf,
        group=group_column,
        group_label=group_label,
        title=title,
    )


def figure_by_mass(prediction_csv: str, out_png: str, out_pdf: str, title: str) -> None:
    from .. import figures

    figures.plot_by_mass(read_csv(prediction_csv, "predictions"), out_png, out_pdf, title=title)


def planned_pushes(config: dict) -> int:
    """Pushes the config's grid asks for: cubes × profiles."""
    g, p = config["cube_grid"], config["push_profiles"]
    cubes = g["mass_kg"]["n"] * g["friction"]["n"] * g["edge_m"]["n"]
    return cubes * len(p["start_fraction"]) * len(p["end_fraction"]) * len(p["speed_mps"])


def build_report(out_html: str, inputs: dict, config: dict) -> None:
    """The report (pushinertia.report.build_report) of the inputs the report rule names, with
    the notes on the run's plan and on the checks that passed added to the rule's."""
    from .. import report

    notes = list(inputs.get("notes", []))
    if inputs.get("simulated"):
        notes.append(
            f"The config's grid plans {planned_pushes(config):,} simulated pushes (cubes × profiles). "
            "The paper's text says 48,000 pushes, but its own factors (20×6×3 cubes × 5×5×4 profiles) "
            "give 36,000; this workflow follows the factors. The counts below are what this run simulated."
        )
    # Each of these stops the run when it fails, so a report exists only if all of them passed.
    notes.append(
        "Checks passed in this run: the config against its schema; every push store's layout on "
        "read (columns, offsets, sample counts); finite features for every push that reaches "
        "the model (a NaN or inf stops the run and names the push ids)."
    )
    report.build_report(out_html, {**inputs, "notes": notes}, config)
