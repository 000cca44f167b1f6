"""The reader's contact check (status lost_contact) on the stand-in and the real sample, now and
as it was before it judged the push proper.

    python bench/contact_check.py                  # a stand-in of --pushes (seed --seed), and the real sample
    python bench/contact_check.py --root STANDIN   # an M-Cube copy already written (no μ per push then)
    python bench/contact_check.py --per-file out.csv

For every constant-speed file: its status with the reader as it is (ingest.judge_push: the force
at or below the contact level in the push proper, from the rod's motion onset to its stop) and
with the former rule (the force at or below 0.05 N in the samples at which the rod moved faster
than 0.2 of its median speed, stop included); for the former lost_contact pushes, where the
first sample at or below 0.05 N lies against the start of the rod's stop (the push proper's
end), and how much of the push proper was lost at 0.05 N; on polygons, when the rod's centre
passed the end of the pushed side (it slid off the face). Per stand-in push the μ it was
simulated with (standin.synthesize's plan). Prints the tables; nothing here tunes the check.
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from pushinertia.mcube import GROUPS, geometry, ingest, streams
from pushinertia.mcube.files import deduplicate, find_push_files
from pushinertia.mcube.protocol import parse_name
from pushinertia.mcube.standin import synthesize
from pushinertia.signals import pusher_speed_mps, rotate

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "resources" / "mcube_real_sample"
FORMER_LEVEL_N = 0.05  # signals.contact_force_n, the level the former check used
FORMER_SHARE = 0.2  # the former check judged samples faster than this share of the median speed
POLYGONS = ("rectangle", "triangle", "hexagon")


def former_lost(recording: dict) -> tuple[np.ndarray, np.ndarray]:
    """(lost, moving), (n,) bool each: the samples the former check judged (the rod faster than
    FORMER_SHARE of its median speed) and those of them it counted as lost contact."""
    t, x, y = recording["t_s"], recording["tip_x_m"], recording["tip_y_m"]
    speed = pusher_speed_mps(t, x, y)
    moving = speed > FORMER_SHARE * np.median(speed) if len(t) >= 3 else np.ones(len(t), bool)
    return moving & (np.hypot(recording["fx_n"], recording["fy_n"]) <= FORMER_LEVEL_N), moving


def former_status(check: dict, recording: dict, max_loss: float) -> str:
    """The status the former check gave a push the later checks (no_contact, force_sign,
    lost_contact) judge; any earlier status as it is."""
    if check["status"] not in ("ok", "lost_contact", "no_contact", "force_sign"):
        return check["status"]
    lost, moving = former_lost(recording)
    force = np.hypot(recording["fx_n"], recording["fy_n"])[moving]
    if not (len(force) and force.mean() > FORMER_LEVEL_N):
        return "no_contact"
    if not check["force_along_n"] > 0:
        return "force_sign"
    return "lost_contact" if lost.sum() > max_loss * moving.sum() else "ok"


def off_face_s(recording: dict, spec, side: int, s: float) -> float:
    """When the rod's centre passes the end of the pushed side (object frame), s from the push
    phase's start; NaN if it never does or the shape is no polygon."""
    if spec.kind not in POLYGONS:
        return math.nan
    a = np.array(geometry.contact_point(spec, side, 0.0))
    b = np.array(geometry.contact_point(spec, side, 1.0))
    x, y = rotate(
        recording["tip_x_m"] - recording["object_x_m"],
        recording["tip_y_m"] - recording["object_y_m"],
        -recording["object_yaw_rad"],
    )
    along = (np.column_stack([x, y]) - a) @ (b - a) / float(np.sum((b - a) ** 2))
    off = np.flatnonzero((along < 0) | (along > 1))
    return float(recording["t_s"][off[0]]) if len(off) else math.nan


def measure(root: Path, settings: ingest.IngestSettings) -> pd.DataFrame:
    objects, frictions = geometry.load_objects(), ingest.load_surfaces()
    rows = []
    for surface, shape in GROUPS:
        kept, _ = deduplicate(find_push_files(root, [surface], [shape]))
        for entry in kept:
            try:
                _, recording, check = ingest.read_push(entry, objects, frictions, settings)
            except ingest.FileSkipped:
                continue
            row = {"name": entry.name, "surface": surface, "shape": shape, "status": check["status"]}
            row |= {"contact_level_n": check["contact_level_n"], "lost": check["contact_lost_fraction"]}
            row["former_status"] = check["status"]
            t = recording["t_s"]
            if len(t) >= settings.min_samples:
                row["former_status"] = former_status(check, recording, settings.max_contact_loss_fraction)
                lost, _ = former_lost(recording)
                proper = streams.push_proper(
                    t, recording["tip_x_m"], recording["tip_y_m"], settings.stop_speed_share
                )
                stop_s = float(t[np.flatnonzero(proper)[-1]]) + 1.0 / settings.rate_hz
                first = np.flatnonzero(lost)
                row |= {
                    "speed_mps": float(
                        np.median(pusher_speed_mps(t, recording["tip_x_m"], recording["tip_y_m"]))
                    ),
                    "first_lost_after_stop_s": float(t[first[0]] - stop_s) if len(first) else math.nan,
                    "former_lost_in_push_proper": float(np.mean(lost[proper])),
                }
                info = parse_name(entry.label)
                row["angle_deg"] = round(math.degrees(abs(info["angle_rad"])))
                row["off_face_s"] = off_face_s(recording, objects[shape], info["side"], info["s"])
                row["push_phase_s"] = float(t[-1])
            rows.append(row)
    return pd.DataFrame(rows)


def report(table: pd.DataFrame, title: str) -> None:
    print(f"\n## {title}: {len(table)} constant-speed files\n")
    print(pd.crosstab(table["former_status"], table["status"], margins=True).to_markdown())
    former = table[table["former_status"] == "lost_contact"]
    if len(former):
        in_stop = (former["first_lost_after_stop_s"] >= 0).mean()
        print(
            f"\nformer lost_contact: {len(former)}; first sample at 0.05 N in the rod's stop in "
            f"{in_stop:.0%}; lost in more than 5 % of the push proper at 0.05 N: "
            f"{(former['former_lost_in_push_proper'] > 0.05).sum()}"
        )
    for column in ("mu", "angle_deg", "speed_mmps"):
        if column in table:
            print()
            print(pd.crosstab(table[column], [table["former_status"], table["status"]]).to_markdown())
    slid = table[table["off_face_s"] < table["push_phase_s"] - 0.1]
    if len(slid):
        print("\nrod's centre past the pushed side's end before the last 0.1 s of the push phase:\n")
        print(
            slid[["name", "status", "former_status", "off_face_s", "push_phase_s", "lost"]].to_markdown(
                index=False
            )
        )


def main(root: Path | None, pushes: int, seed: int, real: Path, per_file: Path | None) -> None:
    settings = ingest.IngestSettings()
    tables = []
    with tempfile.TemporaryDirectory() as scratch:
        plan = None
        if root is None:
            root = Path(scratch)
            plan = synthesize(root, pushes, seed)
        standin = measure(root, settings)
    if plan is not None:
        mu = plan.set_index("name")["friction"]
        standin["mu"] = pd.cut(standin["name"].map(mu), [0.0, 0.15, 0.25, 0.35])
        standin["speed_mmps"] = standin["name"].map(plan.set_index("name")["speed_mmps"])
    report(standin, f"stand-in ({root if plan is None else f'{pushes} pushes, seed {seed}'})")
    tables.append(standin.assign(source="standin"))
    sample = measure(real, settings)
    report(sample, f"real sample ({real})")
    tables.append(sample.assign(source="real"))
    if per_file:
        pd.concat(tables, ignore_index=True).to_csv(per_file, index=False)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--root", type=Path, default=None, help="an M-Cube copy (default: a new stand-in)")
    parser.add_argument("--pushes", type=int, default=440, help="stand-in pushes to synthesise")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--real", type=Path, default=SAMPLE, help="the real recordings")
    parser.add_argument("--per-file", type=Path, default=None, help="write every file's row here")
    args = parser.parse_args()
    main(args.root, args.pushes, args.seed, args.real, args.per_file)
