"""The HTML report is self-contained and every number in it comes from the input files."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pushinertia import figures, metrics, report, tables

PAPER_CSV = Path(__file__).resolve().parents[1] / "resources" / "paper_results.csv"


def synthetic_predictions(seed: int = 2) -> pd.DataFrame:
    """Predictions where CoM y is deliberately poor (~40 % |APD|) and mass is near-perfect."""
    rng = np.random.default_rng(seed)
    parts = []
    for level in (0.05, 0.12):
        n = 80
        mass = rng.choice([0.5, 2.0, 5.0], n)
        frame = pd.DataFrame(
            {
                "push_id": np.arange(n),
                "dataset": "sim",
                "noise_level": level,
                "object": "cube",
                "surface": rng.choice(["μ=0.20", "μ=0.60"], n),
                "friction": 0.2,
                "mass_kg": mass,
                "start_m": rng.choice([-0.05, 0.0, 0.05], n),
            }
        )
        spread = {"mass": 0.01, "inertia": 0.1, "com_x": 0.1, "com_y": 0.6, "friction": 0.05}
        truth = {
            "mass": mass,
            "inertia": mass * 0.01 / 6,
            "com_x": rng.uniform(0.01, 0.03, n),
            "com_y": rng.uniform(0.01, 0.03, n),
            "friction": np.full(n, 0.2),  # μ: the one output without a unit
        }
        for name, values in truth.items():
            frame[f"gt_{name}"] = values
            frame[f"pred_{name}"] = values * np.abs(rng.normal(1.0, spread[name], n))
        parts.append(frame)
    return pd.concat(parts, ignore_index=True)


@pytest.fixture
def inputs(tmp_path):
    preds = synthetic_predictions()
    table = metrics.summarize(preds, by=["dataset", "noise_level"])
    table_csv = tmp_path / "table1.csv"
    table.to_csv(table_csv, index=False)

    status_csv = tmp_path / "status.csv"
    pd.DataFrame(
        {"dataset": "sim", "status": ["ok", "lost_contact", "tilted"], "n_pushes": [1600, 37, 5]}
    ).to_csv(status_csv, index=False)

    cv_rows = []
    rng = np.random.default_rng(3)
    for level in (0.05, 0.12):
        for fold in range(4):
            for parameter in metrics.PARAMETERS:
                cv_rows.append(
                    {
                        "dataset": "sim",
                        "noise_level": level,
                        "fold": fold,
                        "parameter": parameter,
                        "n_validation": 100,
                        "mean_abs_apd_pct": rng.uniform(5, 25),
                        "std_abs_apd_pct": rng.uniform(5, 10),
                        "bias_apd_pct": rng.normal(0, 1),
                        "mae": 0.1,
                        "mae_unit": metrics.PARAMETERS[parameter][1],
                    }
                )
    cv = pd.DataFrame(cv_rows)
    cv_csv = tmp_path / "cv.csv"
    cv.to_csv(cv_csv, index=False)

    by_start = metrics.summarize(preds, by=["noise_level", "start_m"])
    by_start = by_start[by_start["parameter"] == "com_y"]
    start_csv = tmp_path / "com_y_by_start.csv"
    by_start.to_csv(start_csv, index=False)

    png = tmp_path / "fig.png"
    figures.plot_by_group(preds[preds["noise_level"] == 0.05], png, tmp_path / "fig.pdf")

    bench = []
    columns = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time"
    for i, (rule, s, rss, cpu) in enumerate(
        [("simulate", 10.5, 120.0, 9.0), ("simulate", 20.25, 300.5, 18.0), ("train", 3.0, 50, 2)]
    ):
        path = tmp_path / "results" / "benchmarks" / rule / f"job{i}.tsv"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"{columns}\n{s}\t0:00:10\t{rss}\t1\t1\t1\t0\t0\t50\t{cpu}\n")
        bench.append(str(path))

    return {
        "preds": preds,
        "table": table,
        "cv": cv,
        "kwargs": dict(
            title="Test report",
            tables={"Table I": str(table_csv)},
            paper_csv=str(PAPER_CSV),
            figures={"Error by surface": str(png)},
            status_csvs=[str(status_csv)],
            cv_csvs=[str(cv_csv)],
            extra_tables={"CoM y error by start point": str(start_csv)},
            benchmarks=bench,
            config={"seed": np.int64(7), "noise": {"levels": [0.05, 0.12]}},
            notes=["Synthetic <data> & test"],
        ),
    }


@pytest.fixture
def page(tmp_path, inputs):
    out = tmp_path / "out" / "report.html"
    report.build_report(out, **inputs["kwargs"])
    return out.read_text(encoding="utf-8")


def test_self_contained(page):
    assert page.startswith("<!DOCTYPE html>")
    assert 'src="http' not in page
    links = re.findall(r'href="([^"]*)"', page)
    assert links and all(link.startswith("#") for link in links)  # the contents only
    assert all(f'id="{link[1:]}"' in page for link in links if link != "#mcube")
    assert re.search(r'src="data:image/png;base64,[A-Za-z0-9+/=]{1000,}"', page)
    assert "Synthetic &lt;data&gt; &amp; test" in page  # text is escaped


def test_parameters_and_numbers_from_inputs(page, inputs):
    for label in metrics.LABELS.values():
        assert f"<td>{label}</td>" in page
    table = inputs["table"]
    for row in table.itertuples():
        assert f"{row.mean_abs_apd_pct:.2f} ± {row.std_abs_apd_pct:.2f}" in page
        assert tables.fixed2(row.bias_apd_pct) in page
    inertia_mae = table.loc[table["parameter"] == "inertia", "mae"].iloc[0]
    assert f"{inertia_mae:.3g} kg·m²" in page
    # μ has no unit: the CSV's empty cell reads back as NaN, which must not reach the page
    friction_mae = table.loc[table["parameter"] == "friction", "mae"].iloc[0]
    assert f'<td class="num">{friction_mae:.3g}</td>' in page
    assert "nan<" not in page
    assert "7.59 ± 11.04" in page  # paper's mass, from the paper CSV


def test_overview_counts(page):
    assert "Pushes simulated or loaded (all statuses): 1642" in page
    assert "Excluded: 42 (lost_contact: 37, tilted: 5)" in page
    assert '<td class="num">80</td>' in page
    assert '<td class="num">1520</td>' in page  # ok pushes not in the test set


def test_flags_worse_than_paper(page, inputs):
    table = inputs["table"]
    com_y = table[(table["parameter"] == "com_y") & (table["noise_level"] == 0.05)].iloc[0]
    assert com_y["mean_abs_apd_pct"] > 20.61  # the fixture makes CoM y poor
    # the cell shows the measured value and is red; one count, not a sentence per cell
    assert f'<td class="num worse">{com_y["mean_abs_apd_pct"]:.2f} ± ' in page
    mass = table[(table["parameter"] == "mass") & (table["noise_level"] == 0.05)].iloc[0]
    assert f'<td class="num">{mass["mean_abs_apd_pct"]:.2f} ± ' in page  # mass is near-perfect
    assert re.search(r"[1-9][0-9]* cell\(s\) worse than the paper", page)


def test_cv_summary(page, inputs):
    cv = inputs["cv"]
    sub = cv[(cv["noise_level"] == 0.12) & (cv["parameter"] == "com_x")]["mean_abs_apd_pct"]
    assert f"{sub.mean():.2f}" in page and f"{sub.std(ddof=1):.2f}" in page
    summary = report.cv_summary(cv)
    assert len(summary) == 2 * len(metrics.PARAMETERS) and set(summary["folds"]) == {4}


def test_benchmarks(page, inputs):
    summary = report.benchmark_summary(report.benchmark_jobs(inputs["kwargs"]["benchmarks"]))
    simulate = summary.set_index("rule").loc["simulate"]
    assert simulate["jobs"] == 2
    assert simulate["wall_s"] == pytest.approx(30.75)
    assert simulate["cpu_time_s"] == pytest.approx(27.0)
    assert simulate["max_rss_mb"] == pytest.approx(300.5)
    assert "<td>simulate</td>" in page and "30.75" in page and "300.50" in page


def test_extra_tables_config_versions(page):
    assert "CoM y error by start point" in page
    assert "seed: 7" in page and "levels:" in page
    assert "numpy" in page and "snakemake" in page
    assert "<td>python</td>" in page


def test_paper_table_name():
    available = ["table1", "table2"]
    assert report.paper_table_name("table2", available) == "table2"
    assert report.paper_table_name("Table I — simulated", available) == "table1"
    assert report.paper_table_name("Table 2 (M-Cube)", available) == "table2"
    assert report.paper_table_name("By start point", available) is None


def test_the_mcube_section_shows_the_self_check_figures_and_the_ingest_rate(tmp_path, inputs):
    from pushinertia.mcube import ingest

    checks = pd.DataFrame(
        {"status": ["ok", "ok", "force_sign", "contact_gap"], "gap_m": [0.0002, 0.0003, 0.0004, 0.012]}
        | {"flips": [0, 3, 0, 0], "reason": ""}
    )
    skipped = pd.DataFrame({"category": ["tracker_jump", "accelerating"]})
    groups = pd.concat(
        [
            ingest.check_summary(checks, skipped, "abs", "rect1"),
            ingest.check_summary(checks[:2], skipped[:0], "pu", "hex"),
        ]
    )
    groups_csv = tmp_path / "self_check.csv"
    groups.to_csv(groups_csv, index=False)
    columns = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time"
    bench = []
    # two shards of the M-Cube set, and one of the simulated plates, whose time is not the set's
    for mset, k, seconds in (("mcube", 1, 2.0), ("mcube", 2, 2.0), ("sim_plates", 1, 50.0)):
        path = tmp_path / "results" / "benchmarks" / "mcube_ingest" / mset / f"{k}-of-2.tsv"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"{columns}\n{seconds}\t0:00:02\t100\t1\t1\t1\t0\t0\t50\t1.5\n")
        bench.append(str(path))
    assert report.mcube_ingest_rate(groups, report.benchmark_jobs(bench)) == (8, pytest.approx(2.0))
    out = tmp_path / "report.html"
    report.build_report(out, **{**inputs["kwargs"], "benchmarks": bench, "mcube_self_check": str(groups_csv)})
    page = out.read_text(encoding="utf-8")
    assert "M-Cube ingest self-check" in page and "2.0 files/s of ingest-job wall time" in page
    assert "1 of 6 checked file(s) push with the force against" in page
    assert "largest single file 12.00 mm" in page and "6 sample(s) in 2 file(s)" in page


def test_the_physics_section_names_the_run_engine_and_every_missed_check(tmp_path, inputs):
    checks = pd.DataFrame(
        {
            "engine": ["pybullet", "pybullet", "mujoco"],
            "check": [
                "mirror mismatch, straight at ±a/4",
                "centre-push yaw (rad)",
                "mirror mismatch, straight at ±a/4",
            ],
            "value": [0.174, 0.0007, 0.0],
            "target": ["≤ 0.01", "< 0.005", "≤ 0.01"],
            "meets": [False, True, True],
        }
    )
    checks_csv = tmp_path / "engine_checks.csv"
    checks.to_csv(checks_csv, index=False)
    out = tmp_path / "report.html"
    config = {"simulate": {"engine": "mujoco"}}
    report.build_report(out, **{**inputs["kwargs"], "engine_checks": str(checks_csv), "config": config})
    page = out.read_text(encoding="utf-8")
    assert '<h2 id="physics">Physics engines</h2>' in page and 'href="#physics"' in page
    assert "This run simulated its pushes with mujoco" in page
    assert "Missed: pybullet mirror mismatch, straight at ±a/4 = 0.174 (target ≤ 0.01)." in page
    out2 = tmp_path / "without.html"
    report.build_report(out2, **inputs["kwargs"])
    assert 'href="#physics"' not in out2.read_text(encoding="utf-8")


def _protocol_table(tmp_path, preds):
    """A protocol comparison of the fixture's predictions: the model, best and baseline."""
    rows = []
    for protocol in ("paper", "heldout_objects"):
        for configuration, factor in (("model", 1.0), ("best", 0.5), ("baseline", 3.0)):
            part = preds[preds["noise_level"] == 0.05].copy()
            for name in ("mass", "inertia", "com_x", "com_y"):
                error = part[f"pred_{name}"] - part[f"gt_{name}"]
                part[f"pred_{name}"] = part[f"gt_{name}"] + factor * error
                part[f"lo_{name}"] = part[f"pred_{name}"] * 0.8
                part[f"hi_{name}"] = part[f"pred_{name}"] * 1.2
            summary = metrics.summarize(part, by=["dataset", "noise_level"])
            summary.insert(0, "configuration", configuration)
            summary.insert(0, "protocol", protocol)
            rows.append(summary)
    path = tmp_path / "sim_protocols.csv"
    pd.concat(rows).to_csv(path, index=False)
    return path


def _comparison_tables(tmp_path, protocols_csv) -> dict[str, str]:
    """The three comparisons of sim: the protocols, and learners and ablation tables made of its
    paper rows (a label column in place of the configuration)."""
    tables = {"Protocols (sim)": str(protocols_csv)}
    paper = pd.read_csv(protocols_csv).query("protocol == 'paper' and configuration != 'baseline'")
    for heading, column in (("Learners (sim)", "learner"), ("Feature ablation (sim)", "feature_set")):
        path = tmp_path / f"sim_{column}.csv"
        paper.drop(columns="protocol").rename(columns={"configuration": column}).to_csv(path, index=False)
        tables[heading] = str(path)
    return tables


def test_the_report_opens_with_the_summary_then_the_contents(tmp_path, inputs):
    protocols_csv = _protocol_table(tmp_path, inputs["preds"])
    out = tmp_path / "report.html"
    lightgbm = {"n_estimators": 5, "linear_base_alpha": None, "outputs": {"mass": {"linear_base_alpha": 10}}}
    config = {"model": {"learner": "random_forest", "learners": {"lightgbm": lightgbm}}}
    config["features"] = {"set": "paper72"}
    config["compare"] = {"best": {"learner": "lightgbm", "features": "physics", "log_targets": True}}
    report.build_report(
        out,
        **{
            **inputs["kwargs"],
            "comparison_tables": _comparison_tables(tmp_path, protocols_csv),
            "headline_tables": {"sim": "table1"},
            "summary_figure": inputs["kwargs"]["figures"]["Error by surface"],
            "targets_csv": str(PAPER_CSV.parent / "accuracy_targets.csv"),
            "config": config,
        },
    )
    page = out.read_text(encoding="utf-8")
    body = page[page.index("<body>") :]
    order = [body.index(mark) for mark in ('id="summary"', "<nav>", 'id="targets"', 'id="data"')]
    assert order == sorted(order)
    summary = body[body.index('id="summary"') : body.index("<nav>")]
    assert "random_forest, paper72 features, raw targets (the method&#x27;s MORRF)" in summary
    best = "Best configuration (compare.best): lightgbm, physics features, log M, log Izz, log μ"
    assert f"{best}, a ridge regression under Mass." in summary
    for label in ("configured model", "best configuration", "constant guess (training mean)"):
        assert summary.count(f"<td>{label}</td>") == 2  # one row per protocol
    assert "the method&#x27;s MORRF, as published" in summary and "7.59 ± 11.04" in summary
    assert "data:image/png;base64," in summary
    # the targets that apply to what ran: the paper protocol's and held-out cubes' at noise 0.05
    assert "Accuracy targets:" in summary and "(see" in summary
    assert body.count("<td>heldout_friction</td>") == 0
    # the intervals' coverage, 88-92 % for each output the best configuration has intervals for
    table = pd.read_csv(protocols_csv).query("configuration == 'best' and coverage_pct.notna()")
    inside = table["coverage_pct"].between(88, 92)
    assert f"Interval coverage targets: {inside.sum()} of {len(table)} met" in summary
    targets = body[body.index('id="targets"') : body.index('id="table-0"')]
    for protocol, part in table.groupby("protocol"):
        cells = [
            f'<td class="num{" worse" if not 88 <= c <= 92 else ""}">{c:.1f}</td>'
            for c in part["coverage_pct"]
        ]
        n = part["n_test"].iloc[0]
        lo, hi = metrics.chance_band(n, 0.9)
        row = f'<td>{protocol}</td><td class="num">{n}</td><td class="num">{lo:.1f}–{hi:.1f}</td>'
        assert row + "".join(cells) in targets
    assert "points over 80 pushes" in targets
    # each miss is counted inside or outside the chance band of its test pushes
    missed = table[~inside]
    lo, hi = zip(*(metrics.chance_band(n, 0.9) for n in missed["n_test"]), strict=True)
    by_chance = int(
        missed["coverage_pct"]
        .between(pd.Series(lo, index=missed.index), pd.Series(hi, index=missed.index))
        .sum()
    )
    assert len(missed) and f"; {by_chance} of the {len(missed)} misses lie within the chance band" in summary
    assert f"Here {by_chance} of the {len(missed)} misses lie inside." in targets
    # the intervals of each protocol and configuration: coverage and width per parameter
    assert "Mass coverage (%)" in body and "CoM y mean width (mm)" in body
    # ... and every column (bias, MAE) of the comparison behind a fold-out
    details = body[body.index("<details>") : body.index("</details>")]
    assert "Bias APD (%)" in details and "MAE" in details
    comparisons = body[body.index('id="comparisons"') :]
    assert "Learners: the best configuration's features and targets, one fit" in comparisons
    # the learner and ablation variants inherit the best configuration's noise draws: said so
    config["compare"]["best"]["noise_draws"] = 3
    tables = _comparison_tables(tmp_path, protocols_csv)
    report.build_report(out, **{**inputs["kwargs"], "config": config, "comparison_tables": tables})
    comparisons = out.read_text(encoding="utf-8").split('id="comparisons"')[1]
    drawn = "and its 3 noise draws of each training push"
    assert f"features and targets {drawn}, one fit" in comparisons
    assert f"learner {drawn} on each feature set" in comparisons


def test_a_configuration_is_described_by_the_outputs_it_fits():
    lightgbm = {"linear_base_alpha": None, "outputs": {"mass": {"linear_base_alpha": 10}}}
    lightgbm["outputs"]["friction"] = {"linear_base_alpha": 10}
    best = {"learner": "lightgbm", "features": "physics", "log_targets": True}
    with_mu = report.describe(best, {"lightgbm": lightgbm})
    assert (
        with_mu
        == "lightgbm, physics features, log M, log Izz, log μ, a ridge regression under Mass, Friction μ"
    )
    # model.friction_output false: μ is neither a log target nor under the ridge
    without = report.describe(best, {"lightgbm": lightgbm}, friction_output=False)
    assert without == "lightgbm, physics features, log M, log Izz, a ridge regression under Mass"
    plain = {"learner": "random_forest", "features": "paper72", "log_targets": False}
    assert report.describe(plain, {}) == "random_forest, paper72 features, raw targets"
    drawn = report.describe(dict(plain, noise_draws=3), {})
    assert drawn == "random_forest, paper72 features, raw targets, 3 noise draws of each training push"


def test_the_headline_sets_a_dataset_beside_the_paper_table_of_its_sheet_key(tmp_path, inputs):
    protocols = pd.read_csv(_protocol_table(tmp_path, inputs["preds"]))
    paper = pd.read_csv(PAPER_CSV)
    as_table1 = report._headline(protocols, paper, 0.05, {"sim": "table1"})
    assert "the method&#x27;s MORRF, as published" in as_table1 and "7.59 ± 11.04" in as_table1
    # a key the paper has no table of (an engine's own Table I): no paper row, not another's
    for keys in ({"sim": "table1_mujoco"}, {}):
        assert "as published" not in report._headline(protocols, paper, 0.05, keys)


def _benchmark(tmp_path, rule: str, name: str, seconds: float) -> str:
    columns = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time"
    path = tmp_path / "results" / "benchmarks" / rule / f"{name}.tsv"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"{columns}\n{seconds}\t0:00:01\t100\t1\t1\t1\t0\t0\t50\t1\n")
    return str(path)


SPEED_TARGETS = Path(__file__).resolve().parents[1] / "resources" / "speed_targets.csv"


def test_the_speed_checks_read_rates_fit_times_and_a_bound_on_the_run_from_the_benchmarks(tmp_path):
    bench = [
        _benchmark(tmp_path, "simulate/sim", "1-of-2", 10.0),
        _benchmark(tmp_path, "simulate/sim", "2-of-2", 30.0),
        _benchmark(tmp_path, "train", "sim_model_noise0.05", 50.0),
        _benchmark(tmp_path, "train", "sim_model_noise0.12", 70.0),
        # neither is the configured model's training on sim
        _benchmark(tmp_path, "train", "sim_best_noise0.05", 500.0),
        _benchmark(tmp_path, "train", "sim_mujoco_model_noise0.05", 900.0),
    ]
    statuses = pd.DataFrame({"dataset": "sim", "status": ["ok", "lost_contact"], "n_pushes": [35000, 1000]})
    checks = report.speed_checks(pd.read_csv(SPEED_TARGETS), report.benchmark_jobs(bench), statuses, cores=2)
    checks = checks.set_index("check")
    assert "sim_mujoco" not in set(checks["dataset"])  # not simulated in this run: left out
    assert checks["at_scale"].all()  # 36,000 pushes: paper scale
    # 36,000 pushes in 40 s of shard time, on 2 cores
    assert checks.at["simulation_rate", "measured"] == pytest.approx(1800.0)
    assert checks.at["simulation_rate", "met"]
    assert checks.at["cv_final_fit", "measured"] == pytest.approx(70.0)  # the slowest noise level
    assert not checks.at["cv_final_fit", "met"]
    # the files written together: the longest job's 900 s span them, and 1,560 s of jobs fit
    # in 15 min on 2 cores, so one run could have made them
    assert checks.at["whole_run", "measured"] == pytest.approx(900 / 60)
    assert checks.at["whole_run", "met"] == True  # noqa: E712
    slow = bench + [_benchmark(tmp_path, "evaluate", "long", 1200.0)]
    bound = report.speed_checks(pd.read_csv(SPEED_TARGETS), report.benchmark_jobs(slow), statuses, cores=2)
    bound = bound.set_index("check")
    # 2,760 s of jobs cannot fit in their 20-min span on 2 cores: the bound, 23 min, is shown
    assert bound.at["whole_run", "measured"] == pytest.approx(2760 / 2 / 60)
    assert bound.at["whole_run", "met"] == False  # noqa: E712 (False, not None: the bound is 23 min)


def test_the_whole_run_is_timed_from_its_first_jobs_start_to_its_last_jobs_end(tmp_path):
    """The span from the first job's start (file time less wall time) to the last job's end is
    the run's length, whenever the report is built; a span shorter than the work over the cores
    cannot be one run's."""
    start = 1.8e9
    layout = [("a", 0, 600.0), ("b", 0, 300.0), ("c", 300, 500.0), ("d", 800, 460.0)]

    def whole_run(layout, moved=None):
        bench = []
        for name, begin, seconds in layout:
            path = _benchmark(tmp_path, "train", name, seconds)
            end = start + (begin + seconds if moved is None else moved)
            os.utime(path, (end, end))
            bench.append(path)
        statuses = pd.DataFrame({"dataset": ["sim", "mcube"], "status": "ok", "n_pushes": [36000, 3000]})
        checks = report.speed_checks(
            pd.read_csv(SPEED_TARGETS), report.benchmark_jobs(bench), statuses, cores=2
        )
        return checks.set_index("check").loc["whole_run", ["measured", "met"]]

    # 1,860 s of jobs on 2 cores from 0 to 1,260 s: 21 min, one run's, over 20 (resumed?)
    assert whole_run(layout).tolist() == [pytest.approx(21.0), None]
    # without job d the jobs end at 800 s: 13.3 min, met
    assert whole_run(layout[:3]).tolist() == [pytest.approx(800 / 60), True]
    # every file written at once (copied): a span shorter than the 11.7 min of work, the bound
    assert whole_run(layout[:3], moved=600).tolist() == [pytest.approx(1400 / 2 / 60), None]


def test_a_run_below_paper_scale_is_measured_but_not_checked_against_the_speed_targets(tmp_path):
    bench = [_benchmark(tmp_path, "simulate/sim", "1-of-1", 10.0), _benchmark(tmp_path, "train", "x", 5.0)]
    for n_pushes, at_scale in ((35999, False), (36000, True)):
        statuses = pd.DataFrame({"dataset": ["sim"], "status": ["ok"], "n_pushes": [n_pushes]})
        checks = report.speed_checks(pd.read_csv(SPEED_TARGETS), report.benchmark_jobs(bench), statuses, 2)
        assert list(checks["check"]) == ["simulation_rate", "whole_run"]
        assert checks["at_scale"].tolist() == [at_scale, at_scale], n_pushes
    old_form = pd.read_csv(SPEED_TARGETS).drop(columns="min_pushes")
    with pytest.raises(ValueError, match=r"speed_targets.csv\) lack the column\(s\) \['min_pushes'\]"):
        report.speed_checks(old_form, report.benchmark_jobs(bench), statuses, 2)
    # the whole run counts every dataset's pushes: 30,000 simulated and 6,000 read are paper scale
    statuses = pd.DataFrame({"dataset": ["sim", "mcube"], "status": "ok", "n_pushes": [30000, 6000]})
    checks = report.speed_checks(pd.read_csv(SPEED_TARGETS), report.benchmark_jobs(bench), statuses, 2)
    assert checks.set_index("check")["at_scale"].to_dict() == {"simulation_rate": False, "whole_run": True}


def test_the_comparisons_introduction_names_what_this_run_did_not_compare(tmp_path, inputs):
    tables = _comparison_tables(tmp_path, _protocol_table(tmp_path, inputs["preds"]))
    config = {"model": {"learner": "random_forest", "learners": {}}, "features": {"set": "paper72"}}
    out = tmp_path / "report.html"
    for shown, said in (
        (["Protocols (sim)"], "learners, feature ablation."),
        (["Protocols (sim)", "Learners (sim)"], "feature ablation."),
    ):
        kept = {heading: tables[heading] for heading in shown}
        report.build_report(out, **{**inputs["kwargs"], "config": config, "comparison_tables": kept})
        intro = out.read_text(encoding="utf-8").split('id="comparisons"')[1].split("</p>")[0]
        assert f"Not compared in this run (config compare: empty list): {said}" in intro
        assert ("Learners: the best" in intro) == ("Learners (sim)" in shown)
        assert "Ablation: the best" not in intro
    report.build_report(out, **{**inputs["kwargs"], "config": config, "comparison_tables": tables})
    intro = out.read_text(encoding="utf-8").split('id="comparisons"')[1].split("</p>")[0]
    assert "Not compared" not in intro and "Ablation: the best" in intro


def test_the_report_shows_the_speed_targets_in_its_summary_and_run_health(tmp_path, inputs):
    # the fixture's statuses count 1,642 sim pushes; its shards took 40 s
    bench = [_benchmark(tmp_path, "simulate/sim", f"{k}-of-2", 20.0) for k in (1, 2)]
    out = tmp_path / "report.html"
    kwargs = {
        **inputs["kwargs"],
        "benchmarks": bench,
        "comparison_tables": {"Protocols (sim)": str(_protocol_table(tmp_path, inputs["preds"]))},
        "speed_targets_csv": str(SPEED_TARGETS),
        "cores": 2,
        "config": {"model": {"learner": "random_forest", "learners": {}}, "features": {"set": "paper72"}},
    }
    report.build_report(out, **kwargs)
    page = out.read_text(encoding="utf-8")
    health = page[page.index('id="health"') :]
    assert "Speed targets against this run's benchmarks, on 2 cores" in health
    assert "simulation_rate" in health and "82.1" in health  # 1,642 / 40 s × 2
    summary = page[: page.index('id="health"')]
    # the fixture is far below paper scale: measured in Run health, counted nowhere
    assert "whole_run" in health and health.count("not checked: 1,642 of 36,000 pushes") == 2
    assert "Speed targets: none checked, this run is smaller than paper scale" in summary
    paper_scale = tmp_path / "status_paper_scale.csv"
    pd.DataFrame({"dataset": "sim", "status": ["ok", "lost_contact"], "n_pushes": [35400, 600]}).to_csv(
        paper_scale, index=False
    )
    report.build_report(out, **{**kwargs, "status_csvs": [str(paper_scale)]})
    page = out.read_text(encoding="utf-8")
    summary, health = page[: page.index('id="health"')], page[page.index('id="health"') :]
    # 1,800 pushes/s; the two 20-s shards' files span one 20-s run
    assert "Speed targets: 2 of 2 met" in summary
    assert "not checked:" not in health
    report.build_report(out, **{**kwargs, "cores": None})  # a cluster run: no speed checks
    assert "Speed targets" not in out.read_text(encoding="utf-8")


def test_a_missed_noise_target_points_to_the_measurement_of_its_cause():
    row = {"dataset": "sim", "protocol": "paper", "noise_level": 0.12, "parameter": "mass"}
    checks = pd.DataFrame([{**row, "metric": "increase_pp", "target": 1.0, "measured": 2.6, "met": False}])
    assert "bench/noise_transient.py" in report._targets_section(checks)
    met = checks.assign(measured=0.5, met=True)
    missed_elsewhere = checks.assign(metric="mean_abs_apd_pct", noise_level=0.05)
    for section in (report._targets_section(met), report._targets_section(missed_elsewhere)):
        assert "noise_transient" not in section and "<td>Mass</td>" in section


def test_the_coverage_per_speed_names_its_extremes_over_speeds_with_enough_pushes(tmp_path):
    rows = [
        ("paper", "best", 0.01, "mass", 500, 76.5),
        ("paper", "best", 0.06, "mass", 500, 95.7),
        ("paper", "best", 0.2, "mass", 3, 33.3),  # too few pushes to be named
        ("paper", "model", 0.01, "mass", 500, 10.0),  # not the best configuration
    ]
    columns = ["protocol", "configuration", "speed_mps", "parameter", "n_test", "coverage_pct"]
    frame = pd.DataFrame(rows, columns=columns).assign(dataset="sim", noise_level=0.05, mean_width=1.0)
    path = tmp_path / "sim_coverage_by_speed.csv"
    frame.to_csv(path, index=False)
    section = report._speed_coverage({"sim": str(path)})
    assert "from 76.5% (sim, paper, Mass at 0.01 m/s) to 95.7% (sim, paper, Mass at 0.06 m/s)" in section
    assert '<td class="num">33.3 (3)</td>' in section and "10.0" not in section
    assert report._speed_coverage({}) == ""


def test_the_report_states_the_configured_nominal_coverage_and_how_the_widths_were_set(tmp_path, inputs):
    protocols_csv = _protocol_table(tmp_path, inputs["preds"])
    speed_csv = tmp_path / "sim_coverage_by_speed.csv"
    pd.DataFrame(
        [("paper", "best", 0.01, "mass", 500, 79.0)],
        columns=["protocol", "configuration", "speed_mps", "parameter", "n_test", "coverage_pct"],
    ).assign(dataset="sim", noise_level=0.05, mean_width=1.0).to_csv(speed_csv, index=False)
    kwargs = {
        **inputs["kwargs"],
        "comparison_tables": _comparison_tables(tmp_path, protocols_csv),
        "targets_csv": str(PAPER_CSV.parent / "accuracy_targets.csv"),
        "coverage_by": {"speed": {"sim": str(speed_csv)}},
    }
    pages = {}
    for nominal, groups in ((0.8, 4), (0.9, 1)):
        out = tmp_path / f"report{groups}.html"
        model = {"learner": "random_forest", "learners": {}, "interval_coverage": nominal}
        config = {"model": {**model, "interval_groups": groups}, "features": {"set": "paper72"}}
        report.build_report(out, **{**kwargs, "config": config})
        pages[groups] = out.read_text(encoding="utf-8")
    grouped, pooled = pages[4], pages[1]
    assert "80% interval" in grouped and "nominal 80%" in grouped and "√(0.16 / n)" in grouped
    assert "90% interval" not in grouped and "nominal 90%" not in grouped
    assert "per group of the pusher's measured speed (up to 4 equal-count groups" in grouped
    assert "90% interval" in pooled and "√(0.09 / n)" in pooled
    assert "one width per output is set by all pushes together" in pooled


def test_the_coverage_per_held_out_level_names_its_extremes():
    rows = [
        ("heldout_friction", "best", 0.2, "mass", 6000, 53.6),
        ("heldout_friction", "best", 0.36, "mass", 6000, 97.3),
        ("heldout_mass", "best", 1.5, "friction", 4000, 88.0),
        ("heldout_friction", "model", 0.2, "mass", 6000, 10.0),  # not the best configuration
        ("heldout_mass", "best", 1.1974, "com_x", 61, 14.8),  # too few pushes to be named
    ]
    columns = ["protocol", "configuration", "held_out", "parameter", "n_test", "coverage_pct"]
    frame = pd.DataFrame(rows, columns=columns).assign(dataset="sim", noise_level=0.05, mean_width=1.0)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sim_coverage_by_level.csv"
        frame.to_csv(path, index=False)
        section = report._level_coverage({"sim": str(path)})
    low, high = "53.6% (heldout_friction, Mass at μ 0.2)", "97.3% (heldout_friction, Mass at μ 0.36)"
    assert f"it ranges, on sim from {low} to {high}." in section
    assert "<th>mass 1.5 kg</th>" in section and '<td class="num">88.0 (4000)</td>' in section
    assert "<th>mass 1.2 kg</th>" in section and '<td class="num">14.8 (61)</td>' in section
    assert "10.0" not in section
    assert report._level_coverage({}) == ""


def test_a_coverage_miss_is_told_apart_from_chance_by_its_test_pushes():
    # 94.7 % over 113 pushes is inside what chance gives around 90 % (84.1-95.6); 87.2 % over
    # 35,994 pushes is far outside it (89.7-90.3): only the second is the intervals' own miss
    checks = pd.DataFrame(
        {
            "dataset": ["mcube", "sim", "sim"],
            "protocol": ["paper", "heldout_friction", "heldout_friction"],
            "noise_level": 0.05,
            "parameter": ["inertia", "friction", "mass"],
            "metric": "coverage_pct",
            "target_min": 88.0,
            "target": 92.0,
            "measured": [94.7, 87.2, 90.0],
            "met": [False, False, True],
            "n_test": [113.0, 35994.0, 35994.0],
        }
    )
    flagged = report._with_chance(checks, 0.9)
    assert flagged["by_chance"].tolist() == [True, False, False]
    assert flagged["chance_lo"].round(1).tolist() == [84.1, 89.7, 89.7]
    html = report._coverage_targets(checks, 0.9)
    assert "Here 1 of the 2 misses lie inside." in html
    assert '<td>mcube</td><td>paper</td><td class="num">113</td><td class="num">84.1–95.6</td>' in html
    # nominal 80 %: the band moves with the intervals' coverage, and 87.2 % is no longer chance's
    assert report._with_chance(checks, 0.8)["by_chance"].tolist() == [False, False, False]


def test_the_paper_splits_coverage_is_pooled_over_its_extreme_and_other_mass_levels(tmp_path):
    # 7 levels, the 2 lightest and 2 heaviest extreme: CoM x 80 % over 100 + 300 pushes there
    # (85 % pooled), 90 % over the 100 at the others; mass even
    rows = [(m, "com_x", n, c) for m, n, c in [(1, 100, 80), (2, 100, 85), (6, 100, 85), (7, 100, 90)]]
    rows += [(m, "com_x", 100, 90) for m in (3, 4, 5)]
    rows += [(m, "mass", 100, 90) for m in range(1, 8)]
    frame = pd.DataFrame(rows, columns=["mass_kg", "parameter", "n_test", "coverage_pct"])
    frame = frame.assign(protocol="paper", configuration="best", dataset="sim", noise_level=0.05)
    worse = frame.assign(configuration="model", coverage_pct=10.0)
    path = tmp_path / "sim_coverage_by_mass.csv"
    pd.concat([frame, worse]).to_csv(path, index=False)
    section = report._mass_coverage({"sim": str(path)}, 2)
    assert "on sim 57% of its 700 test pushes lie at these levels (4 of 7)" in section
    assert "CoM x is covered 85.0% there against 90.0% at the others" in section
    assert '<td>CoM x</td><td class="num">85.0 (400)</td><td class="num">90.0 (300)</td>' in section
    assert "10.0" not in section  # the best configuration's only
    assert report._mass_coverage({"sim": str(path)}, 4) == ""  # too few levels for 4 + 4
    assert report._mass_coverage({}, 2) == ""
