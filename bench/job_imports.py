"""What a rule's job pays before its work: each workflow script's imports, this checkout against another.

    python bench/job_imports.py --against /path/to/other/checkout/src [--rounds 3]
    python bench/job_imports.py                                     # this checkout only

A default run starts some 330 jobs, and each is a fresh Python process that imports its stage
module before it reads a byte. For every script under workflow/scripts this times its
`pushinertia` imports in a fresh interpreter (wall time of the process, Python's own start-up
included) with this checkout's package and with the other's (`--against`: its src folder),
alternating which goes first; prints each script's median seconds, the sum over the scripts
weighted by their jobs in a default run (`results/benchmarks/<rule>/` of --run, if given) and the
ratio. The machine is shared: only the ratio within one run says anything.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "workflow" / "scripts"


def imports(script: Path) -> str:
    """The script's `pushinertia` import lines, as one statement list."""
    pattern = re.compile(r"(from|import) pushinertia\b")
    lines = [line for line in script.read_text().splitlines() if pattern.match(line)]
    return "; ".join(lines)


def seconds(src: Path, statement: str) -> float:
    """Wall seconds of a fresh interpreter that runs `statement` with the package under src."""
    env = os.environ | {"PYTHONPATH": str(src)}
    began = time.perf_counter()
    subprocess.run([sys.executable, "-c", statement], env=env, check=True, capture_output=True)
    return time.perf_counter() - began


def jobs_per_rule(run: Path | None) -> dict[str, int]:
    """Jobs of each rule in a run's benchmarks (one file per job); empty without a run."""
    if run is None:
        return {}
    root = run / "results" / "benchmarks"
    return {d.name: sum(1 for _ in d.rglob("*.tsv")) for d in root.iterdir() if d.is_dir()}


def main(against: Path | None, rounds: int, run: Path | None) -> None:
    sources = {"this": ROOT / "src"} | ({"other": against} if against else {})
    counts = jobs_per_rule(run)
    totals = dict.fromkeys(sources, 0.0)
    print("script".ljust(24) + "".join(f"{name:>10}" for name in sources) + "  jobs")
    for script in sorted(SCRIPTS.glob("*.py")):
        statement = imports(script)
        if not statement:
            continue
        times: dict[str, list[float]] = {name: [] for name in sources}
        for r in range(rounds):
            order = list(sources) if r % 2 == 0 else list(reversed(sources))
            for name in order:
                times[name].append(seconds(sources[name], statement))
        medians = {name: statistics.median(t) for name, t in times.items()}
        jobs = counts.get(script.stem, 1 if not counts else 0)
        for name in sources:
            totals[name] += jobs * medians[name]
        print(script.stem.ljust(24) + "".join(f"{medians[n]:>10.2f}" for n in sources) + f"  {jobs}")
    weight = f"the jobs of {run}" if counts else "one job per script"
    print(f"summed over {weight}: " + ", ".join(f"{n} {s:.0f} s" for n, s in totals.items()))
    if against:
        print(f"ratio this / other: {totals['this'] / totals['other']:.2f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--against", type=Path, help="another checkout's src folder")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--run", type=Path, help="a run's folder, to weight each script by its jobs")
    args = parser.parse_args()
    main(args.against, args.rounds, args.run)
