"""Simulate cost of the M-Cube stand-in per push, this checkout against another, in one run.

    python bench/standin_cost.py --pushes 50 --against /work/main/src
    python bench/standin_cost.py --pushes 50                     # this checkout only

Each round synthesises the same --pushes stand-in pushes (seed --seed, pybullet, one core) once
with this checkout's package and once with the other's (`--against`: its src folder), each in a
fresh process, alternating which goes first; prints ms per push of every round, the medians and
their ratio. The machine is shared: only the ratio within one run says anything.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

#: what each process runs: the stand-in's synthesize, timed (s per push on stdout)
_TIMED = """
import sys, tempfile, time
from pushinertia.mcube import standin
pushes, seed, engine = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
with tempfile.TemporaryDirectory() as root:
    began = time.perf_counter()
    standin.synthesize(root, pushes, seed, params=standin.SynthParams(engine=engine))
    print((time.perf_counter() - began) / pushes)
"""


def seconds_per_push(src: Path, pushes: int, seed: int, engine: str) -> float:
    """s per push of a stand-in of `pushes` pushes written with the package under src."""
    env = os.environ | {"PYTHONPATH": str(src)}
    out = subprocess.run(
        [sys.executable, "-c", _TIMED, str(pushes), str(seed), engine],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    return float(out.stdout.strip().splitlines()[-1])


def main(pushes: int, seed: int, engine: str, against: Path | None, rounds: int) -> None:
    checkouts = {"this": SRC} | ({"against": against} if against else {})
    times: dict[str, list[float]] = {name: [] for name in checkouts}
    for k in range(rounds):
        order = list(checkouts) if k % 2 == 0 else list(reversed(checkouts))
        for name in order:
            times[name].append(seconds_per_push(checkouts[name], pushes, seed, engine))
        print(f"round {k + 1}: " + ", ".join(f"{n} {1000 * times[n][-1]:.1f} ms/push" for n in checkouts))
    medians = {name: statistics.median(values) for name, values in times.items()}
    for name, value in medians.items():
        print(f"{name} ({checkouts[name]}): {1000 * value:.1f} ms/push (median of {rounds})")
    if against:
        print(f"ratio this / against: {medians['this'] / medians['against']:.2f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--pushes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--engine", default="pybullet")
    parser.add_argument("--against", type=Path, default=None, help="another checkout's src folder")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    main(args.pushes, args.seed, args.engine, args.against, args.rounds)
