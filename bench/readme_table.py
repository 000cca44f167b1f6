"""Write README.md's headline results table from a run's own tables, so it is never typed.

    python bench/readme_table.py [results] [--readme README.md] [--commit SHA]

Opens with the sim → real table where the run tested on real recordings
(`results/checks/sim_to_real.csv`, rule sim_to_real: every simulated training set's configured
model, best configuration and constant guess on each usable real push). Then reads every
`results/tables/<dataset>_protocols.csv` (rule comparison_table: each protocol's
configured model, best configuration and constant guess, as the report's summary shows them) and
`resources/paper_results.csv` with the dataset sheet `config/datasets.tsv` (the paper's row for a
dataset whose table key the paper has), and rewrites the lines between

    <!-- results-table:start -->
    <!-- results-table:end -->

in the README with one Markdown table at the comparisons' lowest noise level: per dataset and
protocol, mean |APD| (%) of each parameter (CoM y also as MAE in mm, since the face-centre
starts make its APD misleading) as "configured model / best configuration / constant guess".
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd
from benchmarks import checked_out_commit

from pushinertia.report.transfer import COLUMNS as TRANSFER_COLUMNS
from pushinertia.report.transfer import paper_sim_to_real

ROOT = Path(__file__).resolve().parents[1]
START = "<!-- results-table:start -->"
END = "<!-- results-table:end -->"

#: the headline's columns: (header, parameter, column of the protocols table)
COLUMNS = [
    ("Mass", "mass", "mean_abs_apd_pct"),
    ("Inertia", "inertia", "mean_abs_apd_pct"),
    ("CoM x", "com_x", "mean_abs_apd_pct"),
    ("CoM y", "com_y", "mean_abs_apd_pct"),
    ("CoM y MAE (mm)", "com_y", "mae"),
    ("μ", "friction", "mean_abs_apd_pct"),
]
#: the cells' order: the variants of the protocols table (workflow/rules/common.smk HEADLINE)
CONFIGURATIONS = ("model", "best", "baseline")


def _cell(values: list[float | None]) -> str:
    return " / ".join("–" if v is None or pd.isna(v) else f"{v:.2f}" for v in values)


def _label(results: Path, dataset: str, sheet: pd.DataFrame) -> str:
    # a stand-in takes a real dataset's place (its sheet row names a source_config) with files the
    # workflow wrote itself (mcube_synthesize); simulated plates in the same format (sim_plates,
    # sim_plates_dr) stand in for nothing real, as the report's headings have it (stand_ins)
    sources = sheet.set_index("dataset")["source_config"]
    real_capable = dataset in sources.index and pd.notna(sources[dataset])
    return f"{dataset} (stand-in)" if real_capable and (results / dataset / "synthetic").is_dir() else dataset


def headline_table(results: Path, paper: pd.DataFrame, sheet: pd.DataFrame) -> tuple[list[str], float]:
    """The table's Markdown lines and the noise level it is read at.

    results : a run's results/ directory; paper : resources/paper_results.csv; sheet :
    config/datasets.tsv (dataset -> its table key, to find the paper's row).
    """
    paths = sorted((results / "tables").glob("*_protocols.csv"))
    if not paths:
        raise SystemExit(f"no protocol tables (results/tables/*_protocols.csv) under {results}")
    protocols = pd.concat([pd.read_csv(p) for p in paths], ignore_index=True)
    level = float(protocols["noise_level"].min())
    protocols = protocols[protocols["noise_level"].round(6) == round(level, 6)]
    keys = dict(zip(sheet["dataset"], sheet["table"], strict=True))
    lines = [
        "| dataset | protocol | " + " | ".join(h for h, _, _ in COLUMNS) + " |",
        "|---|---|" + "---:|" * len(COLUMNS),
    ]
    # datasets in the sheet's order (sim before mcube), any other after them
    order = {name: i for i, name in enumerate(sheet["dataset"])}
    datasets = sorted(protocols["dataset"].unique(), key=lambda d: (order.get(d, len(order)), d))
    for dataset in datasets:
        part = protocols[protocols["dataset"] == dataset]
        ref = paper[paper["table"] == keys.get(dataset)].set_index("parameter")
        if len(ref):
            cells = [
                f"{ref.at[p, 'mean_abs_apd_pct']:.2f}"
                if column == "mean_abs_apd_pct" and p in ref.index
                else "–"
                for _, p, column in COLUMNS
            ]
            lines.append(
                f"| {_label(results, dataset, sheet)} | the paper's MORRF, as published | "
                + " | ".join(cells)
                + " |"
            )
        for protocol, rows in part.groupby("protocol", sort=False):
            by = rows.set_index(["configuration", "parameter"])
            cells = []
            for _, p, column in COLUMNS:
                cells.append(_cell([by[column].get((c, p)) for c in CONFIGURATIONS]))
            lines.append(f"| {_label(results, dataset, sheet)} | {protocol} | " + " | ".join(cells) + " |")
    return lines, level


def transfer_table(results: Path, sheet: pd.DataFrame) -> list[str]:
    """The sim → real table's Markdown lines (none if the run tested on no real recordings):
    per real test set and training set, its configurations as in the headline table; sheet :
    config/datasets.tsv (which training sets are stand-ins)."""
    path = results / "checks" / "sim_to_real.csv"
    if not path.is_file():
        return []
    check = pd.read_csv(path)
    check = check[check["parameter"] != "files"].drop_duplicates(
        ["tests_on", "trains_on", "configuration", "parameter"]
    )
    lines = [
        # the report's sim → real columns: (parameter, column of the sim_to_real check, header)
        "| real test set | trained on | " + " | ".join(h for _, _, h in TRANSFER_COLUMNS) + " |",
        "|---|---|" + "---:|" * len(TRANSFER_COLUMNS),
    ]
    for (tests_on, trains_on), rows in check.groupby(["tests_on", "trains_on"], sort=False):
        by = rows.set_index(["configuration", "parameter"])
        cells = [_cell([by[column].get((c, p)) for c in CONFIGURATIONS]) for p, column, _ in TRANSFER_COLUMNS]
        usable = f"{int(rows['n_test'].max())} of {int(rows['n_files'].max())} files"
        justified = rows["n_justified"].max() if "n_justified" in rows else float("nan")
        usable += f", {int(justified)} rejections justified" if pd.notna(justified) else ""
        lines.append(
            f"| {tests_on} ({usable}) | {_label(results, trains_on, sheet)} | " + " | ".join(cells) + " |"
        )
    return lines


def block(results: Path, commit: str) -> list[str]:
    """The lines between the markers: the tables and a sentence on where each comes from."""
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    sheet = pd.read_csv(ROOT / "config" / "datasets.tsv", sep="\t")
    table, level = headline_table(results, paper, sheet)
    transfer = transfer_table(results, sheet)
    opening = []
    if transfer:
        real = paper[paper["table"] == "table2"].set_index("parameter")["mean_abs_apd_pct"]
        trained = " / ".join(f"{real[p]:.2f}" for p in ("mass", "inertia", "com_x"))
        opening = [
            "**Sim → real**: mean |APD| (%) on the usable pushes of real M-Cube recordings no model "
            "trained on, as **configured model / best configuration / constant guess** of each "
            "simulated training set (CoM y as MAE in mm; the 90 % intervals' coverage of mass). "
            f"The paper reports {paper_sim_to_real(paper)} % for its sim → real cross-test, and {trained} % "
            "(mass / inertia / CoM x, its Table II) trained and tested on real M-Cube pushes "
            "(`results/checks/sim_to_real.csv`).",
            "",
            *transfer,
            "",
        ]
    note = (
        f"Mean |APD| (%) at noise level {level:g} over each protocol's test pushes, as "
        "**configured model (the method's MORRF) / best configuration / constant guess** "
        "(the training mean); CoM y also as mean absolute error in mm. "
        f"Generated by `python bench/readme_table.py` from the tables of a run of commit `{commit}` "
        "(`results/tables/*_protocols.csv`); the report has the std, bias, coverage and every noise level."
    )
    return [*opening, note, "", *table]


def rewrite(readme: Path, lines: list[str]) -> None:
    """Replace what lies between the README's START and END markers with `lines`."""
    text = readme.read_text(encoding="utf-8").splitlines()
    starts = [i for i, line in enumerate(text) if line.strip() == START]
    ends = [i for i, line in enumerate(text) if line.strip() == END]
    if len(starts) != 1 or len(ends) != 1 or ends[0] < starts[0]:
        raise SystemExit(f"{readme} needs one {START} line followed by one {END} line")
    new = text[: starts[0] + 1] + lines + text[ends[0] :]
    readme.write_text("\n".join(new) + "\n", encoding="utf-8")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("results", nargs="?", type=Path, default=Path("results"))
    parser.add_argument("--readme", type=Path, default=ROOT / "README.md")
    parser.add_argument("--commit", help="the commit the run was built from (default: the results' checkout)")
    args = parser.parse_args()
    rewrite(args.readme, block(args.results, args.commit or checked_out_commit(args.results)))
    print(f"rewrote the results table in {args.readme}")
