"""The SLURM profile, for real: one of the tiny config's predictions built on a one-node SLURM
cluster on this host, every job on the way submitted with sbatch, is byte-identical (the cubes'
store and every prediction file the cluster run writes) to the same files of the session's local
tiny run (tests/conftest.py).

The cluster (munged, slurmctld, slurmd) is brought up by tests/slurm/start.sh, which needs root
and the Debian packages `slurm-wlm munge`; if it cannot bring the node up, the test fails with
the script's output (it is never skipped).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from _workflow import copy_workflow, product_digests, result_digests

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "tests/slurm"
TIMEOUT_S = 1800
# Test-only settings on top of profiles/slurm. The test cluster has no accounting database, so
# sacct (the plugin's default status check) cannot see the jobs: ask squeue (slurm.conf keeps
# finished jobs for MinJobAge=600 s). The first status check comes after 2 s instead of 40 s.
SLURM_TEST_ARGS = (
    "--slurm-status-command",
    "squeue",
    "--slurm-init-seconds-before-status-checks",
    "2",
)
CONFIG = ("--configfile", "config/test.yaml")  # last: --configfile takes every argument after it
# What the cluster builds: the configured model's paper-protocol predictions on the cubes, 9 jobs
# (grid, profiles, two simulate shards, merge, features, split, folds, and the two-thread train),
# every kind of job the profile must size (sharded, single- and multi-thread) in a quarter of the
# workflow's PRODUCTS. Each job pays sbatch, status checks and a Snakemake start on the node; the
# stores' and tables' determinism over PRODUCTS is test_reliability's.
TARGETS = ("results/sim/pushes.h5", "results/evaluations/sim/paper/model/noise0.05.csv")

pytestmark = [pytest.mark.slurm, pytest.mark.workflow]


def _start(*args: str, cwd: Path, log: Path) -> subprocess.Popen:
    out = log.open("w")
    return subprocess.Popen(
        [sys.executable, "-m", "snakemake", *args],
        cwd=cwd,
        stdout=out,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )


def _stop(process: subprocess.Popen) -> None:
    # SIGINT: Snakemake cancels its SLURM jobs (scancel) before it exits
    os.killpg(process.pid, signal.SIGINT)
    try:
        process.wait(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def _wait(process: subprocess.Popen, log: Path, what: str) -> str:
    try:
        process.wait(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        _stop(process)
        pytest.fail(f"{what} did not finish in {TIMEOUT_S} s:\n{log.read_text()[-6000:]}")
    text = log.read_text()
    assert process.returncode == 0, f"{what} failed ({process.returncode}):\n{text[-6000:]}"
    return text


def _script(name: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["bash", str(SCRIPTS / name), *args],
        capture_output=True,
        text=True,
        timeout=180,
    )


def _cluster_is_up() -> bool:
    pidfile = Path("/run/slurm-pushinertia/slurmctld.pid")
    try:
        os.kill(int(pidfile.read_text()), 0)
    except (OSError, ValueError):
        return False
    return True


@pytest.fixture(scope="module")
def slurm_cluster():
    """A one-node SLURM cluster on localhost; stopped afterwards unless it was already up."""
    was_up = _cluster_is_up()
    started = _script("start.sh")
    if started.returncode != 0:
        pytest.fail(
            "could not bring up the local SLURM node with tests/slurm/start.sh "
            f"(exit {started.returncode}):\n{started.stdout}\n{started.stderr}",
            pytrace=False,
        )
    yield started.stdout
    if not was_up:
        stopped = _script("stop.sh")
        assert stopped.returncode == 0, stopped.stdout + stopped.stderr


@pytest.fixture(scope="module")
def slurm_run(slurm_cluster, request, tmp_path_factory) -> tuple[Path, str]:
    """TARGETS of the tiny config built through profiles/slurm: the copy and the run's log."""
    base = tmp_path_factory.mktemp("slurm")
    cluster = copy_workflow(base / "cluster")
    process = _start(
        "--profile",
        "profiles/slurm",
        "--workflow-profile",
        "none",
        *SLURM_TEST_ARGS,
        *TARGETS,
        *CONFIG,
        cwd=cluster,
        log=base / "cluster.log",
    )
    # The cluster run mostly waits (submission, status checks): if this session has not built
    # the tiny run yet, it is built meanwhile.
    try:
        request.getfixturevalue("tiny_digests")
    except BaseException:
        _stop(process)
        raise
    log = _wait(process, base / "cluster.log", "the SLURM run")
    return cluster, log


def test_slurm_run_submits_every_job_to_slurm(slurm_run):
    cluster, log = slurm_run
    submitted = log.count("has been submitted with SLURM jobid")
    finished = [line for line in log.splitlines() if line.startswith("Finished jobid:")]
    rules = [line for line in finished if "(Rule: all)" not in line]
    assert rules, log[-4000:]
    assert submitted >= len(rules), log[-4000:]  # every job but `all` went through sbatch
    dry = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", *TARGETS, *CONFIG],
        cwd=cluster,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert "Nothing to be done" in dry.stdout + dry.stderr, dry.stdout + dry.stderr


def test_slurm_run_store_and_predictions_equal_the_tiny_run(slurm_run, tiny_digests):
    cluster, _ = slurm_run
    store = TARGETS[0]
    assert product_digests(cluster, (store,))[store] == tiny_digests["products"][store]
    got = result_digests(cluster)
    assert set(p for p in TARGETS if p.endswith(".csv")) <= set(got)
    # the tiny run builds every default target, more than TARGETS: compare the files the
    # cluster run wrote, each of which the tiny run must have too
    expected = tiny_digests["results"]
    missing = sorted(set(got) - set(expected))
    assert not missing, f"written by the SLURM run, not by the tiny run: {missing}"
    differ = [name for name in got if got[name] != expected[name]]
    assert not differ, f"differ between the tiny run and the SLURM run: {differ}"
