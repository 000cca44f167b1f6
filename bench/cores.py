"""What a second core gives on this machine: the simulation, one job against two side by side.

The default run's jobs are one-thread processes two at a time (`--cores 2`), so its time follows
how much two of them get done together against one alone. This simulates the same sample of the
paper plan in one process, then in two processes at once (each its own copy of the sample), and
prints pushes per second of each and the ratio: 2.0 if the cores were independent.

    python bench/cores.py [--pushes 150]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

from _plan import paper_plan

from pushinertia import simulate


def _simulate(n_pushes: int) -> float:
    """Seconds to simulate n_pushes of the paper plan in this process (pybullet), timed as rule
    host_rate times the host's one-job rate (simulate.one_job_rate)."""
    return simulate.one_job_rate(paper_plan(n_pushes), simulate.SimParams())["seconds"]


def main(n_pushes: int) -> None:
    with ProcessPoolExecutor(2) as pool:
        # alone before and after the pair, so a drift of the shared machine falls on both sides
        alone = [pool.submit(_simulate, n_pushes).result()]
        both = [f.result() for f in [pool.submit(_simulate, n_pushes) for _ in range(2)]]
        alone.append(pool.submit(_simulate, n_pushes).result())
    one = n_pushes / (sum(alone) / 2)
    two = 2 * n_pushes / max(both)
    print(f"one job alone: {n_pushes / alone[0]:.1f} then {n_pushes / alone[1]:.1f} pushes/s")
    print(f"two jobs side by side: {n_pushes / both[0]:.1f} + {n_pushes / both[1]:.1f} pushes/s")
    print(f"throughput of two cores over one: {two / one:.2f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--pushes", type=int, default=150)
    main(parser.parse_args().pushes)
