"""The workflow as a user runs it: lint, formatting, and a tiny end-to-end run."""

from __future__ import annotations

import io
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _workflow import ROOT, copy_workflow
from _workflow import snakemake as _snakemake

# tiny_run: tests/conftest.py (one per session, shared with test_reliability and test_slurm)


def test_lint_is_clean():
    result = _snakemake("--lint", "--cores", "1", cwd=ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Congratulations" in result.stdout + result.stderr, result.stdout + result.stderr


def test_snakemake_files_are_snakefmt_formatted():
    files = ["Snakefile", *map(str, sorted((ROOT / "workflow/rules").glob("*.smk")))]
    result = subprocess.run(
        [sys.executable, "-m", "snakefmt", "--check", *files],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_python_is_ruff_clean():
    for args in (["check"], ["format", "--check"]):
        result = subprocess.run(
            [sys.executable, "-m", "ruff", *args, "src", "tests", "workflow/scripts", "bench"],
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        assert result.returncode == 0, result.stdout + result.stderr


@pytest.fixture(scope="module")
def tiny_plan(tmp_path_factory) -> str:
    """What `snakemake -n --forceall` plans for the tiny config in a fresh copy (its log)."""
    work = copy_workflow(tmp_path_factory.mktemp("plan"))
    dry = _snakemake("-n", "--forceall", "--cores", "2", "--configfile", "config/test.yaml", cwd=work)
    assert dry.returncode == 0, dry.stderr[-3000:]
    return dry.stdout + dry.stderr


def test_the_longest_one_thread_fits_are_planned_first(tiny_plan):
    """Rule priorities (common.smk): the jobs the fits read first, then the best configuration's
    held-out protocols, its training and the model's held-out protocols, then single fits."""
    priority = {}
    for block in re.split(r"\n\s*\n", tiny_plan):
        rule = re.search(r"^rule (\w+):", block, flags=re.MULTILINE)
        wildcards = re.search(r"wildcards: (.*)", block)
        if rule and wildcards:
            w = dict(item.split("=") for item in wildcards.group(1).split(", "))
            level = re.search(r"priority: (\d+)", block)
            key = (rule.group(1), w.get("dataset"), w.get("protocol", "paper"), w.get("variant"))
            priority[key] = int(level.group(1)) if level else 0
    assert priority[("protocol_folds", "sim", "heldout_objects", None)] == 4
    assert priority[("evaluate", "sim", "heldout_objects", "best")] == 3
    assert priority[("train", "sim", "paper", "best")] == 2
    assert priority[("evaluate", "sim", "heldout_objects", "model")] == 2
    assert priority[("train", "sim", "paper", "learner_random_forest")] == 1
    assert priority[("evaluate", "mcube", "heldout_objects", "baseline")] == 1


def test_noise_draws_add_one_feature_draws_job_per_dataset_and_level_that_fits_read(tiny_plan, tmp_path):
    """compare.best.noise_draws 3: the best configuration and its comparisons train on the
    extra draws of rule feature_draws; the method's model and the constant guess do not, and
    by default (tiny_plan) no such job runs."""
    work = copy_workflow(tmp_path)
    (work / "draws.yaml").write_text(
        "compare:\n  best: {learner: lightgbm, features: physics, log_targets: true,"
        " calibration_folds: 2, noise_draws: 3}\n"
    )
    args = ("-n", "--forceall", "--cores", "2", "--configfile", "config/test.yaml", "draws.yaml")
    drawn_plan = _snakemake(*args, cwd=work)
    assert drawn_plan.returncode == 0, drawn_plan.stderr[-3000:]
    reads = {}
    for overlay, planned in ((False, tiny_plan), (True, drawn_plan.stdout + drawn_plan.stderr)):
        blocks = re.split(r"\n\s*\n", planned)
        fits = {}
        for block in blocks:
            rule = re.search(r"^rule (train|evaluate):", block, flags=re.MULTILINE)
            if rule:
                w = dict(
                    item.split("=") for item in re.search(r"wildcards: (.*)", block).group(1).split(", ")
                )
                inputs = re.search(r"input: (.*)", block).group(1)
                fits[(rule.group(1), w["dataset"], w.get("protocol", "paper"), w["variant"], w["noise"])] = (
                    inputs
                )
        drawn = sorted(set(re.findall(r"output: (results/features/\w+/noise[0-9.]+_draws\d+\.h5)", planned)))
        reads[overlay] = (fits, drawn)
    fits, drawn = reads[False]
    assert drawn == [] and not any("_draws" in inputs for inputs in fits.values())
    fits, drawn = reads[True]
    assert drawn == [
        f"results/features/{d}/noise{n}_draws3.h5" for d in ("mcube", "sim") for n in ("0.05", "0.12")
    ]
    for (rule, dataset, protocol, variant, noise), inputs in fits.items():
        copies = f"results/features/{dataset}/noise{noise}_draws3.h5"
        assert (copies in inputs) == (variant not in ("model", "baseline")), (rule, protocol, variant)


def test_noise_draws_at_noise_level_0_stop_the_run_naming_the_keys(tmp_path):
    work = copy_workflow(tmp_path)
    (work / "bad.yaml").write_text("noise: {levels: [0.0, 0.05]}\ncompare:\n  best: {noise_draws: 2}\n")
    dry = _snakemake("-n", "--cores", "2", "--configfile", "config/test.yaml", "bad.yaml", cwd=work)
    assert dry.returncode != 0
    said = dry.stdout + dry.stderr
    assert "config key compare.best.noise_draws: 2 noise draws" in said
    assert "noise.levels [0.0, 0.05]" in said


def test_empty_comparison_lists_build_no_table_and_bad_steps_are_refused(tmp_path):
    """compare.learners: [] and compare.ablation: [] leave their tables (and their fits) out; the
    protocols table stays, as the report's headline reads it (an empty protocols list is refused
    by the schema: tests/test_config_schema.py)."""
    work = copy_workflow(tmp_path)
    (work / "off.yaml").write_text("compare: {learners: [], ablation: []}\n")
    args = ("-n", "--forceall", "--cores", "2", "--configfile", "config/test.yaml", "off.yaml")
    dry = _snakemake(*args, cwd=work)
    assert dry.returncode == 0, dry.stderr[-3000:]
    said = dry.stdout + dry.stderr
    tables = set(re.findall(r"wildcards: dataset=(\w+), comparison=(\w+)", said))
    assert tables == {("sim", "protocols"), ("mcube", "protocols")}
    assert not re.search(r"variant=(learner|features)_", said)
    # each engine's step must divide the F/T sample period: refused before any job, naming it
    (work / "rate.yaml").write_text("simulate: {timestep_s: 0.0025, sample_rate_hz: 400}\n")
    dry = _snakemake("-n", "--cores", "2", "--configfile", "config/test.yaml", "rate.yaml", cwd=work)
    assert dry.returncode != 0
    assert "config key simulate.mujoco_timestep_s: a step of 0.005 s is not 1/k" in dry.stdout + dry.stderr


def test_a_cross_test_across_sample_rates_or_a_window_too_short_stop_the_run_naming_the_keys(tmp_path):
    work = copy_workflow(tmp_path)
    fast = "simulate: {timestep_s: 0.0025, mujoco_timestep_s: 0.0025, sample_rate_hz: 400}\n"
    (work / "fast.yaml").write_text(fast)
    (work / "fast_sim.yaml").write_text(fast + "datasets: [sim]\n")
    (work / "short.yaml").write_text("signals: {savgol_window_s: 0.004}\n")
    (work / "old.yaml").write_text("signals: {savgol_window: 11}\n")
    said = {}
    for overlay in ("fast", "fast_sim", "short", "old"):
        dry = _snakemake(
            "-n", "--cores", "2", "--configfile", "config/test.yaml", f"{overlay}.yaml", cwd=work
        )
        said[overlay] = (dry.returncode, dry.stdout + dry.stderr)
    rc, text = said["fast"]
    assert rc != 0
    assert (
        "cross-test sim_to_mcube: trains at simulate.sample_rate_hz 400 Hz, tests at mcube.rate_hz 100"
        in text
    )
    assert said["fast_sim"][0] == 0, said["fast_sim"][1][-3000:]  # the same rate without M-Cube runs
    rc, text = said["short"]
    assert rc != 0 and "config key signals.savgol_window_s: 0.004 s spans 1 sample(s)" in text
    rc, text = said["old"]
    assert rc != 0 and "signals.savgol_window (samples) is now signals.savgol_window_s" in text


def test_tiny_run_produces_every_final_output(tiny_run):
    dry = _snakemake("--cores", "2", "--configfile", "config/test.yaml", "-n", cwd=tiny_run)
    assert "Nothing to be done" in dry.stdout + dry.stderr
    for table in ("table1", "table2", "cross_sim_to_mcube"):
        for ext in ("csv", "md", "tex"):
            assert (tiny_run / f"results/tables/{table}.{ext}").stat().st_size > 0
    for name in ("sim_com_y_by_start.csv", "mcube_com_y_by_start.csv"):
        assert (tiny_run / "results/tables" / name).stat().st_size > 0
    for dataset in ("sim", "mcube"):
        for comparison in ("protocols", "learners", "ablation"):
            assert (tiny_run / f"results/tables/{dataset}_{comparison}.csv").stat().st_size > 0
    assert (tiny_run / "results/figures/summary.png").stat().st_size > 0
    for panel in ("fig5a", "fig5b", "fig6a", "fig6b"):
        for noise in ("0.05", "0.12"):
            for ext in ("png", "pdf"):
                assert (tiny_run / f"results/figures/{panel}_noise{noise}.{ext}").stat().st_size > 0


@pytest.mark.parametrize("table_name", ["table1", "table2", "cross_sim_to_mcube"])
def test_tiny_run_table_has_a_row_per_noise_level_and_parameter(tiny_run, table_name):
    table = pd.read_csv(tiny_run / f"results/tables/{table_name}.csv")
    assert len(table) == 2 * 2 * 5  # the method's model and the best, two noise levels, five outputs
    assert set(table["configuration"]) == {"model", "best"}
    assert set(table["parameter"]) == {"mass", "inertia", "com_x", "com_y", "friction"}
    assert set(table["noise_level"]) == {0.05, 0.12}
    assert table["mean_abs_apd_pct"].between(0, 200).all()
    assert {"offcentre_abs_apd_pct", "coverage_pct", "mean_width"} <= set(table.columns)


def test_the_noise_transient_bench_reproduces_the_runs_features_and_table_i(tiny_run, tmp_path):
    """bench/noise_transient.py's plans at one noise level throughout are the workflow's own
    features and fit, so its first plan scores Table I's best configuration at noise 0.05."""
    out = tmp_path / "transient.csv"
    result = subprocess.run(
        [
            sys.executable,
            str(ROOT / "bench/noise_transient.py"),
            "results",
            "--starts",
            "4",
            "--out",
            str(out),
        ],
        cwd=tiny_run,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert result.stdout.count("to the bit") == 2 and "differs" not in result.stdout, result.stdout
    plans = pd.read_csv(out).set_index("plan")
    assert len(plans) == 8
    table = pd.read_csv(tiny_run / "results/tables/table1.csv").set_index(["configuration", "noise_level"])
    best = table.loc[("best", 0.05)].set_index("parameter")["mean_abs_apd_pct"]
    for parameter in ("mass", "inertia", "com_x", "com_y", "friction"):
        assert plans.at["0.05 throughout", parameter] == pytest.approx(best[parameter], rel=1e-12)
    best = table.loc[("best", 0.12)].set_index("parameter")["mean_abs_apd_pct"]
    assert plans.at["0.12 throughout", "mass"] == pytest.approx(best["mass"], rel=1e-12)
    # each mixed plan's transient has its own level: its features, and its fit, are neither level's
    whole = set(plans["mass"].iloc[:2])
    assert len(plans["mass"].iloc[2:6].drop_duplicates()) == 4 and not whole & set(plans["mass"].iloc[2:6])
    # four starts averaged: the transient at half of each level, so neither level's fit
    started = plans.loc[["0.05, 4 starts averaged", "0.12, 4 starts averaged"], "mass"]
    assert started.nunique() == 2 and not set(started) & set(plans["mass"].iloc[:6])


def test_tiny_run_protocol_table_has_each_protocol_with_the_constant_guess_beside(tiny_run):
    table = pd.read_csv(tiny_run / "results/tables/sim_protocols.csv")
    assert list(dict.fromkeys(table["protocol"])) == ["paper", "heldout_objects"]  # config/test.yaml
    assert set(table["configuration"]) == {"model", "best", "baseline"}
    assert table.groupby(["protocol", "configuration"]).size().eq(5).all()
    # every push of the tiny set is predicted once under heldout_objects
    held = pd.read_csv(tiny_run / "results/evaluations/sim/heldout_objects/model/noise0.05.csv")
    status = pd.read_csv(tiny_run / "results/sim/status.csv")
    assert len(held) == status.loc[status["status"] == "ok", "n_pushes"].sum()
    learners = pd.read_csv(tiny_run / "results/tables/sim_learners.csv")
    assert set(learners["learner"]) == {"random_forest", "lightgbm"}
    assert (learners["fit_s"] > 0).all()


def test_tiny_run_report_names_the_four_parameters_and_counts(tiny_run):
    html = (tiny_run / "results/report.html").read_text()
    for name in ("Mass", "Inertia", "CoM x", "CoM y", "Friction μ"):
        assert name in html
    # one-screen summary first, then the contents
    assert html.index('id="summary"') < html.index("<nav>") < html.index('id="targets"')
    assert "constant guess (training mean)" in html
    status = pd.read_csv(tiny_run / "results/sim/status.csv")
    assert status["n_pushes"].sum() == 32
    assert 'src="http' not in html
    assert "STAND-IN, not the real dataset" in html  # says plainly where the M-Cube data came from
    for heading in ("Table II", "Cross-test", "M-Cube files skipped"):
        assert heading in html


#: the opt-in datasets' outputs, built in one run beside the tiny run's sim and mcube
EXTRA_TABLES = {
    "sim_mujoco": [
        f"results/tables/cross_{a}_to_{b}.csv" for a, b in (("sim", "sim_mujoco"), ("sim_mujoco", "sim"))
    ],
    "sim_insert": ["results/tables/table1_insert.csv", "results/tables/cross_sim_to_sim_insert.csv"],
    "sim_plates": ["results/tables/table2_sim.csv", "results/tables/cross_sim_plates_to_mcube.csv"],
    # domain-randomised: its protocols (heldout_engine added for it) and its sim → real table
    "sim_plates_dr": ["results/tables/sim_plates_dr_protocols.csv", "results/tables/real_sim_plates_dr.csv"],
}


@pytest.fixture(scope="module")
def extra_run(tiny_run, tiny_plates_dr) -> Path:
    """The tiny run with the opt-in datasets beside sim, mcube and the real sample, built in one
    call (one DAG, both cores shared) rather than one call per dataset; sim_plates_dr's store is
    tiny_plates_dr's, which test_dvc caches."""
    datasets = f"datasets=[sim,mcube,mcube_real_sample,{','.join(EXTRA_TABLES)}]"
    targets = [path for paths in EXTRA_TABLES.values() for path in paths]
    result = _snakemake(
        "--cores", "2", *targets, "--config", datasets, "--configfile", "config/test.yaml", cwd=tiny_run
    )
    assert result.returncode == 0, result.stderr[-4000:]
    return tiny_run


def test_engine_transfer_trains_on_one_engine_and_tests_on_the_other(extra_run):
    from pushinertia import store

    tiny_run, tables = extra_run, EXTRA_TABLES["sim_mujoco"]
    engines = {
        d: store.read_store(tiny_run / f"results/{d}/pushes.h5", samples=False) for d in ("sim", "sim_mujoco")
    }
    assert engines["sim"].attrs["engine"] == "pybullet" and engines["sim_mujoco"].attrs["engine"] == "mujoco"
    # the same plan in both engines: same push ids and targets, other recordings
    a, b = (engines[d].pushes.set_index("push_id") for d in ("sim", "sim_mujoco"))
    assert a.index.equals(b.index)
    assert (a["mass_kg"] == b["mass_kg"]).all() and (a["rx_m"] - b["rx_m"]).abs().max() < 1e-3
    for path in tables:
        table = pd.read_csv(tiny_run / path)
        assert len(table) == 2 * 2 * 5 and table["mean_abs_apd_pct"].notna().all()
    predictions = pd.read_csv(tiny_run / "results/evaluations/sim_to_sim_mujoco/model/noise0.05.csv")
    assert set(predictions["dataset"]) == {"sim→sim_mujoco"}
    assert len(predictions) == int((b["status"] == "ok").sum())


def test_insert_cubes_are_a_dataset_of_their_own_with_targets_from_the_true_com(extra_run):
    from pushinertia import store

    tiny_run, tables = extra_run, EXTRA_TABLES["sim_insert"]
    cubes = pd.read_csv(tiny_run / "results/sim_insert/cubes.csv").set_index("cube_id")
    uniform = pd.read_csv(tiny_run / "results/sim/cubes.csv").set_index("cube_id")
    assert (cubes["insert_fraction"] == 0.8).all() and cubes["com_y_m"].abs().max() > 0.005
    pushes = store.read_store(tiny_run / "results/sim_insert/pushes.h5", samples=False).pushes
    ok = pushes[pushes["status"] == "ok"]
    assert len(ok) >= 24
    # the store's Izz is about the true CoM, and rx is the face-to-CoM distance, a/2 + com_x
    np.testing.assert_allclose(ok["izz_kgm2"], cubes.loc[ok["push_id"] // 2, "izz_kgm2"].to_numpy())
    com_x = cubes.loc[ok["push_id"] // 2, "com_x_m"].to_numpy()
    np.testing.assert_allclose(ok["rx_m"], ok["size_m"] / 2 + com_x, atol=1.5e-3)
    assert (ok["izz_kgm2"] < uniform["izz_kgm2"].max()).all()
    for path in tables:
        assert len(pd.read_csv(tiny_run / path)) == 2 * 2 * 5


def test_simulated_plates_are_read_by_the_mcube_reader_and_cross_tested_on_mcube(extra_run):
    from pushinertia import store

    tiny_run, tables = extra_run, EXTRA_TABLES["sim_plates"]
    plates = store.read_store(tiny_run / "results/sim_plates/pushes.h5", samples=False)
    real = store.read_store(tiny_run / "results/mcube/pushes.h5", samples=False)
    assert set(plates.pushes["dataset"]) == {"sim_plates"} and plates.attrs["dataset"] == "sim_plates"
    assert plates.attrs["source"].startswith("simulated in the format of")
    # the same objects and surfaces as the M-Cube set, other pushes (its own seed)
    assert set(plates.pushes["object"]) == set(real.pushes["object"])
    assert set(plates.pushes["surface"]) == set(real.pushes["surface"])
    key = ["object", "surface", "speed_mps", "push_angle_rad", "start_m"]
    drawn = [set(map(tuple, frame.pushes[key].round(6).itertuples(index=False))) for frame in (plates, real)]
    assert drawn[0] != drawn[1]
    assert (tiny_run / "results/sim_plates/self_check.csv").stat().st_size > 0
    for path in tables:
        assert len(pd.read_csv(tiny_run / path)) == 2 * 2 * 5


def test_domain_randomised_plates_hold_out_one_engine_per_fold_against_the_issues_targets(extra_run):
    """Dataset sim_plates_dr: pushes of both engines, and protocol heldout_engine (not in the
    tiny config's compare.protocols: added for a randomised dataset) predicts each engine's
    pushes from a model trained on the other's only; its targets are checked, and the models
    trained on it predict the real sample."""
    from pushinertia import store
    from pushinertia.checks.targets import accuracy_targets

    tiny_run, (protocols_csv, real_csv) = extra_run, EXTRA_TABLES["sim_plates_dr"]
    pushes = store.read_store(tiny_run / "results/sim_plates_dr/pushes.h5", samples=False).pushes
    ok = pushes[pushes["status"] == "ok"]
    assert set(ok["engine"]) == {"pybullet", "mujoco"}
    assert ok["engine"].value_counts().min() >= len(ok) / 4  # drawn evenly
    folds = pd.read_csv(tiny_run / "results/sim_plates_dr/folds/heldout_engine.csv")
    held = folds[folds["fold"] >= 0].merge(ok[["push_id", "engine"]], on="push_id")
    # one engine per fold, each engine in exactly one fold, every usable push held out once
    assert held.groupby("fold")["engine"].nunique().eq(1).all()
    assert held.groupby("engine")["fold"].nunique().eq(1).all() and held["fold"].nunique() == 2
    assert len(held) == len(folds) == len(ok)
    predicted = pd.read_csv(tiny_run / "results/evaluations/sim_plates_dr/heldout_engine/best/noise0.05.csv")
    assert len(predicted) == len(held) and set(predicted["push_id"]) == set(held["push_id"])
    table = pd.read_csv(tiny_run / protocols_csv)
    assert list(dict.fromkeys(table["protocol"])) == ["paper", "heldout_objects", "heldout_engine"]
    engine_rows = table[table["protocol"] == "heldout_engine"]
    assert set(engine_rows["configuration"]) == {"model", "best", "baseline"}
    assert engine_rows["mean_abs_apd_pct"].between(0, 500).all() and set(engine_rows["n_test"]) == {len(held)}
    # the other datasets keep compare.protocols: heldout_engine only where two engines are
    assert "heldout_engine" not in set(pd.read_csv(tiny_run / "results/tables/sim_protocols.csv")["protocol"])
    targets = pd.read_csv(ROOT / "resources/accuracy_targets.csv")
    checks = accuracy_targets(targets, table, pd.DataFrame(), coverage=0.9)
    checks = checks[checks["protocol"] == "heldout_engine"]
    by = checks.set_index(["parameter", "metric"])
    assert (
        by.loc[("mass", "mean_abs_apd_pct"), "target"] == 10
        and by.loc[("inertia", "mean_abs_apd_pct"), "target"] == 15
    )
    coverage = checks[checks["metric"] == "coverage_pct"]
    assert set(coverage["parameter"]) >= {"mass", "inertia"} and (coverage["target_min"] == 85).all()
    # a coverage floor, not a chance band: met exactly when the best's coverage reaches 85 %
    best = engine_rows[engine_rows["configuration"] == "best"].set_index("parameter")["coverage_pct"]
    assert (coverage["met"] == (best.loc[coverage["parameter"]].to_numpy() >= 85)).all()
    real = pd.read_csv(tiny_run / real_csv)
    assert set(real["configuration"]) == {"model", "best", "baseline"}
    usable = (
        pd.read_csv(tiny_run / "results/mcube_real_sample/status.csv")
        .query("status == 'ok'")["n_pushes"]
        .sum()
    )
    assert set(real["n_test"]) == {usable}


def test_tiny_run_measures_the_hosts_one_job_rate_for_its_speed_targets(tiny_run):
    """Rule host_rate: one simulate job alone on the plan's pushes (the tiny plan has 32), the
    figure the speed target host_rate reads (not the run's shards, which ran side by side)."""
    (probe,) = pd.read_csv(tiny_run / "results/host_rate.csv").to_dict("records")
    assert probe["pushes"] == 32 and probe["pushes_per_s"] > 0
    checks = pd.read_csv(tiny_run / "results/checks/speed_targets.csv").set_index("check")
    assert checks.at["host_rate", "measured"] == pytest.approx(probe["pushes_per_s"])
    assert checks.at["host_rate", "verdict"].startswith("not checked")  # far below paper scale


def test_tiny_run_sets_each_real_object_beside_the_same_object_in_simulation(tiny_run):
    """Rule same_objects: every real cross-test object by object, and the stand-in's own
    protocols' predictions of those objects; the cubes hold none of them."""
    from pushinertia.checks.transfer import best_transfer

    table = pd.read_csv(tiny_run / "results/checks/same_objects.csv")
    check = pd.read_csv(tiny_run / "results/checks/sim_to_real.csv")
    real = table[(table["pushed"] == "real") & (table["parameter"] == "mass")]
    per_estimator = real.groupby(["trains_on", "configuration"])["n_test"].sum()
    usable = check.loc[check["parameter"] == "mass", "n_test"].max()
    assert len(per_estimator) == 6 and set(per_estimator) == {usable}
    simulated = table[table["pushed"] == "simulated"]
    assert set(simulated["trains_on"]) == {"mcube"}
    assert set(simulated["object"]) <= set(real["object"]) and len(simulated)
    assert "paper" in set(simulated["protocol"])
    summary = (tiny_run / "results/report.html").read_text()
    shown = "The same objects in simulation: mcube_real_sample" in summary
    assert shown == (best_transfer(check)["trains_on"] == "mcube")


def test_tiny_run_tests_every_simulated_training_set_on_the_real_sample_and_trains_on_none(tiny_run):
    """Dataset mcube_real_sample: the real recordings are read, never trained on, and every
    training set's configurations and constant guess predict each usable push as recorded."""
    status = pd.read_csv(tiny_run / "results/mcube_real_sample/status.csv")
    usable = int(status.loc[status["status"] == "ok", "n_pushes"].sum())
    assert int(status["n_pushes"].sum()) == 58 and usable > 0
    assert (tiny_run / "results/features/mcube_real_sample/noise0.h5").is_file()
    assert not (tiny_run / "results/models/mcube_real_sample").exists()
    assert not (tiny_run / "results/mcube_real_sample/split.csv").exists()
    check = pd.read_csv(tiny_run / "results/checks/sim_to_real.csv")
    rows = check[check["parameter"] != "files"]
    pairs = set(zip(rows["trains_on"], rows["configuration"], strict=True))
    assert pairs == {(d, c) for d in ("sim", "mcube") for c in ("model", "best", "baseline")}
    assert set(rows["n_test"]) == {usable} and set(check["n_files"]) == {58}
    predicted = pd.read_csv(tiny_run / "results/evaluations/sim_to_mcube_real_sample/best/noise0.05.csv")
    assert len(predicted) == usable and set(predicted["dataset"]) == {"sim→mcube_real_sample"}
    # each estimate marked against the true values its model's card says it trained on
    mass = check[(check["trains_on"] == "sim") & (check["configuration"] == "best")]
    mass = mass[mass["parameter"] == "mass"]
    assert set(mass["extrapolated_pct"]) == {100.0 * predicted["extrapolated_mass"].mean()}
    guess = rows[rows["configuration"] == "baseline"]
    assert (guess["extrapolated_pct"] == 0.0).all()  # the training mean lies within them
    for table in ("real_sim", "real_mcube"):
        assert set(pd.read_csv(tiny_run / f"results/tables/{table}.csv")["configuration"]) == {
            "model",
            "best",
            "baseline",
        }
    page = (tiny_run / "results/report.html").read_text()
    summary = page[page.index('id="summary"') : page.index("<h2>Contents</h2>")]
    assert summary.index("Sim → real: mcube_real_sample") < summary.index("<h3>Dataset sim</h3>")
    assert "Dataset mcube — the M-Cube stand-in" in summary
    # with the surface's μ known: calibrated on rect1, tested on the other objects
    known = pd.read_csv(tiny_run / "results/checks/mcube_real_sample_known_surface.csv")
    calibrated = known[known["mode"] == "calibrated"]
    assert set(calibrated["calibration_object"]) == {"rect1"} and "rect1" not in set(
        calibrated["test_object"]
    )
    assert summary.index("Known surface: mcube_real_sample") < summary.index("<h3>Dataset sim</h3>")
    # the default predict model: the candidate of the lowest mean |APD| of M, Izz, CoM x
    import json

    card = json.loads((tiny_run / "results/models/transfer/best.json").read_text())
    chosen = card["real_transfer"]
    ranked = rows[
        (rows["configuration"] != "baseline") & rows["parameter"].isin(["mass", "inertia", "com_x"])
    ]
    scores = (
        ranked.drop_duplicates(["trains_on", "configuration", "parameter"])
        .groupby(["trains_on", "configuration"])["mean_abs_apd_pct"]
        .mean()
    )
    assert (chosen["trains_on"], chosen["configuration"]) == scores.idxmin()
    assert card["dataset"] == chosen["trains_on"] and chosen["n_usable"] == usable
    source = tiny_run / f"results/models/{chosen['trains_on']}/{chosen['configuration']}/noise0.05.skops"
    assert (tiny_run / "results/models/transfer/best.skops").read_bytes() == source.read_bytes()
    assert "Table II (mcube, the M-Cube stand-in)" in page


def test_pushes_from_rest_train_the_best_configuration_without_the_onset_on_surface_folds(tiny_run):
    """compare.best.from_rest: the M-Cube-format datasets (pushes that start in contact at rest)
    train the best configuration without the onset scalars and calibrate its intervals on folds
    that hold out an engine and a surface at once (the stand-in, of one engine: whole surfaces),
    the cubes with the onset and random folds; the configurations table names both."""
    import json

    from pushinertia import feature_sets

    onset = {f"phys_{name}" for name in feature_sets.ONSET_SCALARS}

    def card(dataset: str) -> dict:
        return json.loads((tiny_run / f"results/models/{dataset}/best/noise0.05.json").read_text())

    cubes, standin = card("sim"), card("mcube")
    assert cubes["variant"]["feature_set"] == "physics_wrench_means_centre"
    assert onset <= set(cubes["features"]["columns"])
    assert standin["variant"]["feature_set"] == "physics_wrench_means_no_onset_centre"
    assert not onset & set(standin["features"]["columns"])
    for card_ in (cubes, standin):  # the tracked centre from the tip, last
        assert card_["features"]["columns"][-2:] == list(feature_sets.CENTRE_NAMES)
    assert "phys_steady_fx" in standin["features"]["columns"]
    best = pd.read_csv(tiny_run / "results/checks/configurations.csv").set_index("configuration").loc["best"]
    assert (best["feature_set"], best["feature_set_from_rest"]) == (
        "physics_wrench_means_centre",
        "physics_wrench_means_no_onset_centre",
    )
    assert best["calibration_groups_from_rest"] == "engine+surface"
    assert best["description"].endswith(
        "; on pushes that start in contact at rest, physics_wrench_means_no_onset_centre features and "
        "intervals from folds that hold out an engine and a surface at once"
    )
    calibrated = (standin["variant"]["calibration_groups"], cubes["variant"]["calibration_groups"])
    assert calibrated == ("engine+surface", None)
    # the stand-in is of one engine: its folds held out whole surfaces, and its card says so
    applied = (
        standin["variant"]["calibration_groups_applied"],
        cubes["variant"]["calibration_groups_applied"],
    )
    assert applied == ("surface", None)


def test_a_missing_real_copy_or_only_real_datasets_stop_the_run_naming_the_key(tmp_path):
    work = copy_workflow(tmp_path)
    (work / "gone.yaml").write_text(f"mcube_real_sample: {{root: {tmp_path / 'nowhere'}}}\n")
    (work / "alone.yaml").write_text("datasets: [mcube_real_sample]\n")
    said = {}
    for overlay in ("gone", "alone"):
        dry = _snakemake(
            "-n", "--cores", "1", "--configfile", "config/test.yaml", f"{overlay}.yaml", cwd=work
        )
        said[overlay] = (dry.returncode, dry.stdout + dry.stderr)
    rc, text = said["gone"]
    assert rc != 0 and "config key mcube_real_sample.root" in text and "is not a directory" in text
    rc, text = said["alone"]
    assert rc != 0 and "['mcube_real_sample'] are only tested on" in text


def test_tiny_run_mcube_stand_in_is_in_the_real_layout_and_every_file_is_accounted_for(tiny_run):
    from pushinertia.mcube import files

    root = tiny_run / "results/mcube/synthetic"
    assert sorted(root.glob("*/*/*_h5.zip"))  # <surface>/<shape>/<shape>_h5.zip, as the dataset ships
    found = files.find_push_files(root)
    assert len(found) == 66  # config/test.yaml: mcube.n_pushes
    status = pd.read_csv(tiny_run / "results/mcube/status.csv")
    skipped = pd.read_csv(tiny_run / "results/mcube/skipped_counts.csv")
    assert status["n_pushes"].sum() + skipped["n_files"].sum() == 66
    assert set(skipped["category"]) <= {"accelerating", "tracker_jump"}
    checks = pd.read_csv(tiny_run / "results/mcube/self_check.csv")
    assert len(checks) == 44 and checks["median_gap_mm"].max() < 1.0 and checks["n_force_sign"].sum() == 0
    html = (tiny_run / "results/report.html").read_text()
    assert "M-Cube ingest self-check" in html and "files/s of ingest-job wall time" in html


def test_tiny_run_snakemake_report_builds(tiny_run):
    result = _snakemake(
        "--cores",
        "1",
        "--configfile",
        "config/test.yaml",
        "--report",
        "snakemake-report.zip",
        cwd=tiny_run,
    )
    assert result.returncode == 0, result.stderr[-4000:]
    assert (tiny_run / "snakemake-report.zip").stat().st_size > 0


def test_the_command_predicts_the_workflows_test_pushes_as_the_workflow_did(tiny_run):
    """`pushinertia predict` on the store, with the best simulated configuration at noise 0.05,
    equals results/evaluations for the paper's test pushes."""
    model = "results/models/sim/best/noise0.05.skops"
    command = [sys.executable, "-m", "pushinertia.cli", "predict", "results/sim/pushes.h5", "--model", model]
    command += ["--format", "csv"]
    done = subprocess.run(command, cwd=tiny_run, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    got = pd.read_csv(io.StringIO(done.stdout)).set_index("push")
    evaluated = pd.read_csv(tiny_run / "results/evaluations/sim/paper/best/noise0.05.csv")
    folds = pd.read_csv(tiny_run / "results/sim/folds/paper.csv")
    test_ids = set(folds.loc[folds["role"] == "test", "push_id"])
    expected = evaluated[evaluated["push_id"].isin(test_ids)].set_index("push_id")
    assert len(expected) > 0
    for name, column in (
        ("mass", "mass_kg"),
        ("inertia", "izz_kgm2"),
        ("com_y", "ry_m"),
        ("friction", "friction"),
    ):
        for kind in ("pred", "lo", "hi"):
            want = expected[f"{kind}_{name}"].to_numpy()
            have = got.loc[expected.index, column if kind == "pred" else f"{column}_{kind}"].to_numpy()
            assert have == pytest.approx(want, rel=1e-9), (name, kind)


def test_rule_predict_estimates_a_folder_of_new_pushes_and_lists_the_ones_it_could_not_read(
    tiny_run, tmp_path
):
    folder = tmp_path / "new_pushes"
    shutil.copytree(tiny_run / "results/mcube/synthetic/abs", folder)
    (folder / "notes.csv").write_text("a,b\n1,2\n")
    target = "results/predict/stand_in.csv"
    config = ("--config", f"predict={{stand_in: {folder}}}")
    result = _snakemake(target, "--cores", "1", "--configfile", "config/test.yaml", *config, cwd=tiny_run)
    assert result.returncode == 0, result.stderr[-3000:]
    table = pd.read_csv(tiny_run / target, keep_default_na=False)
    predicted = table[table["error"] == ""]
    assert len(predicted) > 0 and (pd.to_numeric(predicted["mass_kg"]) > 0).all()
    failed = table[table["error"] != ""]
    assert any(
        s.endswith("notes.csv") and "lacks column" in e
        for s, e in zip(failed["source"], failed["error"], strict=True)
    )


def test_tiny_run_reads_a_real_copy_at_mcube_root_with_no_code_change(tiny_run, tmp_path):
    # the stand-in's files as a "real" copy, read by a fresh copy of the workflow: the tiny run
    # stays as built for the tests that copy from it (test_dvc takes its stores)
    copy = tmp_path / "mcube_copy"
    shutil.copytree(tiny_run / "results/mcube/synthetic", copy)
    work = copy_workflow(tmp_path / "work")
    override = tmp_path / "real.yaml"
    override.write_text(f"mcube:\n  source: path\n  root: {copy}\n")
    configs = ["--configfile", "config/test.yaml", str(override)]
    target = "results/mcube/pushes.h5"
    # targets first: --configfile takes every argument after it
    dry = _snakemake(target, "-n", "--cores", "1", *configs, cwd=work)
    assert dry.returncode == 0, dry.stderr[-3000:]
    assert "mcube_ingest" in dry.stdout and "mcube_synthesize" not in dry.stdout
    run = _snakemake(target, "results/mcube/status.csv", "--cores", "2", *configs, cwd=work)
    assert run.returncode == 0, run.stderr[-3000:]
    before = pd.read_csv(tiny_run / "results/mcube/status.csv")
    after = pd.read_csv(work / "results/mcube/status.csv")
    pd.testing.assert_frame_equal(before, after)
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"mcube:\n  source: path\n  root: {tmp_path / 'nowhere'}\n")
    refused = _snakemake("-n", "--cores", "1", "--configfile", "config/test.yaml", str(bad), cwd=work)
    assert refused.returncode != 0
    assert "mcube.root" in refused.stdout + refused.stderr
