"""Stages of workflow/rules/simulate.smk."""

from __future__ import annotations

import pandas as pd

from .. import grid, profiles, simulate, store
from . import log, read_csv


def cube_grid(
    out_csv: str, mass_kg: dict, friction: dict, edge_m: dict, insert: dict | None = None, seed: int = 0
) -> None:
    cubes = grid.cube_grid(mass_kg, friction, edge_m, insert=dict(insert) if insert else None, seed=seed)
    cubes.to_csv(out_csv, index=False)
    log.info("%d cubes", len(cubes))


def push_profiles(out_csv: str, start_fraction, end_fraction, speed_mps, length_m: float) -> None:
    table = profiles.push_profiles(start_fraction, end_fraction, speed_mps, length_m)
    table.to_csv(out_csv, index=False)
    log.info("%d push profiles", len(table))


def simulate_shard(
    cubes_csv: str,
    profiles_csv: str,
    out_h5: str,
    shard: int,
    n_shards: int,
    simulate_cfg: dict,
    contact_force_n: float,
    seed: int,
    dataset: str = "sim",
) -> None:
    plan = profiles.push_plan(read_csv(cubes_csv, "cube grid"), read_csv(profiles_csv, "push profiles"))
    part = profiles.shard_pushes(plan, shard, n_shards)
    log.info("shard %d of %d: %d of %d pushes", shard + 1, n_shards, len(part), len(plan))
    params = simulate.SimParams.from_config(simulate_cfg, contact_force_n)
    pushes, recordings = simulate.simulate_pushes(part, params, seed, dataset=dataset)
    attrs = {"dataset": dataset, "engine": params.engine}
    store.write_store(out_h5, store.from_recordings(pushes, recordings, attrs))
    log.info("status counts: %s", pushes["status"].value_counts().to_dict())


def merge_shards(shard_h5s: list[str], out_h5: str) -> None:
    """Merge shard stores on disk (one shard in memory at a time)."""
    n = store.merge_store_files(shard_h5s, out_h5)
    log.info("merged %d shards, %d pushes", len(shard_h5s), n)


def engine_checks(out_csv: str, simulate_cfg: dict, contact_force_n: float) -> None:
    """Both engines against the quasi-static model (engine_checks), for the report."""
    from ..engine_checks import engine_checks as measure

    table = measure(simulate.SimParams.from_config(simulate_cfg, contact_force_n))
    table.to_csv(out_csv, index=False)
    log.info("engine checks: %d of %d met", int(table["meets"].sum()), len(table))


def host_rate(
    out_csv: str,
    cube_grid: dict,
    push_profiles: dict,
    simulate_cfg: dict,
    contact_force_n: float,
    n_pushes: int,
    seed: int,
) -> None:
    """The host's one-job simulation rate (simulate.one_job_rate) on n_pushes drawn from the
    config's plan (its cube grid × push profiles, built here from the config: reading the
    run's cubes.csv would make a pulled store's upstream look newer than it)."""
    sample = profiles.plan_sample(cube_grid, push_profiles, n_pushes, seed)
    row = simulate.one_job_rate(sample, simulate.SimParams.from_config(simulate_cfg, contact_force_n))
    pd.DataFrame([row]).to_csv(out_csv, index=False)
    log.info(
        "one job alone: %d pushes in %.2f s, %.1f pushes/s",
        row["pushes"],
        row["seconds"],
        row["pushes_per_s"],
    )
