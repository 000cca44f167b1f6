"""The results tables beside the paper's, the comparisons (protocols, learners, ablation) and the
cross-validation summary."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from pushinertia.metrics import LABELS, PARAMETERS
from pushinertia.tables import HEADERS, comparison_with_paper, fixed2, format_value

from .kit import esc, frame_table, noise, table


def comparison_section(
    name: str,
    frame: pd.DataFrame,
    paper: pd.DataFrame,
    paper_name: str | None,
    anchor: str,
    labels: Mapping[str, str],
    coverage: float = 0.9,
) -> str:
    """Measured |APD|, bias and MAE per configuration and noise level beside the paper's numbers.

    paper_name : the paper's table this one is compared with (the rule's fact), None for none.
    labels : configuration name -> the report's label (the configurations check).
    coverage : the intervals' nominal coverage, a fraction (model.interval_coverage).
    """
    compared = comparison_with_paper(frame, paper, paper_name or "")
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
            label = f" — {labels.get(configuration, configuration)}" if configuration else ""
            parts.append(f"<h3>Dataset {esc(dataset)}{esc(label)}</h3>")
            parts.append(html_table)
    if paper_name:
        parts.append(
            f'<p class="{"warn" if n_worse else ""}">{n_worse} cell(s) worse than the paper (red).</p>'
        )
    return "\n".join(parts)


def _paper_table(by_dataset: pd.DataFrame) -> tuple[str, int]:
    levels = sorted(by_dataset["noise_level"].unique())
    group_header = [("", 1)] + [(f"Noise level {noise(lv)}", 5) for lv in levels]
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
    return table(header, body, group_header=group_header, numeric=numeric, cell_classes=classes), n_worse


def pivot(frame: pd.DataFrame, keys: list[str]) -> tuple[list[str], list[list[str]]]:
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


#: the comparisons a run may make beside the protocols (the rule's comparison names) -> the
#: sentence introducing them, given the best configuration's noise draws (" and its n ..." or "")
KINDS = {
    "learners": lambda drawn: (
        f"Learners: the best configuration's features and targets{drawn}, one fit "
        "on the paper split, fit time of that fit. "
    ),
    "ablation": lambda drawn: f"Ablation: the best configuration's learner{drawn} on each feature set. ",
}
#: how the introduction names a comparison not run
KIND_NAMES = {"learners": "learners", "ablation": "feature ablation"}


def comparisons_section(
    comparisons: list[tuple[dict, pd.DataFrame]],
    labels: Mapping[str, str],
    noise_draws: int = 1,
    coverage: float = 0.9,
) -> str:
    """comparisons : (entry, table) per comparison table; entry: heading and comparison
    (protocols, learners, ablation), as the rule names them.
    noise_draws: the best configuration's (compare.best.noise_draws), which the learner and
    ablation variants inherit; the method's MORRF and the constant guess train on one.
    coverage: the intervals' nominal coverage (model.interval_coverage)."""
    parts = ['<h2 id="comparisons">Comparisons: protocols, learners, feature ablation</h2>']
    drawn = f" and its {noise_draws} noise draws of each training push" if noise_draws > 1 else ""
    run = {entry["comparison"] for entry, _ in comparisons}
    skipped = ", ".join(KIND_NAMES[kind] for kind in KINDS if kind not in run)
    if skipped:
        skipped = f" Not compared in this run (config compare: empty list): {skipped}."
    parts.append(
        "<p>Protocols: paper (the method's split), heldout_objects (grouped folds by object), "
        "heldout_friction (one μ level / M-Cube surface left out), heldout_mass (interior mass levels held "
        "out). "
        + "".join(text(drawn) for kind, text in KINDS.items() if kind in run)
        + f"Coverage: share of tested pushes inside their {coverage:.0%} split-conformal interval "
        "(– where not calibrated)." + skipped + "</p>"
    )
    for entry, frame in comparisons:
        keys = [c for c in ("protocol", "configuration", "learner", "feature_set") if c in frame]
        frame = frame.assign(**{c: frame[c].map(lambda v: labels.get(v, v)) for c in keys})
        for level, sub in frame.groupby("noise_level", sort=True):
            header, body = pivot(sub, keys)
            parts.append(f"<h3>{esc(entry['heading'])}, noise ±{float(level):.0%}</h3>")
            parts.append(
                table(header, body, numeric=[False] * len(keys) + [True] * (len(header) - len(keys)))
            )
            if "protocol" in keys:
                parts.append(_intervals_table(sub, keys, coverage))
            detail = [*keys, "parameter", "n_test", "mean_abs_apd_pct", "std_abs_apd_pct", "bias_apd_pct"]
            detail += ["mae", "mae_unit", "offcentre_abs_apd_pct", "coverage_pct", "mean_width"]
            detail += ["fit_s"] if "fit_s" in sub else []
            parts.append(
                "<details><summary>Every column: bias, MAE, coverage and width per parameter</summary>"
                + frame_table(sub[[c for c in detail if c in sub]])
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
    return caption + table(header, body, numeric=numeric)


def cv_section(summary: pd.DataFrame, labels: Mapping[str, str]) -> str:
    """The cross-validation summary (the cv_summary check), one row per configuration, noise
    level and parameter."""
    parts = ['<h2 id="cv">Cross-validation</h2>']
    if not len(summary):
        return parts[0] + "\n<p>No cross-validation results were given.</p>"
    parts.append(
        "<p>k-fold cross-validation on the training pushes: for each fold the mean |APD| over "
        "its validation pushes; shown is the mean and the standard deviation (ddof 1) of that "
        "value over the folds. n validation: validation pushes summed over folds. A configuration "
        "with compare.best.calibration_folds runs only that many folds (for its intervals), or "
        "more where they validate fewer than model.min_calibration_pushes pushes. The folds are "
        "the paper's random folds also for a configuration with calibration_groups "
        "(model.calibration_groups), whose intervals come from a second cross-validation on folds "
        "that hold out whole groups (μ ranges, surfaces, objects, engines, or an engine and a "
        "surface at once).</p>"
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
            labels.get(getattr(r, "variant", ""), getattr(r, "variant", "")),
            noise(r.noise_level),
            LABELS.get(r.parameter, r.parameter),
            str(int(r.folds)),
            str(int(r.n_validation)),
            f"{r.fold_mean_abs_apd_pct:.2f}",
            "" if pd.isna(r.fold_std_abs_apd_pct) else f"{r.fold_std_abs_apd_pct:.2f}",
            fixed2(r.fold_mean_bias_apd_pct),
        ]
        for r in summary.itertuples()
    ]
    parts.append(table(header, body, numeric=[False, False, True, False] + [True] * 5))
    return "\n".join(parts)
