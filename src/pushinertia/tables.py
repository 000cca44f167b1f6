"""Result tables as CSV, Markdown and LaTeX, and the comparison with the paper's Tables I/II.

The Markdown and LaTeX writers are hand-made so the workflow needs neither tabulate nor jinja2.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from pushinertia.metrics import LABELS, PARAMETERS, summarize

#: column -> human-readable header (units in the header, not in the cells)
HEADERS = {
    "dataset": "Dataset",
    "noise_level": "Noise level",
    "parameter": "Parameter",
    "fold": "Fold",
    "object": "Object",
    "surface": "Surface",
    "friction": "Friction coefficient μ",
    "start_m": "Push start point (m)",
    "mass_kg": "Mass (kg)",
    "n_test": "n test",
    "n_validation": "n validation",
    "mean_abs_apd_pct": "Mean |APD| (%)",
    "std_abs_apd_pct": "Std |APD| (%)",
    "bias_apd_pct": "Bias APD (%)",
    "mae": "MAE",
    "mae_unit": "MAE unit",
    "paper_mean_abs_apd_pct": "Paper mean |APD| (%)",
    "paper_std_abs_apd_pct": "Paper std |APD| (%)",
    "difference_pp": "Difference (pp)",
    "worse_than_paper": "Worse than paper",
    "configuration": "Configuration",
    "protocol": "Protocol",
    "learner": "Learner",
    "feature_set": "Feature set",
    "offcentre_abs_apd_pct": "Mean |APD|, |ry| ≥ 1 mm (%)",
    "coverage_pct": "Interval coverage (%)",
    "mean_width": "Mean interval width",
    "extrapolated_pct": "Extrapolated (%)",
    "fit_s": "Fit time (s)",
    # the M-Cube ingest's self-check (mcube.ingest.check_summary)
    "shape": "Shape",
    "n_files": "Files in store",
    "n_ok": "ok",
    "n_checked": "Checked",
    "median_gap_mm": "Median gap (mm)",
    "max_gap_mm": "Max gap (mm)",
    "n_contact_gap": "Gap over limit",
    "n_force_sign": "Force against motion",
    "share_force_sign": "Share against motion",
    "n_sign_votes": "Sign votes (within 60°)",
    "n_sign_against": "Votes against motion",
    "n_ft_frozen": "F/T frozen",
    "n_no_rest": "No rest for the F/T offset",
    "median_ft_offset_n": "Median F/T offset removed (N)",
    "max_ft_offset_n": "Max F/T offset removed (N)",
    "n_files_flipped": "Files with flips",
    "n_flips": "Flipped samples",
    "n_tracker_jump": "Skipped: yaw jump",
    "n_skipped": "Skipped files",
}


def fixed2(value: float) -> str:
    """Two decimals, without the '-0.00' that a tiny negative bias would print."""
    text = f"{value:.2f}"
    return "0.00" if text == "-0.00" else text


def format_value(column: str, value) -> str:
    """Cell text: percentages and other floats to 2 decimals, MAE to 3 significant digits.

    MAE gets a general format because the inertia MAE is ~1e-4 kg·m², which 2 decimals
    would print as 0.00. Noise levels keep their own precision (0.05, 0.08, 0.12).
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if column == "parameter":
        return LABELS.get(str(value), str(value))
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int) or (hasattr(value, "dtype") and value.dtype.kind in "iu"):
        return str(int(value))
    if isinstance(value, float) or (hasattr(value, "dtype") and value.dtype.kind == "f"):
        value = float(value)
        if column in ("mae", "mean_width") or column.startswith("mae_") or column.endswith("_mae"):
            return f"{value:.3g}"
        if column == "noise_level":
            return f"{value:g}"
        if column.endswith(("_m", "_kg")):
            # Positions/masses in SI: 2 decimals would turn a 12.5 mm start point into 0.01 m.
            return f"{value:.4g}"
        return fixed2(value)
    return str(value)


def formatted_cells(table: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Headers and formatted body cells of `table` (plain text, not yet escaped)."""
    headers = [HEADERS.get(column, column) for column in table.columns]
    body = [
        [format_value(column, value) for column, value in zip(table.columns, row, strict=True)]
        for row in table.itertuples(index=False, name=None)
    ]
    return headers, body


def to_markdown(table: pd.DataFrame) -> str:
    """GitHub-flavoured Markdown table; '|' inside cells is escaped."""

    def cell(text: str) -> str:
        return text.replace("|", r"\|")

    headers, body = formatted_cells(table)
    lines = ["| " + " | ".join(cell(h) for h in headers) + " |"]
    aligns = ["---:" if pd.api.types.is_numeric_dtype(table[c]) else ":---" for c in table.columns]
    lines.append("| " + " | ".join(aligns) + " |")
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in body]
    return "\n".join(lines) + "\n"


# Characters special to LaTeX, and the non-ASCII symbols our units and labels use.
_LATEX_REPLACEMENTS = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    "|": r"$|$",
    "·": r"$\cdot$",
    "²": r"$^{2}$",
    "μ": r"$\mu$",
    "µ": r"$\mu$",
    "σ": r"$\sigma$",
    "±": r"$\pm$",
    "−": r"$-$",
    "–": "--",
    "—": "---",
}


def latex_escape(text: str) -> str:
    """Escape LaTeX specials character by character (so replacements are never re-escaped)."""
    return "".join(_LATEX_REPLACEMENTS.get(char, char) for char in str(text))


def to_latex(table: pd.DataFrame) -> str:
    """A standalone ``tabular`` (needs no LaTeX package beyond the defaults)."""
    headers, body = formatted_cells(table)
    spec = "".join("r" if pd.api.types.is_numeric_dtype(table[c]) else "l" for c in table.columns)
    lines = [f"\\begin{{tabular}}{{{spec}}}", r"\hline"]
    lines.append(" & ".join(latex_escape(h) for h in headers) + r" \\")
    lines.append(r"\hline")
    lines += [" & ".join(latex_escape(c) for c in row) + r" \\" for row in body]
    lines += [r"\hline", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


def write_table(table: pd.DataFrame, csv_path, md_path, tex_path) -> None:
    """Write `table` as CSV (full precision), Markdown and LaTeX (rounded for reading).

    Parameters
    ----------
    table : e.g. ``metrics.summarize(preds, by=["dataset", "noise_level"])``; any columns work,
        known ones get readable headers (see HEADERS) and number formats (see format_value).
    csv_path, md_path, tex_path : output files; parent folders are created.
    """
    for path in (csv_path, md_path, tex_path):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(csv_path, index=False)
    Path(md_path).write_text(to_markdown(table), encoding="utf-8")
    Path(tex_path).write_text(to_latex(table), encoding="utf-8")


def comparison_with_paper(table: pd.DataFrame, paper: pd.DataFrame, table_name: str) -> pd.DataFrame:
    """Measured |APD| next to the paper's, per dataset, noise level and parameter.

    Parameters
    ----------
    table : summary with dataset, noise_level, parameter, n_test, mean_abs_apd_pct,
        std_abs_apd_pct, bias_apd_pct, mae, mae_unit (as from ``metrics.summarize``).
    paper : resources/paper_results.csv (table, parameter, mean_abs_apd_pct, std_abs_apd_pct).
    table_name : which paper table to compare with, e.g. "table1".

    Returns
    -------
    One row per row of `table` with paper_mean_abs_apd_pct, paper_std_abs_apd_pct (%),
    difference_pp = measured − paper mean |APD| (percentage points; positive = worse than
    the paper) and worse_than_paper. Parameters the paper does not list get NaN / False.
    """
    reference = paper.loc[paper["table"] == table_name, ["parameter"]].copy()
    reference["paper_mean_abs_apd_pct"] = paper.loc[reference.index, "mean_abs_apd_pct"]
    reference["paper_std_abs_apd_pct"] = paper.loc[reference.index, "std_abs_apd_pct"]
    merged = table.merge(reference, on="parameter", how="left", validate="many_to_one")
    merged["difference_pp"] = merged["mean_abs_apd_pct"] - merged["paper_mean_abs_apd_pct"]
    merged["worse_than_paper"] = (merged["difference_pp"] > 0).astype(bool)
    # Keep the paper's parameter order (mass, inertia, com_x, com_y) within each group.
    order = {name: i for i, name in enumerate(PARAMETERS)}
    keys = [c for c in ("dataset", "noise_level") if c in merged]
    merged["_order"] = merged["parameter"].map(order)
    merged = merged.sort_values([*keys, "_order"], kind="stable").drop(columns="_order")
    return merged.reset_index(drop=True)


def labelled_summary(
    frames: list[pd.DataFrame], labels: list[dict], by: list[str], fits: list[pd.DataFrame] | None = None
) -> pd.DataFrame:
    """``metrics.summarize`` of each prediction frame, its labels as leading columns, in entry order.

    fits : per frame, the fit records of the run that made it (fold, n_train, fit_s); adds fit_s,
        the seconds of the fit behind the predictions: the final fit (fold −1) for a test set,
        the mean over folds for out-of-fold predictions.
    """
    if not frames:
        raise ValueError("a comparison of no predictions: its config compare list is empty")
    order = {name: i for i, name in enumerate(PARAMETERS)}
    rows = []
    for i, (frame, label) in enumerate(zip(frames, labels, strict=True)):
        table = summarize(frame, by=by)
        table = table.sort_values(
            [*by, "parameter"], key=lambda c: c.map(order) if c.name == "parameter" else c, kind="stable"
        )
        for k, (name, value) in enumerate(label.items()):
            table.insert(k, name, value)
        if fits is not None:
            record = fits[i]
            final = record[record["fold"] == -1]
            tested_by_final = "fold" in frame and (frame["fold"] == -1).all()
            source = final if tested_by_final and len(final) else record[record["fold"] >= 0]
            table["fit_s"] = float(source["fit_s"].mean()) if len(source) else float("nan")
        rows.append(table)
    return pd.concat(rows, ignore_index=True)


def target_check(
    targets: pd.DataFrame, protocols: pd.DataFrame, table: pd.DataFrame, configuration: str
) -> pd.DataFrame:
    """Each accuracy target beside what the run measured for `configuration`.

    targets : resources/accuracy_targets.csv (dataset, protocol, noise_level, parameter, metric,
        target, optional target_min). metric is a column of the summaries (mean_abs_apd_pct,
        mae, coverage_pct) or increase_pp: the mean |APD| at this noise level minus the one at
        the lowest level (Table I / II). A target is a ceiling, or with target_min a band (the
        intervals' coverage); parameter "*" stands for every output the protocol table holds.
    protocols : the datasets' protocol tables; table : the datasets' Tables I / II.
    Rows whose dataset, protocol or noise level did not run, or whose value was not measured,
    are left out.
    """
    targets = targets.copy()
    if "target_min" not in targets:
        targets["target_min"] = math.nan
    every = targets["parameter"] == "*"
    outputs = [p for p in PARAMETERS if p in set(protocols.get("parameter", []))]
    targets = pd.concat(
        [
            targets[~every],
            targets[every].drop(columns="parameter").merge(pd.Series(outputs, name="parameter"), how="cross"),
        ],
        ignore_index=True,
    )[list(targets.columns)]
    rows = []
    for t in targets.itertuples(index=False):
        if t.metric == "increase_pp":
            if not {"dataset", "configuration", "parameter", "noise_level"} <= set(table.columns):
                continue
            part = table[(table["dataset"] == t.dataset) & (table["configuration"] == configuration)]
            part = part[part["parameter"] == t.parameter]
            low = part[part["noise_level"] == part["noise_level"].min()]
            here = part[part["noise_level"].round(6) == round(float(t.noise_level), 6)]
            if not len(low) or not len(here):
                continue
            measured = float(here["mean_abs_apd_pct"].iloc[0] - low["mean_abs_apd_pct"].iloc[0])
            n_test = math.nan
        else:
            part = protocols[
                (protocols["dataset"] == t.dataset)
                & (protocols["protocol"] == t.protocol)
                & (protocols["configuration"] == configuration)
                & (protocols["parameter"] == t.parameter)
                & (protocols["noise_level"].round(6) == round(float(t.noise_level), 6))
            ]
            if not len(part):
                continue
            measured = float(part[t.metric].iloc[0])
            if math.isnan(measured):  # no intervals (an uncalibrated variant): nothing to check
                continue
            n_test = float(part["n_test"].iloc[0]) if "n_test" in part else math.nan
        # a bound left empty is no bound (a coverage target's chance band: checks.targets)
        met = (pd.isna(t.target) or measured <= t.target) and (
            pd.isna(t.target_min) or measured >= t.target_min
        )
        rows.append(
            {
                **t._asdict(),
                "configuration": configuration,
                "measured": measured,
                "met": bool(met),
                "n_test": n_test,
            }
        )
    return pd.DataFrame(rows)
