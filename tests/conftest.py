"""Shared fixtures: one-row push plans, cached short simulated pushes, and the tiny workflow run."""

from __future__ import annotations

import functools
from pathlib import Path

import pandas as pd
import pytest
from _workflow import (
    PLATES_DR_DATASETS,
    PLATES_DR_STORE,
    copy_workflow,
    product_digests,
    result_digests,
    snakemake,
)

from pushinertia import signals, simulate


def make_push(
    mass_kg: float = 1.0,
    friction: float = 0.4,
    edge_m: float = 0.1,
    start_m: float = 0.0,
    end_m: float | None = None,
    length_m: float = 0.05,
    speed_mps: float = 0.05,
    **insert: float,
) -> pd.Series:
    """One plan row for simulate.simulate_push; a straight push along +x unless end_m differs.

    insert: the columns of a cube with an insert (com_x_m, com_y_m, insert_fraction, ...).
    """
    return pd.Series(
        {
            "edge_m": edge_m,
            "mass_kg": mass_kg,
            "friction": friction,
            "start_m": start_m,
            "end_m": start_m if end_m is None else end_m,
            "length_m": length_m,
            "speed_mps": speed_mps,
        }
        | insert
    )


@functools.cache
def _simulated(params: simulate.SimParams, push_items: tuple):
    push = pd.Series(dict(push_items))
    with simulate.open_world(params) as world:
        recording, info = simulate.simulate_push(world, push)
    for values in recording.values():
        values.setflags(write=False)  # cached and shared between tests: read-only
    derived = (
        signals.derive_signals(recording, face_angle_rad=info["face_angle_rad"])
        if len(recording["t_s"])
        else None
    )
    return recording, info, derived


@pytest.fixture(scope="session")
def simulated():
    """simulated(params=None, **push) -> (recording, info, signals or None), cached per push.

    The arrays are read-only: copy before changing them.
    """

    def run(params: simulate.SimParams | None = None, **push):
        row = make_push(**push)
        recording, info, derived = _simulated(params or simulate.SimParams(), tuple(row.items()))
        return recording, dict(info), derived

    return run


@pytest.fixture
def push_row():
    """The make_push factory, for tests that call simulate_push themselves."""
    return make_push


#: the tiny run's digests as tiny_run built them, by its path
_AS_BUILT: dict[Path, dict[str, dict[str, str]]] = {}


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> Path:
    """A copy of the workflow run on config/test.yaml, as `snakemake --cores 2` would run it.

    One per session: test_workflow reads it, test_reliability and test_slurm compare their runs
    with it (tiny_digests), test_dvc caches its push stores.
    """
    work = copy_workflow(tmp_path_factory.mktemp("tiny"))
    result = snakemake("--cores", "2", "--configfile", "config/test.yaml", cwd=work)
    assert result.returncode == 0, result.stderr[-4000:]
    _AS_BUILT[work] = {"products": product_digests(work), "results": result_digests(work)}
    return work


@pytest.fixture(scope="session")
def tiny_plates_dr(tiny_run) -> dict[str, str]:
    """Dataset sim_plates_dr's push store built in the tiny run (132 pushes, seconds), and its
    digest as built (product_digests): test_dvc caches it, test_workflow's extra run builds on it.
    """
    configs = ("--config", PLATES_DR_DATASETS, "--configfile", "config/test.yaml")
    result = snakemake("--cores", "2", PLATES_DR_STORE, *configs, cwd=tiny_run)
    assert result.returncode == 0, result.stderr[-4000:]
    return product_digests(tiny_run, (PLATES_DR_STORE,))


@pytest.fixture(scope="session")
def tiny_digests(tiny_run) -> dict[str, dict[str, str]]:
    """The tiny run's "products" (product_digests) and "results" (result_digests), as built.

    Taken before any test reads the run: test_workflow's later tests add outputs to it, and the
    comparisons must not depend on the modules' order.
    """
    return _AS_BUILT[tiny_run]


def pytest_collection_modifyitems(items):
    """A test that reads the tiny workflow run (directly or through another fixture) is a
    `workflow` test, so `-m "not workflow"` leaves out every test that builds it."""
    for item in items:
        if "tiny_run" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.workflow)
