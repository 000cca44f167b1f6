"""Known-surface accuracy on the real M-Cube sample: μ calibrated on rect1, tested on the others.

    python bench/known_surface.py                       # resources/mcube_real_sample
    python bench/known_surface.py --root /data/mcube --calibration-object rect1

Reads each surface × shape of the copy as the workflow does (mcube.ingest.build_group), twice:
with the reader as it is, and with the F/T rest offset removed (the median wrench of the rest
before the rod moves, subtracted from the push; the pushes then judged again by the ingest's
own check, so a push refused for force_sign may come back). For each it prints
surface.known_surface_table: per surface, μ̂ calibrated on the calibration object's pushes and
the other objects' mass and Izz mean |APD| (calibrated), each calibration push from the others
(leave_one_push_out: the same object, so an optimistic figure), and μ as the surfaces table
lists it (listed). No estimator is fitted to these files: the physics has no free parameter.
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
from pushinertia.store import from_recordings, merge_stores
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
        table = known_surface_table(store_estimates(merged), calibration_object)
        print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))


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
    args = parser.parse_args()
    main(args.root, args.calibration_object, args.groups)
