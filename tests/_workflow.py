"""Run the workflow as a user would: a copy of its files, and `python -m snakemake` on it."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the package as pip installs it (pyproject.toml names README.md as its readme)
PACKAGE_FILES = ("pyproject.toml", "README.md", "src")
#: the workflow's files; src/ holds the M-Cube tables the rules read (src/pushinertia/data), and
#: with pyproject.toml the copy is installable, as envs/pushinertia.post-deploy.sh needs
WORKFLOW_FILES = ("Snakefile", "workflow", "config", "resources", "envs", "profiles", *PACKAGE_FILES)
#: left out of every copy: caches and build products of the checkout
_IGNORED = shutil.ignore_patterns("__pycache__", "*.egg-info", "build", ".pytest_cache", ".ruff_cache")
#: every product a user reads: both stores, the method's tables and predictions of each protocol
#: kind. The reliability run builds only these (a third of the tiny run's jobs) and compares them
#: with the session's tiny run (tests/conftest.py), whose default targets include them all.
PRODUCTS = (
    "results/sim/pushes.h5",
    "results/mcube/pushes.h5",
    "results/tables/table1.csv",
    "results/tables/table2.csv",
    "results/tables/cross_sim_to_mcube.csv",
    "results/evaluations/sim/paper/model/noise0.05.csv",
    "results/evaluations/mcube/paper/best/noise0.12.csv",
    "results/evaluations/sim/heldout_objects/best/noise0.05.csv",
)

#: the tiny run's datasets and sim_plates_dr, the domain-randomised plates, which config/test.yaml
#: leaves out (the tiny run would take about twice as long); its store, built by tiny_plates_dr
PLATES_DR_DATASETS = "datasets=[sim,mcube,mcube_real_sample,sim_plates_dr]"
PLATES_DR_STORE = "results/sim_plates_dr/pushes.h5"


def copy_workflow(dest: Path, names: tuple[str, ...] = WORKFLOW_FILES) -> Path:
    """The workflow's files (or `names` of the checkout), copied to dest (no results, no .snakemake)."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in names:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, dest / name, ignore=_IGNORED)
        else:
            shutil.copy(source, dest / name)
    return dest


def copy_package(dest: Path) -> Path:
    """What pip needs to build pushinertia, copied to dest, so a build writes nothing into the checkout."""
    return copy_workflow(dest, PACKAGE_FILES)


def snakemake(*args: str, cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess:
    """`python -m snakemake ARGS` in cwd; targets must come before --configfile (it takes the rest)."""
    return subprocess.run(
        [sys.executable, "-m", "snakemake", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )


def product_digests(work: Path, paths: tuple[str, ...] = PRODUCTS) -> dict[str, str]:
    """sha256 of every PRODUCTS file (or of `paths`) of a run, byte for byte."""
    import hashlib

    return {p: hashlib.sha256((work / p).read_bytes()).hexdigest() for p in paths}


#: columns that hold measured times: they differ from run to run by nature
TIMING_COLUMNS = ("fit_s",)


def result_digests(work: Path) -> dict[str, str]:
    """sha256 of every table and prediction file a run writes, timing columns left out."""
    import hashlib

    import pandas as pd

    files = sorted((work / "results/tables").glob("*.csv")) + sorted(
        p for p in (work / "results/evaluations").rglob("*.csv") if not p.name.endswith("_fits.csv")
    )
    digests = {}
    for path in files:
        data = path.read_bytes()
        header = data.split(b"\n", 1)[0].decode()
        if any(column in header.split(",") for column in TIMING_COLUMNS):
            frame = pd.read_csv(path)
            data = frame.drop(columns=[c for c in TIMING_COLUMNS if c in frame]).to_csv(index=False).encode()
        digests[str(path.relative_to(work))] = hashlib.sha256(data).hexdigest()
    return digests
