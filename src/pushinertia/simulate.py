"""The simulated cube datasets: every push of a cube-grid plan, pushed in an engine, as a store.

Each plan row (profiles.push_plan) becomes an engine-neutral push plan (engines.cube_plan): the
cube at the origin with yaw 0, its -x face pushed by a small rigid sphere tip, position-controlled
like a stiff robot. The face frame (x = inward normal, y along the face) starts aligned with the
world frame, and the face angle in the object frame is 0. The engine (simulate.engine, one of
engines.ENGINES) steps it; engines.finish_push records it as real instruments would.
"""

from __future__ import annotations

import logging
import time

import numpy as np
import pandas as pd

from .engines import ENGINES, Cube, SimParams, World, cube_plan, finish_push, open_world

log = logging.getLogger(__name__)

__all__ = [
    "ENGINES",
    "Cube",
    "SimParams",
    "one_job_rate",
    "open_world",
    "push_seed",
    "simulate_push",
    "simulate_pushes",
]


def simulate_push(world: World, push: pd.Series) -> tuple[dict[str, np.ndarray], dict]:
    """Simulate one push of the plan in the world's engine; returns the recording (store sample
    columns) and its info.

    info holds the status, the targets rx_m, ry_m (r = CoM − first contact, face frame) and t0_s.
    The recording starts at the first sample whose F/T force exceeds contact_force_n, as a robot
    that starts logging on contact would.
    """
    plan = cube_plan(push, world.params)
    return finish_push(world.push(plan), world.params, plan.body)


def push_seed(seed: int, push_id: int) -> int:
    """A push's own seed, from the run seed and its id only (never its shard)."""
    return int(np.random.SeedSequence([seed, push_id]).generate_state(1)[0])


def one_job_rate(plan: pd.DataFrame, params: SimParams) -> dict:
    """How fast this process simulates the pushes of `plan`, timed over the pushes alone (the
    world opened first, nothing written): engine, pushes, seconds and pushes_per_s. Run with
    nothing beside it, it is the host's one-job rate (bench/cores.py's "one job alone")."""
    if not len(plan):
        raise ValueError("no push to time the host's rate on")
    with open_world(params) as world:
        began = time.perf_counter()
        for _, push in plan.iterrows():
            simulate_push(world, push)
        seconds = time.perf_counter() - began
    return {
        "engine": params.engine,
        "pushes": len(plan),
        "seconds": seconds,
        "pushes_per_s": len(plan) / seconds,
    }


def simulate_pushes(plan: pd.DataFrame, params: SimParams, seed: int, dataset: str = "sim"):
    """Simulate every push of `plan`; returns (metadata frame in store schema, recordings).

    Logs progress (pushes done of total, and the rate) about every 10% of the shard.
    """
    recordings, infos = [], []
    began = time.perf_counter()
    every = max(1, len(plan) // 10)
    with open_world(params) as world:
        for i, (_, push) in enumerate(plan.iterrows(), start=1):
            recording, info = simulate_push(world, push)
            recordings.append(recording)
            infos.append(info)
            if i % every == 0 or i == len(plan):
                elapsed = time.perf_counter() - began
                log.info("simulated %d/%d pushes, %.1f pushes/s", i, len(plan), i / max(elapsed, 1e-9))
    info = pd.DataFrame(infos)
    pushes = pd.DataFrame(
        {
            "push_id": plan["push_id"].to_numpy(),
            "dataset": dataset,
            "engine": params.engine,
            "object": [f"cube{int(c):03d}" for c in plan["cube_id"]],
            "shape": "cube",
            "surface": [f"μ={m:.2f}" for m in plan["friction"]],
            "friction": plan["friction"].to_numpy(),
            "mass_kg": plan["mass_kg"].to_numpy(),
            "izz_kgm2": plan["izz_kgm2"].to_numpy(),
            "rx_m": info["rx_m"].to_numpy(),
            "ry_m": info["ry_m"].to_numpy(),
            "size_m": plan["edge_m"].to_numpy(),
            "speed_mps": plan["speed_mps"].to_numpy(),
            "acc_mps2": 0.0,
            "start_m": plan["start_m"].to_numpy(),
            "end_m": plan["end_m"].to_numpy(),
            "push_angle_rad": plan["push_angle_rad"].to_numpy(),
            "face_angle_rad": info["face_angle_rad"].to_numpy(),
            "t0_s": info["t0_s"].to_numpy(),
            "seed": [push_seed(seed, int(i)) for i in plan["push_id"]],
            "status": info["status"].to_numpy(),
        }
    )
    return pushes, recordings
