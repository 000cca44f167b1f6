"""Deterministic, resumable runs: a killed run finishes only what is missing, with the same result.

The resumed run's PRODUCTS are compared byte for byte with the session's tiny run
(tests/conftest.py), an unbroken run in another directory with another shard count: the one
comparison shows that two runs give byte-identical stores and tables (determinism), that the
shard count changes no push, and that resuming changes nothing. test_slurm compares another
unbroken run (the cubes' store and its predictions) with the tiny run too.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _workflow import PRODUCTS, copy_workflow, product_digests, snakemake

pytestmark = pytest.mark.workflow

TINY = ("--configfile", "config/test.yaml")


def _kill_during_simulation(work: Path, extra: tuple[str, ...]) -> set[str]:
    """Start a run and SIGKILL it (with its jobs) once a shard job has finished; the shards done.

    A shard counts as done once its benchmark is written (after the job's script ends) and
    Snakemake has had a moment to record it; a shard file alone may belong to a job that
    Snakemake has not yet seen finish, which --rerun-incomplete rightly runs again.
    """
    process = subprocess.Popen(
        [sys.executable, "-m", "snakemake", "--cores", "2", *PRODUCTS, *TINY, *extra],
        cwd=work,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    benchmarks = work / "results/benchmarks/simulate/sim"
    deadline = time.monotonic() + 300
    try:
        while time.monotonic() < deadline and process.poll() is None:
            if benchmarks.exists() and any(benchmarks.glob("*.tsv")):
                time.sleep(1.0)
                done = {p.stem for p in benchmarks.glob("*.tsv")}
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
                return done
            time.sleep(0.05)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    pytest.fail("the run ended before the kill: no shard had finished in time")


def test_run_killed_mid_simulation_resumes_only_the_missing_shards_byte_identical_to_an_unbroken_run(
    tiny_digests, tmp_path
):
    # Six shards instead of the tiny run's two: a push's data must not depend on the shard count,
    # and the kill has shards to miss. The tiny run (every default target) is the unbroken run.
    work = copy_workflow(tmp_path / "killed")
    six = work / "six_shards.yaml"
    six.write_text("simulate:\n  shards: 6\n")
    done = _kill_during_simulation(work, (str(six),))
    assert 0 < len(done) < 6, done
    # SIGKILL leaves Snakemake's lock behind: the documented resume is --unlock, then the run
    unlocked = snakemake("--unlock", *TINY, str(six), cwd=work)
    assert unlocked.returncode == 0, unlocked.stderr[-4000:]
    resumed = snakemake("--cores", "2", "--rerun-incomplete", *PRODUCTS, *TINY, str(six), cwd=work)
    assert resumed.returncode == 0, resumed.stderr[-4000:]
    log = resumed.stdout + resumed.stderr
    again = set(re.findall(r"output: results/sim/shards/(\S+)\.h5", log))
    assert again == {f"{k}-of-6" for k in range(1, 7)} - done, f"simulated again {again}, done {done}"
    assert product_digests(work) == tiny_digests["products"]
