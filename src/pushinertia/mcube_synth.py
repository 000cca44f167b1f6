"""A stand-in for the M-Cube pushing dataset, written in its exact on-disk format.

This machine has no copy of the real dataset, so `synthesize` simulates the dataset's protocol in
pybullet — the 11 steel plates on the 4 surfaces, pushed by a 4.75 mm rod at a side, position and
angle, 5 cm at constant speed (a few at constant acceleration) — and writes one file per push
exactly as the real dataset stores it: `<root>/<surface>/<shape>/motion_surface=..._t=....h5` with
`tip_pose`, `object_pose` and `ft_wrench` arrays [t, x, y, yaw] / [t, fx, fy, τz], Unix
timestamps, and three unsynchronised ~250 Hz streams with timing jitter and occasional duplicate
rows. The same reader (`mcube.ingest`) then reads it as it would read the real data.

Frames: the robot (world) frame; object poses are of the dataset's tracked frame (the centroid,
or for the triangles the frame of `shapes`), not of the CoM. `ft_wrench` is the force the rod
applies to the object and the z-moment about the rod's axis.
"""

from __future__ import annotations

import logging
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pybullet as pb

from . import shapes
from .mcube import load_surfaces
from .signals import rotate
from .simulate import _wrench, add_pusher, reset_world

log = logging.getLogger(__name__)

ROD_RADIUS_M = 0.00475
ROD_FRICTION = 0.25  # rod–object friction of the dataset's setup
PUSH_LENGTH_M = 0.05
STREAM_RATE_HZ = 250.0
SPEEDS_MMPS = (10, 20, 50, 75, 100)
ACCELERATIONS_MMPS2 = (100, 200, 500)
ANGLE_LIMIT_RAD = 1.396  # ±80° from the contact normal
POSITIONS = (0.2, 0.35, 0.5, 0.65, 0.8)
EPOCH_START_S = 1.47e9  # mid-2016, when the dataset was recorded


@dataclass(frozen=True)
class SynthParams:
    """Simulation settings of the stand-in: 500 Hz physics, finer than the 250 Hz streams."""

    timestep_s: float = 0.002
    solver_iterations: int = 20
    tip_mass_kg: float = 1.0
    max_force_n: float = 200.0
    approach_gap_m: float = 0.0003
    jitter_s: float = 0.0004
    duplicate_fraction: float = 0.01
    accelerating_fraction: float = 0.05


def synth_plan(n_pushes: int, seed: int, objects: dict, surfaces: dict, accelerating_fraction: float):
    """The pushes to synthesise: shape, surface, μ, side, s, angle, speed or acceleration, rep.

    Drawn with the dataset's protocol; repeated parameter sets get a `rep` number, as in the real
    file names.
    """
    names = sorted(objects)
    rows = []
    angles = np.round(np.linspace(-ANGLE_LIMIT_RAD, ANGLE_LIMIT_RAD, 9), 3)
    for k in range(n_pushes):
        rng = np.random.default_rng([seed, k, 0])  # push k's protocol depends on k alone
        shape = names[k % len(names)]
        surface = sorted(surfaces)[(k // len(names)) % len(surfaces)]
        lo, hi = surfaces[surface]
        spec = objects[shape]
        side = int(rng.integers(shapes.side_count(spec)))
        s = float(rng.uniform(0, 1)) if spec.geometry == "ellipse" else float(rng.choice(POSITIONS))
        accelerating = rng.uniform() < accelerating_fraction
        speed, acceleration = int(rng.choice(SPEEDS_MMPS)), int(rng.choice(ACCELERATIONS_MMPS2))
        rows.append(
            {
                "shape": shape,
                "surface": surface,
                "friction": float(rng.uniform(lo, hi)),
                "side": side,
                "s": round(s, 3),
                "angle_rad": float(rng.choice(angles)),
                "speed_mmps": -1 if accelerating else speed,
                "acc_mmps2": acceleration if accelerating else 0,
                "x0_m": float(rng.uniform(0.25, 0.35)),
                "y0_m": float(rng.uniform(-0.05, 0.05)),
                "yaw0_rad": float(rng.uniform(-np.pi, np.pi)),
            }
        )
    plan = pd.DataFrame(rows)
    keys = ["surface", "shape", "acc_mmps2", "speed_mmps", "side", "s", "angle_rad"]
    plan["rep"] = plan.groupby(keys).cumcount()
    plan["name"] = [file_name(row) for row in plan.itertuples()]
    return plan


def file_name(row) -> str:
    """The dataset's file name for a push (with `_rep=NNNN` for repeats)."""
    name = (
        f"motion_surface={row.surface}_shape={row.shape}_a={row.acc_mmps2:.0f}_v={row.speed_mmps:.0f}"
        f"_i={row.side:.3f}_s={row.s:.3f}_t={row.angle_rad:.3f}"
    )
    return name + (f"_rep={row.rep:04d}" if row.rep else "") + ".h5"


def _prism_obj(path: Path, outline: np.ndarray, half_thickness: float) -> None:
    """A convex plate outline extruded to ±half_thickness, as a Wavefront .obj file."""
    k = len(outline)
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for z in (-half_thickness, half_thickness) for x, y in outline]
    lines += ["f " + " ".join(str(i + 1) for i in reversed(range(k)))]  # bottom
    lines += ["f " + " ".join(str(k + i + 1) for i in range(k))]  # top
    lines += [f"f {i + 1} {(i + 1) % k + 1} {(i + 1) % k + k + 1} {i + k + 1}" for i in range(k)]
    path.write_text("\n".join(lines) + "\n")


def _collision_shape(client: int, spec: shapes.ObjectSpec, workdir: Path) -> int:
    """Convex hull of the outline; the non-convex butterfly as two convex trapezoids."""
    half = spec.thickness_m / 2
    if spec.geometry != "butterfly":
        points = [(x, y, z) for x, y in shapes.outline(spec, n_points=96) for z in (-half, half)]
        return pb.createCollisionShape(pb.GEOM_MESH, vertices=points, physicsClientId=client)
    # pybullet builds compound shapes only from mesh files
    v = shapes.vertices(spec)
    files = []
    for k, part in enumerate((v[[0, 1, 2, 5]], v[[5, 2, 3, 4]])):
        files.append(str(workdir / f"{spec.shape}_{k}.obj"))
        _prism_obj(Path(files[-1]), part, half)
    return pb.createCollisionShapeArray(
        [pb.GEOM_MESH] * 2, fileNames=files, meshScales=[[1, 1, 1]] * 2, physicsClientId=client
    )


def _object_body(client: int, spec: shapes.ObjectSpec, position, yaw: float, workdir: Path) -> int:
    """The plate as a rigid body whose mass, Izz and CoM are the published ones."""
    half = spec.thickness_m / 2
    com = [spec.com_x_m, spec.com_y_m, 0.0]
    body = pb.createMultiBody(
        spec.mass_kg,
        _collision_shape(client, spec, workdir),
        basePosition=[position[0], position[1], half],
        baseOrientation=pb.getQuaternionFromEuler([0, 0, yaw]),
        baseInertialFramePosition=com,
        physicsClientId=client,
    )
    # Bullet would take the inertia of the hull's bounding box: set the published Izz (thin plate:
    # Ixx + Iyy = Izz).
    pb.changeDynamics(
        body,
        -1,
        localInertiaDiagonal=[spec.izz_kgm2 / 2, spec.izz_kgm2 / 2, spec.izz_kgm2],
        physicsClientId=client,
    )
    return body


def _tracked_pose(client: int, body: int, spec: shapes.ObjectSpec) -> tuple[float, float, float]:
    """Pose of the dataset's tracked frame; pybullet reports the CoM's."""
    pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    yaw = pb.getEulerFromQuaternion(orn)[2]
    dx, dy = rotate(spec.com_x_m, spec.com_y_m, yaw)
    return pos[0] - dx, pos[1] - dy, yaw


def simulate_mcube_push(
    client: int, push, spec: shapes.ObjectSpec, params: SynthParams, workdir: Path
) -> np.ndarray:
    """One push at the physics rate: rows [t, tip x, y, yaw, object x, y, yaw, fx, fy, τz]."""
    p = params
    table = reset_world(client, p.timestep_s, p.solver_iterations, 9.81, 1.0)
    body = _object_body(client, spec, (push.x0_m, push.y0_m), push.yaw0_rad, workdir)
    pb.changeDynamics(body, -1, lateralFriction=push.friction, physicsClientId=client)

    # Contact point and inward normal in the robot frame at the start.
    cx, cy = shapes.contact_point(spec, push.side, push.s)
    wx, wy = rotate(cx, cy, push.yaw0_rad)
    normal = push.yaw0_rad + shapes.inward_normal_angle(spec, push.side, push.s)
    back = ROD_RADIUS_M + p.approach_gap_m
    start = np.array([push.x0_m + wx - back * np.cos(normal), push.y0_m + wy - back * np.sin(normal)])
    heading = normal + push.angle_rad
    direction = np.array([np.cos(heading), np.sin(heading)])
    height = spec.thickness_m / 2
    anchor = [start[0], start[1], height]
    rod_shape = pb.createCollisionShape(
        pb.GEOM_CYLINDER, radius=ROD_RADIUS_M, height=0.02, physicsClientId=client
    )
    rod, constraint = add_pusher(client, rod_shape, p.tip_mass_kg, anchor, ROD_FRICTION, push.friction, table)
    for _ in range(int(0.3 / p.timestep_s)):  # let the plate settle before the rod moves
        pb.stepSimulation(physicsClientId=client)

    rows, step = [], 0
    while True:
        t = step * p.timestep_s
        if push.speed_mmps > 0:
            travelled = push.speed_mmps / 1000 * t
        else:
            travelled = 0.5 * push.acc_mmps2 / 1000 * t * t
        if travelled > PUSH_LENGTH_M:
            break
        target = start + direction * travelled
        pb.changeConstraint(
            constraint, [target[0], target[1], height], maxForce=p.max_force_n, physicsClientId=client
        )
        pb.stepSimulation(physicsClientId=client)
        tip = pb.getBasePositionAndOrientation(rod, physicsClientId=client)[0]
        ox, oy, oyaw = _tracked_pose(client, body, spec)
        fx, fy, moment, _ = _wrench(client, body, rod, tip[0], tip[1])
        rows.append((t + p.timestep_s, tip[0], tip[1], 0.0, ox, oy, oyaw, fx, fy, moment))
        step += 1
    return np.asarray(rows, dtype=float).reshape(len(rows), 10)


def to_streams(record: np.ndarray, t0_s: float, params: SynthParams, rng: np.random.Generator) -> dict:
    """Three unsynchronised ~250 Hz streams with jitter and duplicate rows, as the real sensors gave.

    Yaw is wrapped to (-π, π] as a tracker reports it.
    """
    t = record[:, 0]
    streams = {}
    for key, columns in (("tip_pose", [1, 2, 3]), ("object_pose", [4, 5, 6]), ("ft_wrench", [7, 8, 9])):
        offset = rng.uniform(0, 1 / STREAM_RATE_HZ)
        n = int((t[-1] - t[0] - offset) * STREAM_RATE_HZ)
        times = t[0] + offset + np.arange(n) / STREAM_RATE_HZ + rng.normal(0, params.jitter_s, n)
        times = np.sort(np.clip(times, t[0], t[-1]))
        values = np.column_stack([np.interp(times, t, record[:, c]) for c in columns])
        if key != "ft_wrench":
            values[:, 2] = np.angle(np.exp(1j * values[:, 2]))
        rows = np.column_stack([t0_s + times, values])
        dupes = rng.choice(n, size=int(params.duplicate_fraction * n), replace=False)
        streams[key] = np.insert(rows, np.sort(dupes), rows[np.sort(dupes)], axis=0)
    return streams


def write_push_file(path: Path, streams: dict) -> None:
    """One push in the dataset's .h5 layout: datasets tip_pose, object_pose, ft_wrench of (n, 4)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    with h5py.File(tmp, "w") as h5:
        for key, values in streams.items():
            h5.create_dataset(key, data=np.asarray(values, dtype=np.float64))
    tmp.replace(path)


def synthesize(
    root: str | Path,
    n_pushes: int,
    seed: int,
    objects_csv: str | Path = shapes.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path | None = None,
    params: SynthParams | None = None,
) -> pd.DataFrame:
    """Write `n_pushes` stand-in pushes under `root`; returns the plan with the files written.

    Each push's streams are seeded by its own plan row, so the data do not depend on the others.
    """
    params = params or SynthParams()
    objects = shapes.load_objects(objects_csv)
    surfaces = load_surfaces(surfaces_csv) if surfaces_csv else load_surfaces()
    plan = synth_plan(n_pushes, seed, objects, surfaces, params.accelerating_fraction)
    root = Path(root)
    began = time.perf_counter()
    client = pb.connect(pb.DIRECT)
    try:
        with tempfile.TemporaryDirectory() as workdir:
            _synthesize_all(client, plan, objects, params, root, Path(workdir), seed)
    finally:
        pb.disconnect(client)
    log.info("synthesised %d pushes in %.0f s", len(plan), time.perf_counter() - began)
    return plan


def _synthesize_all(client, plan, objects, params, root: Path, workdir: Path, seed: int) -> None:
    began, n_pushes = time.perf_counter(), len(plan)
    for k, push in enumerate(plan.itertuples()):
        record = simulate_mcube_push(client, push, objects[push.shape], params, workdir)
        rng = np.random.default_rng([seed, k, 1])
        streams = to_streams(record, EPOCH_START_S + 60.0 * k, params, rng)
        write_push_file(root / push.surface / push.shape / push.name, streams)
        if (k + 1) % max(1, n_pushes // 10) == 0:
            rate = (k + 1) / (time.perf_counter() - began)
            log.info("synthesised %d/%d pushes, %.1f pushes/s", k + 1, n_pushes, rate)
