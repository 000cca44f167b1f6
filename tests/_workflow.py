"""Run the workflow as a user would: a copy of its files, and `python -m snakemake` on it."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW_FILES = ("Snakefile", "workflow", "config", "resources", "envs", "profiles")


def copy_workflow(dest: Path) -> Path:
    """The workflow's files, copied to dest (no results, no .snakemake)."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES:
        source = ROOT / name
        (shutil.copytree if source.is_dir() else shutil.copy)(source, dest / name)
    return dest


def snakemake(*args: str, cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess:
    """`python -m snakemake ARGS` in cwd; targets must come before --configfile (it takes the rest)."""
    return subprocess.run(
        [sys.executable, "-m", "snakemake", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )
