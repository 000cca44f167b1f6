"""The two physics engines side by side: cost per push on the paper plan, and the physics checks.

Both engines simulate the same random sample of the paper-scale plan (all speeds, sizes,
offsets), alternating engine by push so that the shared machine's load falls on both alike.
Prints ms per push, pushes/s on one core, the ratio to pybullet, the statuses, and
engine_checks' table (steady force, centre-push yaw, mirror mismatch, ω / ω_model).

    python bench/simulate_engines.py [--pushes 120]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import pandas as pd
from _plan import paper_plan

from pushinertia import engine_checks, simulate


def main(n_pushes: int) -> None:
    plan = paper_plan(n_pushes)
    params = simulate.SimParams()
    worlds = {e: simulate.open_world(replace(params, engine=e)) for e in simulate.ENGINES}
    seconds = dict.fromkeys(worlds, 0.0)
    statuses = {e: [] for e in worlds}
    for _, push in plan.iterrows():
        for engine, world in worlds.items():
            began = time.perf_counter()
            _, info = simulate.simulate_push(world, push)
            seconds[engine] += time.perf_counter() - began
            statuses[engine].append(info["status"])
    for world in worlds.values():
        world.close()
    rows = [
        {
            "engine": e,
            "ms_per_push": 1000 * s / n_pushes,
            "pushes_per_s_one_core": n_pushes / s,
            "cost_vs_pybullet": s / seconds["pybullet"],
            "statuses": pd.Series(statuses[e]).value_counts().to_dict(),
        }
        for e, s in seconds.items()
    ]
    duration = (plan["length_m"] / plan["speed_mps"]).mean()
    print(f"{n_pushes} pushes of the paper plan (mean duration {duration:.1f} s):")
    print(pd.DataFrame(rows).to_string(index=False, float_format=lambda v: f"{v:.2f}"))
    print()
    print(engine_checks.engine_checks(params).to_string(index=False, float_format=lambda v: f"{v:.4g}"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--pushes", type=int, default=120)
    main(parser.parse_args().pushes)
