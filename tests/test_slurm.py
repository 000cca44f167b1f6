"""The SLURM profile, for real: the tiny config's products built on a one-node SLURM cluster on this
host are byte-identical (tables and predictions) to a local build.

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
from _workflow import PRODUCTS, copy_workflow, result_digests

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


def _wait(process: subprocess.Popen, log: Path, what: str) -> str:
    try:
        process.wait(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        # SIGINT: Snakemake cancels its SLURM jobs (scancel) before it exits
        os.killpg(process.pid, signal.SIGINT)
        try:
            process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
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
def local_and_slurm_runs(slurm_cluster, tmp_path_factory) -> tuple[Path, Path, str]:
    """The tiny config's products built locally and through profiles/slurm, side by side."""
    base = tmp_path_factory.mktemp("slurm")
    local = copy_workflow(base / "local")
    cluster = copy_workflow(base / "cluster")
    # The cluster run mostly waits (submission, status checks), so both runs go at once.
    slurm_run = _start(
        "--profile",
        "profiles/slurm",
        "--workflow-profile",
        "none",
        *SLURM_TEST_ARGS,
        *PRODUCTS,
        *CONFIG,
        cwd=cluster,
        log=base / "cluster.log",
    )
    local_run = _start("--cores", "2", *PRODUCTS, *CONFIG, cwd=local, log=base / "local.log")
    _wait(local_run, base / "local.log", "the local run")
    log = _wait(slurm_run, base / "cluster.log", "the SLURM run")
    return local, cluster, log


def _outputs(work: Path) -> dict[str, str]:
    return result_digests(work)


def test_slurm_run_submits_every_job_to_slurm(local_and_slurm_runs):
    _, cluster, log = local_and_slurm_runs
    submitted = log.count("has been submitted with SLURM jobid")
    finished = [line for line in log.splitlines() if line.startswith("Finished jobid:")]
    rules = [line for line in finished if "(Rule: all)" not in line]
    assert rules, log[-4000:]
    assert submitted >= len(rules), log[-4000:]  # every job but `all` went through sbatch
    dry = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", *PRODUCTS, *CONFIG],
        cwd=cluster,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert "Nothing to be done" in dry.stdout + dry.stderr, dry.stdout + dry.stderr


def test_slurm_run_tables_and_predictions_equal_the_local_run(local_and_slurm_runs):
    local, cluster, _ = local_and_slurm_runs
    expected = _outputs(local)
    assert set(p for p in PRODUCTS if p.endswith(".csv")) <= set(expected)
    assert any(name.startswith("results/evaluations/sim_to_mcube/") for name in expected)
    got = _outputs(cluster)
    assert sorted(got) == sorted(expected)
    differ = [name for name in expected if got[name] != expected[name]]
    assert not differ, f"differ between the local and the SLURM run: {differ}"
