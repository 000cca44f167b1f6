"""The sim → real check (checks.transfer) and its table in the report's summary (report.transfer)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushinertia.checks import transfer
from pushinertia.metrics import METHOD_PARAMETERS, PARAMETERS
from pushinertia.report.transfer import paper_sim_to_real, transfer_section

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
TARGETS = pd.read_csv(ROOT / "resources" / "transfer_targets.csv")


def _predictions(n: int, mass_error: float, cover: bool) -> pd.DataFrame:
    """n real pushes of a 0.8374 kg plate predicted `mass_error` too heavy (a fraction), every
    other parameter exact; intervals around the prediction that hold the truth or not."""
    frame = pd.DataFrame({"push_id": np.arange(n)})
    truth = {"mass": 0.8374, "inertia": 0.001131, "com_x": 0.05, "com_y": 0.01}
    for name, value in truth.items():
        pred = value * (1 + mass_error) if name == "mass" else value
        frame[f"gt_{name}"], frame[f"pred_{name}"] = value, pred
        half = abs(pred - value) * (2 if cover else 0.5) + 1e-12
        frame[f"lo_{name}"], frame[f"hi_{name}"] = pred - half, pred + half
    return frame


def _label(trains_on: str, configuration: str) -> dict:
    return {"tests_on": "real", "trains_on": trains_on, "configuration": configuration, "noise_level": 0.05}


def _check(frames_labels, files=(58, 41, 0)) -> pd.DataFrame:
    frames, labels = zip(*frames_labels, strict=True)
    return transfer.sim_to_real(list(frames), list(labels), {"real": files}, TARGETS, 0.9)


def test_usable_files_counts_every_file_the_reader_found_stored_or_skipped():
    status = pd.DataFrame({"status": ["ok", "force_sign", "no_contact"], "n_pushes": [41, 11, 3]})
    skipped = pd.DataFrame({"category": ["accelerating"], "n_files": [3]})
    assert transfer.usable_files(status, skipped) == (58, 41, 0)
    assert transfer.usable_files(status, skipped[:0]) == (55, 41, 0)
    evidence = pd.DataFrame({"status": ["force_sign"] * 11 + ["no_contact"] * 3})
    evidence["justified"] = [True] * 9 + [False] * 5
    assert transfer.usable_files(status, skipped, evidence) == (58, 41, 9)
    with pytest.raises(ValueError, match="justified rejections"):
        transfer.usable_files(status, skipped, pd.DataFrame({"justified": [True] * 20}))


def test_the_files_target_counts_justified_rejections_and_reports_the_usable_share_beside():
    label = _label("mcube", "model")
    # 41 usable + 12 justified of 58: 91.4 % against the 90 % target, 70.7 % usable alone
    check = _check([(_predictions(41, 0.1, cover=True), label)], files=(58, 41, 12))
    files = check[check["parameter"] == "files"].iloc[0]
    assert files["metric"] == "usable_or_justified_pct" and files["target_min"] == 90.0
    assert files["measured"] == pytest.approx(100 * 53 / 58) and files["met"]
    assert files["usable_pct"] == pytest.approx(100 * 41 / 58) and files["n_justified"] == 12
    # one justified rejection fewer: 89.7 %, missed
    short = _check([(_predictions(41, 0.1, cover=True), label)], files=(58, 41, 11))
    assert not short[short["parameter"] == "files"]["met"].iloc[0]
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    html = transfer_section(check, paper, {"model": "configured model"}, set(), 0.9)
    assert "41 of 58 real files usable (71 %) and 12 rejection(s) justified" in html
    assert "91 % usable or justified, target ≥ 90 % (met" in html


def test_each_parameter_is_held_to_its_target_and_the_intervals_to_the_coverage_band():
    check = _check([(_predictions(41, 0.05, cover=True), _label("sim", "best"))])
    mass = check[(check["parameter"] == "mass") & (check["metric"] == "mean_abs_apd_pct")].iloc[0]
    # APD of a 5 % heavier estimate: 2 * 0.05 / 2.05
    assert mass["measured"] == pytest.approx(200 * 0.05 / 2.05) and mass["met"]
    assert mass["target"] == 10.0 and mass["n_test"] == 41
    coverage = check[check["metric"] == "coverage_pct"]
    assert set(coverage["parameter"]) == set(METHOD_PARAMETERS)
    # every interval holds its truth: 100 % is above the 95 % bound, so no coverage target is met
    assert (coverage["measured"] == 100.0).all() and not coverage["met"].any()
    lo, hi = coverage[["chance_lo", "chance_hi"]].iloc[0]
    assert lo < 90 < hi
    com_y = check[(check["parameter"] == "com_y") & (check["metric"] == "mae")].iloc[0]
    assert com_y["measured"] == pytest.approx(0.0) and com_y["met"] and com_y["mae_unit"] == "mm"


def test_a_heavy_estimate_misses_and_the_files_row_states_the_usable_share():
    check = _check([(_predictions(41, 0.5, cover=False), _label("mcube", "model"))], files=(58, 41, 0))
    mass = check[(check["parameter"] == "mass") & (check["metric"] == "mean_abs_apd_pct")].iloc[0]
    assert mass["measured"] == pytest.approx(200 * 0.5 / 2.5) and not mass["met"]
    files = check[check["parameter"] == "files"].iloc[0]
    assert files["measured"] == pytest.approx(100 * 41 / 58) and not files["met"]
    assert files["target_min"] == 90.0 and "usable" in files["source"]
    enough = _check([(_predictions(41, 0.5, cover=False), _label("mcube", "model"))], files=(44, 41, 0))
    assert enough[enough["parameter"] == "files"]["met"].iloc[0]


def test_no_usable_push_leaves_its_row_unmeasured_not_perfect():
    check = _check([(_predictions(0, 0.0, cover=True), _label("sim", "model"))])
    apd = check[check["metric"] == "mean_abs_apd_pct"]
    assert apd["measured"].isna().all() and not apd["met"].any()
    assert (check.loc[check["parameter"] != "files", "n_test"] == 0).all()


def test_the_summary_table_orders_by_mass_marks_misses_and_names_the_stand_in():
    check = _check(
        [
            (_predictions(41, 0.5, cover=False), _label("sim", "model")),
            (_predictions(41, 0.05, cover=True), _label("mcube", "best")),
        ]
    )
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    html = transfer_section(
        check, paper, {"best": "best configuration", "model": "configured model"}, {"mcube"}, 0.9
    )
    first, second = (
        html.index("best configuration trained on mcube, the M-Cube stand-in"),
        html.index("configured model trained on sim"),
    )
    assert first < second  # the better mass estimate first
    assert "41 of 58 real files usable" in html and "40–60" in html
    # the paper's real-trained Table II beside it, to its printed figures
    table2 = paper[paper["table"] == "table2"].set_index("parameter")["mean_abs_apd_pct"]
    assert f"{table2['mass']:.1f}" in html and f"{table2['inertia']:.1f}" in html
    row = html[second : html.index("</tr>", second)]
    assert 'class="num worse">40.0<' in row  # 40 % mass APD against a 10 % target
    best = html[first : html.index("</tr>", first)]
    assert 'class="num">4.9<' in best  # 4.9 % meets it
    assert transfer_section(None, paper, {}, set(), 0.9) == ""


def test_the_papers_sim_to_real_range_is_read_from_its_results_file_not_typed():
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    assert paper_sim_to_real(paper) == "40–60"  # section IV.A: "error rates of 40-60%"
    moved = paper.copy()
    moved.loc[moved["table"] == "sim_to_real", ["low_pct", "high_pct"]] = [35, 65]
    check = _check([(_predictions(41, 0.5, cover=False), _label("sim", "model"))])
    html = transfer_section(check, moved, {}, set(), 0.9)
    assert html.count(">35–65<") == 3 and "40–60" not in html
    with pytest.raises(ValueError, match="sim_to_real"):
        paper_sim_to_real(paper[paper["table"] != "sim_to_real"])


def test_the_check_has_a_row_per_method_parameter_and_target():
    check = _check([(_predictions(10, 0.1, cover=True), _label("sim", "model"))])
    per_parameter = check[check["parameter"] != "files"].groupby("parameter").size()
    # one target of its own and the coverage target each
    assert per_parameter.to_dict() == {p: 2 for p in METHOD_PARAMETERS}
    assert list(check.columns) == transfer.COLUMNS
    assert "friction" in PARAMETERS and "friction" not in set(check["parameter"])


def test_the_known_surface_table_is_judged_against_its_targets_and_rendered_with_its_marks():
    table = pd.DataFrame(
        {
            "surface": ["plywood", "plywood"],
            "mode": ["calibrated", "listed"],
            "calibration_object": ["rect1", ""],
            "friction": [0.245, np.nan],
            "test_object": ["hex", "hex"],
            "n": [3, 3],
            "n_mass": [3, 3],
            "n_limit_surface": [2, 0],
            "mass_abs_apd_pct": [6.0, 12.0],
            "limit_surface_mass_abs_apd_pct": [9.5, np.nan],
            "izz_abs_apd_pct": [30.0, np.nan],
        }
    )
    judged = transfer.known_surface_targets(table, TARGETS)
    assert judged["mass_abs_apd_pct_met"].tolist() == [True, False]
    assert judged["izz_abs_apd_pct_met"].iloc[0] == False  # noqa: E712 - 30 % against 20 %
    assert pd.isna(judged["izz_abs_apd_pct_met"].iloc[1])  # no push served: not judged
    assert judged["limit_surface_mass_abs_apd_pct_met"].iloc[0] == False  # noqa: E712 - 9.5 % against 8 %
    assert pd.isna(judged["limit_surface_mass_abs_apd_pct_met"].iloc[1])
    with pytest.raises(ValueError, match="no such column"):
        transfer.known_surface_targets(table.drop(columns="izz_abs_apd_pct"), TARGETS)
    from pushinertia.report.transfer import known_surface_section

    html = known_surface_section({"real": judged})
    calibrated = html[html.index("μ calibrated on rect1") :]
    assert 'class="num">6.0<' in calibrated[: calibrated.index("</tr>")]
    assert 'class="num worse">30.0<' in calibrated[: calibrated.index("</tr>")]
    assert 'class="num worse">9.5<' in calibrated[: calibrated.index("</tr>")]
    listed = html[html.index("μ as the dataset lists it") :]
    assert 'class="num worse">12.0<' in listed[: listed.index("</tr>")]
    assert "3 (3 / 0)" in listed


def test_the_best_transfer_is_the_lowest_mean_apd_of_mass_izz_com_x_never_the_constant_guess():
    check = _check(
        [
            (_predictions(41, 0.30, cover=False), _label("sim", "model")),
            (_predictions(41, 0.10, cover=True), _label("mcube", "best")),
            (_predictions(41, 0.00, cover=True), _label("mcube", "baseline")),
        ]
    )
    chosen = transfer.best_transfer(check)
    assert (chosen["trains_on"], chosen["configuration"]) == ("mcube", "best")
    # only mass is off: the mean of mass, Izz and CoM x |APD| is a third of mass's
    assert chosen["score"] == pytest.approx(200 * 0.10 / 2.10 / 3, abs=1e-3)
    assert chosen["accuracy"]["mass"]["n_test"] == 41 and chosen["accuracy"]["mass"]["coverage_pct"] == 100.0
    assert set(chosen["accuracy"]) == set(METHOD_PARAMETERS) and chosen["n_files"] == 58
    assert chosen["accuracy"]["mass"]["extrapolated_pct"] is None  # frames without the marks
    marked = _predictions(41, 0.10, cover=True).assign(extrapolated_mass=np.arange(41) < 4)
    again = transfer.best_transfer(_check([(marked, _label("mcube", "best"))]))
    assert again["accuracy"]["mass"]["extrapolated_pct"] == pytest.approx(100 * 4 / 41, abs=0.01)
    with pytest.raises(ValueError, match="no estimator predicted a real push"):
        transfer.best_transfer(check[check["configuration"] == "baseline"])


def test_rule_transfer_models_stage_copies_the_chosen_bundle_and_adds_its_real_accuracy(
    tmp_path, monkeypatch
):
    import json

    from pushinertia import card as cards
    from pushinertia.stages import model as model_stages

    check = _check(
        [
            (_predictions(41, 0.30, cover=False), _label("sim", "best")),
            (_predictions(41, 0.10, cover=True), _label("mcube", "model")),
        ]
    )
    check.to_csv(tmp_path / "check.csv", index=False)
    paths, labels = [], []
    for trains_on, configuration in (("sim", "best"), ("mcube", "model")):
        path = tmp_path / f"{trains_on}_{configuration}.skops"
        path.write_bytes(f"bundle of {trains_on}".encode())
        card = {"card_version": cards.CARD_VERSION, "dataset": trains_on}
        (tmp_path / f"{trains_on}_{configuration}.json").write_text(json.dumps(card))
        paths.append(str(path))
        labels.append({"trains_on": trains_on, "configuration": configuration, "noise_level": 0.05})
    # read_card checks the features a card names; these stand-in cards name none
    monkeypatch.setattr(cards, "read_card", lambda path: json.loads(open(path).read()))
    model_stages.transfer_model(
        str(tmp_path / "check.csv"), paths, labels, str(tmp_path / "out.skops"), str(tmp_path / "out.json")
    )
    assert (tmp_path / "out.skops").read_bytes() == b"bundle of mcube"
    card = json.loads((tmp_path / "out.json").read_text())
    assert card["dataset"] == "mcube" and card["real_transfer"]["configuration"] == "model"
    assert (
        card["real_transfer"]["model"] == paths[1]
        and "lowest mean |APD|" in card["real_transfer"]["chosen_by"]
    )


def test_each_row_states_its_flagged_share_and_the_coverage_of_the_pushes_left():
    """The model flags 30 of 40 pushes; the 10 it serves are covered, the 30 it flags are not: the
    coverage over every push (the target's) is 25 %, over the unflagged 100 %."""
    frame = _predictions(40, 0.1, cover=True)
    flagged = np.arange(40) < 30
    for name in ("mass", "inertia", "com_x", "com_y"):
        frame.loc[flagged, f"hi_{name}"] = frame.loc[flagged, f"gt_{name}"] - 1.0  # misses the truth
    # as rule cross_test writes and the check reads it back: True / False in a CSV
    frame["out_of_domain"] = pd.Series(flagged).astype(str)
    check = _check(
        [(frame, _label("sim", "best")), (_predictions(40, 0.1, cover=True), _label("sim", "model"))]
    )
    best = check[(check["configuration"] == "best") & (check["parameter"] != "files")]
    assert (best["flagged_pct"] == 75.0).all()
    assert (best["coverage_pct"] == 25.0).all() and (best["coverage_unflagged_pct"] == 100.0).all()
    coverage = best[(best["parameter"] == "mass") & (best["metric"] == "coverage_pct")].iloc[0]
    assert coverage["measured"] == 25.0 and not coverage["met"]  # the target counts every push
    unflagged = check[(check["configuration"] == "model") & (check["parameter"] != "files")]
    assert unflagged["flagged_pct"].isna().all()  # a model without the flag: unknown, not 0
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    html = transfer_section(check, paper, {"best": "best configuration"}, set(), 0.9)
    assert "flagged (%)" in html
    row = html[html.index("best configuration trained on sim") :]
    cells = row[: row.index("</tr>")].split("</td>")
    assert cells[2].endswith('class="num">75.0')  # beside the real pushes' count


def test_each_row_states_the_share_of_estimates_beyond_the_true_values_its_model_trained_on():
    """12 of 40 mass estimates are marked extrapolated (card.mark_extrapolated, as read back
    from rule cross_test's CSV), no CoM x estimate; a frame without the marks leaves it unknown."""
    frame = _predictions(40, 0.1, cover=True)
    frame["extrapolated_mass"] = pd.Series(np.arange(40) < 12).astype(str)
    frame["extrapolated_com_x"] = False
    check = _check(
        [(frame, _label("sim", "best")), (_predictions(40, 0.1, cover=True), _label("sim", "model"))]
    )
    best = check[check["configuration"] == "best"].drop_duplicates("parameter").set_index("parameter")
    assert best.at["mass", "extrapolated_pct"] == 30.0 and best.at["com_x", "extrapolated_pct"] == 0.0
    assert np.isnan(best.at["inertia", "extrapolated_pct"])  # not marked: unknown, not 0
    assert check.loc[check["configuration"] == "model", "extrapolated_pct"].isna().all()
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    html = transfer_section(check, paper, {"best": "best configuration"}, set(), 0.9)
    assert "mass extrapolated (%)" in html
    row = html[html.index("best configuration trained on sim") :]
    cells = row[: row.index("</tr>")].split("</td>")
    assert cells[3].endswith('class="num">30.0')  # beside the flagged share
    with pytest.raises(ValueError, match="extrapolated_mass"):
        _check([(frame.assign(extrapolated_mass="maybe"), _label("sim", "best"))])


def test_every_push_flagged_leaves_no_unflagged_coverage():
    frame = _predictions(5, 0.1, cover=True).assign(out_of_domain=True)
    check = _check([(frame, _label("sim", "best"))])
    rows = check[check["parameter"] != "files"]
    assert (rows["flagged_pct"] == 100.0).all() and rows["coverage_unflagged_pct"].isna().all()
