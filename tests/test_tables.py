"""Table writers (CSV, Markdown, LaTeX) and the comparison with the paper."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pushinertia import metrics, tables

PAPER_CSV = Path(__file__).resolve().parents[1] / "resources" / "paper_results.csv"


def synthetic_predictions(seed: int = 1) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for level in (0.05, 0.12):
        n = 50
        frame = pd.DataFrame({"dataset": "sim", "noise_level": level, "push_id": np.arange(n)})
        for name, scale in [("mass", 2.0), ("inertia", 1e-3), ("com_x", 0.02), ("com_y", 0.02)]:
            truth = rng.uniform(0.5, 1.5, n) * scale
            frame[f"gt_{name}"] = truth
            frame[f"pred_{name}"] = truth * rng.normal(1.0, 0.1 + level, n)
        rows.append(frame)
    return pd.concat(rows, ignore_index=True)


@pytest.fixture
def table():
    return metrics.summarize(synthetic_predictions(), by=["dataset", "noise_level"])


@pytest.fixture
def paper():
    return pd.read_csv(PAPER_CSV)


def test_write_table_formats(tmp_path, table):
    csv, md, tex = tmp_path / "t.csv", tmp_path / "t.md", tmp_path / "t.tex"
    tables.write_table(table, csv, md, tex)
    assert len(pd.read_csv(csv)) == len(table) == 8

    md_lines = md.read_text(encoding="utf-8").strip().splitlines()
    assert len(md_lines) == 2 + len(table)  # header, separator, one line per row
    assert all(line.startswith("| ") and line.endswith(" |") for line in md_lines)
    assert r"Mean \|APD\| (%)" in md_lines[0]
    assert "| Inertia |" in md.read_text(encoding="utf-8")
    first = table.iloc[0]
    assert f"{first['mean_abs_apd_pct']:.2f}" in md_lines[2]

    tex_text = tex.read_text(encoding="utf-8")
    body = [line for line in tex_text.splitlines() if line.endswith(r"\\")]
    assert len(body) == 1 + len(table)  # header + rows
    assert r"\%" in tex_text
    assert "%" not in tex_text.replace(r"\%", "")  # no unescaped comment characters
    assert r"kg$\cdot$m$^{2}$" in tex_text and "·" not in tex_text
    assert tex_text.startswith(r"\begin{tabular}") and tex_text.rstrip().endswith(r"\end{tabular}")


def test_mae_keeps_small_inertia_errors(table):
    inertia = table[table["parameter"] == "inertia"].iloc[0]
    text = tables.format_value("mae", inertia["mae"])
    assert float(text) != 0.0 and text == f"{inertia['mae']:.3g}"
    assert tables.format_value("mean_abs_apd_pct", 12.3456) == "12.35"
    assert tables.format_value("noise_level", 0.05) == "0.05"


def test_latex_escape_specials():
    assert tables.latex_escape("a_b & 5% #1") == r"a\_b \& 5\% \#1"
    assert tables.latex_escape("μ=0.20") == r"$\mu$=0.20"


def test_comparison_with_paper(table, paper):
    compared = tables.comparison_with_paper(table, paper, "table1")
    assert len(compared) == len(table)
    mass = compared[(compared["parameter"] == "mass") & (compared["noise_level"] == 0.05)].iloc[0]
    assert mass["paper_mean_abs_apd_pct"] == pytest.approx(7.59)
    assert mass["paper_std_abs_apd_pct"] == pytest.approx(11.04)
    assert mass["difference_pp"] == pytest.approx(mass["mean_abs_apd_pct"] - 7.59)
    assert mass["worse_than_paper"] == (mass["mean_abs_apd_pct"] > 7.59)
    # parameters come in the paper's order within each noise level
    assert compared["parameter"].tolist()[:4] == list(metrics.METHOD_PARAMETERS)
    other = tables.comparison_with_paper(table, paper, "table2")
    com_y = other[other["parameter"] == "com_y"].iloc[0]
    assert com_y["paper_mean_abs_apd_pct"] == pytest.approx(13.32)


def test_paper_csv_has_both_tables_and_its_sim_to_real_range(paper):
    assert paper.groupby("table").size().to_dict() == {"table1": 4, "table2": 4, "sim_to_real": 1}
    tables_ = paper[paper["table"] != "sim_to_real"]
    assert set(tables_["parameter"]) == set(metrics.METHOD_PARAMETERS)
    assert tables_["mean_abs_apd_pct"].notna().all() and tables_["low_pct"].isna().all()
    assert paper.loc[paper["table"] == "sim_to_real", ["low_pct", "high_pct"]].values.tolist() == [[40, 60]]


def test_small_values_keep_their_digits():
    assert tables.format_value("bias_apd_pct", -0.001) == "0.00"
    assert tables.format_value("start_m", 0.0125) == "0.0125"
    assert tables.format_value("n_test", np.int64(360)) == "360"
    assert tables.format_value("parameter", "com_y") == "CoM y"


def test_labelled_summary_puts_the_labels_first_and_the_fit_time_of_the_predicting_fit():
    preds = synthetic_predictions()
    a = preds[preds["noise_level"] == 0.05].assign(fold=-1)
    b = preds[preds["noise_level"] == 0.05].assign(fold=np.arange(50) % 2)
    fits_a = pd.DataFrame({"fold": [0, 1, -1], "fit_s": [1.0, 2.0, 10.0]})
    fits_b = pd.DataFrame({"fold": [0, 1], "fit_s": [3.0, 5.0]})
    table = tables.labelled_summary(
        [a, b], [{"protocol": "paper"}, {"protocol": "heldout"}], by=["noise_level"], fits=[fits_a, fits_b]
    )
    assert list(table.columns[:3]) == ["protocol", "noise_level", "parameter"]
    assert table["protocol"].tolist() == ["paper"] * 4 + ["heldout"] * 4
    # the test set is predicted by the final fit; out-of-fold predictions by the folds' fits
    assert set(table.loc[table["protocol"] == "paper", "fit_s"]) == {10.0}
    assert set(table.loc[table["protocol"] == "heldout", "fit_s"]) == {4.0}
    with pytest.raises(ValueError, match="a comparison of no predictions: its config compare list is empty"):
        tables.labelled_summary([], [], by=["noise_level"])


def test_target_check_reads_the_best_configurations_measured_values():
    targets = pd.DataFrame(
        {
            "dataset": ["sim", "sim", "sim", "mcube"],
            "protocol": ["paper", "paper", "paper", "paper"],
            "noise_level": [0.05, 0.05, 0.12, 0.05],
            "parameter": ["mass", "com_y", "mass", "mass"],
            "metric": ["mean_abs_apd_pct", "mae", "increase_pp", "mean_abs_apd_pct"],
            "target": [4.0, 0.5, 1.0, 4.0],
            "source": "test",
        }
    )
    protocols = pd.DataFrame(
        {
            "dataset": "sim",
            "protocol": "paper",
            "configuration": ["best", "best", "model"],
            "noise_level": 0.05,
            "parameter": ["mass", "com_y", "mass"],
            "mean_abs_apd_pct": [3.5, 20.0, 13.0],
            "mae": [0.1, 0.6, 0.5],
        }
    )
    table = pd.DataFrame(
        {
            "dataset": "sim",
            "configuration": "best",
            "noise_level": [0.05, 0.12],
            "parameter": "mass",
            "mean_abs_apd_pct": [3.5, 5.0],
        }
    )
    checks = tables.target_check(targets, protocols, table, "best").set_index(["parameter", "metric"])
    assert len(checks) == 3  # M-Cube did not run: its target is left out
    assert checks.loc[("mass", "mean_abs_apd_pct"), "measured"] == 3.5
    assert checks.loc[("mass", "mean_abs_apd_pct"), "met"]
    assert checks.loc[("com_y", "mae"), "measured"] == 0.6 and not checks.loc[("com_y", "mae"), "met"]
    assert checks.loc[("mass", "increase_pp"), "measured"] == pytest.approx(1.5)
    assert not checks.loc[("mass", "increase_pp"), "met"]


def test_shipped_accuracy_targets_name_known_protocols_parameters_and_metrics():
    from pushinertia.protocols import PROTOCOLS

    targets = pd.read_csv(PAPER_CSV.parent / "accuracy_targets.csv")
    assert set(targets["protocol"]) <= set(PROTOCOLS)
    assert set(targets["parameter"]) <= {*metrics.PARAMETERS, "*"}
    assert set(targets["metric"]) <= {
        "mean_abs_apd_pct",
        "mae",
        "increase_pp",
        "coverage_pct",
        "level_coverage_pct",
    }
    band = targets.dropna(subset=["target_min"])
    assert set(band["metric"]) <= {"coverage_pct", "level_coverage_pct"}
    assert (band["target_min"] < band["target"].fillna(100.0)).all()
    # issue 30: every held-out level at least 80 % (checks.coverage.level_verdicts), a floor
    levels = targets[targets["metric"] == "level_coverage_pct"]
    assert len(levels) and (levels["target_min"] == 80.0).all() and levels["target"].isna().all()
    # issue 30: the coverage targets are each row's chance band (no bounds of their own), but
    # heldout_engine's, a floor of 85 % (across engines); the noise-0.12 target is retired
    coverage = targets[targets["metric"] == "coverage_pct"]
    engine = coverage["protocol"] == "heldout_engine"
    assert len(coverage[~engine]) and coverage[~engine][["target", "target_min"]].isna().all().all()
    assert (
        engine.any()
        and (coverage[engine]["target_min"] == 85.0).all()
        and coverage[engine]["target"].isna().all()
    )
    assert "increase_pp" not in set(targets["metric"])


def test_a_coverage_target_is_a_band_checked_for_every_output_of_the_protocol_table():
    targets = pd.DataFrame(
        {
            "dataset": "sim",
            "protocol": ["paper", "heldout_mass"],
            "noise_level": 0.05,
            "parameter": "*",
            "metric": "coverage_pct",
            "target": 92.0,
            "target_min": 88.0,
            "source": "test",
        }
    )
    protocols = pd.DataFrame(
        {
            "dataset": "sim",
            "protocol": "paper",
            "configuration": ["best"] * 3 + ["model"],
            "noise_level": 0.05,
            "parameter": ["mass", "inertia", "friction", "com_x"],
            "coverage_pct": [90.0, 87.9, 92.5, 50.0],
            "n_test": 400,
        }
    )
    checks = tables.target_check(targets, protocols, pd.DataFrame(), "best").set_index("parameter")
    # the outputs the table holds (com_x only for another configuration: not measured for best);
    # heldout_mass did not run
    assert list(checks.index) == ["mass", "inertia", "friction"]
    assert checks["met"].to_dict() == {"mass": True, "inertia": False, "friction": False}
    assert (checks["n_test"] == 400).all() and (checks["protocol"] == "paper").all()
