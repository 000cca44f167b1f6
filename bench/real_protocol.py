"""The recorded M-Cube protocol, measured from the real sample: what the stand-in draws.

    python bench/real_protocol.py                    # prints the figures
    python bench/real_protocol.py --write            # and rewrites src/pushinertia/data/mcube_protocol.csv
    python bench/real_protocol.py --root /data/mcube --per-file per_file.csv
    python bench/real_protocol.py --root STANDIN_FILES     # loose files: the stand-in, measured alike

Per file (resources/mcube_real_sample by default; constant-speed pushes only), from the raw
streams as the authors' tools wrote them:

- **clocks**: each stream's sample intervals (sorted, positive), its start after the earliest
  stream's first sample and its end before the latest stream's last, its share of rows out of
  time order and of repeated timestamps;
- **the rod** (tip_pose, the robot's own state): the time to reach the push speed and its
  acceleration (a ramp of uniform acceleration fitted to the travel), the rest from the
  recording's start to that ramp's start (where the tip stream starts later, to the rod's first
  0.1 mm, streams.push_phase), the peak acceleration over 16 ms windows, the speed's overshoot
  over the plateau, the ramp down (fitted likewise), the push length and the final rest (the rod
  stopped, still recording);
- **the sensors in the rest** (before the onset, the rod at the face): the F/T reading's median
  (its offset: fx, fy in the store's sign and robot frame, the in-plane magnitude, τz) and std,
  the tracker's x, y and yaw std, and the share of the offset along the push (a pre-load presses
  along it; a sensor offset points anywhere).

Prints each figure's quantiles over the files; with --write, the quantiles the stand-in draws
from (pushinertia.mcube.recorded) go to the data file, which names this script. Nothing here is
fitted to make an estimator score: the figures are the recordings'.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pandas as pd

from pushinertia.mcube import files, protocol
from pushinertia.mcube.recorded import DEFAULT_PROTOCOL_CSV, QUANTILES
from pushinertia.mcube.streams import ARRAYS, clean_stream, push_phase, store_wrench

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "resources" / "mcube_real_sample"
WINDOW_S = 0.016  # speed and acceleration windows: four samples of a ~250 Hz stream
REST_MARGIN_S = 0.01  # the rest's last samples before the onset are left out (the rod may start)
MIN_TIP_REST_S = 0.02  # a ramp is fitted only where the tip stream holds this much rest before it


def _ramp_travel(t: np.ndarray, onset_s: float, ramp_s: float, speed_mps: float) -> np.ndarray:
    """Travel of a rod accelerating uniformly to speed_mps over ramp_s from onset_s, m."""
    u = np.clip(t - onset_s, 0.0, None)
    return np.where(u < ramp_s, 0.5 * speed_mps / ramp_s * u * u, speed_mps * (u - ramp_s / 2))


def fit_ramp(t: np.ndarray, travel: np.ndarray, speed_mps: float) -> tuple[float, float]:
    """(onset s, time to speed s) of the uniform-acceleration ramp that fits the first 0.15 s of
    travel (m) best, by grid search (ms steps; the speed is the plateau's)."""
    best = (math.inf, 0.0, 0.0)
    for ramp in np.arange(0.002, 0.2, 0.001):
        for onset in np.arange(t[0], t[0] + 0.05, 0.0005):
            err = float(np.sum((_ramp_travel(t, onset, ramp, speed_mps) - travel) ** 2))
            if err < best[0]:
                best = (err, float(onset), float(ramp))
    return best[1], best[2]


def _speed(t: np.ndarray, d: np.ndarray):
    """Speed over WINDOW_S windows on a 1 ms grid: (times s, speed m/s)."""
    grid = np.arange(t[0], t[-1], 0.001)
    travel = np.interp(grid, t, d)
    k = int(round(WINDOW_S / 0.001))
    return grid[k // 2 : len(grid) - k + k // 2], (travel[k:] - travel[:-k]) / WINDOW_S


def measure_rod(tip: np.ndarray, start_s: float, end_s: float) -> dict:
    """The rod's profile from its cleaned tip_pose rows [t, x, y, yaw] (t s, epoch): the rest
    from start_s (the recording's first sample) to the ramp's start, the ramps, the push, and the
    final rest from the ramp down's end to end_s (the recording's last sample)."""
    t = tip[:, 0]
    d = np.hypot(tip[:, 1] - tip[0, 1], tip[:, 2] - tip[0, 2])
    phase = push_phase(tip[:, 1], tip[:, 2])
    moved, settled = t[phase.start], t[phase.stop - 1]  # 0.1 mm from the rests (streams.push_phase)
    length = float(d[-1])
    tv, v = _speed(t, d)
    edge = min(0.1, (settled - moved) / 3)  # clear of the ramps, also in a short, fast push
    plateau = float(np.median(v[(tv > moved + edge) & (tv < settled - edge)]))
    early = (t >= moved - 0.02) & (t <= moved + 0.15)
    onset, ramp = fit_ramp(t[early], d[early], plateau)
    # the ramp down: the same ramp fitted backwards in time from the rest at the end
    late = (t >= settled - 0.15) & (t <= settled + 0.02)
    last = t[late][-1]
    back_onset, decel = fit_ramp((last - t[late])[::-1], (length - d[late])[::-1], plateau)
    stop = last - back_onset
    # the ramp is seen only where the tip stream starts before the rod moves
    seen = moved - t[0] >= MIN_TIP_REST_S
    onset = onset if seen else moved
    resting = tip[t < onset - REST_MARGIN_S, 1:3]
    k = int(round(WINDOW_S / 0.001))
    acc = np.convolve(np.diff(v) / 0.001, np.ones(k) / k, mode="same")
    at_start = (tv[1:] > onset) & (tv[1:] < onset + 0.15)
    first = (tv > onset + ramp) & (tv < onset + ramp + 0.1)
    later = (tv > onset + ramp + 0.2) & (tv < onset + ramp + 0.3)
    return {
        "rest_s": float(onset - start_s),
        "tip_rest_s": float(max(onset - t[0], 0.0)),
        "time_to_speed_s": ramp if seen else math.nan,
        "ramp_acceleration_mps2": plateau / ramp if seen else math.nan,
        "peak_acceleration_mps2": float(acc[at_start].max()) if seen else math.nan,
        # the speed's largest excess over the plateau just after the ramp, and later in the
        # push: alike, it is the tip clock's jitter, not an overshoot
        "speed_overshoot": float(v[first].max() / plateau - 1.0) if first.any() and seen else math.nan,
        "speed_overshoot_later": float(v[later].max() / plateau - 1.0) if later.any() else math.nan,
        "plateau_speed_mps": plateau,
        "deceleration_s": decel,
        "position_overshoot_m": float(d.max() - length),
        "push_length_m": length,
        "push_s": float(stop - onset),
        "final_rest_s": float(end_s - stop),
        "tip_rest_xy_std_m": float(_robust_std(resting).mean()) if len(resting) >= 3 else math.nan,
    }


def measure_rest(streams: dict, onset_s: float, push_xy: np.ndarray) -> dict:
    """The sensors in the rest before onset_s (epoch s): F/T median (store sign) and std, the
    tracker's std, and the offset's share along the push direction push_xy (unit)."""
    ft, obj = streams["ft_wrench"], streams["object_pose"]
    rest_ft = ft[ft[:, 0] < onset_s - REST_MARGIN_S]
    rest_obj = obj[obj[:, 0] < onset_s - REST_MARGIN_S]
    out = {
        "ft_rest_s": float(max(onset_s - ft[0, 0], 0.0)),
        "ft_rest_samples": len(rest_ft),
        "tracker_rest_samples": len(rest_obj),
    }
    if len(rest_ft) >= 3:
        wrench = store_wrench(rest_ft[:, 1:])
        median = np.median(wrench, axis=0)
        plane = float(np.hypot(median[0], median[1]))
        held = bool(np.any(_robust_std(wrench) == 0))
        out |= {
            "ft_held": held,
            "offset_fx_n": float(median[0]),
            "offset_fy_n": float(median[1]),
            "offset_inplane_n": plane,
            "offset_tz_nm": float(median[2]),
            "offset_along_push": float(median[:2] @ push_xy / plane) if plane > 0 else math.nan,
            # a held reading (constant, as in some files) says nothing about the sensor's noise
            "force_std_n": math.nan if held else float(_robust_std(wrench[:, :2]).mean()),
            "torque_std_nm": math.nan if held else float(_robust_std(wrench[:, 2:])[0]),
        }
    if len(rest_obj) >= 3:
        out |= {
            "tracker_xy_std_m": float(_robust_std(rest_obj[:, 1:3]).mean()),
            "tracker_yaw_std_rad": float(_robust_std(np.unwrap(rest_obj[:, 3:], axis=0))[0]),
        }
    return out


def _robust_std(a: np.ndarray) -> np.ndarray:
    """Per column 1.4826 × the median absolute deviation: a std that one step or outlier in a
    short rest does not inflate."""
    return 1.4826 * np.median(np.abs(a - np.median(a, axis=0)), axis=0)


def measure_file(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """(per-file figures, each stream's sample intervals s) of one push file."""
    info = protocol.parse_name(path.name)
    raw = files.read_push_file(path)
    streams = {k: clean_stream(raw[k]) for k in ARRAYS}
    start = min(streams[k][0, 0] for k in ARRAYS)
    end = max(streams[k][-1, 0] for k in ARRAYS)
    row = {
        "file": path.name,
        "surface": info["surface"],
        "shape": info["shape"],
        "speed_mmps": info["speed_mmps"],
    }
    intervals = {}
    for key in ARRAYS:
        a, r = streams[key], raw[key]
        short = key.split("_")[0]
        intervals[key] = np.diff(a[:, 0])
        row[f"{short}_start_s"] = float(a[0, 0] - start)
        row[f"{short}_end_s"] = float(end - a[-1, 0])
        row[f"{short}_rate_hz"] = float((len(a) - 1) / (a[-1, 0] - a[0, 0]))
        row[f"{short}_out_of_order"] = float(np.mean(np.diff(r[:, 0]) < 0))
        row[f"{short}_repeated"] = float(np.mean(np.diff(np.sort(r[:, 0])) == 0))
    tip = streams["tip_pose"]
    row |= measure_rod(tip, start, end)
    onset = start + row["rest_s"]
    motion = tip[-1, 1:3] - tip[0, 1:3]
    row |= measure_rest(streams, onset, motion / np.hypot(*motion))
    return row, intervals


#: figure -> unit, the stand-in's quantity; what the stand-in draws per push
DRAWN = {
    "rest_s": "s",
    "time_to_speed_s": "s",
    "deceleration_s": "s",
    "final_rest_s": "s",
    "tip_rest_s": "s",
    "ft_rest_s": "s",
    "object_end_s": "s",
    "ft_end_s": "s",
    "tip_end_s": "s",
    "object_out_of_order": "1",
    "offset_inplane_n": "N",
    "offset_tz_nm": "N·m",
    "force_std_n": "N",
    "torque_std_nm": "N·m",
    "tracker_xy_std_m": "m",
    "tracker_yaw_std_rad": "rad",
}


def quantile_table(per_file: pd.DataFrame, intervals: dict[str, np.ndarray]) -> pd.DataFrame:
    """One row per drawn quantity: unit, n and its QUANTILES (over files, or over all of a
    stream's sample intervals for <stream>_interval_s)."""
    rows = []
    for key, values in intervals.items():
        rows.append((f"{key.split('_')[0]}_interval_s", "s", values))
    for name, unit in DRAWN.items():
        rows.append((name, unit, per_file[name].dropna().to_numpy()))
    table = []
    for name, unit, values in rows:
        q = np.quantile(values, QUANTILES)
        table.append(
            {"quantity": name, "unit": unit, "n": len(values)}
            | {f"q{p:g}": v for p, v in zip(100 * np.asarray(QUANTILES), q, strict=True)}
        )
    return pd.DataFrame(table)


def measure(root: Path) -> tuple[pd.DataFrame, dict[str, np.ndarray]]:
    """Every constant-speed file under root: the per-file table and the pooled intervals."""
    rows, pooled = [], {k: [] for k in ARRAYS}
    for path in sorted(p for p in root.rglob("*") if p.suffix in (".json", ".h5")):
        if protocol.is_accelerating(protocol.parse_name(path.name)):
            continue
        row, intervals = measure_file(path)
        rows.append(row)
        for key in ARRAYS:
            pooled[key].append(intervals[key])
    return pd.DataFrame(rows), {k: np.concatenate(v) for k, v in pooled.items()}


def write_csv(table: pd.DataFrame, path: Path, root: Path, n_files: int) -> None:
    where = root.relative_to(ROOT) if root.is_relative_to(ROOT) else root
    header = (
        "# The recorded M-Cube protocol the stand-in draws (pushinertia.mcube.recorded): quantiles of\n"
        f"# each figure over {n_files} real recordings ({where}),\n"
        "# measured by bench/real_protocol.py --write (rerun it to regenerate; its docstring defines each\n"
        "# figure). <stream>_interval_s pools every sample interval of that stream.\n"
    )
    path.write_text(header + table.to_csv(index=False, float_format="%.6g"))


def main(root: Path, write: bool, per_file_csv: Path | None) -> None:
    per_file, intervals = measure(root)
    if per_file_csv:
        per_file.to_csv(per_file_csv, index=False)
    pd.set_option("display.width", 200)
    figures = [c for c in per_file.columns if c not in ("file", "surface", "shape", "speed_mmps")]
    summary = per_file.groupby(["surface", "shape", "speed_mmps"])[figures].median().T
    summary.columns = [f"{a}/{b} {c:.0f} mm/s" for a, b, c in summary.columns]
    summary["all (median)"] = per_file[figures].median()
    summary["all (min)"] = per_file[figures].min()
    summary["all (max)"] = per_file[figures].max()
    print(f"{len(per_file)} constant-speed files under {root}; medians per surface × shape × speed:\n")
    print(summary.to_string(float_format=lambda v: f"{v:.4g}"))
    table = quantile_table(per_file, intervals)
    print("\nwhat the stand-in draws (quantiles):\n")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    if write:
        write_csv(table, DEFAULT_PROTOCOL_CSV, root, len(per_file))
        print(f"\nwrote {DEFAULT_PROTOCOL_CSV}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--root", type=Path, default=SAMPLE, help="real push files (default: the sample)")
    parser.add_argument("--write", action="store_true", help="rewrite the stand-in's data file")
    parser.add_argument("--per-file", type=Path, default=None, help="also write the per-file figures (CSV)")
    args = parser.parse_args()
    main(args.root, args.write, args.per_file)
