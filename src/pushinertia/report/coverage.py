"""The accuracy and coverage targets (the accuracy_targets check) and the intervals' coverage
per speed, held-out level and mass level (the coverage_summary checks)."""

from __future__ import annotations

import pandas as pd

from pushinertia.checks.coverage import LEVEL_METRIC, MIN_NAMED_PUSHES, judged_levels
from pushinertia.metrics import LABELS, PARAMETERS
from pushinertia.protocols import PROTOCOLS

from .kit import esc, noise, table

#: what a held-out protocol's level is called, and its unit, by protocol (the registry's)
LEVEL_NAMES = {name: (p.level_name, p.level_unit) for name, p in PROTOCOLS.items() if p.held_out}
#: the estimated parameter whose true value a held-out protocol's levels are (mass, μ)
LEVEL_PARAMETER = {
    name: k
    for name, p in PROTOCOLS.items()
    for k, (column, _, _) in PARAMETERS.items()
    if column == p.held_out
}


def split_coverage(checks: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(the accuracy targets, the intervals' coverage targets) of the checks."""
    coverage = checks["metric"] == "coverage_pct"
    return checks[~coverage], checks[coverage]


def target_kinds(checks: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """The accuracy targets and the intervals' coverage targets, each where any applies."""
    if not len(checks):
        return []
    kinds = zip(("Accuracy targets", "Interval coverage targets"), split_coverage(checks), strict=True)
    return [(label, part) for label, part in kinds if len(part)]


def targets_section(checks: pd.DataFrame, coverage: float = 0.9) -> str:
    """The target checks; coverage: the intervals' nominal coverage (model.interval_coverage)."""
    parts = ['<h2 id="targets">Accuracy targets</h2>']
    if not len(checks):
        return parts[0] + "\n<p>No target applies to the datasets and noise levels of this run.</p>"
    checks, bands = split_coverage(checks)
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
                noise(r.noise_level),
                LABELS[r.parameter],
                r.metric,
                f"{r.target:g}",
                f"{r.measured:.2f}",
                "yes" if r.met else "no",
            ]
        )
        classes.append([""] * 6 + ["" if r.met else "worse"] * 2)
    if len(body):
        parts.append(table(header, body, numeric=[False] * 5 + [True, True, False], cell_classes=classes))
    if len(bands):
        parts.append(coverage_targets(bands, coverage))
    if ((checks["metric"] == "increase_pp") & ~checks["met"].astype(bool)).any():
        parts.append(
            "<p>Where a noise target is missed, <code>python bench/noise_transient.py</code> "
            "measures on this run's push store how much of the increase the noise on the first "
            "samples of the wrench (the start's impulse) accounts for; docs/estimator.md "
            '("Known limits", "Noise") gives its reading and what a faster F/T rate changes.</p>'
        )
    return "\n".join(parts)


def coverage_targets(checks: pd.DataFrame, coverage: float = 0.9) -> str:
    """The coverage targets (with their chance band: chance_lo, chance_hi, by_chance) as one row
    per dataset and protocol, red where outside the target; coverage: the intervals' nominal
    coverage (model.interval_coverage)."""
    band = f"{checks['target_min'].iloc[0]:g}–{checks['target'].iloc[0]:g}"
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
            f" Here {int(missed['by_chance'].astype(bool).sum())} of the {len(missed)} misses lie inside."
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
        + table(header, body, numeric=[False, False] + [True] * (2 + len(parameters)), cell_classes=classes)
    )


def _coverage_cells(rows: pd.DataFrame, column: str, values) -> list[str]:
    """ "coverage (tested pushes)" of coverage-table rows at each of `values` of `column`,
    "" where none."""
    by = rows.set_index(column)
    return [
        f"{by.at[v, 'coverage_pct']:.1f} ({int(by.at[v, 'n_test'])})" if v in by.index else "" for v in values
    ]


def speed_coverage(frame: pd.DataFrame, groups: int = 1) -> str:
    """The best configuration's coverage per commanded pusher speed (checks.coverage.
    speed_summary; a table per dataset: one row per protocol and output), with the sentence
    naming its extremes; groups: model.interval_groups, how the widths were set."""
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
            + table(header, body, numeric=[False] * 2 + [True] * len(speeds))
            + "</details>"
        )
    sentence = ""
    if frame["lowest"].any():
        lo, hi = frame[frame["lowest"]].iloc[0], frame[frame["highest"]].iloc[0]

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


def _level_cell(row) -> tuple[str, str]:
    """(text, class) of one output's coverage at a level: its coverage, and where the model flags
    some of the level's pushes out of domain, that of the others; red where its target is missed."""
    text = f"{row['coverage_pct']:.1f}"
    if row.get("flagged_pct", 0) > 0 and pd.notna(row.get("coverage_unflagged_pct")):
        text += f" ({row['coverage_unflagged_pct']:.1f})"
    return text, "worse" if str(row.get("met")).lower() == "false" else ""


def _verdict(level) -> str:
    if level is None:
        return ""
    if not level.met:
        return "missed: " + ", ".join(LABELS[p] for p in level.missed)
    return "met by its flags" if level.by_flags else "met"


def level_coverage(frame: pd.DataFrame) -> str:
    """The best configuration's coverage per held-out level (checks.coverage.level_summary;
    heldout_friction, heldout_mass; a table per dataset and protocol, one row per level with
    its flagged share and verdict), with the sentences naming each dataset's extremes and
    counting the levels that meet their target."""
    if not len(frame):
        return ""
    levels = judged_levels(frame)
    judged = {(r.dataset, r.protocol, r.held_out): r for r in levels.itertuples(index=False)}
    blocks = []
    for (dataset, protocol), part in frame.groupby(["dataset", "protocol"], sort=False):
        name, unit = LEVEL_NAMES.get(protocol, ("level", ""))
        parameters = list(dict.fromkeys(part["parameter"]))
        held = LEVEL_PARAMETER.get(protocol)
        body, classes = [], []
        for level, rows in part.groupby("held_out", sort=True):
            by = rows.set_index("parameter")
            cells = [_level_cell(by.loc[p]) if p in by.index else ("", "") for p in parameters]
            flagged = rows["flagged_pct"].iloc[0] if "flagged_pct" in rows else float("nan")
            beyond = (
                by.at[held, "extrapolated_pct"] if held in by.index and "extrapolated_pct" in by else None
            )
            verdict = _verdict(judged.get((dataset, protocol, level)))
            body.append(
                [
                    f"{level:.3g}{unit}",
                    f"{int(rows['n_test'].max())}",
                    "" if pd.isna(flagged) else f"{flagged:.1f}",
                    "" if beyond is None or pd.isna(beyond) else f"{beyond:.1f}",
                    *[c[0] for c in cells],
                    verdict,
                ]
            )
            classes.append(
                ["", "", "", "", *[c[1] for c in cells], "worse" if verdict.startswith("missed") else ""]
            )
        header = [f"Held-out {name}", "Pushes", "Flagged (%)"]
        header += [f"{LABELS[held]} extrapolated (%)" if held else "Extrapolated (%)"]
        header += [f"{LABELS[p]} (%)" for p in parameters] + ["Verdict"]
        blocks.append(
            f"<details><summary>Coverage (%) per held-out level, {esc(dataset)}, {esc(protocol)}, "
            "best configuration</summary>"
            + table(
                header, body, numeric=[False] + [True] * (3 + len(parameters)) + [False], cell_classes=classes
            )
            + "</details>"
        )

    def where(r):
        name, unit = LEVEL_NAMES.get(r["protocol"], ("level", ""))
        return f"{r['protocol']}, {LABELS[r['parameter']]} at {name} {r['held_out']:.3g}{unit}"

    ranges = []
    for dataset, part in frame[frame["lowest"] | frame["highest"]].groupby("dataset", sort=False):
        lo, hi = part[part["lowest"]].iloc[0], part[part["highest"]].iloc[0]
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
        + " "
        + level_targets_text(frame, levels)
        + "</p>"
        + "".join(blocks)
    )


def level_targets_text(frame: pd.DataFrame, levels: pd.DataFrame) -> str:
    """The per-level target and how many of the levels judged in `frame` meet it (levels:
    checks.coverage.judged_levels of it), "" where none is judged."""
    if not len(levels):
        return ""
    floor = frame["target_min"].dropna()
    floors = "–".join(f"{v:g}" for v in sorted(set(floor)))
    return (
        f"A level meets its target (resources/accuracy_targets.csv, {LEVEL_METRIC}) where every "
        f"output's intervals cover at least {floors}% of its pushes, or of those its fold's model "
        "does not flag out of domain (the flagged share and, in brackets, the coverage of the "
        "others stand in the tables; the domain score is fitted on the fold's training pushes; "
        "the extrapolated share is of the level's own quantity, estimated outside the true values "
        "its fold's model trained on, which `pushinertia predict` warns of, not a flag): "
        f"{int(levels['met'].sum())} of {len(levels)} levels met, "
        f"{int(levels['by_flags'].sum())} of them by their flags."
    )


def mass_coverage(frame: pd.DataFrame) -> str:
    """The best configuration's coverage on the paper split's test pushes pooled over its extreme
    mass levels and over the others (checks.coverage.mass_summary)."""
    if not len(frame):
        return ""
    body, sentences = [], []
    for dataset, part in frame.groupby("dataset", sort=False):
        for r in part.itertuples(index=False):
            body.append(
                [
                    esc(dataset),
                    LABELS[r.parameter],
                    f"{r.extreme_coverage_pct:.1f} ({int(r.extreme_n_test)})",
                    f"{r.other_coverage_pct:.1f} ({int(r.other_n_test)})",
                ]
            )
        worst = part[part["largest_shortfall"].astype(bool)].iloc[0]
        # every output is tested on the same pushes; the check took the share from the last
        first, last = part.iloc[0], part.iloc[-1]
        n = int(last["extreme_n_test"] + last["other_n_test"])
        sentences.append(
            f"on {dataset} {first['extreme_share_pct']:.0f}% of its {n} test pushes lie at these "
            f"levels ({2 * int(first['extreme_levels'])} of {int(first['levels'])}), and "
            f"{LABELS[worst['parameter']]} is covered {worst['extreme_coverage_pct']:.1f}% there against "
            f"{worst['other_coverage_pct']:.1f}% at the others"
        )
    extreme_levels = int(frame["extreme_levels"].iloc[0])
    header = ["Dataset", "Output", "Extreme levels (%, pushes)", "Other levels (%, pushes)"]
    return (
        f"<p>Coverage on the paper split by mass level: its test set over-represents the "
        f"{extreme_levels} lightest and {extreme_levels} heaviest mass levels (split.extreme_levels), "
        "while the widths are set on cross-validation pushes spread over the levels as the data "
        "are (less the test set); where those levels' residuals differ from the rest's, the test "
        "set's coverage departs from the nominal with them. The largest shortfall at those levels: "
        + "; ".join(sentences)
        + ".</p><details><summary>Coverage (%) on the paper split's test pushes by mass level, best "
        "configuration</summary>" + table(header, body, numeric=[False, False, True, True]) + "</details>"
    )
