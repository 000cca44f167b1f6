"""Known-surface accuracy on the real M-Cube sample: μ calibrated on rect1, tested on the others.

    python bench/known_surface.py                       # resources/mcube_real_sample
    python bench/known_surface.py --root /data/mcube --calibration-object rect1
    python bench/known_surface.py --sim                 # simulated cubes, each engine

Reads each surface × shape of the copy as the workflow does (mcube.ingest.build_group), twice:
with the reader as it is, and with the F/T rest offset removed (the median wrench of the rest
before the rod moves, subtracted from the push; the pushes then judged again by the ingest's
own check, so a push refused for force_sign may come back). For each it prints
surface.known_surface_table: per surface, μ̂ calibrated on the calibration object's pushes and
the other objects' mass and Izz mean |APD| (calibrated), each calibration push from the others
(leave_one_push_out: the same object, so an optimistic figure), and μ as the surfaces table
lists it (listed). No estimator is fitted to these files: the physics has no free parameter.

With --store the same table of a push store the workflow wrote (e.g. the stand-in's
results/mcube/pushes.h5, every shape on every surface at the dataset's ten speeds), pooled over
the surfaces per push speed (μ as listed).

With --sim the same table of simulated cubes in each engine (SIM_GRID: on each μ, the 1 kg
cube of edge 0.1 m is the calibration object; 5 cm pushes at 5 cm/s from the face centre and
off it), where the truth is exact and the support is the engine's.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from pushinertia.mcube import geometry
from pushinertia.mcube.files import deduplicate, find_push_files
from pushinertia.mcube.ingest import IngestSettings, build_group, judge_push, read_streams
from pushinertia.mcube.protocol import GROUP_ID_STRIDE, GROUPS, parse_name
from pushinertia.mcube.streams import push_phase, resample
from pushinertia.physics import G
from pushinertia.store import from_recordings, merge_stores, read_store
from pushinertia.surface import known_surface_table, store_estimates

ROOT = Path(__file__).resolve().parents[1] / "resources" / "mcube_real_sample"
WRENCH = ("fx_n", "fy_n", "mz_nm")


def rest_wrench(entry, rate_hz: float) -> np.ndarray:
    """The median wrench (fx, fy N, mz N·m, store sign) of the rest before the rod moves."""
    info = parse_name(entry.label)
    streams, _ = read_streams(entry, info["speed_mmps"])
    full, _ = resample(streams, rate_hz)
    phase = push_phase(full["tip_x_m"], full["tip_y_m"])
    rest = slice(0, max(phase.start, 1))
    return np.array([np.median(full[k][rest]) for k in WRENCH])


def without_rest(store, root: Path, group: int, settings: IngestSettings):
    """The group's store with each push's rest wrench subtracted and its status judged again."""
    surface, shape = GROUPS[group]
    kept, _ = deduplicate(find_push_files(root, [surface], [shape]))
    spec = geometry.load_objects()[shape]
    pushes = store.pushes.copy()
    recordings, offsets = [], []
    for row in range(len(pushes)):
        recording = {k: np.asarray(v, float).copy() for k, v in store.recording(row).items()}
        meta = pushes.iloc[row]
        entry = kept[int(meta["push_id"]) % GROUP_ID_STRIDE]  # ids count the group's files
        if len(recording["t_s"]):
            offset = rest_wrench(entry, settings.rate_hz)
            for key, value in zip(WRENCH, offset, strict=True):
                recording[key] -= value
            info = parse_name(entry.label)
            if meta["status"] in ("ok", "force_sign", "lost_contact", "no_contact"):
                pushes.loc[pushes.index[row], "status"] = judge_push(
                    recording, spec, info["side"], info["s"], settings
                )["status"]
            offsets.append(float(np.hypot(*offset[:2])))
        recordings.append({k: v.astype(np.float32) for k, v in recording.items()})
    return from_recordings(pushes, recordings, store.attrs), offsets


#: simulated pushes: (mass kg, edge m) cubes × μ × start along the face (fraction of the half edge)
SIM_CUBES = ((1.0, 0.1), (0.5, 0.1), (3.0, 0.15), (2.0, 0.2))
SIM_FRICTIONS = (0.2, 0.4)
SIM_STARTS = (0.0, 0.3, -0.5)


def simulated_store(engine: str):
    """A push store of SIM_CUBES × SIM_FRICTIONS × SIM_STARTS pushed in `engine`."""
    from pushinertia import simulate

    rows, recordings = [], []
    with simulate.open_world(simulate.SimParams(engine=engine)) as world:
        for mu in SIM_FRICTIONS:
            for mass, edge in SIM_CUBES:
                for start in SIM_STARTS:
                    plan = {"edge_m": edge, "mass_kg": mass, "friction": mu, "start_m": start * edge / 2}
                    plan |= {"end_m": start * edge / 2, "length_m": 0.05, "speed_mps": 0.05}
                    recording, info = simulate.simulate_push(world, pd.Series(plan))
                    rows.append(
                        {
                            "object": f"cube{mass:g}kg_{edge:g}m",
                            "surface": f"μ={mu:g}",
                            "friction": mu,
                            "mass_kg": mass,
                            "izz_kgm2": mass * edge**2 / 6,
                            "face_angle_rad": info["face_angle_rad"],
                            "status": info["status"],
                        }
                    )
                    recordings.append(recording)
    pushes = pd.DataFrame(rows)
    pushes.insert(0, "push_id", np.arange(len(rows)))
    return from_recordings(pushes, recordings, {"dataset": f"sim_{engine}"})


def main(root: Path, calibration_object: str, surfaces_shapes: list[tuple[str, str]]) -> None:
    settings = IngestSettings()
    groups = [GROUPS.index(g) for g in surfaces_shapes if g in GROUPS]
    as_read, cleaned, offsets = [], [], []
    for group in groups:
        store, result = build_group(root, group, settings)
        if not result.n_found:
            continue
        as_read.append(store)
        fixed, found = without_rest(store, root, group, settings)
        cleaned.append(fixed)
        offsets += found
    pd.set_option("display.width", 200)
    print(
        f"F/T rest offset |(fx, fy)| over {len(offsets)} pushes: median {np.median(offsets):.3f} N, "
        f"max {np.max(offsets):.3f} N"
    )
    for label, stores in (("reader as is", as_read), ("rest wrench removed", cleaned)):
        merged = merge_stores(stores)
        status = merged.pushes.groupby(["surface", "object"])["status"].apply(lambda s: (s == "ok").sum())
        print(f"\n## {label}: usable pushes {dict(status)}")
        estimates = store_estimates(merged)
        table = known_surface_table(estimates, calibration_object)
        print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        print(limit_surface_summary(estimates).to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    print("\n## μ̂ of the calibration pushes by their F/T rest reading (reader as is)")
    print(friction_by_rest(as_read, offsets_by_push(as_read, root, groups, settings), calibration_object))


def limit_surface_summary(estimates: pd.DataFrame) -> pd.DataFrame:
    """Per surface × object: the median c / κ and uniform ρ of the pushes with a fit, against the
    object's true radius of gyration √(Izz / M), m."""
    est = estimates.assign(
        c_over_kappa=estimates["limit_surface_c_m"] / estimates["gyration_factor"],
        true_rho=np.sqrt(estimates["izz_kgm2_true"] / estimates["mass_kg_true"]),
    )
    return est.groupby(["surface", "object"], as_index=False).agg(
        n_fit=("limit_surface_c_m", "count"),
        median_c_over_kappa_m=("c_over_kappa", "median"),
        median_uniform_rho_m=("uniform_gyration_radius_m", "median"),
        true_rho_m=("true_rho", "first"),
    )


def offsets_by_push(stores, root: Path, groups: list[int], settings: IngestSettings) -> dict[int, float]:
    """push_id -> |(fx, fy)| of its rest wrench, N."""
    out = {}
    for store, group in zip(stores, groups, strict=True):
        surface, shape = GROUPS[group]
        kept, _ = deduplicate(find_push_files(root, [surface], [shape]))
        for push_id, n in zip(store.pushes["push_id"], store.pushes["n_samples"], strict=True):
            if n:
                rest = rest_wrench(kept[int(push_id) % GROUP_ID_STRIDE], settings.rate_hz)
                out[int(push_id)] = float(np.hypot(*rest[:2]))
    return out


def friction_by_rest(stores, rest_n: dict[int, float], calibration_object: str, below_n: float = 0.1) -> str:
    """μ̂ of the calibration object's usable pushes with a rest reading under `below_n` N, and of all:
    count, median and mean |deviation| from that median (%), per surface."""
    estimates = store_estimates(merge_stores(stores))
    estimates["rest_n"] = estimates["push_id"].map(rest_n)
    estimates["mu"] = estimates["steady_force_n"] / (estimates["mass_kg_true"] * G)
    lines = []
    for surface, on in estimates[estimates["object"] == calibration_object].groupby("surface"):
        for label, part in ((f"rest < {below_n:g} N", on[on["rest_n"] < below_n]), ("all", on)):
            mu = part["mu"][part["mu"] > 0]
            if len(mu):
                dev = 100 * float(np.mean(np.abs(mu / mu.median() - 1)))
                lines.append(
                    f"{surface} {label}: {len(mu)} of {len(part)} pushes give μ̂, median {mu.median():.3f}, "
                    f"mean |deviation| {dev:.1f} %"
                )
    return "\n".join(lines)


ENGINE_NAMES = ("pybullet", "mujoco")


def simulated(engines: tuple[str, ...]) -> None:
    pd.set_option("display.width", 200)
    calibration = f"cube{SIM_CUBES[0][0]:g}kg_{SIM_CUBES[0][1]:g}m"
    for engine in engines:
        print(f"\n## simulated cubes, {engine}")
        table = known_surface_table(store_estimates(simulated_store(engine)), calibration)
        print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))


def of_store(path: Path, calibration_object: str) -> None:
    """The known-surface table of a push store's usable pushes, then μ as listed pooled per speed."""
    pushes = read_store(path)
    estimates = store_estimates(pushes)
    table = known_surface_table(estimates, calibration_object)
    print(f"\n## {path}: {len(estimates)} usable pushes")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    speeds = pushes.pushes.set_index("push_id")["speed_mps"]
    estimates["speed_mps"] = speeds.loc[estimates["push_id"]].to_numpy()
    rows = []
    for speed, at in estimates.groupby("speed_mps"):
        # μ as listed: a calibration on one speed's few rect1 pushes would add its own noise
        part = known_surface_table(at, calibration_object)
        part = part[part["mode"] == "listed"]
        row = {"speed_mps": speed, "n": int(part["n"].sum())}
        for column, served in POOLED.items():
            k = part[served].to_numpy(float)
            row[served] = int(k.sum())
            # a mean over the pushes each estimator served; none served is no figure, not 0
            row[column] = float(np.nansum(part[column] * k) / k.sum()) if k.sum() else np.nan
        rows.append(row)
    print("\n## μ as listed, pooled over surfaces and objects (means over the pushes served), per push speed")
    print(pd.DataFrame(rows).to_string(index=False, float_format=lambda v: f"{v:.4g}"))


#: the pooled columns of of_store, each with the column counting the pushes it is a mean over
POOLED = {
    "mass_abs_apd_pct": "n_mass",
    "limit_surface_mass_abs_apd_pct": "n_limit_surface",
    "izz_abs_apd_pct": "n_limit_surface",
}


def _groups(text: str) -> list[tuple[str, str]]:
    return [tuple(part.split("/")) for part in text.split(",")]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--root", type=Path, default=ROOT, help="an M-Cube copy (default: the real sample)")
    parser.add_argument(
        "--calibration-object", default="rect1", help="the object of known mass (default rect1)"
    )
    parser.add_argument(
        "--groups",
        type=_groups,
        default=_groups("abs/rect1,plywood/rect1,plywood/hex"),
        help="surface/shape groups, comma-separated (default: the sample's)",
    )
    parser.add_argument("--sim", action="store_true", help="simulated cubes in each engine instead")
    parser.add_argument("--store", type=Path, help="a push store the workflow wrote, instead of a copy")
    args = parser.parse_args()
    if args.sim:
        simulated(ENGINE_NAMES)
    elif args.store:
        of_store(args.store, args.calibration_object)
    else:
        main(args.root, args.calibration_object, args.groups)
