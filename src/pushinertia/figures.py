"""Figures 5/6 of the method paper: |APD| per parameter by surface (a) and by test mass (b)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

# Headless backend before pyplot is imported: the workflow runs on machines without a display.
matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from pushinertia.metrics import LABELS, error_frame, predicted_parameters  # noqa: E402

DPI = 150
APD_LABEL = "Mean |APD| (%)"
#: above this many distinct test masses the x axis is binned, or the lines become noise
MAX_MASS_LEVELS = 30
MASS_BINS = 20


def _hue_order(predictions: pd.DataFrame) -> list[str]:
    return [LABELS[name] for name in predicted_parameters(predictions)]


def _errors(predictions: pd.DataFrame) -> pd.DataFrame:
    """Per-push, per-parameter |APD| with the display label of the parameter as a column."""
    errors = error_frame(predictions)
    errors["Parameter"] = errors["parameter"].map(LABELS)
    return errors


def _save(fig: plt.Figure, png_path, pdf_path) -> None:
    """Write the figure as PNG and PDF (creating folders) and free its memory."""
    for path in (png_path, pdf_path):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png_path, dpi=DPI, bbox_inches="tight")
    fig.savefig(pdf_path, bbox_inches="tight")
    plt.close(fig)


def plot_by_group(
    predictions: pd.DataFrame,
    png_path,
    pdf_path,
    group: str = "surface",
    group_label: str = "Surface friction coefficient μ",
    title: str = "Estimation error by surface",
) -> None:
    """Bar chart of mean |APD| per parameter for each value of `group` (Fig. 5a/6a).

    Parameters
    ----------
    predictions : one row per test push (columns gt_<p>, pred_<p> in SI units and `group`).
        Pass a single noise level; rows are used as given.
    png_path, pdf_path : output files (PNG at 150 dpi, vector PDF).
    group : column whose values form the x axis, e.g. "surface" ("μ=0.20") or "object".
    group_label : x-axis label.
    title : figure title.

    Notes
    -----
    Bar height is the mean |APD| (%) over the test pushes of the group; the whisker is one
    standard deviation of the per-push |APD| (seaborn ``errorbar="sd"``, ddof=1).
    """
    errors = _errors(predictions)
    order = sorted(errors[group].dropna().unique().tolist())
    width = max(6.0, 1.2 * len(order) + 2.0)
    fig, ax = plt.subplots(figsize=(width, 4.2))
    sns.barplot(
        data=errors,
        x=group,
        y="abs_apd_pct",
        hue="Parameter",
        order=order,
        hue_order=_hue_order(predictions),
        errorbar="sd",
        capsize=0.1,
        err_kws={"linewidth": 1.0},
        palette="colorblind",
        ax=ax,
    )
    ax.set_xlabel(group_label)
    ax.set_ylabel(APD_LABEL)
    ax.set_title(title)
    ax.set_ylim(bottom=0)
    ax.legend(title="Parameter", ncols=5, loc="upper center", bbox_to_anchor=(0.5, -0.18))
    ax.grid(axis="y", alpha=0.3)
    _save(fig, png_path, pdf_path)


def _mass_axis(gt_mass: pd.Series) -> tuple[pd.Series, str]:
    """x values for the mass plot: the test masses themselves, or bin means if too many distinct."""
    # Rounding merges float noise (e.g. 0.5 vs 0.5000000001) into one grid level.
    rounded = gt_mass.round(6)
    if rounded.nunique() <= MAX_MASS_LEVELS:
        return rounded, "Ground-truth mass of the test object (kg)"
    bins = pd.cut(gt_mass, bins=MASS_BINS)
    centres = gt_mass.groupby(bins, observed=True).transform("mean")
    return centres, f"Ground-truth mass of the test object (kg, mean of {MASS_BINS} bins)"


def plot_by_mass(
    predictions: pd.DataFrame,
    png_path,
    pdf_path,
    title: str = "Estimation error by object mass",
) -> None:
    """Line plot of mean |APD| (%) against the ground-truth test mass, one line per parameter.

    Parameters
    ----------
    predictions : one row per test push (gt_mass in kg; gt_<p>, pred_<p> in SI units).
        Pass a single noise level.
    png_path, pdf_path : output files (PNG at 150 dpi, vector PDF).
    title : figure title.

    Notes
    -----
    No error bars (as in Fig. 5b/6b). With more than 30 distinct masses (continuous masses)
    the pushes are grouped into 20 equal-width mass bins plotted at the bin's mean mass.
    """
    errors = _errors(predictions)
    x, xlabel = _mass_axis(_gt_mass(predictions))
    errors["mass_axis"] = x.to_numpy()
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    sns.lineplot(
        data=errors,
        x="mass_axis",
        y="abs_apd_pct",
        hue="Parameter",
        style="Parameter",
        hue_order=_hue_order(predictions),
        style_order=_hue_order(predictions),
        estimator="mean",
        errorbar=None,
        markers=True,
        dashes=False,
        palette="colorblind",
        ax=ax,
    )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(APD_LABEL)
    ax.set_title(title)
    ax.set_ylim(bottom=0)
    # Outside the axes: low-error lines near 0 % would otherwise hide under the legend.
    ax.legend(title="Parameter", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    _save(fig, png_path, pdf_path)


def _gt_mass(predictions: pd.DataFrame) -> pd.Series:
    """Ground-truth mass repeated once per parameter, aligned with `error_frame`'s row order."""
    # error_frame drops gt_* columns, so rebuild them in its concatenation order.
    return pd.Series(np.tile(predictions["gt_mass"].to_numpy(float), len(predicted_parameters(predictions))))


def plot_summary(protocols: pd.DataFrame, png_path, pdf_path) -> None:
    """The report's opening figure: mean |APD| per parameter of each configuration (the method's
    model, the best, the constant-guess baseline), one panel per dataset and protocol.

    Parameters
    ----------
    protocols : the datasets' protocol tables (dataset, protocol, configuration, noise_level,
        parameter, mean_abs_apd_pct); the lowest noise level is shown.
    """
    table = protocols[protocols["noise_level"] == protocols["noise_level"].min()].copy()
    table["Parameter"] = table["parameter"].map(LABELS)
    datasets = list(dict.fromkeys(table["dataset"]))
    names = list(dict.fromkeys(table["protocol"]))
    fig, axes = plt.subplots(
        len(datasets),
        len(names),
        figsize=(3.2 * len(names) + 1, 2.8 * len(datasets)),
        squeeze=False,
        sharey="row",
    )
    hue_order = list(dict.fromkeys(table["configuration"]))
    for i, dataset in enumerate(datasets):
        for j, name in enumerate(names):
            ax = axes[i][j]
            part = table[(table["dataset"] == dataset) & (table["protocol"] == name)]
            sns.barplot(
                data=part,
                x="Parameter",
                y="mean_abs_apd_pct",
                hue="configuration",
                hue_order=hue_order,
                palette="colorblind",
                ax=ax,
                legend=(i == 0 and j == len(names) - 1),
            )
            ax.set_title(f"{dataset}: {name}", fontsize=9)
            ax.set_xlabel("")
            ax.set_ylabel(APD_LABEL if j == 0 else "")
            ax.tick_params(axis="x", labelrotation=45, labelsize=8)
            ax.grid(axis="y", alpha=0.3)
    if axes[0][-1].get_legend():
        axes[0][-1].legend(title="Configuration", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    level = float(table["noise_level"].iloc[0]) if len(table) else float("nan")
    fig.suptitle(f"Mean |APD| by protocol, noise ±{level:.0%}")
    fig.tight_layout()
    _save(fig, png_path, pdf_path)
