"""Push profiles: a straight, constant-speed pusher path from a start to an end point on the pushed face."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

from .grid import cube_grid


def push_profiles(
    start_fraction: list[float], end_fraction: list[float], speed_mps: list[float], length_m: float
) -> pd.DataFrame:
    """One row per profile: profile_id, start_fraction, end_fraction, speed_mps, length_m.

    Start and end are lateral contact offsets along the pushed face as a fraction of the half-edge
    a/2 (0 is the face centre), so one profile fits every cube size. The path runs from the start
    point to the end point shifted length_m along the path, so the push has the same length for
    every angle.
    """
    rows = list(itertools.product(start_fraction, end_fraction, speed_mps))
    profiles = pd.DataFrame(rows, columns=["start_fraction", "end_fraction", "speed_mps"])
    profiles.insert(0, "profile_id", np.arange(len(profiles), dtype=np.int64))
    profiles["length_m"] = float(length_m)
    return profiles


def push_plan(cubes: pd.DataFrame, profiles: pd.DataFrame) -> pd.DataFrame:
    """Every cube × profile pair, one row per push, with push_id = cube_id * n_profiles + profile_id.

    The id depends only on the grid, never on sharding, so a push's seed and data are the same
    whichever shard simulates it.
    """
    plan = cubes.merge(profiles, how="cross")
    plan.insert(0, "push_id", plan["cube_id"] * len(profiles) + plan["profile_id"])
    half = plan["edge_m"] / 2.0
    plan["start_m"] = plan["start_fraction"] * half
    plan["end_m"] = plan["end_fraction"] * half
    lateral = plan["end_m"] - plan["start_m"]
    if (np.abs(lateral) >= plan["length_m"]).any():
        raise ValueError("push_profiles.length_m must exceed the lateral travel |end - start| of every push")
    plan["push_angle_rad"] = np.arctan2(lateral, np.sqrt(plan["length_m"] ** 2 - lateral**2))
    return plan.sort_values("push_id").reset_index(drop=True)


def plan_sample(cube_grid_cfg: dict, push_profiles_cfg: dict, n_pushes: int, seed: int = 0) -> pd.DataFrame:
    """n_pushes of the plan of a config's cube_grid and push_profiles sections (at most all of
    it), drawn at random: the pushes the host's rate and the benchmarks are timed on."""
    g, p = cube_grid_cfg, push_profiles_cfg
    cubes = cube_grid(g["mass_kg"], g["friction"], g["edge_m"])
    table = push_profiles(p["start_fraction"], p["end_fraction"], p["speed_mps"], p["length_m"])
    plan = push_plan(cubes, table)
    return plan.sample(min(int(n_pushes), len(plan)), random_state=seed)


def shard_pushes(plan: pd.DataFrame, shard: int, n_shards: int) -> pd.DataFrame:
    """The pushes of one shard: contiguous, near-equal blocks of push ids.

    A push's data does not depend on its shard, so the blocks need not align with cubes.
    """
    if not 0 <= shard < n_shards:
        raise ValueError(f"shard {shard} is outside 0..{n_shards - 1}")
    blocks = np.array_split(np.arange(len(plan)), n_shards)
    return plan.iloc[blocks[shard]].reset_index(drop=True)
