"""The HTML report is self-contained and every number in it comes from the input files: the
results tables and the check rules' tables, which these tests build as the rules do
(pushinertia.stages.checks) from the same inputs."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _factories import coverage_checks

from pushinertia import figures, metrics, report, tables
from pushinertia.stages import checks as check_stages

ROOT = Path(__file__).resolve().parents[1]
PAPER_CSV = ROOT / "resources" / "paper_results.csv"
TARGETS_CSV = ROOT / "resources" / "accuracy_targets.csv"
SPEED_TARGETS = ROOT / "resources" / "speed_targets.csv"
COLUMNS = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time"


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


def _variant(learner, feature_set, log_targets, params=None, noise_draws=1) -> dict:
    """A variant spec as workflow/rules/common.smk variant_spec gives it."""
    return {
        "learner": learner,
        "params": params or {},
        "feature_set": feature_set,
        "log_targets": log_targets,
        "friction_output": True,
        "calibration_folds": None,
        "noise_draws": noise_draws,
    }


#: the headline configurations of the fixture: the method's MORRF, a best and the baseline
VARIANTS = {
    "model": _variant("random_forest", "paper72", False),
    "best": _variant("lightgbm", "physics", True),
    "baseline": _variant("constant", "paper72", False),
}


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
    for i, (rule, s, rss, cpu) in enumerate(
        [("simulate", 10.5, 120.0, 9.0), ("simulate", 20.25, 300.5, 18.0), ("train", 3.0, 50, 2)]
    ):
        path = tmp_path / "results" / "benchmarks" / rule / f"job{i}.tsv"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"{COLUMNS}\n{s}\t0:00:10\t{rss}\t1\t1\t1\t0\t0\t50\t{cpu}\n")
        bench.append(str(path))

    return {
        "preds": preds,
        "table": table,
        "cv": cv,
        "kwargs": dict(
            title="Test report",
            tables=[{"heading": "Table I", "path": str(table_csv), "paper_table": "table1"}],
            paper=str(PAPER_CSV),
            figures={"Error by surface": str(png)},
            status=[str(status_csv)],
            cv=[str(cv_csv)],
            extra={"CoM y error by start point": str(start_csv)},
            benchmarks=bench,
            config={"seed": np.int64(7), "noise": {"levels": [0.05, 0.12]}},
            notes=["Synthetic <data> & test"],
        ),
    }


def render(
    folder: Path,
    *,
    title: str,
    tables: list[dict],
    paper: str,
    status: list[str],
    cv: list[str],
    benchmarks: list[str],
    config: dict,
    notes: list[str],
    figures: dict | None = None,
    extra: dict | None = None,
    comparisons: list[dict] | None = None,
    headline_tables: dict | None = None,
    summary_figure: str | None = None,
    targets: str | None = None,
    speed_targets: str = str(SPEED_TARGETS),
    cores: int | None = None,
    coverage_by: dict | None = None,
    variants: dict | None = None,
    mcube_self_check: str | None = None,
    engine_checks: str | None = None,
    engine: str = "pybullet",
    interval_coverage: float = 0.9,
    interval_groups: int = 1,
    extreme_levels: int = 3,
    host_rate: float | None = 45.0,
    out: Path | None = None,
) -> str:
    """The report's page of these inputs: the check tables made as the check rules make them
    (stages.checks), then report.build_report on the mapping the report rule gives."""
    folder = Path(folder) / "checks"
    folder.mkdir(parents=True, exist_ok=True)
    comparisons = comparisons or []
    files = {name: str(folder / f"{name}.csv") for name in report.page.CHECKS}
    host = None
    if host_rate is not None:  # rule host_rate's table: one job alone
        host = str(folder / "host_rate.csv")
        pd.DataFrame(
            [{"engine": engine, "pushes": 200, "seconds": 200 / host_rate, "pushes_per_s": host_rate}]
        ).to_csv(host, index=False)
    check_stages.speed_checks(
        benchmarks, status, speed_targets, cores, files["speed"], files["rule_times"], host
    )
    protocols = [c["path"] for c in comparisons if c["comparison"] == "protocols"]
    if targets and protocols:
        table_paths = [t["path"] for t in tables]
        check_stages.accuracy_targets(targets, protocols, table_paths, interval_coverage, files["targets"])
    else:  # no target: the columns alone, as the rule writes when none applies
        pd.DataFrame(columns=["dataset", "metric", "met"]).to_csv(files["targets"], index=False)
    for by in ("speed", "level", "mass"):
        paths = list((coverage_by or {}).get(by, []))
        check_stages.coverage_summary(paths, by, extreme_levels, files[f"coverage_{by}"], targets)
    check_stages.configurations(variants or VARIANTS, files["configurations"])
    check_stages.cv_summary(cv, files["cv"])
    rate = None
    if mcube_self_check:
        rate = str(folder / "mcube_ingest.csv")
        check_stages.ingest_summary(mcube_self_check, benchmarks, rate, "mcube")
    inputs = {
        "title": title,
        "paper": paper,
        "tables": tables,
        "headline_tables": headline_tables or {},
        "comparisons": comparisons,
        "figures": figures or {},
        "summary_figure": summary_figure,
        "status": status,
        "extra": extra or {},
        "checks": files,
        "mcube_self_check": mcube_self_check,
        "mcube_ingest": rate,
        "engine_checks": engine_checks,
        "notes": notes,
        "facts": {
            "cores": cores,
            "interval_coverage": interval_coverage,
            "interval_groups": interval_groups,
            "engine": engine,
        },
    }
    out = out or folder.parent / "out" / "report.html"
    report.build_report(out, inputs, config)
    return out.read_text(encoding="utf-8")


@pytest.fixture
def page(tmp_path, inputs):
    return render(tmp_path, **inputs["kwargs"])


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
    cross = page[page.index('id="cv"') : page.index('id="data"')]
    assert f"{sub.mean():.2f}" in cross and f"{sub.std(ddof=1):.2f}" in cross
    assert cross.count("<tr>") == 1 + 2 * len(metrics.PARAMETERS)  # header, one row per level × output


def test_benchmarks(page):
    health = page[page.index('id="health"') :]
    # the fixture's two simulate jobs: 30.75 s of wall time, 27 s of CPU, 300.5 MB at most
    row = '<td>simulate</td><td class="num">2</td><td class="num">30.75</td><td class="num">27.00</td>'
    assert row + '<td class="num">300.50</td>' in health


def test_extra_tables_config_versions(page):
    assert "CoM y error by start point" in page
    assert "seed: 7" in page and "levels:" in page
    from pushinertia.card import versions

    for name, version in versions().items():  # the one list of software versions
        assert f"<td>{name}</td><td>{version}</td>" in page
    assert "<td>python</td>" in page and "<td>numpy</td>" in page


def test_a_table_is_compared_with_the_paper_table_the_rule_names(tmp_path, inputs):
    kwargs = inputs["kwargs"]
    entry = kwargs["tables"][0]
    compared = render(tmp_path / "a", **kwargs)
    assert "Compared with the paper's table1." in compared and "7.59 ± 11.04" in compared
    # a key the paper has no table of (a cross-test's), or none: measured values only
    for key in ("cross", None):
        alone = render(tmp_path / f"b{key}", **{**kwargs, "tables": [{**entry, "paper_table": key}]})
        assert "No paper table matches this heading; measured values only." in alone
        assert "7.59 ± 11.04" not in alone and "cell(s) worse than the paper" not in alone


def _mcube_self_check(tmp_path) -> Path:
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
    return groups_csv


def test_the_mcube_section_shows_the_self_check_figures_and_the_ingest_rate(tmp_path, inputs):
    groups_csv = _mcube_self_check(tmp_path)
    bench = []
    # two shards of the M-Cube set, and one of the simulated plates, whose time is not the set's
    for mset, k, seconds in (("mcube", 1, 2.0), ("mcube", 2, 2.0), ("sim_plates", 1, 50.0)):
        path = tmp_path / "results" / "benchmarks" / "mcube_ingest" / mset / f"{k}-of-2.tsv"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"{COLUMNS}\n{seconds}\t0:00:02\t100\t1\t1\t1\t0\t0\t50\t1.5\n")
        bench.append(str(path))
    page = render(tmp_path, **{**inputs["kwargs"], "benchmarks": bench, "mcube_self_check": str(groups_csv)})
    # 8 files (5 kept, 3 skipped) in the M-Cube set's 4 s of ingest
    assert "8 file(s) read in 2 surface × shape group(s)" in page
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
    page = render(tmp_path / "a", **inputs["kwargs"], engine_checks=str(checks_csv), engine="mujoco")
    assert '<h2 id="physics">Physics engines</h2>' in page and 'href="#physics"' in page
    assert "This run simulated its pushes with mujoco" in page
    assert "Missed: pybullet mirror mismatch, straight at ±a/4 = 0.174 (target ≤ 0.01)." in page
    assert 'href="#physics"' not in render(tmp_path / "b", **inputs["kwargs"])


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


def _comparison_tables(tmp_path, protocols_csv) -> list[dict]:
    """The three comparisons of sim: the protocols, and learners and ablation tables made of its
    paper rows (a label column in place of the configuration)."""
    entries = [{"heading": "Protocols (sim)", "path": str(protocols_csv), "comparison": "protocols"}]
    paper = pd.read_csv(protocols_csv).query("protocol == 'paper' and configuration != 'baseline'")
    for heading, comparison, column in (
        ("Learners (sim)", "learners", "learner"),
        ("Feature ablation (sim)", "ablation", "feature_set"),
    ):
        path = tmp_path / f"sim_{column}.csv"
        paper.drop(columns="protocol").rename(columns={"configuration": column}).to_csv(path, index=False)
        entries.append({"heading": heading, "path": str(path), "comparison": comparison})
    return entries


LIGHTGBM = {"n_estimators": 5, "linear_base_alpha": None, "outputs": {"mass": {"linear_base_alpha": 10}}}


def test_the_report_opens_with_the_summary_then_the_contents(tmp_path, inputs):
    protocols_csv = _protocol_table(tmp_path, inputs["preds"])
    variants = {**VARIANTS, "best": _variant("lightgbm", "physics", True, LIGHTGBM)}
    kwargs = {
        **inputs["kwargs"],
        "comparisons": _comparison_tables(tmp_path, protocols_csv),
        "headline_tables": {"sim": "table1"},
        "summary_figure": inputs["kwargs"]["figures"]["Error by surface"],
        "targets": str(TARGETS_CSV),
        "variants": variants,
    }
    page = render(tmp_path / "a", **kwargs)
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
    drawn_variants = {**variants, "best": _variant("lightgbm", "physics", True, LIGHTGBM, noise_draws=3)}
    page = render(tmp_path / "b", **{**kwargs, "variants": drawn_variants})
    comparisons = page.split('id="comparisons"')[1]
    drawn = "and its 3 noise draws of each training push"
    assert f"features and targets {drawn}, one fit" in comparisons
    assert f"learner {drawn} on each feature set" in comparisons


def test_the_headline_sets_a_dataset_beside_the_paper_table_of_its_sheet_key(tmp_path, inputs):
    protocols = pd.read_csv(_protocol_table(tmp_path, inputs["preds"]))
    paper = pd.read_csv(PAPER_CSV)
    labels = {"model": "configured model"}
    as_table1 = report.summary.headline(protocols, paper, 0.05, {"sim": "table1"}, labels)
    assert "the method&#x27;s MORRF, as published" in as_table1 and "7.59 ± 11.04" in as_table1
    assert "<td>configured model</td>" in as_table1
    # a key the paper has no table of (an engine's own Table I): no paper row, not another's
    for keys in ({"sim": "table1_mujoco"}, {}):
        assert "as published" not in report.summary.headline(protocols, paper, 0.05, keys, labels)


def test_the_comparisons_introduction_names_what_this_run_did_not_compare(tmp_path, inputs):
    entries = _comparison_tables(tmp_path, _protocol_table(tmp_path, inputs["preds"]))
    for i, (shown, said) in enumerate(
        (
            (["protocols"], "learners, feature ablation."),
            (["protocols", "learners"], "feature ablation."),
        )
    ):
        kept = [e for e in entries if e["comparison"] in shown]
        page = render(tmp_path / str(i), **{**inputs["kwargs"], "comparisons": kept})
        intro = page.split('id="comparisons"')[1].split("</p>")[0]
        assert f"Not compared in this run (config compare: empty list): {said}" in intro
        assert ("Learners: the best" in intro) == ("learners" in shown)
        assert "Ablation: the best" not in intro
    page = render(tmp_path / "all", **{**inputs["kwargs"], "comparisons": entries})
    intro = page.split('id="comparisons"')[1].split("</p>")[0]
    assert "Not compared" not in intro and "Ablation: the best" in intro


def _benchmark(tmp_path, rule: str, name: str, seconds: float) -> str:
    path = tmp_path / "results" / "benchmarks" / rule / f"{name}.tsv"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"{COLUMNS}\n{seconds}\t0:00:01\t100\t1\t1\t1\t0\t0\t50\t1\n")
    return str(path)


def test_the_report_shows_the_speed_targets_in_its_summary_and_run_health(tmp_path, inputs):
    # the fixture's statuses count 1,642 sim pushes; its shards took 40 s
    bench = [_benchmark(tmp_path, "simulate/sim", f"{k}-of-2", 20.0) for k in (1, 2)]
    kwargs = {
        **inputs["kwargs"],
        "benchmarks": bench,
        "comparisons": _comparison_tables(tmp_path, _protocol_table(tmp_path, inputs["preds"]))[:1],
        "cores": 2,
    }
    page = render(tmp_path / "a", **kwargs)
    health = page[page.index('id="health"') :]
    assert "Speed targets against this run's benchmarks, on 2 cores" in health
    assert "simulation_rate" in health and "82.1" in health  # 1,642 / 40 s × 2
    summary = page[: page.index('id="health"')]
    # the fixture is far below paper scale: measured in Run health, counted nowhere
    assert "whole_run" in health and "host_rate" in health
    assert health.count("not checked: 1,642 of 36,000 pushes") == 3
    assert "Speed targets: none checked, this run is smaller than paper scale" in summary
    paper_scale = tmp_path / "status_paper_scale.csv"
    pd.DataFrame({"dataset": "sim", "status": ["ok", "lost_contact"], "n_pushes": [35400, 600]}).to_csv(
        paper_scale, index=False
    )
    page = render(tmp_path / "b", **{**kwargs, "status": [str(paper_scale)]})
    summary, health = page[: page.index('id="health"')], page[page.index('id="health"') :]
    # 1,800 pushes/s; the two 20-s shards' files span one 20-s run
    assert "Speed targets: 3 of 3 met" in summary
    assert "not checked:" not in health
    # a cluster run: no speed checks
    assert "Speed targets" not in render(tmp_path / "c", **{**kwargs, "cores": None})


def test_a_missed_noise_target_points_to_the_measurement_of_its_cause():
    row = {"dataset": "sim", "protocol": "paper", "noise_level": 0.12, "parameter": "mass"}
    checks = pd.DataFrame([{**row, "metric": "increase_pp", "target": 1.0, "measured": 2.6, "met": False}])
    assert "bench/noise_transient.py" in report.coverage.targets_section(checks)
    met = checks.assign(measured=0.5, met=True)
    missed_elsewhere = checks.assign(metric="mean_abs_apd_pct", noise_level=0.05)
    for section in (report.coverage.targets_section(met), report.coverage.targets_section(missed_elsewhere)):
        assert "noise_transient" not in section and "<td>Mass</td>" in section


def test_the_coverage_targets_tell_a_miss_from_chance_by_its_test_pushes():
    # 94.7 % over 113 pushes is inside what chance gives around 90 % (84.1-95.6); 87.2 % over
    # 35,994 pushes is far outside it (89.7-90.3): only the second is the intervals' own miss
    from pushinertia.checks.targets import with_chance

    checks = coverage_checks()
    html = report.coverage.coverage_targets(with_chance(checks, 0.9), 0.9)
    assert "Here 1 of the 2 misses lie inside." in html
    assert '<td>mcube</td><td>paper</td><td class="num">113</td><td class="num">84.1–95.6</td>' in html
    assert '<td class="num worse">87.2</td>' in html and '<td class="num">90.0</td>' in html


def _speed_table(tmp_path, rows) -> str:
    columns = ["protocol", "configuration", "speed_mps", "parameter", "n_test", "coverage_pct"]
    frame = pd.DataFrame(rows, columns=columns).assign(dataset="sim", noise_level=0.05, mean_width=1.0)
    path = tmp_path / "sim_coverage_by_speed.csv"
    frame.to_csv(path, index=False)
    return str(path)


def test_the_coverage_per_speed_names_its_extremes_over_speeds_with_enough_pushes(tmp_path, inputs):
    rows = [
        ("paper", "best", 0.01, "mass", 500, 76.5),
        ("paper", "best", 0.06, "mass", 500, 95.7),
        ("paper", "best", 0.2, "mass", 3, 33.3),  # too few pushes to be named
        ("paper", "model", 0.01, "mass", 500, 10.0),  # not the best configuration
    ]
    path = _speed_table(tmp_path, rows)
    page = render(tmp_path, **inputs["kwargs"], coverage_by={"speed": [path]})
    section = page[page.index('id="targets"') : page.index('id="table-0"')]
    assert "from 76.5% (sim, paper, Mass at 0.01 m/s) to 95.7% (sim, paper, Mass at 0.06 m/s)" in section
    assert '<td class="num">33.3 (3)</td>' in section and "10.0" not in section
    assert report.coverage.speed_coverage(pd.DataFrame()) == ""


def test_the_report_states_the_configured_nominal_coverage_and_how_the_widths_were_set(tmp_path, inputs):
    protocols_csv = _protocol_table(tmp_path, inputs["preds"])
    speed_csv = _speed_table(tmp_path, [("paper", "best", 0.01, "mass", 500, 79.0)])
    kwargs = {
        **inputs["kwargs"],
        "comparisons": _comparison_tables(tmp_path, protocols_csv),
        "targets": str(TARGETS_CSV),
        "coverage_by": {"speed": [speed_csv]},
    }
    pages = {}
    for nominal, groups in ((0.8, 4), (0.9, 1)):
        folder = tmp_path / f"groups{groups}"
        pages[groups] = render(folder, **kwargs, interval_coverage=nominal, interval_groups=groups)
    grouped, pooled = pages[4], pages[1]
    assert "80% interval" in grouped and "nominal 80%" in grouped and "√(0.16 / n)" in grouped
    assert "90% interval" not in grouped and "nominal 90%" not in grouped
    assert "per group of the pusher's measured speed (up to 4 equal-count groups" in grouped
    assert "90% interval" in pooled and "√(0.09 / n)" in pooled
    assert "one width per output is set by all pushes together" in pooled


def test_the_coverage_per_held_out_level_names_its_extremes(tmp_path, inputs):
    rows = [
        ("heldout_friction", "best", 0.2, "mass", 6000, 53.6),
        ("heldout_friction", "best", 0.36, "mass", 6000, 97.3),
        ("heldout_mass", "best", 1.5, "friction", 4000, 88.0),
        ("heldout_friction", "model", 0.2, "mass", 6000, 10.0),  # not the best configuration
        ("heldout_mass", "best", 1.1974, "com_x", 61, 14.8),  # too few pushes to be named
    ]
    columns = ["protocol", "configuration", "held_out", "parameter", "n_test", "coverage_pct"]
    frame = pd.DataFrame(rows, columns=columns).assign(dataset="sim", noise_level=0.05, mean_width=1.0)
    path = tmp_path / "sim_coverage_by_level.csv"
    frame.to_csv(path, index=False)
    page = render(tmp_path, **inputs["kwargs"], coverage_by={"level": [str(path)]})
    section = page[page.index('id="targets"') : page.index('id="table-0"')]
    low, high = "53.6% (heldout_friction, Mass at μ 0.2)", "97.3% (heldout_friction, Mass at μ 0.36)"
    assert f"it ranges, on sim from {low} to {high}." in section
    assert "<th>Held-out mass</th>" in section and "<td>1.5 kg</td>" in section
    assert '<td class="num">4000</td>' in section and '<td class="num">88.0</td>' in section
    assert "<td>1.2 kg</td>" in section and '<td class="num">14.8</td>' in section
    assert "10.0" not in section
    # no target given: no verdict, nothing counted
    assert "levels met" not in page and "missed" not in section
    assert report.coverage.level_coverage(pd.DataFrame()) == ""


def test_each_held_out_level_states_the_share_of_its_own_quantity_estimated_beyond_training():
    # μ levels: the column is μ's extrapolated share (the 0.2 level read below the μ its fold
    # trained on), not mass's; mass levels: mass's; a run without the marks leaves it empty
    from pushinertia.checks.coverage import level_summary

    rows = [
        ("heldout_friction", 0.2, "mass", 47.2, 0.0),
        ("heldout_friction", 0.2, "friction", 51.0, 88.9),
        ("heldout_friction", 0.36, "mass", 90.0, 0.0),
        ("heldout_friction", 0.36, "friction", 91.0, 0.0),
        ("heldout_mass", 0.74, "mass", 72.7, 12.5),
        ("heldout_mass", 0.74, "friction", 90.0, 0.0),
    ]
    frame = pd.DataFrame(
        rows, columns=["protocol", "held_out", "parameter", "coverage_pct", "extrapolated_pct"]
    )
    frame = frame.assign(dataset="sim", configuration="best", noise_level=0.05, n_test=500, flagged_pct=0.0)
    html = report.coverage.level_coverage(level_summary(frame))
    start = "per held-out level, sim, heldout_"
    friction = html[html.index(start + "friction") : html.index(start + "mass")]
    assert "<th>Friction μ extrapolated (%)</th>" in friction
    assert '<td class="num">0.0</td><td class="num">88.9</td><td class="num">47.2</td>' in friction
    mass = html[html.index(start + "mass") :]
    assert "<th>Mass extrapolated (%)</th>" in mass and '<td class="num">12.5</td>' in mass
    bare = report.coverage.level_coverage(level_summary(frame.drop(columns="extrapolated_pct")))
    assert '<td class="num">0.0</td><td class="num"></td><td class="num">47.2</td>' in bare


def test_the_report_shows_each_held_out_levels_flagged_share_verdict_and_counts_them(tmp_path, inputs):
    """The shipped 80 % per-level target: μ 0.2 covered 53.6 %, its misses flagged (unflagged
    pushes covered 91.2 %), passes by its flags; μ 0.6 covered 54.0 % with 5 % flagged fails;
    μ 0.36 passes on coverage. The table shows the measured flagged shares, the verdicts, and
    the summary's coverage sentence counts the levels."""
    rows = [
        ("heldout_friction", 0.2, "mass", 6000, 53.6, 41.2, 91.2),
        ("heldout_friction", 0.2, "inertia", 6000, 85.0, 41.2, 88.0),
        ("heldout_friction", 0.36, "mass", 6000, 97.3, 0.0, 97.3),
        ("heldout_friction", 0.36, "inertia", 6000, 90.1, 0.0, 90.1),
        ("heldout_friction", 0.6, "mass", 6000, 54.0, 5.0, 55.9),
        ("heldout_friction", 0.6, "inertia", 6000, 81.0, 5.0, 81.3),
    ]
    columns = ["protocol", "held_out", "parameter", "n_test", "coverage_pct", "flagged_pct"]
    frame = pd.DataFrame(rows, columns=[*columns, "coverage_unflagged_pct"])
    frame = frame.assign(dataset="sim", configuration="best", noise_level=0.05, mean_width=1.0)
    path = tmp_path / "sim_coverage_by_level.csv"
    frame.to_csv(path, index=False)
    protocols_csv = _protocol_table(tmp_path, inputs["preds"])
    page = render(
        tmp_path,
        **{
            **inputs["kwargs"],
            "comparisons": _comparison_tables(tmp_path, protocols_csv),
            "targets": str(TARGETS_CSV),
        },
        coverage_by={"level": [str(path)]},
    )
    section = page[page.index('id="targets"') : page.index('id="table-0"')]
    assert "<th>Flagged (%)</th>" in section and "<th>Verdict</th>" in section
    assert '<td class="num">41.2</td>' in section and '<td class="num">5.0</td>' in section
    assert (
        '<td class="num">53.6 (91.2)</td><td class="num">85.0 (88.0)</td><td>met by its flags</td>' in section
    )
    assert '<td class="num worse">54.0 (55.9)</td>' in section
    assert '<td class="worse">missed: Mass</td>' in section
    assert '<td class="num">97.3</td><td class="num">90.1</td><td>met</td>' in section
    assert "cover at least 80% of its pushes" in section  # read from the target row
    assert "2 of 3 levels met, 1 of them by their flags." in section
    summary = page[page.index('id="summary"') : page.index('id="targets"')]
    assert "per held-out level, 2 of 3 levels met (1 by their out-of-domain flags)" in summary
    # targets of the levels alone: the summary still counts them, in a sentence of their own
    only = pd.read_csv(TARGETS_CSV).query("metric == 'level_coverage_pct'")
    only.to_csv(tmp_path / "level_targets.csv", index=False)
    alone = render(
        tmp_path / "alone",
        **{
            **inputs["kwargs"],
            "comparisons": _comparison_tables(tmp_path, protocols_csv),
            "targets": str(tmp_path / "level_targets.csv"),
        },
        coverage_by={"level": [str(path)]},
    )
    summary = alone[alone.index('id="summary"') : alone.index('id="targets"')]
    assert 'class="warn">Interval coverage per held-out level: 2 of 3 levels met' in summary


def test_the_paper_splits_coverage_is_pooled_over_its_extreme_and_other_mass_levels(tmp_path, inputs):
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

    def section(extreme_levels):
        page = render(
            tmp_path / str(extreme_levels),
            **inputs["kwargs"],
            coverage_by={"mass": [str(path)]},
            extreme_levels=extreme_levels,
        )
        return page[page.index('id="targets"') : page.index('id="table-0"')]

    pooled = section(2)
    assert "over-represents the 2 lightest and 2 heaviest mass levels" in pooled
    assert "on sim 57% of its 700 test pushes lie at these levels (4 of 7)" in pooled
    assert "CoM x is covered 85.0% there against 90.0% at the others" in pooled
    assert '<td>CoM x</td><td class="num">85.0 (400)</td><td class="num">90.0 (300)</td>' in pooled
    assert "10.0" not in pooled  # the best configuration's only
    assert "Coverage on the paper split by mass level" not in section(4)  # too few levels for 4 + 4
    assert report.coverage.mass_coverage(pd.DataFrame()) == ""


def test_the_data_section_lists_each_rejected_file_with_its_evidence_and_marks_the_unjustified():
    from pushinertia.report.run import data_section

    evidence = pd.DataFrame(
        {
            "path": ["r/plywood/rect1/a.json", "r/plywood/rect1/b.json"],
            "status": ["lost_contact", "contact_gap"],
            "justified": [True, False],
            "evidence": ["the rod is off the object's outline in 28% of the push proper", "no corroboration"],
        }
    )
    statuses = pd.DataFrame({"dataset": ["real"], "status": ["ok"], "n_pushes": [3]})
    html = data_section([], statuses, {}, {"real": evidence})
    assert "1 of 2 rejections justified (contact_gap: 0 of 1, lost_contact: 1 of 1)" in html
    assert "a.json" in html and "off the object&#x27;s outline in 28%" in html
    row = html[html.index("b.json") : html.index("</tr>", html.index("b.json"))]
    assert 'class="worse">no<' in row  # not justified: marked
    assert "No file was rejected" in data_section([], statuses, {}, {"real": evidence[:0]})
