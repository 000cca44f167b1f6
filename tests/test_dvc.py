"""DVC caches the expensive push stores: push, delete, pull, and Snakemake does not simulate again.

The stage outputs of the session's tiny run (config/test.yaml, tests/conftest.py) with dataset
sim_plates_dr's store built beside it (tiny_plates_dr), copied into a temp copy of the workflow with
the repo's dvc.yaml and .dvc/config; the remote is a local temp directory (`dvc remote modify
--local`). The stages' outs are checked against the jobs a dry run of the default config plans for
each store.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from _workflow import PLATES_DR_STORE, copy_workflow, product_digests, result_digests, snakemake

ROOT = Path(__file__).resolve().parents[1]
COPIED = (
    "Snakefile",
    "workflow",
    "src",
    "config",
    "resources",
    "envs",
    "dvc.yaml",
    ".dvcignore",
    ".gitignore",
)
TINY = ("--configfile", "config/test.yaml")  # last: --configfile takes every argument after it
# The run after the pull builds one table that reads both pulled stores (trained on the cubes,
# tested on the stand-in), and every prediction on the way, to stay quick; the dry runs plan the
# whole workflow (rule all, with the report and its benchmarks).
COMPARED = ("results/tables/cross_sim_to_mcube.csv",)
# and the plates' push status, a quick job that reads the pulled plates' store
PLATES_STATUS = "results/sim_plates_dr/status.csv"
STORES = ("results/sim/pushes.h5", "results/mcube/pushes.h5", PLATES_DR_STORE)
#: the dataset of each store, in STORES' order
STORE_DATASETS = ("sim", "mcube", "sim_plates_dr")
#: the rules of the stages' jobs (the stand-in's and sim_plates_dr's M-Cube-format jobs share
#: theirs): after a pull no job of any of them may run
EXPENSIVE_RULES = {
    "cube_grid",
    "push_profiles",
    "simulate",
    "merge_shards",
    "mcube_synthesize",
    "mcube_ingest",
    "mcube_merge",
}
ENV = {**os.environ, "DVC_NO_ANALYTICS": "1"}

pytestmark = pytest.mark.workflow


def _run(*cmd: str, cwd: Path, timeout: int = 120) -> subprocess.CompletedProcess:
    result = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=ENV)
    assert result.returncode == 0, f"{' '.join(cmd)}\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    return result


def _dvc(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return _run(sys.executable, "-m", "dvc", *args, cwd=cwd)


def _snakemake(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return _run(sys.executable, "-m", "snakemake", "--cores", "2", *args, cwd=cwd, timeout=600)


def _dry_run_jobs(text: str) -> list[dict]:
    """The jobs a `snakemake -n` output lists: each job's rule, and its input, output, benchmark
    and wildcards as lists (a field the job lacks is absent)."""
    jobs: list[dict] = []
    for line in text.splitlines():
        if head := re.match(r"^(?:local)?rule (\w+):$", line):
            jobs.append({"rule": head[1]})
        elif jobs and (field := re.match(r"^    (input|output|benchmark|wildcards): (.+)$", line)):
            jobs[-1][field[1]] = field[2].split(", ")
    return jobs


def _planned_jobs(work: Path) -> list[dict]:
    """The jobs `snakemake -n` would run (on the tiny config)."""
    dry = _snakemake("-n", *TINY, cwd=work)
    return _dry_run_jobs(dry.stdout + dry.stderr)


def _stage_outs() -> list[str]:
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    return [out for stage in stages.values() for out in stage["outs"]]


def _files(work: Path, outs: list[str]) -> list[Path]:
    paths = [work / out for out in outs]
    return sorted(f for p in paths for f in ([p] if p.is_file() else p.rglob("*")) if f.is_file())


@pytest.fixture(scope="module")
def round_trip(tiny_run, tiny_digests, tiny_plates_dr, tmp_path_factory) -> dict:
    """The tiny run's stage outputs; commit, push; delete results/, the cache and Snakemake's
    state; pull; dry-run; finish."""
    base = tmp_path_factory.mktemp("dvc")
    work, remote = base / "clone", base / "remote"
    work.mkdir()
    for name in COPIED:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, work / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        else:
            shutil.copy(source, work / name)
    (work / ".dvc").mkdir()
    shutil.copy(ROOT / ".dvc/config", work / ".dvc/config")
    # the real sample's store is read from files in git in a second, so DVC caches none of it:
    # without it the dry runs below plan only what a pull leaves to do; with sim_plates_dr, each
    # stage's store. The stages' params read config/config.yaml: make it the tiny config that ran
    tiny = work / "config/test.yaml"
    text = tiny.read_text()
    assert "datasets: [sim, mcube, mcube_real_sample]\n" in text
    datasets = f"datasets: [{', '.join(STORE_DATASETS)}]\n"
    tiny.write_text(text.replace("datasets: [sim, mcube, mcube_real_sample]\n", datasets))
    shutil.copy(tiny, work / "config/config.yaml")
    _run("git", "init", "-q", cwd=work)
    state: dict = {"work": work, "remote": remote}

    # 1. the stage outputs a Snakemake run of this config wrote: the session's tiny run's (its
    #    other datasets change no store) and sim_plates_dr's, as built; then record them in
    #    dvc.lock and the cache
    for source in _files(tiny_run, _stage_outs()):
        (work / source.relative_to(tiny_run)).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, work / source.relative_to(tiny_run))
    as_built = {**tiny_digests["products"], **tiny_plates_dr}
    assert product_digests(work, STORES) == {s: as_built[s] for s in STORES}
    state["first_outs"] = {str(f.relative_to(work)): f.read_bytes() for f in _files(work, _stage_outs())}
    _dvc("commit", "--force", cwd=work)
    state["status_after_commit"] = _dvc("status", cwd=work).stdout

    # 2. push to a local remote (the repo's remote name, url overridden in config.local)
    _dvc("remote", "modify", "--local", "shared", "url", str(remote), cwd=work)
    _dvc("push", cwd=work)
    state["remote_files"] = [f for f in remote.rglob("*") if f.is_file()]

    # 3. a fresh clone: no results/, no DVC cache, no Snakemake metadata (no Snakemake ran here)
    for name in ("results", ".dvc/cache"):
        shutil.rmtree(work / name)
    assert not (work / ".snakemake").exists()

    # 4. pull
    _dvc("pull", cwd=work)
    state["pulled"] = {str(f.relative_to(work)): f.read_bytes() for f in _files(work, _stage_outs())}
    state["status_after_pull"] = _dvc("status", cwd=work).stdout

    # 5. what Snakemake would run now; then again with the pulled files' mtimes in the worst order
    #    (stores oldest, everything else newer), since `dvc pull` writes them in no fixed order
    state["planned_after_pull"] = _planned_jobs(work)
    #    A pull comes after the checkout, so every pulled file stays newer than the newest
    #    checked-out file (copytree kept the repo's mtimes), as on a real fresh clone.
    pulled_files = sorted(_files(work, _stage_outs()), key=lambda f: str(f.relative_to(work)) not in STORES)
    pulled = set(pulled_files)
    checkout = max(f.stat().st_mtime for f in work.rglob("*") if f.is_file() and f not in pulled)
    for age, path in enumerate(pulled_files):
        stamp = checkout + 1 + age
        os.utime(path, (stamp, stamp))
    state["planned_any_mtime_order"] = _planned_jobs(work)

    # 6. finish the run
    state["second_run"] = _snakemake(*COMPARED, PLATES_STATUS, *TINY, cwd=work)
    state["second_hashes"] = result_digests(work)
    return state


def test_default_remote_is_a_directory_beside_the_clone():
    from dvc.repo import Repo

    with Repo(str(ROOT)) as repo:
        assert repo.config["core"]["remote"] == "shared"
        url = repo.config["remote"]["shared"]["url"]
    assert Path(url) == ROOT.parent / "pushinertia-dvc-remote"


def test_each_stage_runs_its_snakemake_target_and_depends_on_files_that_exist():
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    targets = {stage["cmd"].split()[-1]: stage for stage in stages.values()}
    assert set(targets) == set(STORES)
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for target, stage in targets.items():
        assert stage["cmd"] == f"snakemake --cores 2 {target}"
        assert target in stage["outs"]
        for dep in stage["deps"]:
            assert (ROOT / dep).exists(), dep  # a file, or a package folder
        for params in stage["params"]:
            for key in params["config/config.yaml"]:
                value = config
                for part in key.split("."):
                    value = value[part]  # KeyError names a key the config does not have


def _config_paths(source: str) -> set[str]:
    """The config keys a piece of common.smk or a rule reads: config["a"]["b"] as a.b, and
    MCUBE["x"] (config["mcube"]) as mcube.x."""
    paths = {".".join(re.findall(r'\["(\w+)"\]', m)) for m in re.findall(r'config((?:\["\w+"\])+)', source)}
    paths |= {f"mcube.{key}" for key in re.findall(r'MCUBE\["(\w+)"\]', source)}
    return paths


def _block(text: str, start: str) -> str:
    """The lines of text from the one starting with `start` to the next blank line."""
    lines = text.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith(start))
    end = next((i for i in range(first + 1, len(lines)) if not lines[i].strip()), len(lines))
    return "\n".join(lines[first:end])


def test_the_plate_stores_params_cover_every_config_key_their_reader_and_stand_in_read():
    """A setting of the M-Cube reader or of the stand-in's synthesis that DVC does not list
    would leave a pulled store stale after it changes: every key mcube_ingest_settings reads,
    and every key rule mcube_synthesize's params read (beside the dataset's own section), is
    a param of both plate stores (itself or a section above it)."""
    common = (ROOT / "workflow/rules/common.smk").read_text()
    mcube_rules = (ROOT / "workflow/rules/mcube.smk").read_text()
    read = _config_paths(_block(common, "def mcube_ingest_settings"))
    synthesize = _block(mcube_rules[mcube_rules.index("rule mcube_synthesize") :], "    params:")
    read |= _config_paths(synthesize)
    assert {"mcube.rate_hz", "features.windows", "mcube.tool_mass_kg"} <= read  # the parse works
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    for name in ("mcube_store", "sim_plates_dr_store"):
        listed = [key for params in stages[name]["params"] for key in params["config/config.yaml"]]
        uncovered = sorted(k for k in read if not any(k == p or k.startswith(p + ".") for p in listed))
        assert not uncovered, f"dvc.yaml {name} lacks params {uncovered}"


def test_commit_after_a_snakemake_run_leaves_dvc_up_to_date(round_trip):
    assert "Data and pipelines are up to date" in round_trip["status_after_commit"]


def test_push_uploads_every_store_to_the_remote(round_trip):
    sizes = sorted(f.stat().st_size for f in round_trip["remote_files"])
    for store in STORES:
        assert len(round_trip["first_outs"][store]) in sizes


def test_pull_restores_every_stage_output_byte_for_byte(round_trip):
    assert set(round_trip["pulled"]) == set(round_trip["first_outs"])
    assert round_trip["pulled"] == round_trip["first_outs"]
    assert "Data and pipelines are up to date" in round_trip["status_after_pull"]


@pytest.mark.parametrize("case", ["planned_after_pull", "planned_any_mtime_order"])
def test_snakemake_after_pull_neither_simulates_nor_ingests(round_trip, case):
    planned = round_trip[case]
    rules = {job["rule"] for job in planned}
    assert {"features", "train", "evaluate", "report"} <= rules  # the dry run was parsed
    assert rules.isdisjoint(EXPENSIVE_RULES), rules & EXPENSIVE_RULES
    # it plans the work on every pulled store: each store's dataset's features
    featured = {w for job in planned if job["rule"] == "features" for w in job["wildcards"]}
    assert {f"dataset={dataset}" for dataset in STORE_DATASETS} <= featured, featured


def test_run_after_pull_reproduces_the_tiny_runs_tables_and_predictions(round_trip, tiny_digests):
    first, second = tiny_digests["results"], round_trip["second_hashes"]
    assert set(COMPARED) <= set(second)
    assert any(name.startswith("results/evaluations/sim_to_mcube/") for name in second)
    assert set(second) <= set(first), sorted(set(second) - set(first))
    assert second == {name: first[name] for name in second}
    log = round_trip["second_run"].stdout + round_trip["second_run"].stderr
    assert not re.search(r"^\s*(?:local)?rule (?:simulate|merge_shards|mcube_\w+):", log, re.MULTILINE)
    # the plates' status was read from the pulled store, which holds usable pushes
    assert re.search(r"^\s*(?:local)?rule push_status:", log, re.MULTILINE)
    status = pd.read_csv(round_trip["work"] / PLATES_STATUS)
    assert set(status["dataset"]) == {"sim_plates_dr"}
    assert status.loc[status["status"] == "ok", "n_pushes"].sum() > 0


def _producers(jobs: list[dict]) -> dict[str, dict]:
    return {path: job for job in jobs for path in job.get("output", [])}


def _upstream(job: dict, producers: dict[str, dict]) -> list[dict]:
    """The job and every job it needs, from the files they read and write."""
    found, todo = [], [job]
    while todo:
        current = todo.pop()
        if not any(current is seen for seen in found):
            found.append(current)
            todo += [producers[path] for path in current.get("input", []) if path in producers]
    return found


def test_each_stage_caches_the_outputs_of_its_stores_job_and_every_upstream_benchmark(tmp_path):
    """outs: every output of the job that writes the store, and every benchmark of it and of the
    jobs upstream (a scattered rule's in its folder), as a dry run of the default config plans
    them from nothing; nothing else, the upstream intermediates least of all."""
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    work = copy_workflow(tmp_path / "work")
    dry = snakemake("--cores", "2", "-n", *STORES, cwd=work)
    assert dry.returncode == 0, dry.stderr[-3000:]
    jobs = _dry_run_jobs(dry.stdout + dry.stderr)
    producers = _producers(jobs)
    rules = set()
    for stage in stages.values():
        store = stage["cmd"].split()[-1]
        needed = _upstream(producers[store], producers)
        rules |= {job["rule"] for job in needed}
        expected = set(producers[store]["output"]) | {b for job in needed for b in job.get("benchmark", [])}
        outs = stage["outs"]
        covering = {
            path: [out for out in outs if path == out or path.startswith(out + "/")] for path in expected
        }
        assert not {path: found for path, found in covering.items() if len(found) != 1}, store
        assert not set(outs) - {found[0] for found in covering.values()}, store  # no other out
    # the stages cache exactly the expensive rules' jobs (every one of them for some store)
    assert rules == EXPENSIVE_RULES
