"""The generated pages: docs/benchmarks.md from a run's benchmarks (bench/benchmarks.py) and
README.md's headline table from a run's protocol tables (bench/readme_table.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from _factories import make_store

from pushinertia import store

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

import benchmarks  # noqa: E402
import readme_table  # noqa: E402

#: Snakemake's benchmark columns
BENCH_COLUMNS = "s h:m:s max_rss max_vms max_uss max_pss io_in io_out mean_load cpu_time".split()


def write_benchmark(results: Path, relative: str, seconds: float, end: float, rss: float = 100.0) -> None:
    """One job's benchmark file, its modification time `end` (s since the epoch) as Snakemake
    leaves it when the job ends."""
    path = results / "benchmarks" / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    row = [seconds, "0:00:00", rss, 0, 0, 0, 0, 0, 50, 0.9 * seconds]
    pd.DataFrame([row], columns=BENCH_COLUMNS).to_csv(path, sep="\t", index=False)
    os.utime(path, (end, end))


@pytest.fixture
def bench_results(tmp_path) -> Path:
    """A run of five jobs on 2 cores: two simulation shards of 20 pushes in all, a merge, two trains."""
    results = tmp_path / "results"
    t0 = 1_800_000_000.0
    write_benchmark(results, "simulate/sim/0-of-2.tsv", 4.0, t0 + 4)
    write_benchmark(results, "simulate/sim/1-of-2.tsv", 6.0, t0 + 6)
    write_benchmark(results, "merge_shards/sim.tsv", 2.0, t0 + 8, rss=300.0)
    write_benchmark(results, "train/sim_model_noise0.05.tsv", 10.0, t0 + 18)
    write_benchmark(results, "train/sim_best_noise0.05.tsv", 8.0, t0 + 16)
    store.write_store(results / "sim" / "pushes.h5", make_store(range(20)))
    return results


def test_the_runs_span_runs_from_the_first_jobs_start_to_the_last_jobs_end(bench_results):
    jobs = benchmarks.benchmark_jobs(sorted(str(p) for p in (bench_results / "benchmarks").glob("**/*.tsv")))
    span = benchmarks.run_span(jobs, cores=2)
    # first start: t0 + 0 (both shards), last end: t0 + 18
    assert span["span_min"] == pytest.approx(18 / 60)
    assert span["core_s"] == pytest.approx(30.0)
    assert span["bound_min"] == pytest.approx(15 / 60)
    assert span["busy_pct"] == pytest.approx(100 * 15 / 18)


def test_the_simulation_rate_is_the_stores_pushes_over_the_shards_summed_wall_time(bench_results):
    jobs = benchmarks.benchmark_jobs(sorted(str(p) for p in (bench_results / "benchmarks").glob("**/*.tsv")))
    (rate,) = benchmarks.simulation_rates(bench_results, jobs, cores=2)
    assert (rate["pushes"], rate["shards"], rate["wall_s"]) == (20, 2, 10.0)
    assert rate["per_job"] == pytest.approx(2.0)
    assert rate["on_cores"] == pytest.approx(4.0)


def test_the_page_states_the_hosts_one_job_rate_where_the_run_measured_it(bench_results):
    without = "\n".join(benchmarks.summary_lines(bench_results, 2))
    assert "one-job rate" not in without and "2.0 pushes/s per job" in without
    row = {"engine": "pybullet", "pushes": 200, "seconds": 5.0, "pushes_per_s": 40.0}
    pd.DataFrame([row]).to_csv(bench_results / "host_rate.csv", index=False)
    page = "\n".join(benchmarks.summary_lines(bench_results, 2))
    assert "the host's one-job rate (rule host_rate, 200 pushes timed alone): 40.0 pushes/s" in page


def test_the_rule_table_gives_jobs_summed_and_median_seconds_and_peak_memory(bench_results):
    jobs = benchmarks.benchmark_jobs(sorted(str(p) for p in (bench_results / "benchmarks").glob("**/*.tsv")))
    table = benchmarks.rule_table(jobs).set_index("rule")
    assert table.at["simulate", "jobs"] == 2
    assert table.at["simulate", "wall_s"] == pytest.approx(10.0)
    assert table.at["simulate", "median_s"] == pytest.approx(5.0)
    assert table.at["train", "median_s"] == pytest.approx(9.0)
    assert table.at["merge_shards", "max_rss_mb"] == pytest.approx(300.0)


def test_the_markdown_page_names_its_commit_and_holds_every_rule_and_estimator(bench_results, tmp_path):
    page = tmp_path / "docs" / "benchmarks.md"
    run = [sys.executable, str(ROOT / "bench" / "benchmarks.py"), str(bench_results)]
    subprocess.run([*run, "--markdown", str(page), "--commit", "abc1234"], check=True, capture_output=True)
    text = page.read_text(encoding="utf-8")
    assert text.startswith("# Measurements of one run\n")
    assert "commit `abc1234`" in text
    assert "| first job's start to last job's end (min) | 0.3 |" in text
    rate = "sim: 20 pushes in 10 s of shard wall time (2 jobs): 2.0 pushes/s per job, about 4.0 pushes/s"
    assert rate in text
    for rule in ("simulate", "merge_shards", "train"):
        assert f"\n| {rule} | " in text
    assert "| sim_model_noise0.05 | 10.0 | 100 |" in text
    # the same run gives the same page
    assert benchmarks.markdown_page(bench_results, 2, "abc1234") == text


def write_protocols(results: Path, dataset: str) -> None:
    """A protocols table as rule comparison_table writes it: mass |APD| per configuration is
    10 (model), 2 (best), 60 (constant) on the paper split and one more on heldout_objects."""
    rows = []
    base = {"model": 10.0, "best": 2.0, "baseline": 60.0}
    for k, protocol in enumerate(("paper", "heldout_objects")):
        for configuration, apd in base.items():
            for noise in (0.05, 0.12):
                for parameter in ("mass", "inertia", "com_x", "com_y", "friction"):
                    rows.append(
                        {
                            "protocol": protocol,
                            "configuration": configuration,
                            "dataset": dataset,
                            "noise_level": noise,
                            "parameter": parameter,
                            "n_test": 100,
                            "mean_abs_apd_pct": apd + k + (50 if noise > 0.1 else 0),
                            "std_abs_apd_pct": 1.0,
                            "bias_apd_pct": 0.0,
                            "mae": 0.5 if parameter == "com_y" else 0.01,
                            "mae_unit": "mm",
                            "offcentre_abs_apd_pct": apd,
                            "coverage_pct": 90.0,
                            "mean_width": 0.1,
                            "fit_s": 1.0,
                        }
                    )
    path = results / "tables" / f"{dataset}_protocols.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(path, index=False)


def test_the_headline_table_reads_model_best_and_constant_at_the_lowest_noise_beside_the_paper(tmp_path):
    results = tmp_path / "results"
    write_protocols(results, "sim")
    write_protocols(results, "mcube")
    (results / "mcube" / "synthetic").mkdir(parents=True)  # mcube_synthesize's stand-in
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    sheet = pd.read_csv(ROOT / "config" / "datasets.tsv", sep="\t")
    lines, level = readme_table.headline_table(results, paper, sheet)
    assert level == pytest.approx(0.05)
    assert lines[0].startswith("| dataset | protocol | Mass | Inertia |")
    table1 = paper[(paper["table"] == "table1") & (paper["parameter"] == "mass")]["mean_abs_apd_pct"].item()
    assert any(line.startswith("| sim | the paper's MORRF") and f"| {table1:.2f} |" in line for line in lines)
    assert "| sim | paper | 10.00 / 2.00 / 60.00 |" in "\n".join(lines)
    assert "| sim | heldout_objects | 11.00 / 3.00 / 61.00 |" in "\n".join(lines)
    assert "| mcube (stand-in) | paper | 10.00 / 2.00 / 60.00 |" in "\n".join(lines)
    # every row has the header's cells, and the sheet's order puts sim first
    assert len({line.count("|") for line in lines}) == 1
    assert lines[2].startswith("| sim |") and lines[-1].startswith("| mcube (stand-in) |")


def test_the_readme_block_is_rewritten_between_its_markers_and_nothing_else_moves(tmp_path):
    results = tmp_path / "results"
    write_protocols(results, "sim")
    readme = tmp_path / "README.md"
    readme.write_text(f"# title\n\nbefore\n{readme_table.START}\nold table\n{readme_table.END}\nafter\n")
    run = [sys.executable, str(ROOT / "bench" / "readme_table.py"), str(results), "--readme", str(readme)]
    subprocess.run([*run, "--commit", "abc1234"], check=True, capture_output=True)
    text = readme.read_text()
    assert text.startswith(f"# title\n\nbefore\n{readme_table.START}\n")
    assert text.endswith(f"{readme_table.END}\nafter\n")
    assert "old table" not in text and "commit `abc1234`" in text
    assert "| sim | paper | 10.00 / 2.00 / 60.00 |" in text


def test_a_readme_without_its_markers_is_refused(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# no markers\n")
    with pytest.raises(SystemExit, match="results-table:start"):
        readme_table.rewrite(readme, ["| a |"])


def test_the_readme_holds_one_results_block_with_a_table_and_the_ci_test_command():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    starts = [i for i, line in enumerate(lines) if line.strip() == readme_table.START]
    ends = [i for i, line in enumerate(lines) if line.strip() == readme_table.END]
    assert len(starts) == 1 and len(ends) == 1 and starts[0] < ends[0]
    inside = lines[starts[0] + 1 : ends[0]]
    assert any(line.startswith("| dataset | protocol |") for line in inside)
    # .ci/run reads the fenced line after the marker
    marker = lines.index("<!-- test-command -->")
    assert lines[marker + 1] == "```bash"
    assert lines[marker + 2] == (
        "bash tests/slurm/install.sh && python3 -m venv .venv && . .venv/bin/activate "
        "&& pip install -e '.[test]' && python -m pytest"
    )
    assert len(lines) <= 200


def test_the_readme_block_opens_with_sim_to_real_where_the_run_tested_on_real_recordings(tmp_path):
    results = tmp_path / "results"
    write_protocols(results, "sim")
    (results / "checks").mkdir(parents=True)
    rows = []
    for configuration, apd in (("model", 50.0), ("best", 20.0), ("baseline", 22.0)):
        for parameter, column, value in (("mass", "mean_abs_apd_pct", apd), ("com_y", "mae", 6.0)):
            rows.append(
                {
                    "tests_on": "real",
                    "trains_on": "sim",
                    "configuration": configuration,
                    "parameter": parameter,
                    "n_test": 41,
                    "n_files": 58,
                    "n_justified": 12,
                    column: value,
                }
            )
    rows.append(
        {
            "tests_on": "real",
            "trains_on": "sim",
            "configuration": "model",
            "parameter": "files",
            "n_files": 58,
        }
    )
    from pushinertia.checks.transfer import COLUMNS

    pd.DataFrame(rows).reindex(columns=COLUMNS).to_csv(results / "checks" / "sim_to_real.csv", index=False)
    lines = readme_table.block(results, "abc1234")
    text = "\n".join(lines)
    assert (
        text.startswith("**Sim → real**")
        and "| real (41 of 58 files, 12 rejections justified) | sim | 50.00 / 20.00 / 22.00 |" in text
    )
    assert "| 6.00 / 6.00 / 6.00 |" in text
    assert text.index("Sim → real") < text.index("| sim | paper |")
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    mass = paper[(paper["table"] == "table2") & (paper["parameter"] == "mass")]["mean_abs_apd_pct"].item()
    assert f"{mass:.2f} /" in text
    (results / "checks" / "sim_to_real.csv").unlink()
    sheet = pd.read_csv(ROOT / "config" / "datasets.tsv", sep="\t")
    assert readme_table.transfer_table(results, sheet) == []


def test_only_a_stand_in_for_a_real_dataset_is_labelled_stand_in(tmp_path):
    """mcube_synthesize writes both the M-Cube stand-in and the simulated plates (sim_plates_dr):
    only the first takes a real dataset's place (its sheet row names a source_config)."""
    results = tmp_path / "results"
    for dataset in ("mcube", "sim_plates_dr"):
        write_protocols(results, dataset)
        (results / dataset / "synthetic").mkdir(parents=True)
    paper = pd.read_csv(ROOT / "resources" / "paper_results.csv")
    sheet = pd.read_csv(ROOT / "config" / "datasets.tsv", sep="\t")
    text = "\n".join(readme_table.headline_table(results, paper, sheet)[0])
    assert "| mcube (stand-in) | paper |" in text
    assert "| sim_plates_dr | paper |" in text and "sim_plates_dr (stand-in)" not in text
    # a real copy (no synthetic/ folder) of the real-capable dataset is not a stand-in either
    (results / "mcube" / "synthetic").rmdir()
    text = "\n".join(readme_table.headline_table(results, paper, sheet)[0])
    assert "| mcube | paper |" in text and "(stand-in)" not in text
