"""How the simulated plates rest on the table, against the real plates: c / ρ per object.

c is the limit surface's m_max / f_max that each push's wrench and twist give
(physics.PushPhysics.limit_surface_fit), ρ = √(Izz / M) the plate's true radius of gyration:
c / ρ measures how far from the CoM the support carries the weight (a uniform square: 0.94, its
four corners: 1.73). The stand-in is simulated with each support (standin.SUPPORTS) in each
engine, and the real sample is read as the workflow reads it; the wall time per push says what
the footprint's feet cost.

    python bench/plate_support.py [--pushes 132] [--out results/bench/plate_support]
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from engine_transfer import simulated_store  # bench/: the stand-in read as a push store

from pushinertia.inputs import store_pushes
from pushinertia.mcube import standin
from pushinertia.store import read_store
from pushinertia.surface import push_estimates

REAL_STORE = Path("results/mcube_real_sample/pushes.h5")


def simulated(root: Path, n_pushes: int, seed: int, params: standin.SynthParams) -> tuple[object, float]:
    """The stand-in of n_pushes under root as a push store, and the seconds per push its
    simulation took (timed here; engine_transfer.simulated_store then only reads it)."""
    start = time.perf_counter()
    standin.synthesize(root, n_pushes, seed, params=params)
    per_push = (time.perf_counter() - start) / n_pushes
    return simulated_store(root, n_pushes, seed, params), per_push


def spread(store, label: str) -> pd.DataFrame:
    """c / ρ and the limit surface's f_max / (μ M g) of each usable push, with its object."""
    est = push_estimates(store_pushes(store, label), None)
    meta = store.pushes[store.pushes["status"] == "ok"].reset_index(drop=True)
    rho = np.sqrt(meta["izz_kgm2"] / meta["mass_kg"])
    return pd.DataFrame(
        {
            "set": label,
            "object": meta["object"],
            "c_over_rho": est["limit_surface_c_m"].to_numpy() / rho,
            "fmax_over_mumg": est["limit_surface_force_n"].to_numpy()
            / (meta["mass_kg"] * 9.81 * meta["friction"]),
        }
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pushes", type=int, default=132, help="stand-in pushes per engine and support")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--real", type=Path, default=REAL_STORE, help="the real sample's push store")
    ap.add_argument("--out", type=Path, default=Path("results/bench/plate_support"))
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    frames, costs = [], []
    if args.real.is_file():
        frames.append(spread(read_store(args.real), "real"))
    for support in standin.SUPPORTS:
        for engine in ("pybullet", "mujoco"):
            label = f"{engine}, {support}"
            params = dataclasses.replace(standin.SynthParams(engine=engine), support=support)
            store, per_push = simulated(args.out / f"{engine}_{support}", args.pushes, args.seed, params)
            frames.append(spread(store, label))
            costs.append({"set": label, "s_per_push": per_push})
            print(f"{label}: {per_push * 1000:.0f} ms per push", file=sys.stderr)
    pushes = pd.concat(frames, ignore_index=True)
    table = pushes.groupby(["object", "set"])[["c_over_rho", "fmax_over_mumg"]].median().unstack("set")
    overall = pushes.groupby("set")[["c_over_rho", "fmax_over_mumg"]].median()
    table.loc["all objects"] = [overall.loc[s, q] for q, s in table.columns]
    pushes.to_csv(args.out / "pushes.csv", index=False)
    pd.DataFrame(costs).to_csv(args.out / "cost.csv", index=False)
    print(table["c_over_rho"].round(3).to_markdown())
    print(table["fmax_over_mumg"].round(3).to_markdown())
    print(pd.DataFrame(costs).to_markdown(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
