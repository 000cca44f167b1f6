"""Simulate cost of the M-Cube stand-in per push: seconds per push of `synthesize`, one core.

    python bench/standin_cost.py --pushes 50          # this checkout's stand-in
    PYTHONPATH=/other/checkout/src python bench/standin_cost.py --pushes 50

Prints pushes, seconds, s/push and the mean simulated record length. Run two checkouts back to
back on a quiet machine to compare (the machine is shared: compare rates from one session).
"""

from __future__ import annotations

import argparse
import tempfile
import time

from pushinertia.mcube import standin


def main(pushes: int, seed: int, engine: str) -> None:
    with tempfile.TemporaryDirectory() as root:
        began = time.perf_counter()
        standin.synthesize(root, pushes, seed, params=standin.SynthParams(engine=engine))
        seconds = time.perf_counter() - began
    print(f"{engine}: {pushes} pushes in {seconds:.1f} s, {seconds / pushes * 1000:.1f} ms/push")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--pushes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--engine", default="pybullet")
    args = parser.parse_args()
    main(args.pushes, args.seed, args.engine)
