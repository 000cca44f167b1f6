"""The push stores bench/domain_flags.py measures on, built once into a cache folder.

- sim_pybullet, sim_mujoco: the same random sample of the default config's plan (cubes, its
  speeds, offsets and 15 cm pushes) pushed in each engine;
- standin: the M-Cube stand-in (simulated plates with the dataset's protocol, written in its
  format and read back by the reader), as the workflow's dataset mcube;
- real: the real M-Cube sample shipped in resources/mcube_real_sample, read as the workflow
  reads it.
"""

from __future__ import annotations

import logging
import time
from dataclasses import replace
from pathlib import Path

from _plan import paper_plan

from pushinertia import simulate, store
from pushinertia.mcube import standin
from pushinertia.mcube.ingest import IngestSettings, build_store

log = logging.getLogger("domain_data")

REAL_ROOT = Path(__file__).resolve().parents[1] / "resources" / "mcube_real_sample"
SEED = 20190701


def _simulated(path: Path, n_pushes: int, engine: str) -> None:
    plan = paper_plan(n_pushes, seed=1)
    params = replace(simulate.SimParams(), engine=engine)
    began = time.perf_counter()
    pushes, recordings = simulate.simulate_pushes(plan, params, SEED, dataset=f"sim_{engine}")
    store.write_store(path, store.from_recordings(pushes, recordings, {"dataset": f"sim_{engine}"}))
    log.info("%s: %d pushes in %.0f s", engine, len(plan), time.perf_counter() - began)


def _standin(path: Path, n_pushes: int, work: Path) -> None:
    began = time.perf_counter()
    standin.synthesize(work, n_pushes, SEED)
    built, _ = build_store(work, IngestSettings())
    store.write_store(path, built)
    log.info("stand-in: %d files in %.0f s", n_pushes, time.perf_counter() - began)


def stores(cache: Path, n_sim: int, n_standin: int) -> dict[str, Path]:
    """name -> push store file of each measured set in `cache`, built where missing."""
    cache.mkdir(parents=True, exist_ok=True)
    paths = {name: cache / f"{name}.h5" for name in ("sim_pybullet", "sim_mujoco", "standin", "real")}
    for engine in simulate.ENGINES:
        if not paths[f"sim_{engine}"].exists():
            _simulated(paths[f"sim_{engine}"], n_sim, engine)
    if not paths["standin"].exists():
        _standin(paths["standin"], n_standin, cache / "standin_root")
    if not paths["real"].exists():
        real, _ = build_store(REAL_ROOT, IngestSettings())
        store.write_store(paths["real"], real)
    return paths


if __name__ == "__main__":
    import argparse

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(message)s")
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--cache", type=Path, default=Path("/tmp/domain-bench"))
    parser.add_argument("--sim-pushes", type=int, default=3000)
    parser.add_argument("--standin-pushes", type=int, default=1500)
    args = parser.parse_args()
    print(stores(args.cache, args.sim_pushes, args.standin_pushes))
