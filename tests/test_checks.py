"""The analyses the report shows (pushinertia.checks): speed, targets, coverage, configurations,
cross-validation; each is a rule's CSV (workflow/rules/checks.smk), computed without Snakemake."""

from __future__ import annotations

import os
import re
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _factories import coverage_checks

from pushinertia import metrics
from pushinertia.checks import configurations, coverage, cv, mcube, speed, targets

ROOT = Path(__file__).resolve().parents[1]
SPEED_TARGETS = ROOT / "resources" / "speed_targets.csv"
COLUMNS = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time"


def benchmark(tmp_path, rule: str, name: str, seconds: float, rss: float = 100, cpu: float = 1) -> str:
    """A Snakemake benchmark file of one job, results/benchmarks/<rule>/<name>.tsv."""
    path = tmp_path / "results" / "benchmarks" / rule / f"{name}.tsv"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"{COLUMNS}\n{seconds}\t0:00:01\t{rss}\t1\t1\t1\t0\t0\t50\t{cpu}\n")
    return str(path)


def test_the_rule_times_sum_each_rules_jobs(tmp_path):
    bench = [
        benchmark(tmp_path, "simulate", "job0", 10.5, 120.0, 9.0),
        benchmark(tmp_path, "simulate", "job1", 20.25, 300.5, 18.0),
        benchmark(tmp_path, "train", "job2", 3.0, 50, 2),
    ]
    summary = speed.benchmark_summary(speed.benchmark_jobs(bench)).set_index("rule")
    simulate = summary.loc["simulate"]
    assert simulate["jobs"] == 2
    assert simulate["wall_s"] == pytest.approx(30.75)
    assert simulate["cpu_time_s"] == pytest.approx(27.0)
    assert simulate["max_rss_mb"] == pytest.approx(300.5)
    assert summary.loc["train", "jobs"] == 1
    assert list(speed.benchmark_summary(speed.benchmark_jobs([])).columns) == speed.SUMMARY_COLUMNS


def test_the_mcube_ingest_rate_counts_the_mcube_sets_shards_only(tmp_path):
    self_check = pd.DataFrame({"n_files": [3, 2], "n_skipped": [2, 1]})
    # two shards of the M-Cube set, and one of the simulated plates, whose time is not the set's
    shards = [("mcube", 1, 2.0), ("mcube", 2, 2.0), ("sim_plates", 1, 50.0)]
    bench = [benchmark(tmp_path, f"mcube_ingest/{mset}", f"{k}-of-2", s) for mset, k, s in shards]
    assert speed.mcube_ingest_rate(self_check, speed.benchmark_jobs(bench)) == (8, pytest.approx(2.0))
    n_files, rate = speed.mcube_ingest_rate(self_check, speed.benchmark_jobs(bench[2:]))
    assert n_files == 8 and np.isnan(rate)


def test_the_ingest_summary_totals_the_self_checks_groups(tmp_path):
    columns = ["n_files", "n_skipped", "n_checked", "median_gap_mm", "max_gap_mm", "n_contact_gap"]
    columns += ["n_force_sign", "n_flips", "n_files_flipped", "n_tracker_jump"]
    self_check = pd.DataFrame(
        [
            (4, 1, 4, 0.2, 0.3, 0, 1, 3, 1, 0),
            (2, 1, 2, 0.4, 12.0, 1, 0, 0, 0, 1),
            (1, 0, 0, np.nan, np.nan, 0, 0, 0, 0, 0),
        ],
        columns=columns,
    )
    bench = [benchmark(tmp_path, "mcube_ingest/mcube", "1-of-1", 4.0)]
    row = mcube.ingest_summary(self_check, speed.benchmark_jobs(bench)).iloc[0]
    assert row["n_files"] == 9 and row["n_groups"] == 3 and row["files_per_s"] == pytest.approx(2.25)
    # the gap over the two groups with a checked file only
    assert row["median_gap_mm"] == pytest.approx(0.3) and row["max_group_gap_mm"] == pytest.approx(0.4)
    assert row["max_file_gap_mm"] == pytest.approx(12.0)
    assert row[["n_contact_gap", "n_checked", "n_force_sign"]].tolist() == [1, 6, 1]
    assert row[["n_flips", "n_files_flipped", "n_tracker_jump"]].tolist() == [3, 1, 1]
    assert not len(mcube.ingest_summary(self_check[:0], speed.benchmark_jobs(bench)))


def test_the_speed_checks_read_rates_fit_times_and_a_bound_on_the_run_from_the_benchmarks(tmp_path):
    bench = [
        benchmark(tmp_path, "simulate/sim", "1-of-2", 10.0),
        benchmark(tmp_path, "simulate/sim", "2-of-2", 30.0),
        benchmark(tmp_path, "train", "sim_model_noise0.05", 50.0),
        benchmark(tmp_path, "train", "sim_model_noise0.12", 70.0),
        # neither is the configured model's training on sim
        benchmark(tmp_path, "train", "sim_best_noise0.05", 500.0),
        benchmark(tmp_path, "train", "sim_mujoco_model_noise0.05", 900.0),
    ]
    statuses = pd.DataFrame({"dataset": "sim", "status": ["ok", "lost_contact"], "n_pushes": [35000, 1000]})
    host = pd.DataFrame([{"engine": "pybullet", "pushes": 200, "seconds": 4.0, "pushes_per_s": 50.0}])
    jobs = speed.benchmark_jobs(bench)
    checks = speed.speed_checks(pd.read_csv(SPEED_TARGETS), jobs, statuses, cores=2, host=host)
    checks = checks.set_index("check")
    assert "sim_mujoco" not in set(checks["dataset"])  # not simulated in this run: left out
    assert checks["at_scale"].all()  # 36,000 pushes: paper scale
    # 36,000 pushes in 40 s of shard time, on 2 cores
    assert checks.at["simulation_rate", "measured"] == pytest.approx(1800.0)
    assert checks.at["simulation_rate", "met"] and checks.at["simulation_rate", "verdict"] == "yes"
    # the host's rate: rule host_rate's one job alone, not the run's shards (900 per job here)
    assert checks.at["host_rate", "measured"] == pytest.approx(50.0) and checks.at["host_rate", "met"]
    slow_host = host.assign(pushes_per_s=31.5)
    slow = speed.speed_checks(pd.read_csv(SPEED_TARGETS), jobs, statuses, cores=2, host=slow_host)
    assert slow.set_index("check").at["host_rate", "verdict"] == "no"
    unmeasured = speed.speed_checks(pd.read_csv(SPEED_TARGETS), jobs, statuses, cores=2)
    assert "host_rate" not in set(unmeasured["check"])  # no probe, no row
    assert checks.at["cv_final_fit", "measured"] == pytest.approx(70.0)  # the slowest noise level
    assert not checks.at["cv_final_fit", "met"] and checks.at["cv_final_fit", "verdict"] == "no"
    # the files written together: the longest job's 900 s span them, and 1,560 s of jobs fit
    # in 15 min on 2 cores, so one run could have made them
    assert checks.at["whole_run", "measured"] == pytest.approx(900 / 60)
    assert checks.at["whole_run", "met"] == True  # noqa: E712
    slow = bench + [benchmark(tmp_path, "evaluate", "long", 1500.0)]
    bound = speed.speed_checks(pd.read_csv(SPEED_TARGETS), speed.benchmark_jobs(slow), statuses, cores=2)
    bound = bound.set_index("check")
    # 3,060 s of jobs cannot fit in their 25-min span on 2 cores: the bound, 25.5 min, is shown
    assert bound.at["whole_run", "measured"] == pytest.approx(3060 / 2 / 60)
    assert bound.at["whole_run", "met"] == False  # noqa: E712 (False, not None: the bound is 25.5 min)


def test_the_whole_run_is_timed_from_its_first_jobs_start_to_its_last_jobs_end(tmp_path):
    """The span from the first job's start (file time less wall time) to the last job's end is
    the run's length, whenever the checks run; a span shorter than the work over the cores
    cannot be one run's."""
    start = 1.8e9
    layout = [("a", 0, 600.0), ("b", 0, 300.0), ("c", 300, 500.0), ("d", 800, 760.0)]

    def whole_run(layout, moved=None):
        bench = []
        for name, begin, seconds in layout:
            path = benchmark(tmp_path, "train", name, seconds)
            end = start + (begin + seconds if moved is None else moved)
            os.utime(path, (end, end))
            bench.append(path)
        statuses = pd.DataFrame({"dataset": ["sim", "mcube"], "status": "ok", "n_pushes": [36000, 3000]})
        jobs = speed.benchmark_jobs(bench)
        checks = speed.speed_checks(pd.read_csv(SPEED_TARGETS), jobs, statuses, cores=2)
        return checks.set_index("check").loc["whole_run", ["measured", "met", "verdict"]]

    # 2,160 s of jobs on 2 cores from 0 to 1,560 s: 26 min, one run's, over 25 (resumed?)
    assert whole_run(layout).tolist() == [pytest.approx(26.0), None, "not known"]
    # without job d the jobs end at 800 s: 13.3 min, met
    assert whole_run(layout[:3]).tolist() == [pytest.approx(800 / 60), True, "yes"]
    # every file written at once (copied): a span shorter than the 11.7 min of work, the bound
    assert whole_run(layout[:3], moved=600).tolist() == [pytest.approx(1400 / 2 / 60), None, "not known"]


def test_a_run_below_paper_scale_is_measured_but_not_checked_against_the_speed_targets(tmp_path):
    bench = [benchmark(tmp_path, "simulate/sim", "1-of-1", 10.0), benchmark(tmp_path, "train", "x", 5.0)]
    host = pd.DataFrame([{"engine": "pybullet", "pushes": 200, "seconds": 4.0, "pushes_per_s": 50.0}])
    for n_pushes, at_scale in ((35999, False), (36000, True)):
        statuses = pd.DataFrame({"dataset": ["sim"], "status": ["ok"], "n_pushes": [n_pushes]})
        checks = speed.speed_checks(
            pd.read_csv(SPEED_TARGETS), speed.benchmark_jobs(bench), statuses, 2, host
        )
        assert list(checks["check"]) == ["simulation_rate", "host_rate", "whole_run"]
        assert checks["at_scale"].tolist() == [at_scale] * 3, n_pushes
    assert checks["verdict"].tolist() == ["yes", "yes", "yes"]
    below = pd.DataFrame({"dataset": ["sim"], "status": ["ok"], "n_pushes": [1642]})
    checks = speed.speed_checks(pd.read_csv(SPEED_TARGETS), speed.benchmark_jobs(bench), below, 2)
    assert set(checks["verdict"]) == {"not checked: 1,642 of 36,000 pushes"}
    old_form = pd.read_csv(SPEED_TARGETS).drop(columns="min_pushes")
    with pytest.raises(ValueError, match=r"speed_targets.csv\) lack the column\(s\) \['min_pushes'\]"):
        speed.speed_checks(old_form, speed.benchmark_jobs(bench), statuses, 2)
    # the whole run counts every dataset's pushes: 30,000 simulated and 6,000 read are paper scale
    statuses = pd.DataFrame({"dataset": ["sim", "mcube"], "status": "ok", "n_pushes": [30000, 6000]})
    checks = speed.speed_checks(pd.read_csv(SPEED_TARGETS), speed.benchmark_jobs(bench), statuses, 2, host)
    at_scale = checks.set_index("check")["at_scale"].to_dict()
    assert at_scale == {"simulation_rate": False, "host_rate": False, "whole_run": True}
    # no benchmark: no check, with the columns the report reads
    none = speed.speed_checks(pd.read_csv(SPEED_TARGETS), speed.benchmark_jobs([]), statuses, 2)
    assert not len(none) and list(none.columns) == speed.CHECK_COLUMNS


def test_a_coverage_miss_is_told_apart_from_chance_by_its_test_pushes():
    checks = coverage_checks()
    flagged = targets.with_chance(checks, 0.9)
    assert flagged["by_chance"].tolist() == [True, False, False]
    assert flagged["chance_lo"].round(1).tolist() == [84.1, 89.7, 89.7]
    assert flagged["chance_hi"].round(1).tolist()[0] == 95.6
    # nominal 80 %: the band moves with the intervals' coverage, and 87.2 % is no longer chance's
    assert targets.with_chance(checks, 0.8)["by_chance"].tolist() == [False, False, False]


def protocol_table(rows) -> pd.DataFrame:
    """A protocol table of (protocol, configuration, parameter, mean |APD|, coverage, n_test)."""
    columns = ["protocol", "configuration", "parameter", "mean_abs_apd_pct", "coverage_pct", "n_test"]
    return pd.DataFrame(rows, columns=columns).assign(dataset="sim", noise_level=0.05, mae=0.1)


def test_the_targets_check_the_best_configuration_and_band_only_the_coverage_targets():
    table = protocol_table(
        [
            ("paper", "best", "mass", 3.0, 94.7, 113),  # APD met (≤ 4), coverage missed by chance
            ("paper", "best", "inertia", 9.0, 80.0, 113),  # APD missed (> 7), coverage far off
            ("paper", "model", "mass", 50.0, 10.0, 113),  # not the best configuration
        ]
    )
    rows = [("sim", "paper", 0.05, "mass", "mean_abs_apd_pct", 4.0, None)]
    rows += [("sim", "paper", 0.05, "inertia", "mean_abs_apd_pct", 7.0, None)]
    rows += [("sim", "paper", 0.05, "*", "coverage_pct", 92.0, 88.0)]
    rows += [("mcube", "paper", 0.05, "*", "coverage_pct", 92.0, 88.0)]  # not run: left out
    goals = pd.DataFrame(
        rows, columns=["dataset", "protocol", "noise_level", "parameter", "metric", "target", "target_min"]
    ).assign(source="test")
    checks = targets.accuracy_targets(goals, table, pd.DataFrame(), 0.9)
    assert list(checks.columns[: len(targets.COLUMNS)]) == targets.COLUMNS
    assert (checks["configuration"] == "best").all() and set(checks["dataset"]) == {"sim"}
    apd = checks[checks["metric"] == "mean_abs_apd_pct"].set_index("parameter")
    assert apd["met"].to_dict() == {"mass": True, "inertia": False}
    assert apd["chance_lo"].isna().all() and not apd["by_chance"].any()
    band = checks[checks["metric"] == "coverage_pct"].set_index("parameter")
    assert band["measured"].to_dict() == {"mass": 94.7, "inertia": 80.0}
    assert band["by_chance"].to_dict() == {"mass": True, "inertia": False}
    assert band.loc["mass", "chance_lo"] == pytest.approx(84.1, abs=0.05)
    empty = targets.accuracy_targets(goals.iloc[3:], table, pd.DataFrame(), 0.9)
    assert not len(empty) and list(empty.columns) == targets.COLUMNS


def test_the_coverage_per_speed_marks_its_extremes_over_speeds_with_enough_pushes():
    rows = [
        ("paper", "best", 0.01, "mass", 500, 76.5),
        ("paper", "best", 0.06, "mass", 500, 95.7),
        ("paper", "best", 0.2, "mass", 3, 33.3),  # too few pushes to be named
        ("paper", "model", 0.01, "mass", 500, 10.0),  # not the best configuration
    ]
    columns = ["protocol", "configuration", "speed_mps", "parameter", "n_test", "coverage_pct"]
    frame = pd.DataFrame(rows, columns=columns).assign(dataset="sim", noise_level=0.05, mean_width=1.0)
    summary = coverage.speed_summary(frame)
    assert summary["coverage_pct"].tolist() == [76.5, 95.7, 33.3]
    assert summary["lowest"].tolist() == [True, False, False]
    assert summary["highest"].tolist() == [False, True, False]
    assert not len(coverage.speed_summary(pd.DataFrame()))


def test_the_coverage_per_held_out_level_marks_each_datasets_extremes():
    rows = [
        ("sim", "heldout_friction", "best", 0.2, "mass", 6000, 53.6),
        ("sim", "heldout_friction", "best", 0.36, "mass", 6000, 97.3),
        ("sim", "heldout_mass", "best", 1.5, "friction", 4000, 88.0),
        ("sim", "heldout_friction", "model", 0.2, "mass", 6000, 10.0),  # not the best configuration
        ("sim", "heldout_mass", "best", 1.1974, "com_x", 61, 14.8),  # too few pushes to be named
        ("mcube", "heldout_mass", "best", 0.8, "mass", 200, 70.0),
    ]
    columns = ["dataset", "protocol", "configuration", "held_out", "parameter", "n_test", "coverage_pct"]
    frame = pd.DataFrame(rows, columns=columns).assign(noise_level=0.05, mean_width=1.0)
    summary = coverage.level_summary(frame)
    assert 10.0 not in set(summary["coverage_pct"])
    assert summary.loc[summary["lowest"], "coverage_pct"].tolist() == [53.6, 70.0]  # one per dataset
    assert summary.loc[summary["highest"], "coverage_pct"].tolist() == [97.3, 70.0]


SHIPPED_TARGETS = ROOT / "resources" / "accuracy_targets.csv"


def _levels(rows) -> pd.DataFrame:
    """A coverage-by-level table of (protocol, level, parameter, n_test, coverage, flagged,
    unflagged coverage) rows, sim's best configuration at noise 0.05."""
    columns = ["protocol", "held_out", "parameter", "n_test", "coverage_pct", "flagged_pct"]
    frame = pd.DataFrame(rows, columns=[*columns, "coverage_unflagged_pct"])
    return frame.assign(dataset="sim", configuration="best", noise_level=0.05, mean_width=1.0)


def test_a_held_out_level_passes_covered_or_flagged_and_fails_when_its_misses_go_unflagged():
    """The shipped per-level target (80 %): a level covered 80 % passes on coverage; one covered
    54 % whose uncovered pushes its model flags passes on the flags (its unflagged pushes are
    covered 90 %); one covered 54 % with 5 % flagged, its unflagged pushes covered 56 %, fails;
    a level every push of which is flagged passes; a model without the flag, only coverage."""
    frame = _levels(
        [
            ("heldout_friction", 0.36, "mass", 6000, 80.0, 0.0, 80.0),
            ("heldout_friction", 0.2, "mass", 6000, 54.0, 40.0, 90.0),
            ("heldout_friction", 0.6, "mass", 6000, 54.0, 5.0, 56.0),
            ("heldout_friction", 0.6, "inertia", 6000, 79.9, 0.0, 79.9),
            ("heldout_mass", 5.0, "mass", 300, 20.0, 100.0, np.nan),
            ("heldout_mass", 1.5, "mass", 300, 85.0, np.nan, np.nan),
            ("heldout_mass", 2.5, "mass", 300, 75.0, np.nan, np.nan),
        ]
    )
    summary = coverage.level_summary(frame, pd.read_csv(SHIPPED_TARGETS)).set_index(["held_out", "parameter"])
    assert (summary["target_min"] == 80.0).all()
    assert summary["met"].to_dict() == {
        (0.36, "mass"): True,
        (0.2, "mass"): True,
        (0.6, "mass"): False,
        (0.6, "inertia"): False,
        (5.0, "mass"): True,
        (1.5, "mass"): True,
        (2.5, "mass"): False,
    }
    assert summary["met_by"].tolist() == ["coverage", "flags", "", "", "flags", "coverage", ""]
    # without a target (no row of its dataset): no verdict at all, not a pass
    other = coverage.level_summary(frame.assign(dataset="sim_plates"), pd.read_csv(SHIPPED_TARGETS))
    assert other["met"].isna().all() and other["target_min"].isna().all()


def test_the_per_level_verdict_follows_its_target_row_and_can_fail():
    """Mutation-style: the verdict reads the target row, not a constant. The same level covered
    85 % passes at the shipped 80 and fails once the row says 90; flags that no longer cover the
    misses (the unflagged coverage lowered to the coverage) turn the flagged pass into a fail."""
    frame = _levels(
        [
            ("heldout_friction", 0.36, "mass", 6000, 85.0, 0.0, 85.0),
            ("heldout_friction", 0.2, "mass", 6000, 54.0, 40.0, 90.0),
        ]
    )
    shipped = pd.read_csv(SHIPPED_TARGETS)
    assert coverage.level_summary(frame, shipped)["met"].tolist() == [True, True]
    stricter = shipped.assign(
        target_min=np.where(shipped["metric"] == coverage.LEVEL_METRIC, 90.0, shipped["target_min"])
    )
    assert coverage.level_summary(frame, stricter)["met"].tolist() == [False, True]
    unflagging = frame.assign(coverage_unflagged_pct=frame["coverage_pct"])
    assert coverage.level_summary(unflagging, shipped)["met"].tolist() == [True, False]


def test_the_accuracy_targets_check_leaves_the_per_level_targets_to_the_coverage_check():
    table = protocol_table([("heldout_friction", "best", "mass", 3.0, 88.0, 600)])
    checks = targets.accuracy_targets(pd.read_csv(SHIPPED_TARGETS), table, pd.DataFrame(), 0.9)
    assert len(checks) and coverage.LEVEL_METRIC not in set(checks["metric"])


def test_the_paper_splits_coverage_is_pooled_over_its_extreme_and_other_mass_levels():
    # 7 levels, the 2 lightest and 2 heaviest extreme: CoM x 80 % over 100 + 300 pushes there
    # (85 % pooled), 90 % over the 100 at the others; mass even
    rows = [(m, "com_x", n, c) for m, n, c in [(1, 100, 80), (2, 100, 85), (6, 100, 85), (7, 100, 90)]]
    rows += [(m, "com_x", 100, 90) for m in (3, 4, 5)]
    rows += [(m, "mass", 100, 90) for m in range(1, 8)]
    frame = pd.DataFrame(rows, columns=["mass_kg", "parameter", "n_test", "coverage_pct"])
    frame = frame.assign(protocol="paper", configuration="best", dataset="sim", noise_level=0.05)
    worse = frame.assign(configuration="model", coverage_pct=10.0)
    pooled = coverage.mass_summary(pd.concat([frame, worse]), 2).set_index("parameter")
    assert pooled.loc["com_x", ["extreme_coverage_pct", "extreme_n_test"]].tolist() == [85.0, 400]
    assert pooled.loc["com_x", ["other_coverage_pct", "other_n_test"]].tolist() == [90.0, 300]
    assert pooled.loc["mass", "extreme_coverage_pct"] == pytest.approx(90.0)
    assert pooled["largest_shortfall"].to_dict() == {"com_x": True, "mass": False}
    assert pooled["extreme_share_pct"].round(0).tolist() == [57.0, 57.0]  # 400 of 700
    assert (pooled["levels"] == 7).all() and (pooled["extreme_levels"] == 2).all()
    assert not len(coverage.mass_summary(frame, 4))  # too few levels for 4 + 4
    assert list(coverage.mass_summary(pd.DataFrame(), 2).columns) == coverage.MASS_COLUMNS


def spec(learner, feature_set, log_targets, params=None, friction_output=True, noise_draws=1) -> dict:
    """A variant spec as workflow/rules/common.smk variant_spec gives it."""
    return {
        "learner": learner,
        "params": params or {},
        "feature_set": feature_set,
        "log_targets": log_targets,
        "friction_output": friction_output,
        "calibration_folds": None,
        "noise_draws": noise_draws,
    }


def test_a_configuration_is_described_by_the_outputs_it_fits():
    lightgbm = {"linear_base_alpha": None, "outputs": {"mass": {"linear_base_alpha": 10}}}
    lightgbm["outputs"]["friction"] = {"linear_base_alpha": 10}
    with_mu = configurations.describe(spec("lightgbm", "physics", True, lightgbm))
    assert (
        with_mu
        == "lightgbm, physics features, log M, log Izz, log μ, a ridge regression under Mass, Friction μ"
    )
    # model.friction_output false: μ is neither a log target nor under the ridge
    without = configurations.describe(spec("lightgbm", "physics", True, lightgbm, friction_output=False))
    assert without == "lightgbm, physics features, log M, log Izz, a ridge regression under Mass"
    plain = spec("random_forest", "paper72", False)
    assert configurations.describe(plain) == "random_forest, paper72 features, raw targets"
    drawn = configurations.describe(dict(plain, noise_draws=3))
    assert drawn == "random_forest, paper72 features, raw targets, 3 noise draws of each training push"
    # what differs on pushes from rest is named where it differs, and only there
    rest = dict(plain, feature_set_from_rest="physics_wrench_means_no_onset")
    assert configurations.describe(rest) == (
        "random_forest, paper72 features, raw targets; on pushes that start in contact at rest, "
        "physics_wrench_means_no_onset features"
    )
    assert configurations.describe(dict(rest, calibration_groups_from_rest="surface")).endswith(
        "physics_wrench_means_no_onset features and intervals from folds that hold out whole surfaces"
    )
    same = dict(plain, feature_set_from_rest="paper72", calibration_groups_from_rest=None)
    assert configurations.describe(same) == configurations.describe(plain)
    # every grouping a config may name has its words
    from pushinertia.protocols import CALIBRATION_GROUPS

    assert set(configurations.CALIBRATION_FOLDS) == {None, *CALIBRATION_GROUPS}


def test_the_configurations_table_labels_each_headline_configuration():
    table = configurations.configurations(
        {
            "model": spec("random_forest", "paper72", False),
            "best": spec("lightgbm", "physics", True, noise_draws=3),
            "baseline": spec("constant", "paper72", False),
        }
    ).set_index("configuration")
    assert table["label"].to_dict() == {
        "model": "configured model",
        "best": "best configuration",
        "baseline": "constant guess (training mean)",
    }
    assert table["is_method"].to_dict() == {"model": True, "best": False, "baseline": False}
    assert table.loc["best", "noise_draws"] == 3
    assert table.loc["best", "description"].startswith("lightgbm, physics features, log M")
    assert table["feature_set_from_rest"].to_dict() == {
        "model": "paper72",
        "best": "physics",
        "baseline": "paper72",
    }
    assert table["calibration_groups_from_rest"].isna().all()


def test_the_cv_summary_is_the_mean_and_std_over_folds():
    rng = np.random.default_rng(3)
    rows = [
        {
            "dataset": "sim",
            "noise_level": level,
            "fold": fold,
            "parameter": parameter,
            "n_validation": 100,
            "mean_abs_apd_pct": rng.uniform(5, 25),
            "bias_apd_pct": rng.normal(0, 1),
        }
        for level in (0.05, 0.12)
        for fold in range(4)
        for parameter in metrics.PARAMETERS
    ]
    folds = pd.DataFrame(rows)
    summary = cv.cv_summary(folds)
    assert len(summary) == 2 * len(metrics.PARAMETERS) and set(summary["folds"]) == {4}
    assert set(summary["n_validation"]) == {400}
    sub = folds[(folds["noise_level"] == 0.12) & (folds["parameter"] == "com_x")]["mean_abs_apd_pct"]
    row = summary[(summary["noise_level"] == 0.12) & (summary["parameter"] == "com_x")].iloc[0]
    assert row["fold_mean_abs_apd_pct"] == pytest.approx(sub.mean())
    assert row["fold_std_abs_apd_pct"] == pytest.approx(sub.std(ddof=1))
    assert summary["parameter"].tolist()[: len(metrics.PARAMETERS)] == list(metrics.PARAMETERS)


@pytest.mark.workflow
def test_the_speed_checks_read_one_benchmark_of_every_job_the_run_plans(tmp_path):
    """benchmark_files (workflow/rules/common.smk) lists the jobs from the rules' keys, not from
    the DAG: on the tiny config it names exactly one benchmark per job of the dry run (the check
    rules and the report, which the speed checks do not time, aside)."""
    from _workflow import copy_workflow, snakemake

    work = copy_workflow(tmp_path / "work")
    dry = snakemake("-n", "--forceall", "--configfile", "config/test.yaml", cwd=work)
    assert dry.returncode == 0, dry.stderr[-3000:]
    text = dry.stdout + dry.stderr
    jobs = Counter(re.findall(r"^\s*(?:local)?rule (\w+):", text, flags=re.MULTILINE))
    speed_job = text[text.index("rule speed_checks:") :]
    inputs = speed_job.split("input:", 1)[1].split("\n", 1)[0].split(",")
    benchmarks = [p.strip() for p in inputs if p.strip().startswith("results/benchmarks/")]
    timed = Counter(speed.benchmark_rule(p) for p in benchmarks)
    report_stage = {"speed_checks", "ingest_summary", "accuracy_targets", "coverage_summary"}
    report_stage |= {"configurations", "cv_summary", "sim_to_real", "same_objects", "known_surface"}
    report_stage |= {"report", "all"}
    assert timed == Counter({rule: n for rule, n in jobs.items() if rule not in report_stage})
    assert len(set(benchmarks)) == len(benchmarks)


def test_a_coverage_target_without_bounds_is_met_inside_the_chance_band_of_its_test_pushes():
    """Issue 30: coverage is held to the binomial band chance alone spans on a row's pushes."""
    check_targets = targets.accuracy_targets
    goal = pd.DataFrame(
        [("sim", "paper", 0.05, "mass", "coverage_pct", np.nan, np.nan, "chance band")],
        columns=[
            "dataset",
            "protocol",
            "noise_level",
            "parameter",
            "metric",
            "target",
            "target_min",
            "source",
        ],
    )
    lo, hi = metrics.chance_band(400, 0.9)
    rows = []
    for measured in (lo - 1.0, (lo + hi) / 2, hi + 1.0):
        protocols = pd.DataFrame(
            [("sim", "paper", "best", 0.05, "mass", measured, 400)],
            columns=[
                "dataset",
                "protocol",
                "configuration",
                "noise_level",
                "parameter",
                "coverage_pct",
                "n_test",
            ],
        )
        rows.append(check_targets(goal, protocols, pd.DataFrame(), 0.9).iloc[0])
    assert [bool(r["met"]) for r in rows] == [False, True, False]
    assert rows[1]["target"] == pytest.approx(hi) and rows[1]["target_min"] == pytest.approx(lo)
    assert not any(bool(r["by_chance"]) for r in rows)
