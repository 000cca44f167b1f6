"""Sim → real with and without the tool's inertia removed (mcube.tool_mass_kg): does it help?

    python bench/tool_transfer.py [--pushes 400] [--tool-mass 0.34] [--out /tmp/tool_transfer]

Simulates one stand-in plan (mcube.standin.synthesize, pybullet, the recorded protocol) twice,
its F/T without and with the tool's term (SynthParams.tool_mass_kg: the same pushes, the same
draws), reads each back with the M-Cube reader, and trains on its usable pushes the method's
MORRF (config model: learner, features.set) and the best configuration (config compare.best),
5 calibration folds, at compare's noise level. Each predicts the real sample's usable pushes
(resources/mcube_real_sample, read as recorded: noise 0). Rows, as stand-in F/T / reader removal
on the stand-in / reader removal on the real sample:

    no tool / 0 / 0            today's default
    no tool / 0 / m            the rig's term removed from the real pushes only
    tool / m / m               both datasets with the term, both removed (the key on)
    tool / 0 / 0               the stand-in given the rig's term instead, nothing removed

Prints mass, Izz and CoM x mean |APD| and the 90 % mass interval's coverage (metrics.summarize),
and the real files whose status changes with the removal. The tool mass is bench/tool_inertia.py's
(free stops); no object's true value enters an estimate. The simulated roots are kept under --out.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _variants import headline  # noqa: E402
from engine_transfer import best_variant, feature_settings, ok_pushes, row, transfer  # noqa: E402

from pushinertia.features import store_features  # noqa: E402
from pushinertia.mcube import standin  # noqa: E402
from pushinertia.mcube.ingest import IngestSettings, build_group  # noqa: E402
from pushinertia.mcube.protocol import GROUPS  # noqa: E402
from pushinertia.store import merge_stores  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"
REAL = ROOT / "resources" / "mcube_real_sample"


def read_root(root: Path, tool_mass_kg: float, dataset: str):
    """(store, checks) of every surface × shape under root, read with that tool mass removed."""
    stores, checks = [], []
    for g in range(len(GROUPS)):
        store, result = build_group(root, g, IngestSettings(tool_mass_kg=tool_mass_kg), dataset=dataset)
        if len(store):
            stores.append(store)
            checks.append(result.checks)
    return merge_stores(stores), pd.concat(checks, ignore_index=True)


def main(n_pushes: int, tool_mass_kg: float, out: Path, seed: int) -> None:
    config = yaml.safe_load(CONFIG.read_text())
    model = config["model"]
    variants = {
        "MORRF": headline(config)["model"].variant,
        "best": best_variant(config),
    }
    groups, noise = model["interval_groups"], float(config["compare"]["noise_levels"][0])
    settings = feature_settings(config)
    roots = {}
    for label, mass in (("no tool", 0.0), ("tool", tool_mass_kg)):
        roots[label] = out / label.replace(" ", "_")
        if not (roots[label] / "engines.csv").is_file():
            standin.synthesize(roots[label], n_pushes, seed, params=standin.SynthParams(tool_mass_kg=mass))
    real = {}
    for mass in (0.0, tool_mass_kg):
        store, checks = read_root(REAL, mass, "mcube_real_sample")
        real[mass] = {"store": store, "features": store_features(store, 0.0, settings), "checks": checks}
    changed = real[0.0]["checks"]["status"] != real[tool_mass_kg]["checks"]["status"]
    print(f"real files whose status changes with {tool_mass_kg} kg removed: {int(changed.sum())}")
    # how well the reader's removal undoes the stand-in's term: the same pushes' stored force
    plain, removed = (
        read_root(roots[k], m, "mcube")[0] for k, m in (("no tool", 0.0), ("tool", tool_mass_kg))
    )
    worst = [
        float(np.max(np.hypot(*(np.asarray(a[c]) - np.asarray(b[c]) for c in ("fx_n", "fy_n")))))
        for a, b in ((plain.recording(k), removed.recording(k)) for k in range(len(plain)))
        if 0 < len(a["t_s"]) == len(b["t_s"])
    ]
    print(
        "stand-in, its term removed against none simulated: per push the largest force difference "
        f"{np.median(worst):.2f} N median, {np.quantile(worst, 0.9):.2f} N at 90 %, "
        f"{max(worst):.2f} N at most"
    )
    rows = []
    for sim, sim_removal, real_removal in (
        ("no tool", 0.0, 0.0),
        ("no tool", 0.0, tool_mass_kg),
        ("tool", tool_mass_kg, tool_mass_kg),
        ("tool", 0.0, 0.0),
    ):
        store, _ = read_root(roots[sim], sim_removal, "mcube")
        train = {"store": store, "features": store_features(store, noise, settings)}
        label = f"{sim} / {sim_removal:g} / {real_removal:g}"
        print(f"{label}: {len(ok_pushes(store))} usable stand-in pushes", flush=True)
        for name, variant in variants.items():
            predictions = transfer(train, real[real_removal], variant, seed, groups)
            rows.append(
                {"stand-in F/T / removal sim / real": label, "configuration": name} | row("", predictions)
            )
    table = pd.DataFrame(rows).drop(columns=["trained → tested"])
    table = table.drop(columns=[c for c in table if c.endswith("covered %") and not c.startswith("mass")])
    print(table.to_string(index=False, float_format=lambda v: f"{v:.1f}"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--pushes", type=int, default=400)
    parser.add_argument("--tool-mass", type=float, default=0.34, help="kg (bench/tool_inertia.py)")
    parser.add_argument("--out", type=Path, default=Path("/tmp/tool_transfer"))
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    main(args.pushes, args.tool_mass, args.out, args.seed)
