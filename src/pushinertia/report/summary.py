"""The one-screen summary: the configurations, the targets met, the headline tables."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from pushinertia.checks.coverage import judged_levels
from pushinertia.metrics import LABELS, PARAMETERS

from .accuracy import pivot
from .coverage import target_kinds
from .kit import esc, image, table


def headline(
    protocols: pd.DataFrame,
    paper: pd.DataFrame,
    level: float,
    keys: Mapping[str, str],
    labels: Mapping[str, str],
    stand_ins: frozenset[str] = frozenset(),
) -> str:
    """The headline table of each dataset: its protocols' configurations, and the paper's row
    where the paper has a table of the dataset's key (keys: dataset -> table key; labels:
    configuration name -> the report's label; stand_ins: the datasets simulated in a real
    dataset's format, whose heading says so)."""
    parts = []
    frame = protocols[protocols["noise_level"].round(6) == round(level, 6)].copy()
    frame["configuration"] = frame["configuration"].map(lambda c: labels.get(c, c))
    for dataset, sub in frame.groupby("dataset", sort=False):
        header, body = pivot(sub, ["protocol", "configuration"])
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
        what = " — the M-Cube stand-in, simulated here: not real pushes" if dataset in stand_ins else ""
        parts.append(f"<h3>Dataset {esc(dataset)}{esc(what)}</h3>")
        parts.append(table(header, body, numeric=[False, False] + [True] * (len(header) - 2)))
    return "\n".join(parts)


def _configurations_text(configurations: pd.DataFrame, level: float) -> str:
    """Noise level, then the configured model and the best configuration described (the
    configurations check)."""
    by = configurations.set_index("configuration")
    text = f"Noise ±{level:.0%}. Configured model: {by.at['model', 'description']}"
    if bool(by.at["model", "is_method"]):
        text += " (the method's MORRF)"
    if "best" in by.index:
        text += f". Best configuration (compare.best): {by.at['best', 'description']}"
    return text + (
        ". Mean |APD| ± std over the pushes each protocol tests; the constant guess predicts the "
        "training mean and shows what the estimators add beyond it."
    )


def _speed_text(speed: pd.DataFrame | None) -> str:
    """How many speed targets this run met (the speed check), or none checked below scale."""
    checked = speed[speed["at_scale"].astype(bool)] if speed is not None and len(speed) else pd.DataFrame()
    if len(checked):
        met = int(checked["met"].eq(True).sum())  # None (not known) is not met
        unknown = int(checked["met"].isna().sum())
        below = len(speed) - len(checked)
        return (
            f'<p class="{"" if met == len(checked) else "warn"}">Speed targets: {met} of {len(checked)} met'
            + (f", {unknown} not known from the benchmarks" if unknown else "")
            + (f", {below} not checked below paper scale" if below else "")
            + ' (see <a href="#health">Run health</a>).</p>'
        )
    if speed is not None and len(speed):
        return (
            "<p>Speed targets: none checked, this run is smaller than paper scale "
            '(see <a href="#health">Run health</a>).</p>'
        )
    return ""


def summary_section(
    protocols: pd.DataFrame,
    paper: pd.DataFrame,
    figure: str | None,
    configurations: pd.DataFrame,
    checks: pd.DataFrame,
    headline_tables: Mapping[str, str],
    speed: pd.DataFrame | None = None,
    transfer: str = "",
    stand_ins: frozenset[str] = frozenset(),
    levels: pd.DataFrame | None = None,
) -> str:
    """protocols : the datasets' protocol tables, concatenated (empty: none was run).
    configurations, checks, speed : the configurations, accuracy-target and speed checks.
    levels : the coverage per held-out level (its check), whose verdicts the coverage
        sentence counts.
    headline_tables : dataset -> the paper table its headline sits beside.
    transfer : the sim → real section (report.transfer), which opens the summary.
    stand_ins : the datasets simulated in a real dataset's format (their headings say so)."""
    parts = ['<section class="summary"><h2 id="summary">Summary</h2>', transfer]
    if not len(protocols):
        return "".join(parts) + "<p>No protocol comparison was run.</p></section>"
    level = float(protocols["noise_level"].min())
    parts.append(f"<p>{esc(_configurations_text(configurations, level))}</p>")
    levels = judged_levels(levels if levels is not None else pd.DataFrame())
    counted = (
        f"{int(levels['met'].sum())} of {len(levels)} levels met "
        f"({int(levels['by_flags'].sum())} by their out-of-domain flags)"
    )
    told = False
    for label, part in target_kinds(checks):
        met = int(part["met"].sum())
        coverage = (part["metric"] == "coverage_pct").all()
        missed = part[~part["met"].astype(bool)] if coverage else part[:0]
        chance = (
            f"; {int(missed['by_chance'].astype(bool).sum())} of the {len(missed)} misses lie within the "
            "chance band of their test pushes"
            if len(missed)
            else ""
        )
        of_levels = f"; per held-out level, {counted}" if coverage and len(levels) else ""
        ok = met == len(part) and (not of_levels or levels["met"].all())
        told |= bool(of_levels)
        parts.append(
            f'<p class="{"" if ok else "warn"}">{label}: {met} of {len(part)} met{chance}{of_levels} '
            '(see <a href="#targets">Accuracy targets</a>).</p>'
        )
    if len(levels) and not told:
        parts.append(
            f'<p class="{"" if levels["met"].all() else "warn"}">Interval coverage per held-out level: '
            f'{counted} (see <a href="#targets">Accuracy targets</a>).</p>'
        )
    speed_text = _speed_text(speed)
    if speed_text:
        parts.append(speed_text)
    labels = dict(zip(configurations["configuration"], configurations["label"], strict=True))
    parts.append(headline(protocols, paper, level, headline_tables, labels, stand_ins))
    if figure:
        parts.append(
            image(figure, "summary", "Mean |APD| per parameter by protocol and configuration.", "image/png")
        )
    parts.append("</section>")
    return "\n".join(parts)
