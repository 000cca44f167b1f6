"""The mass of the tool below the F/T sensor, measured from the real sample's own streams.

    python bench/tool_inertia.py                   # per file and per method, and the summary
    python bench/tool_inertia.py --per-file out.csv

The wrist F/T reads F_sensor = F_contact + m_tool · a_rod (store sign: the rod's force on the
object; pushinertia.mcube.tool). m_tool is read with no object's true value:

- **free stop** (the real files whose rod slid off the face half way, status lost_contact in
  tests/data/mcube_real_sample_statuses.csv; the plate's tracked speed along the push over the
  stop window is checked to be ≈ 0, so nothing touches the rod): F_sensor = c + m_tool · a_rod,
  c the F/T's in-motion level.
  (a) impulse: m = −∫(F − c) dt / V over [brake − 50 ms, stop + 100 ms] (V the rod's plateau
  speed, c the mean force over the 100 ms before that window): no clock alignment needed, the
  rod's ringing after the stop integrates out;
  (b) regression of F on a_rod (tool.rod_acceleration, as the reader computes it) over
  [brake − 100 ms, stop + 100 ms].
- **in contact** (every other live plywood file, a cross-check): over the start (onset − 50 ms to
  the ramp's end + 100 ms) and the stop windows, F = c + M · a_object + m · a_rod, a_object the
  tracked plate's acceleration along the push (smoothed alike); M is fitted, never given.

The rod's ramps come from bench/momentum_mass.rod_profile (the uniform-acceleration fit of
bench/real_protocol.py). The F/T offset is removed as the reader does (momentum_mass.raw_push).
Also per file: the force's minimum along the push in the stop, as read and with m_tool removed;
and per shape the usable pushes' steady force over Mg (phys_steady_fx, the bound
tests/test_real_sample.py asserts; M, the true mass, only scales it), as read and removed.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from momentum_mass import SAMPLE, raw_push, rod_profile  # noqa: E402

from pushinertia import signals  # noqa: E402
from pushinertia.feature_sets import physics_features, physics_names  # noqa: E402
from pushinertia.mcube import files, protocol  # noqa: E402
from pushinertia.mcube import geometry as geo  # noqa: E402
from pushinertia.mcube.ingest import IngestSettings, build_group  # noqa: E402
from pushinertia.mcube.tool import remove_tool_inertia, rod_acceleration  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STATUSES = ROOT / "tests" / "data" / "mcube_real_sample_statuses.csv"
STOP_LEAD_S = 0.1  # the stop window starts this long before the brake
AFTER_STOP_S = 0.1  # and ends this long after the rod stops
IMPULSE_LEAD_S = 0.05  # the impulse window starts this long before the brake
START_LEAD_S = 0.05  # the start window: from this long before the onset
AFTER_RAMP_S = 0.1  # to this long after the ramp
FREE_OBJECT_SPEED_MPS = 0.005  # the plate counts as still below this speed along the push


def _fit(columns: list[np.ndarray], y: np.ndarray) -> np.ndarray:
    x = np.c_[[np.ones(len(y)), *columns]].T
    return np.linalg.lstsq(x, y, rcond=None)[0] if len(y) > x.shape[1] else np.full(x.shape[1], np.nan)


def measure_file(streams: dict, free: bool, tool_mass_kg: float) -> dict:
    """Each method's m_tool (kg) of one file's streams (store sign, offset removed)."""
    tip, ft, obj = streams["tip_pose"], streams["ft_wrench"], streams["object_pose"]
    rod = rod_profile(tip[:, 0], tip[:, 1:3])
    if rod is None:
        return {}
    d, t = rod["d"], ft[:, 0]
    force = ft[:, 1:3] @ d
    a_rod = rod_acceleration(tip, t) @ d
    a_obj = rod_acceleration(obj, t) @ d
    stop = (t > rod["brake"] - STOP_LEAD_S) & (t < rod["stop"] + AFTER_STOP_S)
    still = (obj[:, 0] > rod["brake"] - STOP_LEAD_S) & (obj[:, 0] < rod["stop"] + AFTER_STOP_S)
    obj_speed = float(np.polyfit(obj[still, 0], obj[still, 1:3] @ d, 1)[0]) if still.sum() > 3 else math.nan
    removed = remove_tool_inertia(ft, tip, tool_mass_kg)[:, 1:3] @ d
    row = {
        "free": free,
        "object_speed_stop_mps": obj_speed,
        "stop_min_n": float(force[stop].min()),
        "stop_min_removed_n": float(removed[stop].min()),
        "stop_a_min_mps2": float(a_rod[stop].min()),
    }
    if free:
        base = (t > rod["brake"] - IMPULSE_LEAD_S - 0.1) & (t < rod["brake"] - IMPULSE_LEAD_S)
        c = float(force[base].mean())
        w = (t >= rod["brake"] - IMPULSE_LEAD_S) & (t <= rod["stop"] + AFTER_STOP_S)
        tw, fw = t[w], force[w] - c
        j = float(np.sum(np.diff(tw) * (fw[1:] + fw[:-1]) / 2))
        row["free_impulse_kg"] = -j / rod["speed"]
        row["free_regression_kg"] = float(_fit([a_rod[stop]], force[stop])[1])
    else:
        start = (t > rod["onset"] - START_LEAD_S) & (t < rod["onset"] + rod["ramp"] + AFTER_RAMP_S)
        for name, w in (("start", start), ("stop", stop)):
            coef = _fit([a_obj[w], a_rod[w]], force[w])
            row[f"contact_{name}_kg"] = float(coef[2])
            row[f"contact_{name}_plate_kg"] = float(coef[1])  # M, fitted beside it: a diagnostic
    return row


def measure(tool_mass_kg: float) -> pd.DataFrame:
    statuses = pd.read_csv(STATUSES, comment="#")
    lost = set(statuses.loc[statuses["status"] == "lost_contact", "file"])
    objects, settings = geo.load_objects(), IngestSettings()
    rows = []
    for entry in files.find_push_files(SAMPLE, ["plywood"], ["rect1", "hex"]):
        loaded = raw_push(entry, objects, settings)
        if loaded is None:
            continue
        row = measure_file(loaded[0], entry.name in lost, tool_mass_kg)
        if row:
            rows.append({"file": entry.name} | row)
    return pd.DataFrame(rows)


def steady_over_mg(tool_mass_kg: float) -> pd.DataFrame:
    """Per plywood shape: the usable pushes' phys_steady_fx / (M g), min, median and max."""
    k = physics_names(4).index("phys_steady_fx")
    rows = []
    for shape in ("rect1", "hex"):
        group = protocol.GROUPS.index(("plywood", shape))
        store, _ = build_group(SAMPLE, group, IngestSettings(tool_mass_kg=tool_mass_kg))
        ratios = []
        for i, row in enumerate(store.pushes.itertuples()):
            if row.status == "ok":
                rec = {c: np.asarray(v, float) for c, v in store.recording(i).items()}
                derived = signals.derive_signals(rec, row.face_angle_rad)
                ratios.append(physics_features(derived, rec["t_s"])[k] / (row.mass_kg * 9.81))
        rows.append(
            {"tool_mass_kg": tool_mass_kg, "shape": shape, "pushes": len(ratios)}
            | {"min": min(ratios), "median": float(np.median(ratios)), "max": max(ratios)}
        )
    return pd.DataFrame(rows)


def summary(per_file: pd.DataFrame) -> pd.DataFrame:
    """Per method: files, median, IQR, min and max of m_tool, kg."""
    methods = ["free_impulse_kg", "free_regression_kg", "contact_start_kg", "contact_stop_kg"]
    rows = []
    for m in methods + ["contact_start_plate_kg", "contact_stop_plate_kg"]:
        v = per_file[m].dropna() if m in per_file else pd.Series(dtype=float)
        rows.append(
            {
                "method": m.removesuffix("_kg"),
                "files": len(v),
                "median": v.median(),
                "q25": v.quantile(0.25),
                "q75": v.quantile(0.75),
                "min": v.min(),
                "max": v.max(),
            }
        )
    return pd.DataFrame(rows)


def main(per_file_csv: Path | None, tool_mass_kg: float | None) -> None:
    first = measure(0.0)
    mass = tool_mass_kg if tool_mass_kg is not None else float(first["free_impulse_kg"].median())
    per_file = measure(mass)
    if per_file_csv:
        per_file.to_csv(per_file_csv, index=False)
    pd.set_option("display.width", 250)
    pd.set_option("display.max_rows", 200)
    shown = per_file.copy()
    shown["file"] = shown["file"].str.replace("motion_surface=plywood_shape=", "").str.replace(".json", "")
    print(shown.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print("\nm_tool per method (kg):")
    print(summary(per_file).to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    free = per_file[per_file["free"]]
    print(
        "\nfree stops: plate speed along the push in the stop window "
        f"{free['object_speed_stop_mps'].abs().max():.4f} m/s at most"
    )
    for label, col in (("as read", "stop_min_n"), (f"m_tool {mass:.3f} kg removed", "stop_min_removed_n")):
        v = per_file[col]
        print(
            f"stop's minimum force along the push, {label}: median {v.median():.2f} N, "
            f"below -0.3 N in {int((v < -0.3).sum())} of {len(v)} files"
        )
    print("\nsteady force over Mg of the usable pushes (phys_steady_fx):")
    steady = pd.concat([steady_over_mg(0.0), steady_over_mg(mass)], ignore_index=True)
    print(steady.to_string(index=False, float_format=lambda v: f"{v:.3f}"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--per-file", type=Path, help="write the per-file table here")
    parser.add_argument(
        "--tool-mass",
        type=float,
        help="m_tool removed in the last columns (default: the free stops' median impulse)",
    )
    args = parser.parse_args()
    main(args.per_file, args.tool_mass)
