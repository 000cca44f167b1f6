"""Mass without μ from the inertia of a real push: does the momentum of the start (or the stop) carry it?

    python bench/momentum_mass.py                  # the real sample and simulated pushes, both engines
    python bench/momentum_mass.py --sim-pushes 0   # the real sample only
    python bench/momentum_mass.py --engines mujoco --sim-pushes 10 --per-file per_file.csv

While the rod accelerates the plate, F(t) = F_friction + M a(t): the only μ-free mass information of
a quasi-static push. Each estimator reads only the instruments (the F/T wrench with the reader's
offset removal, the rod's tip_pose, the tracked object pose); F is projected on the rod's direction
of motion d, or kept as a vector (the *_vector estimators) against the tracked plate's steady
velocity vector u (served where |u| is at least MIN_OBJECT_SPEED of the rod's speed):

- the rod's profile: the uniform-acceleration ramps (real_protocol.fit_ramp) fitted to the tip's
  travel: onset t_on, time to speed T, plateau speed V, the ramp down (brake → stop); the steady
  force c = mean F over [t_on + T + 50 ms, brake − 50 ms]; u a line fitted to the tracked travel
  over the same window;
- (a) impulse, a_rod / a_object / a_vector: J = ∫(F − c) dt over [t_on, t_on + 2T] (the ramp and
  as long again to settle), M = J / Δu with Δu = V (a sticking contact), the plate's speed along
  d, or J·u / |u|²;
- (b) Newton–Euler in integrated form, b / b_vector: I(t) = ∫_{t_on}^t F dt = c (t − t_on) +
  M v_rod(t) (v_rod the fitted profile; b_vector: M u v_rod(t) / V, one M for both components),
  least squares over [t_on, brake], b with its OLS standard error b_se (residuals correlated:
  a floor); b0 / b0_vector: from the force's breakaway t_b (the first F/T sample at which F
  reaches c: before it static friction can hold the plate), I(t) − I(t_b) = c (t − t_b) + M V
  over the steady part only (the steady impulse's intercept);
- (c) the stop: the same fit over [brake − 150 ms, stop + 100 ms], I = const + c · (min(t, stop)
  − t0) + M v_rod; bc: the whole push [t_on, stop + 100 ms].

Beside them, per push: the steady force's drift (first half of its window against the second)
times 2T and the F/T noise (the rest's std) over the window, N·s, against M V; and per engine
the impulse theorem in the engine's own 500 Hz record (engine_momentum: no sensors, no offset).

Run on the real sample (resources/mcube_real_sample, plywood rect1 and hex; frozen F/T streams
skipped) at the streams' own rates and on the 100 Hz push phase the workflow stores (ingest
build_group: the rod's, F/T's and tracker's samples on one time base), and on simulated pushes of
the recorded protocol (the stand-in's plate push in pybullet and MuJoCo: the real files' side,
position, angle and speed; rest, ramps, rates, noise and F/T offsets drawn from the recordings),
written as raw files and read back by the same reader. Nothing is fitted to the masses: the
windows come from the rod's measured ramp and fixed margins stated above; the true mass only
scores (APD = estimate / M − 1).
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from real_protocol import fit_ramp  # noqa: E402  (the ramp fit the stand-in's protocol was measured with)

from pushinertia.mcube import files, protocol  # noqa: E402
from pushinertia.mcube import geometry as geo  # noqa: E402
from pushinertia.mcube.ingest import IngestSettings, build_group, load_surfaces, read_streams, targets  # noqa: E402
from pushinertia.mcube.standin import (  # noqa: E402
    EPOCH_START_S,
    SynthParams,
    h5_bytes,
    push_figures,
    simulate_plate_push,
    to_streams,
)
from pushinertia.mcube.streams import (  # noqa: E402
    ft_offset,
    ft_repeat_fraction,
    ft_rest,
    push_phase,
    remove_ft_offset,
)

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "resources" / "mcube_real_sample"
SETTLE_MARGIN_S = (
    0.05  # the steady window starts this long after the ramp and ends this long before the brake
)
STOP_LEAD_S = 0.15  # the stop fit starts this long before the brake
AFTER_STOP_S = 0.1  # and ends this long after the rod stops
METHODS = ("a_rod", "a_object", "a_vector", "b", "b0", "b_vector", "b0_vector", "c", "bc")
MIN_OBJECT_SPEED = (
    0.5  # the vector estimators serve pushes whose plate moves at this share of the rod's speed
)


# ----------------------------------------------------------------------------- the rod's profile


def rod_profile(t: np.ndarray, xy: np.ndarray) -> dict | None:
    """The rod's ramps from its tip travel (t s, xy m): direction d, onset, time to speed T, speed
    V, brake and stop times (s, the stream's clock); None if the rod never moves 1 mm or the
    stream starts with the rod already moving (no rest to fit the ramp from)."""
    phase = push_phase(xy[:, 0], xy[:, 1])
    if phase is None:
        return None
    d = xy[-1] - xy[0]
    d = d / np.hypot(*d)
    s = (xy - xy[0]) @ d
    moved, settled = t[phase.start], t[min(phase.stop, len(t)) - 1]
    mid = (t > moved + 0.1) & (t < settled - 0.1)
    speed = float(np.polyfit(t[mid], s[mid], 1)[0])
    early = (t >= moved - 0.02) & (t <= moved + 0.15)
    onset, ramp = fit_ramp(t[early], s[early], speed)
    late = (t >= settled - 0.15) & (t <= settled + 0.02)
    last = t[late][-1]
    back, decel = fit_ramp((last - t[late])[::-1], (s[-1] - s[late])[::-1], speed)
    if moved - t[0] < 0.02 or ramp < 0.005:  # the ramp is not seen (real_protocol.MIN_TIP_REST_S)
        return None
    stop = last - back
    return {"d": d, "onset": onset, "ramp": ramp, "speed": speed, "brake": stop - decel, "stop": stop}


def rod_speed(t: np.ndarray, rod: dict) -> np.ndarray:
    """The fitted profile's speed at t (s), m/s."""
    on, ramp, v, brake, stop = (rod[k] for k in ("onset", "ramp", "speed", "brake", "stop"))
    return np.select(
        [t < on, t < on + ramp, t < brake, t < stop],
        [0.0, v * (t - on) / ramp, v, v * (stop - t) / (stop - brake)],
        0.0,
    )


def impulse(t: np.ndarray, force: np.ndarray, t0: float) -> tuple[np.ndarray, np.ndarray]:
    """(times, ∫_{t0}^t F dt N·s) by the trapezoid rule over the samples after t0, F at t0 interpolated."""
    after = t > t0
    times = np.r_[t0, t[after]]
    f = np.r_[np.interp(t0, t, force), force[after]]
    return times, np.r_[0.0, np.cumsum(np.diff(times) * (f[1:] + f[:-1]) / 2)]


def _lstsq(x: np.ndarray, y: np.ndarray, column: int) -> tuple[float, float]:
    """(coefficient, its OLS standard error) of one column of a least-squares fit."""
    if len(y) <= x.shape[1]:
        return math.nan, math.nan
    coef, *_ = np.linalg.lstsq(x, y, rcond=None)
    resid = y - x @ coef
    sigma2 = float(resid @ resid) / (len(y) - x.shape[1])
    cov = sigma2 * np.linalg.pinv(x.T @ x)
    return float(coef[column]), float(math.sqrt(max(cov[column, column], 0.0)))


# ----------------------------------------------------------------------------- the estimators


def estimates(t_ft, f_xy, t_tip, tip_xy, t_obj, obj_xy) -> dict:
    """Every estimator's mass (kg) of one push, from its wrench (store sign), rod and tracker."""
    out = {m: math.nan for m in METHODS} | {
        k: math.nan
        for k in ("b_se", "ramp_s", "object_speed_mps", "steady_force_n", "c_drift_ns", "j_noise_ns")
    }
    rod = rod_profile(t_tip, tip_xy)
    if rod is None:
        return out
    on, ramp, v, brake, stop = (rod[k] for k in ("onset", "ramp", "speed", "brake", "stop"))
    force = f_xy @ rod["d"]
    steady = (t_ft > on + ramp + SETTLE_MARGIN_S) & (t_ft < brake - SETTLE_MARGIN_S)
    if steady.sum() < 5:
        return out
    c = float(force[steady].mean())
    halves = np.array_split(force[steady], 2)
    # what a steady force off by its own drift (first half against second) does to J over 2T
    out["c_drift_ns"] = abs(float(halves[0].mean() - halves[1].mean())) * 2 * ramp
    rest = force[t_ft < on - 0.01]
    # the F/T noise's share of J: the rest's std over the window's samples
    n_window = int(np.sum((t_ft >= on) & (t_ft < on + 2 * ramp)))
    out["j_noise_ns"] = (
        float(np.std(rest)) * math.sqrt(n_window) * 2 * ramp / max(n_window, 1) if len(rest) > 2 else math.nan
    )
    moving = (t_obj > on + ramp + SETTLE_MARGIN_S) & (t_obj < brake - SETTLE_MARGIN_S)
    u_obj = (
        float(np.polyfit(t_obj[moving], (obj_xy[moving] - obj_xy[0]) @ rod["d"], 1)[0])
        if moving.sum() > 3
        else math.nan
    )
    out |= {"ramp_s": ramp, "object_speed_mps": u_obj, "steady_force_n": c}
    # the tracked plate's steady velocity vector (its CoM: the tracked origin), m/s
    u_vec = (
        np.array([np.polyfit(t_obj[moving], obj_xy[moving, k], 1)[0] for k in (0, 1)])
        if moving.sum() > 3
        else np.full(2, np.nan)
    )
    fast = bool(np.hypot(*u_vec) >= MIN_OBJECT_SPEED * v)
    c_vec = f_xy[steady].mean(axis=0)
    # (a) the impulse of the ramp and as long again
    times, total = impulse(t_ft, force, on)
    j = float(np.interp(on + 2 * ramp, times, total)) - c * 2 * ramp
    out["a_rod"] = j / v
    out["a_object"] = j / u_obj if u_obj > 0 else math.nan
    if fast:
        j_vec = (
            np.array([np.interp(on + 2 * ramp, *impulse(t_ft, f_xy[:, k], on)) for k in (0, 1)])
            - c_vec * 2 * ramp
        )
        out["a_vector"] = float(j_vec @ u_vec / (u_vec @ u_vec))
        # I(t) = c (t − t_on) + M u v_rod(t) / V, both components, one M
        tx, ix = impulse(t_ft, f_xy[:, 0], on)
        _, iy = impulse(t_ft, f_xy[:, 1], on)
        w = tx <= brake
        shape, z, lag = rod_speed(tx[w], rod) / v, np.zeros(w.sum()), tx[w] - on
        x = np.r_[np.c_[lag, z, u_vec[0] * shape], np.c_[z, lag, u_vec[1] * shape]]
        out["b_vector"], _ = _lstsq(x, np.r_[ix[w], iy[w]], 2)
    # (b) I(t) = c (t − t_on) + M v_rod(t) over [t_on, brake]
    w = times <= brake
    out["b"], out["b_se"] = _lstsq(np.c_[times[w] - on, rod_speed(times[w], rod)], total[w], 1)
    # (b0) from the breakaway: the first F/T sample after the onset at which F reaches c
    reached = np.flatnonzero((t_ft >= on) & (force >= c))
    if len(reached):
        tb = float(t_ft[reached[0]])
        tb_times, tb_total = impulse(t_ft, force, tb)
        w = (tb_times > on + ramp + SETTLE_MARGIN_S) & (tb_times < brake - SETTLE_MARGIN_S)
        intercept, _ = _lstsq(np.c_[np.ones(w.sum()), tb_times[w] - tb], tb_total[w], 0)
        out["b0"] = intercept / v
        if fast:  # the same intercept per component, against the tracked plate's velocity
            per = [
                _lstsq(np.c_[np.ones(w.sum()), tb_times[w] - tb], impulse(t_ft, f_xy[:, k], tb)[1][w], 0)[0]
                for k in (0, 1)
            ]
            out["b0_vector"] = float(np.asarray(per) @ u_vec / (u_vec @ u_vec))
    # (c) the stop: I = const + c · (min(t, stop) − t0) + M v_rod(t)
    t0 = brake - STOP_LEAD_S
    s_times, s_total = impulse(t_ft, force, t0)
    w = s_times <= stop + AFTER_STOP_S
    x = np.c_[np.ones(w.sum()), np.minimum(s_times[w], stop) - t0, rod_speed(s_times[w], rod)]
    out["c"], _ = _lstsq(x, s_total[w], 2)
    # (b+c) the whole push
    w = times <= stop + AFTER_STOP_S
    out["bc"], _ = _lstsq(np.c_[np.minimum(times[w], stop) - on, rod_speed(times[w], rod)], total[w], 1)
    return out


# ----------------------------------------------------------------------------- the pushes


def raw_push(entry, objects, settings: IngestSettings):
    """(streams with the reader's F/T offset removed, true mass kg) of one file; None if its F/T
    stream is frozen (ingest's ft_frozen)."""
    info = protocol.parse_name(entry.name)
    spec = objects[info["shape"]]
    streams, _ = read_streams(entry, info["speed_mmps"])
    if ft_repeat_fraction(streams["ft_wrench"]) > settings.max_ft_repeat_fraction:
        return None
    rest = ft_rest(streams, targets(spec, info["side"], info["s"])["face_angle_rad"])
    offset = ft_offset(rest, settings.rod_friction, settings.contact_force_n, settings.ft_offset_min_rest_s)
    if np.isfinite(offset).all():
        streams["ft_wrench"] = remove_ft_offset(streams["ft_wrench"], offset)
    return streams, spec.mass_kg


def measure_root(root: Path, source: str, shapes=("rect1", "hex")) -> pd.DataFrame:
    """Every estimator on each plywood push under root, raw rate and 100 Hz (one row per push × rate)."""
    objects, settings = geo.load_objects(), IngestSettings()
    rows = []
    for entry in files.find_push_files(root, ["plywood"], list(shapes)):
        loaded = raw_push(entry, objects, settings)
        if loaded is None:
            continue
        st, mass = loaded
        tip, obj, ft = st["tip_pose"], st["object_pose"], st["ft_wrench"]
        est = estimates(ft[:, 0], ft[:, 1:3], tip[:, 0], tip[:, 1:3], obj[:, 0], obj[:, 1:3])
        rows.append(
            {"source": source, "rate": "raw", "file": entry.name, "shape": entry.shape, "mass_kg": mass} | est
        )
    for shape in shapes:
        group = protocol.GROUPS.index(("plywood", shape))
        store, result = build_group(root, group, settings)
        names = dict(
            zip(result.checks["push_id"], result.checks["path"].map(lambda p: Path(p).name), strict=True)
        )
        for k, row in enumerate(store.pushes.itertuples()):
            if row.status != "ok":
                continue
            rec = store.recording(k)
            t = np.asarray(rec["t_s"], float)
            # the stored push phase starts at the rod's onset: the ramp needs rest before it, so
            # the first stored sample is repeated 0.05 s earlier (the rod at rest there)
            pad = np.r_[t[0] - 0.05, t]
            tip = np.r_[_xy(rec, "tip_x_m", "tip_y_m")[:1], _xy(rec, "tip_x_m", "tip_y_m")]
            est = estimates(t, _xy(rec, "fx_n", "fy_n"), pad, tip, t, _xy(rec, "object_x_m", "object_y_m"))
            rows.append(
                {
                    "source": source,
                    "rate": "100 Hz",
                    "file": names[row.push_id],
                    "shape": shape,
                    "mass_kg": row.mass_kg,
                }
                | est
            )
    return pd.DataFrame(rows)


def _xy(rec: dict, x: str, y: str) -> np.ndarray:
    return np.c_[np.asarray(rec[x], float), np.asarray(rec[y], float)]


def simulate(engine: str, n_pushes: int, seed: int, out: Path) -> None:
    """n_pushes plate pushes of the real rect1 files' protocol (name: side, position, angle, speed)
    in one engine, written as raw files under out/plywood/rect1/ as the stand-in writes them."""
    objects, surfaces = geo.load_objects(), load_surfaces()
    params = SynthParams(engine=engine)
    names = [e.name for e in files.find_push_files(SAMPLE, ["plywood"], ["rect1"])][:n_pushes]
    lo, hi = surfaces["plywood"]
    folder = out / "plywood" / "rect1"
    folder.mkdir(parents=True, exist_ok=True)
    for k, name in enumerate(names):
        info = protocol.parse_name(name)
        rng = np.random.default_rng([seed, k])
        recorded = params.recorded
        push = pd.Series(
            {
                "surface": "plywood",
                "shape": "rect1",
                "friction": float(rng.uniform(lo, hi)),
                "side": info["side"],
                "s": info["s"],
                "angle_rad": info["angle_rad"],
                "acc_mmps2": 0,
                "speed_mmps": info["speed_mmps"],
                "x0_m": 0.3,
                "y0_m": 0.0,
                "yaw0_rad": float(rng.uniform(-np.pi, np.pi)),
                "engine": engine,
                "rest_s": float(recorded.draw("rest_s", rng)),
                "ramp_s": float(recorded.draw("time_to_speed_s", rng)),
                "stop_s": float(recorded.draw("deceleration_s", rng)),
                "final_rest_s": float(recorded.draw("final_rest_s", rng)),
            }
        )
        record = simulate_plate_push(push, objects["rect1"], params)
        rest = push_figures(push, params)["rest_s"]
        streams = to_streams(record, EPOCH_START_S + 60.0 * k, params, rng, "none", rest)
        (folder / Path(name).with_suffix(".h5").name).write_bytes(h5_bytes(streams))


def engine_momentum(engine: str) -> pd.DataFrame:
    """The impulse theorem in the engine's own record (500 Hz, no noise, no offset): J / (M Δu)
    with J = ∫(F − c) dt over [t_on, t_on + W], c the mean force of the steady push, Δu the
    plate's velocity at t_on + W (vectors), for a central and an off-centre straight push and an
    angled one of rect1 on plywood (μ 0.26), ramp 52 ms."""
    spec = geo.load_objects()["rect1"]
    rows = []
    for s, angle in ((0.5, 0.0), (0.3, 0.0), (0.5, 0.698)):
        push = pd.Series(
            dict(surface="plywood", shape="rect1", friction=0.26, side=0, s=s, angle_rad=angle, acc_mmps2=0)
            | dict(speed_mmps=100, x0_m=0.3, y0_m=0.0, yaw0_rad=0.0, engine=engine, rest_s=0.2, ramp_s=0.052)
            | dict(stop_s=0.053, final_rest_s=0.3)
        )
        r = simulate_plate_push(push, spec, SynthParams(engine=engine))
        t, f, u = r[:, 0], r[:, 7:9], np.gradient(r[:, 4:6], r[:, 0], axis=0)
        dt, on = float(np.median(np.diff(t))), 0.2
        c = f[(t > on + 0.1) & (t < on + 0.4)].mean(axis=0)
        row = {"engine": engine, "s": s, "angle_rad": angle, "steady_force_n": float(np.hypot(*c))}
        for window in (0.052, 0.104, 0.2):
            w = (t >= on) & (t < on + window)
            j = (f[w] - c).sum(axis=0) * dt
            du = u[np.searchsorted(t, on + window)]
            row[f"J/(M du) {1000 * window:.0f} ms"] = float(j @ du / (spec.mass_kg * (du @ du)))
        rows.append(row)
    return pd.DataFrame(rows)


# ----------------------------------------------------------------------------- tables


def summary(per_file: pd.DataFrame) -> pd.DataFrame:
    """Mean and median |APD| (%) and the share served, per source × rate × shape × estimator."""
    rows = []
    for (source, rate, shape), group in per_file.groupby(["source", "rate", "shape"], sort=False):
        for method in METHODS:
            apd = 100 * (group[method] / group["mass_kg"] - 1).abs()
            served = apd.notna()
            rows.append(
                {
                    "source": source,
                    "rate": rate,
                    "shape": shape,
                    "estimator": method,
                    "pushes": len(group),
                    "served": int(served.sum()),
                    "mean |APD| %": apd[served].mean(),
                    "median |APD| %": apd[served].median(),
                    "median M / M_true": (group[method] / group["mass_kg"]).median(),
                }
            )
    return pd.DataFrame(rows)


def main(engines: list[str], n_sim: int, seed: int, per_file_csv: Path | None) -> None:
    tables = [measure_root(SAMPLE, "real")]
    for engine in engines if n_sim else []:
        with tempfile.TemporaryDirectory(prefix=f"momentum-{engine}-") as tmp:
            simulate(engine, n_sim, seed, Path(tmp))
            tables.append(measure_root(Path(tmp), f"sim {engine}", shapes=("rect1",)))
    per_file = pd.concat(tables, ignore_index=True)
    per_file["APD b %"] = 100 * (per_file["b"] / per_file["mass_kg"] - 1)
    if per_file_csv:
        per_file.to_csv(per_file_csv, index=False)
    pd.set_option("display.width", 250)
    pd.set_option("display.max_rows", 500)
    fmt = lambda v: f"{v:.3g}"  # noqa: E731
    columns = [
        "source",
        "rate",
        "file",
        "mass_kg",
        "ramp_s",
        "steady_force_n",
        "object_speed_mps",
        *METHODS,
        "b_se",
    ]
    shown = per_file[columns].copy()
    shown["file"] = (
        shown["file"]
        .str.replace("motion_surface=plywood_shape=", "")
        .str.replace(r"\.(json|h5)$", "", regex=True)
    )
    print("per push: each estimator's mass, kg (true mass in mass_kg)\n")
    print(shown.to_string(index=False, float_format=fmt))
    print("\nsummary\n")
    print(summary(per_file).to_string(index=False, float_format=fmt))
    errors = per_file.groupby(["source", "rate"])[
        ["steady_force_n", "c_drift_ns", "j_noise_ns", "object_speed_mps"]
    ].median()
    errors["M_true du_rod_ns"] = (per_file["mass_kg"] * 0.1).median()
    print("\nmedians: the steady force's drift over 2T and the F/T noise, against M V (N·s)\n")
    print(errors.to_string(float_format=fmt))
    if engines:
        print("\nthe impulse theorem in each engine's own 500 Hz record (no sensors)\n")
        print(pd.concat([engine_momentum(e) for e in engines]).to_string(index=False, float_format=fmt))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--engines", nargs="*", default=["pybullet", "mujoco"], help="engines of the simulated pushes"
    )
    parser.add_argument(
        "--sim-pushes",
        type=int,
        default=41,
        help="simulated pushes per engine: the protocols of the first N real rect1 files (0: none)",
    )
    parser.add_argument("--seed", type=int, default=30, help="seed of the simulated pushes' draws")
    parser.add_argument("--per-file", type=Path, default=None, help="also write the per-push table (CSV)")
    args = parser.parse_args()
    main(args.engines, args.sim_pushes, args.seed, args.per_file)
