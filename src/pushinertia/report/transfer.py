"""The summary's opening table: sim → real, the estimators trained on simulated pushes on real
recordings no model trained on, beside what the paper reports for the same step."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from pushinertia.card import DOMAIN_TOLERANCE
from pushinertia.checks.objects import KEYS
from pushinertia.checks.transfer import best_transfer

from .kit import esc, table

#: the table's columns: (parameter, metric of the sim → real check, header)
COLUMNS = [
    ("mass", "mean_abs_apd_pct", "Mass |APD| (%)"),
    ("inertia", "mean_abs_apd_pct", "Izz |APD| (%)"),
    ("com_x", "mean_abs_apd_pct", "CoM x |APD| (%)"),
    ("com_y", "mae", "CoM y MAE (mm)"),
    ("mass", "coverage_pct", "interval covers mass (%)"),
]
#: the row of resources/paper_results.csv that holds the paper's sim → real cross-test, which
#: its text states as one range for every parameter (section IV.A)
PAPER_SIM_TO_REAL = "sim_to_real"


def paper_sim_to_real(paper: pd.DataFrame) -> str:
    """The paper's sim → real error range as text ("40–60"), from its row of the paper's
    results (columns low_pct, high_pct); ValueError naming the file's table if it is missing."""
    rows = paper[paper["table"] == PAPER_SIM_TO_REAL] if "low_pct" in paper else paper.iloc[:0]
    if len(rows) != 1:
        raise ValueError(
            f"resources/paper_results.csv: needs one row of table {PAPER_SIM_TO_REAL!r} with "
            "low_pct and high_pct (the paper's sim → real range)"
        )
    low, high = rows["low_pct"].iloc[0], rows["high_pct"].iloc[0]
    return f"{low:g}–{high:g}"


def _label(trains_on: str, configuration: str, labels: Mapping[str, str], stand_ins: set[str]) -> str:
    what = f"{trains_on}, the M-Cube stand-in" if trains_on in stand_ins else trains_on
    return f"{labels.get(configuration, configuration)} trained on {what}"


def _cell(value: float) -> str:
    return "–" if pd.isna(value) else f"{value:.1f}"


def transfer_section(
    check: pd.DataFrame | None,
    paper: pd.DataFrame,
    labels: Mapping[str, str],
    stand_ins: set[str],
    nominal: float,
) -> str:
    """The sim → real table of each real test set (the sim_to_real check), rows ordered from
    the best mass estimate; a cell that misses its target is marked. Then the paper's two
    figures for the same data: its sim → real range and its Table II (trained and tested on
    real M-Cube pushes). Empty when the run tested on no real recordings."""
    if check is None or not len(check):
        return ""
    parts = []
    paper2 = paper[paper["table"] == "table2"].set_index("parameter")
    header = ["estimator", "real pushes", "flagged (%)", "mass extrapolated (%)"] + [h for _, _, h in COLUMNS]
    header[-1] = f"{nominal:.0%} interval covers mass (%)"
    for tests_on, sub in check.groupby("tests_on", sort=False):
        files = sub[sub["parameter"] == "files"]
        body, classes = [], []
        keys = ["trains_on", "configuration", "noise_level"]
        rows = sub[sub["parameter"] != "files"]
        order = rows[(rows["parameter"] == "mass") & (rows["metric"] == "mean_abs_apd_pct")]
        order = order.sort_values("measured", kind="stable")[keys].drop_duplicates()
        for key in order.itertuples(index=False, name=None):
            mine = rows[(rows[keys] == pd.Series(key, index=keys)).all(axis=1)]
            row, marks = [_label(key[0], key[1], labels, stand_ins), f"{int(mine['n_test'].max())}"], ["", ""]
            # the share of the pushes the model flags out of domain (counted in every target)
            row.append(_cell(mine["flagged_pct"].max() if "flagged_pct" in mine else float("nan")))
            # its mass estimates outside the masses it trained on (what `predict` warns of)
            mass = mine[mine["parameter"] == "mass"]
            row.append(_cell(mass["extrapolated_pct"].max() if "extrapolated_pct" in mass else float("nan")))
            marks += ["", ""]
            for parameter, metric, _ in COLUMNS:
                cell = mine[(mine["parameter"] == parameter)]
                judged = cell[cell["metric"] == metric]
                value = cell[metric].iloc[0] if len(cell) else float("nan")
                row.append(_cell(value))
                missed = len(judged) and pd.notna(value) and not bool(judged["met"].iloc[0])
                marks.append("worse" if missed else "")
            body.append(row)
            classes.append(marks)
        ref = [
            paper2.at[p, "mean_abs_apd_pct"] if p in paper2.index else float("nan") for p, _, _ in COLUMNS[:3]
        ]
        body.append(
            ["the paper: its sim → real cross-test (text, §IV.A)", "–", "–", "–"]
            + [paper_sim_to_real(paper)] * 3
            + ["–", "–"]
        )
        body.append(
            ["the paper: Table II, trained and tested on real M-Cube", "–", "–", "–"]
            + [_cell(v) for v in ref]
            + ["–", "–"]
        )
        classes += [[""] * len(header)] * 2
        usable = ""
        if len(files):
            first = files.iloc[0]
            justified = int(first["n_justified"]) if pd.notna(first.get("n_justified")) else 0
            usable = (
                f" {int(first['n_usable'])} of {int(first['n_files'])} real files usable "
                f"({first['usable_pct']:.0f} %) and {justified} rejection(s) justified by the data: "
                f"{first['measured']:.0f} % usable or justified, target ≥ {first['target_min']:.0f} % "
                f"({'met' if bool(first['met']) else 'missed'}; each rejected file's evidence is under "
                "Data: pushes used and excluded)."
            )
        parts.append(
            f"<h3>Sim → real: {esc(tests_on)}</h3><p>Every estimator trained on simulated pushes predicts "
            f"each usable push of real recordings no model trained on.{esc(usable)} Flagged: the share "
            "of those pushes the model flags out of domain (its features far from the training "
            "pushes'); every figure counts them. Mass extrapolated: the share whose mass estimate "
            f"lies outside the true masses the model trained on (by more than {DOMAIN_TOLERANCE:.0%}), "
            "which only a linear base can give and `pushinertia predict` warns of. Marked: a figure "
            "that misses its target (resources/transfer_targets.csv). The paper's CoM y is an APD, "
            "not comparable to a MAE.</p>"
        )
        parts.append(table(header, body, numeric=[False] + [True] * (len(header) - 1), cell_classes=classes))
    return "\n".join(parts)


#: the known-surface table's modes, as the report names them
MODES = {
    "calibrated": "μ calibrated on {calibration_object}",
    "leave_one_push_out": "μ from the other pushes of {calibration_object}",
    "listed": "μ as the dataset lists it",
}


def known_surface_section(frames: Mapping[str, pd.DataFrame]) -> str:
    """Each real test set's known-surface table (rule known_surface): the physics estimators'
    mass and Izz where the surface's μ is known, a cell that misses its target marked."""
    parts = []
    header = [
        "surface",
        "μ",
        "μ̂",
        "tested on",
        "pushes (mass / Izz served)",
        "Mass |APD| (%)",
        "Mass, limit surface |APD| (%)",
        "Izz |APD| (%)",
    ]
    for name, frame in frames.items():
        if not len(frame):
            continue
        body, classes = [], []
        for row in frame.to_dict("records"):
            mu = MODES.get(row["mode"], row["mode"]).format(calibration_object=row["calibration_object"])
            body.append(
                [
                    row["surface"],
                    mu,
                    _cell3(row["friction"]),
                    row["test_object"],
                    f"{int(row['n'])} ({int(row['n_mass'])} / {int(row['n_limit_surface'])})",
                    _cell(row["mass_abs_apd_pct"]),
                    _cell(row["limit_surface_mass_abs_apd_pct"]),
                    _cell(row["izz_abs_apd_pct"]),
                ]
            )
            marks = ["", "", "", "", ""]
            for metric in ("mass_abs_apd_pct", "limit_surface_mass_abs_apd_pct", "izz_abs_apd_pct"):
                met = row.get(f"{metric}_met")
                marks.append("worse" if pd.notna(met) and not bool(met) else "")
            classes.append(marks)
        parts.append(
            f"<h3>Known surface: {esc(name)}</h3><p>With the surface's μ known, mass is the steady push "
            "force over μg and Izz follows from the limit surface (pushinertia.physics): no learner, "
            "nothing trained on a simulator. Marked: a figure that misses its target.</p>"
        )
        parts.append(
            table(header, body, numeric=[False, False, True, False, *[True] * 4], cell_classes=classes)
        )
    return "\n".join(parts)


def _cell3(value: float) -> str:
    return "–" if pd.isna(value) else f"{value:.3f}"


#: the same-objects table's columns: (parameter, metric, header); a mean |APD| shows its bias
SAME_OBJECT_COLUMNS = [
    ("mass", "mean_abs_apd_pct", "Mass |APD| (bias) (%)"),
    ("inertia", "mean_abs_apd_pct", "Izz |APD| (bias) (%)"),
    ("com_x", "mean_abs_apd_pct", "CoM x |APD| (bias) (%)"),
    ("com_y", "mae", "CoM y MAE (mm)"),
    ("friction", "mean_abs_apd_pct", "μ |APD| (bias) (%)"),
    ("mass", "coverage_pct", "interval covers mass (%)"),
    ("inertia", "coverage_pct", "interval covers Izz (%)"),
]


def _same_object_cell(rows: pd.DataFrame, parameter: str, metric: str) -> str:
    row = rows[rows["parameter"] == parameter]
    if not len(row):
        return "–"
    value = row[metric].iloc[0]
    if metric != "mean_abs_apd_pct" or pd.isna(value):
        return _cell(value)
    return f"{value:.1f} ({row['bias_apd_pct'].iloc[0]:+.1f})"


def same_objects_section(
    objects: pd.DataFrame | None,
    check: pd.DataFrame | None,
    labels: Mapping[str, str],
    stand_ins: set[str],
) -> str:
    """The default predict model's real pushes object by object (the same_objects check), each
    beside the same estimator's predictions of that object in its own simulation under every
    protocol of its training set. Empty without real recordings or without the object in
    the training set's simulation."""
    if objects is None or check is None or not len(objects) or not len(check):
        return ""
    pick = best_transfer(check)
    keys = ["tests_on", *KEYS]
    mine = objects[(objects[keys] == pd.Series({k: pick[k] for k in keys})).all(axis=1)]
    if not (mine["pushed"] == "simulated").any():
        return ""
    header = ["object", "pushed", "pushes"] + [h for _, _, h in SAME_OBJECT_COLUMNS]
    body = []
    real = mine[(mine["pushed"] == "real") & (mine["parameter"] == "mass")]
    order = real.sort_values(["n_test", "object"], ascending=[False, True], kind="stable")["object"]
    for obj in order:
        rows = mine[mine["object"] == obj]
        for (pushed, protocol), sub in rows.groupby(["pushed", "protocol"], sort=False):
            where = "real" if pushed == "real" else f"simulated, {protocol}"
            cells = [_same_object_cell(sub, p, m) for p, m, _ in SAME_OBJECT_COLUMNS]
            body.append([obj, where, f"{int(sub['n_test'].max())}", *cells])
    name = _label(pick["trains_on"], pick["configuration"], labels, stand_ins)
    return (
        f"<h3>The same objects in simulation: {esc(pick['tests_on'])}</h3><p>The default predict "
        f"model ({esc(name)}) on the real pushes of each object, beside its predictions of the "
        "same object in its own training set's simulation, every push tested by a model that "
        "did not train on it (paper: random folds; heldout_*: folds that hold out an engine, a "
        "μ, a mass or the object). Where the simulated error is as large as the real one, a "
        "single push of that object leaves it even with no gap between simulation and the "
        "real rig; the difference is what the real push adds. Bias: the signed APD, positive "
        "where the estimate is low. Every estimator's rows are in results/checks/same_objects.csv.</p>"
        + table(header, body, numeric=[False, False] + [True] * (len(header) - 2))
    )
