"""M-Cube ingest rate (files/s), per surface × shape, on the stand-in or on a copy.

    python bench/mcube_ingest.py                 # synthesises a stand-in of --pushes pushes first
    python bench/mcube_ingest.py --root /data/mcube

Prints one line per surface × shape group (files, seconds, files/s, ok pushes) and the total.
One ingest job reads one group; a million-push copy has ~23,000 files per group, so the rate
says how long each job of the workflow will take. The machine is shared: compare rates from
one run, not across runs.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from pushinertia.mcube import GROUPS, IngestSettings, build_group
from pushinertia.mcube.standin import synthesize


def main(root: Path | None, pushes: int, seed: int) -> None:
    with tempfile.TemporaryDirectory() as scratch:
        if root is None:
            root = Path(scratch)
            began = time.perf_counter()
            synthesize(root, pushes, seed)
            print(f"stand-in of {pushes} pushes synthesised in {time.perf_counter() - began:.0f} s")
        settings = IngestSettings(constant_speed_only=False)
        total_files, total_s = 0, 0.0
        print("| surface | shape | files | s | files/s | ok |")
        print("|---|---|---:|---:|---:|---:|")
        for group, (surface, shape) in enumerate(GROUPS):
            began = time.perf_counter()
            _, result = build_group(root, group, settings)
            seconds = time.perf_counter() - began
            if not result.n_found:
                continue
            ok = int((result.checks["status"] == "ok").sum())
            rate = result.n_found / seconds
            print(f"| {surface} | {shape} | {result.n_found} | {seconds:.2f} | {rate:.1f} | {ok} |")
            total_files, total_s = total_files + result.n_found, total_s + seconds
        rate = total_files / max(total_s, 1e-9)
        print(f"\n{total_files} files in {total_s:.1f} s: {rate:.1f} files/s on one core")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--root", type=Path, default=None, help="an M-Cube copy (default: a new stand-in)")
    parser.add_argument("--pushes", type=int, default=440, help="stand-in pushes to synthesise")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    main(args.root, args.pushes, args.seed)
