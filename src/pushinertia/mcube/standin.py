"""A stand-in for the M-Cube dataset, run with the dataset's protocol and written in its format.

This machine has no copy of the real dataset, so `synthesize` simulates its protocol in pybullet
and writes what the authors' tools wrote, with the authors' conventions (protocol, geometry and
streams state them; nothing here restates one):

- the 11 plates (outlines of `geometry`, published mass, Izz and CoM) on the 4 surfaces; the rod
  (4.75 mm) starts at the contact, rests 0.5 s with logging on, pushes 5 cm at one of the
  dataset's 10 speeds (or accelerates at one of its 8 rates) and rests again; sides, positions
  and angles on the dataset's grids; repeats of the nominal push with ``_rep=%04d`` names in the
  ``straight_push_rep`` tree;
- three unsynchronised ~250 Hz streams with Unix timestamps, jitter, repeated rows and sensor
  noise; yaw wrapped as a tracker reports it, with tracker flips (±π/2, π) in a few % of the
  files and, rarer, a jump no repair can undo; ft_wrench as the object's wrench on the rod;
- ``<root>/<surface>/<shape>/<shape>_h5.zip`` archives (the pu surface's with an inner folder).

Because it follows the authors' conventions, not the reader's, reading it back is a test of the
reader: a reader convention flipped makes the ingest's self-check fail (tests/test_mcube.py).
"""

from __future__ import annotations

import io
import logging
import tempfile
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pybullet as pb

from ..signals import rotate
from ..simulate import add_pusher, contact_wrench, reset_world
from . import geometry as geo
from . import protocol as proto
from .ingest import load_surfaces

log = logging.getLogger(__name__)

ROD_FRICTION = 0.25  # rod–plate friction of the stand-in
STREAM_RATE_HZ = 250.0
EPOCH_START_S = 1.47e9  # mid-2016, when the dataset was recorded


@dataclass(frozen=True)
class SynthParams:
    """Settings of the stand-in: 500 Hz physics (finer than the 250 Hz streams), sensor noise,
    and the shares of accelerating pushes, repeats, tracker flips and irreparable jumps.

    Bullet pads convex meshes with a ~1 mm collision margin: the rod, placed at the contact,
    would start inside that shell and kick the plate. collision_margin_m shrinks it on both.
    """

    timestep_s: float = 0.002
    solver_iterations: int = 20
    tip_mass_kg: float = 1.0
    max_force_n: float = 200.0
    approach_gap_m: float = 0.0002
    collision_margin_m: float = 0.0001
    settle_s: float = 0.3
    end_rest_s: float = 0.3
    jitter_s: float = 0.0004
    duplicate_fraction: float = 0.01
    force_noise_n: float = 0.02
    moment_noise_nm: float = 0.0005
    tracker_noise_m: float = 0.0001
    tracker_noise_rad: float = 0.001
    accelerating_fraction: float = 0.05
    repeat_fraction: float = 0.03
    flip_fraction: float = 0.04
    jump_fraction: float = 0.005


def synth_plan(n_pushes: int, seed: int, objects: dict, surfaces: dict, params: SynthParams) -> pd.DataFrame:
    """The pushes to synthesise, one row each: where the file goes, its name and its protocol.

    Push k's draw depends on (seed, k) only. Its surface × shape cycles through protocol.GROUPS;
    side, s, t and the speed or acceleration come from the dataset's grids. A drawn parameter set
    that already exists is drawn again, as the dataset holds each once; repeats are the nominal
    push (protocol.REP_NOMINAL), numbered from 0000 per surface × shape.
    """
    rows, seen = [], set()
    reps: dict[tuple, int] = {}
    for k in range(n_pushes):
        surface, shape = proto.GROUPS[k % len(proto.GROUPS)]
        spec = objects[shape]
        rng = np.random.default_rng([seed, k, 0])
        lo, hi = surfaces[surface]
        row = {"surface": surface, "shape": shape, "friction": float(rng.uniform(lo, hi))}
        if rng.uniform() < params.repeat_fraction:
            rep = reps.get((surface, shape), 0)
            reps[(surface, shape)] = rep + 1
            row |= proto.REP_NOMINAL | {"rep": rep, "reptype": "normal"}
        else:
            for _ in range(1000):
                protocol = _draw(rng, spec, params)
                key = (surface, shape) + tuple(protocol.values())
                if key not in seen:
                    break
            else:
                raise ValueError(f"{n_pushes} stand-in pushes exhaust the protocol grid of {surface}/{shape}")
            seen.add(key)
            row |= protocol | {"rep": None, "reptype": ""}
        row |= {
            "x0_m": float(rng.uniform(0.25, 0.35)),
            "y0_m": float(rng.uniform(-0.05, 0.05)),
            "yaw0_rad": float(rng.uniform(-np.pi, np.pi)),
            "defect": str(rng.choice(["none", "flip", "jump"], p=_defect_odds(params))),
        }
        rows.append(row)
    plan = pd.DataFrame(rows)
    plan["name"] = [
        proto.push_name(r.surface, r.shape, r.acc_mmps2, r.speed_mmps, r.side, r.s, r.angle_rad, _rep(r.rep))
        for r in plan.itertuples()
    ]
    return plan


def _rep(value):
    return None if value is None or pd.isna(value) else int(value)


def _defect_odds(params: SynthParams) -> list[float]:
    return [1 - params.flip_fraction - params.jump_fraction, params.flip_fraction, params.jump_fraction]


def _draw(rng: np.random.Generator, spec: geo.ObjectSpec, params: SynthParams) -> dict:
    positions = proto.ROUND_POSITIONS if spec.round else proto.POLYGON_POSITIONS
    accelerating = rng.uniform() < params.accelerating_fraction
    return {
        "side": int(rng.integers(geo.side_count(spec))),
        "s": float(rng.choice(positions)),
        "angle_rad": float(rng.choice(proto.PUSH_ANGLES_RAD)),
        "acc_mmps2": int(rng.choice(proto.ACCELERATIONS_MMPS2)) if accelerating else 0,
        "speed_mmps": proto.ACCELERATING_SPEED_MMPS if accelerating else int(rng.choice(proto.SPEEDS_MMPS)),
    }


# ----------------------------------------------------------------------------- the plate in pybullet


def _prism_obj(path: Path, outline: np.ndarray, half_thickness: float) -> None:
    """A convex plate outline extruded to ±half_thickness, as a Wavefront .obj file."""
    k = len(outline)
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for z in (-half_thickness, half_thickness) for x, y in outline]
    lines += ["f " + " ".join(str(i + 1) for i in reversed(range(k)))]  # bottom
    lines += ["f " + " ".join(str(k + i + 1) for i in range(k))]  # top
    lines += [f"f {i + 1} {(i + 1) % k + 1} {(i + 1) % k + k + 1} {i + k + 1}" for i in range(k)]
    path.write_text("\n".join(lines) + "\n")


def _clip(points: np.ndarray, y_min: float, y_max: float) -> np.ndarray:
    """A polygon clipped to the strip y_min <= y <= y_max (Sutherland–Hodgman, two edges)."""
    for sign, bound in ((1.0, y_min), (-1.0, -y_max)):
        out = []
        for a, b in zip(points, np.roll(points, -1, axis=0), strict=True):
            da, db = sign * a[1] - bound, sign * b[1] - bound
            if da >= 0:
                out.append(a)
            if da * db < 0:
                out.append(a + (b - a) * da / (da - db))
        points = np.array(out)
        if not len(points):
            break
    return points


def convex_strips(outline: np.ndarray, n_strips: int = 24) -> list[np.ndarray]:
    """A non-convex outline as the convex hulls of n_strips horizontal strips (for Bullet, which
    collides convex pieces only); each strip's hull is as (k, 2) counter-clockwise points."""
    from scipy.spatial import ConvexHull

    edges = np.linspace(outline[:, 1].min(), outline[:, 1].max(), n_strips + 1)
    pieces = []
    for y0, y1 in zip(edges[:-1], edges[1:], strict=True):
        part = _clip(outline, y0, y1)
        if len(part) >= 3:
            pieces.append(part[ConvexHull(part).vertices])
    return pieces


def _collision_shape(client: int, spec: geo.ObjectSpec, workdir: Path) -> int:
    """Convex hull of the outline; the non-convex butterfly as convex strips."""
    half = spec.thickness_m / 2
    if spec.kind != "butterfly":
        points = [(x, y, z) for x, y in geo.outline(spec, n_points=96) for z in (-half, half)]
        return pb.createCollisionShape(pb.GEOM_MESH, vertices=points, physicsClientId=client)
    files = sorted(str(f) for f in workdir.glob(f"{spec.shape}_*.obj"))
    if not files:  # the same strips for every push: written once per run, not per push
        for k, piece in enumerate(convex_strips(geo.vertices(spec))):
            files.append(str(workdir / f"{spec.shape}_{k:02d}.obj"))
            _prism_obj(Path(files[-1]), piece, half)
    return pb.createCollisionShapeArray(
        [pb.GEOM_MESH] * len(files),
        fileNames=files,
        meshScales=[[1, 1, 1]] * len(files),
        physicsClientId=client,
    )


def object_body(client: int, spec: geo.ObjectSpec, position, yaw: float, workdir: Path) -> int:
    """The plate as a rigid body with the published mass, Izz and CoM, its tracked frame at position."""
    half = spec.thickness_m / 2
    body = pb.createMultiBody(
        spec.mass_kg,
        _collision_shape(client, spec, workdir),
        basePosition=[position[0], position[1], half],
        baseOrientation=pb.getQuaternionFromEuler([0, 0, yaw]),
        baseInertialFramePosition=[spec.com_x_m, spec.com_y_m, 0.0],
        physicsClientId=client,
    )
    # Bullet would take the inertia of the hull's bounding box: set the published Izz (thin plate).
    pb.changeDynamics(
        body,
        -1,
        localInertiaDiagonal=[spec.izz_kgm2 / 2, spec.izz_kgm2 / 2, spec.izz_kgm2],
        physicsClientId=client,
    )
    return body


def tracked_pose(client: int, body: int, spec: geo.ObjectSpec) -> tuple[float, float, float]:
    """Pose of the dataset's tracked frame; pybullet reports the CoM's."""
    pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    return tracked_frame(spec, pos[0], pos[1], pb.getEulerFromQuaternion(orn)[2])


def tracked_frame(spec: geo.ObjectSpec, com_x, com_y, yaw):
    """The tracked frame's (x, y, yaw) from the CoM's (floats or arrays): off it by the CoM offset."""
    dx, dy = rotate(spec.com_x_m, spec.com_y_m, yaw)
    return com_x - dx, com_y - dy, yaw


def simulate_push(client: int, push, spec: geo.ObjectSpec, params: SynthParams, workdir: Path) -> np.ndarray:
    """One push at the physics rate, from the start of logging to its end.

    Returns rows [t, rod x, y, yaw, object x, y, yaw, fx, fy, τz]: t from the start of logging
    (s), the tracked frame's pose, and the rod's wrench **on the plate** (robot frame).
    """
    p = params
    table = reset_world(client, p.timestep_s, p.solver_iterations, 9.81, 1.0)
    body = object_body(client, spec, (push.x0_m, push.y0_m), push.yaw0_rad, workdir)
    pb.changeDynamics(
        body, -1, lateralFriction=push.friction, collisionMargin=p.collision_margin_m, physicsClientId=client
    )

    contact, normal_out = geo.contact_and_normal(spec, push.side, push.s)
    rod_obj = contact + (proto.ROD_RADIUS_M + p.approach_gap_m) * normal_out
    start = np.array([push.x0_m, push.y0_m]) + np.array(rotate(rod_obj[0], rod_obj[1], push.yaw0_rad))
    inward = np.array(rotate(-normal_out[0], -normal_out[1], push.yaw0_rad + push.angle_rad))
    height = spec.thickness_m / 2
    rod_shape = pb.createCollisionShape(
        pb.GEOM_CYLINDER, radius=proto.ROD_RADIUS_M, height=0.02, physicsClientId=client
    )
    anchor = [start[0], start[1], height]
    rod, constraint = add_pusher(client, rod_shape, p.tip_mass_kg, anchor, ROD_FRICTION, push.friction, table)
    pb.changeDynamics(rod, -1, collisionMargin=p.collision_margin_m, physicsClientId=client)
    for _ in range(int(round(p.settle_s / p.timestep_s))):  # the plate settles before logging
        pb.stepSimulation(physicsClientId=client)

    info = {"acc_mmps2": push.acc_mmps2, "speed_mmps": push.speed_mmps}
    duration = proto.REST_S + proto.push_duration_s(info) + p.end_rest_s
    n_steps = int(np.ceil(duration / p.timestep_s))
    travel = proto.rod_travel_m(info, np.arange(1, n_steps + 1) * p.timestep_s - proto.REST_S)
    # the rod's targets all at once (the same values), and rows as tuples, not numpy per step
    targets = (start + inward * travel[:, None]).tolist()
    rows, held = [], None
    for target in targets:
        if target != held:  # the rod rests before and after the push: a held target is set once
            pb.changeConstraint(constraint, [*target, height], maxForce=p.max_force_n, physicsClientId=client)
            held = target
        pb.stepSimulation(physicsClientId=client)
        tip = pb.getBasePositionAndOrientation(rod, physicsClientId=client)[0]
        com, orn = pb.getBasePositionAndOrientation(body, physicsClientId=client)
        fx, fy, moment, _ = contact_wrench(client, body, rod, tip[0], tip[1])
        rows.append((tip[0], tip[1], com[0], com[1], pb.getEulerFromQuaternion(orn)[2], fx, fy, moment))
    # the clock and the tracked frame for all steps at once (the same values as step by step)
    tip_x, tip_y, com_x, com_y, yaw, fx, fy, moment = np.array(rows, dtype=float).reshape(n_steps, 8).T
    t = np.arange(1, n_steps + 1) * p.timestep_s
    tracked = tracked_frame(spec, com_x, com_y, yaw)
    return np.column_stack([t, tip_x, tip_y, np.zeros(n_steps), *tracked, fx, fy, moment])


# ----------------------------------------------------------------------------- as the sensors wrote it


def to_streams(
    record: np.ndarray, t0_s: float, params: SynthParams, rng: np.random.Generator, defect: str
) -> dict:
    """The three raw arrays of a push file, as the authors' tools wrote them.

    Own ~250 Hz clocks with jitter, repeated rows, sensor noise; yaw wrapped; the wrench turned
    into ft_wrench (the object's on the rod: protocol of `streams`); a tracker flip or an
    irreparable yaw jump where `defect` says so.
    """
    t = record[:, 0]
    record = record.copy()
    record[:, 6] = np.unwrap(record[:, 6])  # interpolate yaw across ±π, then wrap it as a tracker does
    streams = {}
    noise = {
        "tip_pose": (0.0, 0.0, 0.0),
        "object_pose": (params.tracker_noise_m, params.tracker_noise_m, params.tracker_noise_rad),
        "ft_wrench": (params.force_noise_n, params.force_noise_n, params.moment_noise_nm),
    }
    for key, columns in (("tip_pose", [1, 2, 3]), ("object_pose", [4, 5, 6]), ("ft_wrench", [7, 8, 9])):
        offset = rng.uniform(0, 1 / STREAM_RATE_HZ)
        n = int((t[-1] - t[0] - offset) * STREAM_RATE_HZ)
        times = t[0] + offset + np.arange(n) / STREAM_RATE_HZ + rng.normal(0, params.jitter_s, n)
        times = np.sort(np.clip(times, t[0], t[-1]))
        values = np.column_stack([np.interp(times, t, record[:, c]) for c in columns])
        values += rng.normal(0, 1, values.shape) * noise[key]
        if key == "ft_wrench":
            values = -values  # the object's wrench on the rod (streams.FT_TO_STORE_SIGN)
        if key == "object_pose":
            values[:, 2] = _tracker_defect(values[:, 2], rng, defect)
            values[:, 2] = np.angle(np.exp(1j * values[:, 2]))
        rows = np.column_stack([t0_s + times, values])
        dupes = np.sort(rng.choice(n, size=int(params.duplicate_fraction * n), replace=False))
        streams[key] = np.insert(rows, dupes, rows[dupes], axis=0)
    return streams


def _tracker_defect(yaw: np.ndarray, rng: np.random.Generator, defect: str) -> np.ndarray:
    """A run of flipped samples (±π/2 or π, as a tracker confusing symmetric poses), or a 1 rad
    jump for the rest of the file (no flip, no repair)."""
    yaw = yaw.copy()
    n = len(yaw)
    if defect == "flip":
        begin = int(rng.integers(n // 4, max(n // 4 + 1, 3 * n // 4)))
        yaw[begin : begin + int(rng.integers(2, 12))] += float(rng.choice([np.pi / 2, -np.pi / 2, np.pi]))
    elif defect == "jump":
        yaw[int(rng.integers(n // 4, max(n // 4 + 1, 3 * n // 4))) :] += 1.0
    return yaw


def h5_bytes(streams: dict) -> bytes:
    """One push in the dataset's .h5 layout: datasets tip_pose, object_pose, ft_wrench of (n, 4).

    h5py outside store.py: this writes the dataset's foreign raw format, not the push store.
    """
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as h5:
        for key, values in streams.items():
            h5.create_dataset(key, data=np.asarray(values, dtype=np.float64))
    return buffer.getvalue()


def archive_member(surface: str, shape: str, name: str) -> str:
    """A file's path inside ``<shape>_h5.zip``: flat, or in an inner folder on the pu surface."""
    return f"{shape}_h5/{name}" if surface == "pu" else name


#: every member's time stamp: zip stores the write time, so without one fixed date the same
#: stand-in would differ byte for byte from run to run (and DVC would see new data)
MEMBER_DATE = (1980, 1, 1, 0, 0, 0)


def write_archive(path: Path, members: dict[str, bytes]) -> None:
    """``<shape>_h5.zip`` holding `members` (member name -> bytes), written under a temporary name."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for member, data in members.items():
            zf.writestr(zipfile.ZipInfo(member, date_time=MEMBER_DATE), data)
    tmp.replace(path)


def write_file(path: Path, data: bytes) -> None:
    """One loose push file, written under a temporary name."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    tmp.write_bytes(data)
    tmp.replace(path)


def synthesize(
    root: str | Path,
    n_pushes: int,
    seed: int,
    objects_csv: str | Path = geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path | None = None,
    params: SynthParams | None = None,
) -> pd.DataFrame:
    """Write `n_pushes` stand-in pushes under `root`; returns the plan (one row per file).

    Each push's streams are seeded by its own plan row, so the data do not depend on the others.
    """
    params = params or SynthParams()
    objects = geo.load_objects(objects_csv)
    surfaces = load_surfaces(surfaces_csv) if surfaces_csv else load_surfaces()
    plan = synth_plan(n_pushes, seed, objects, surfaces, params)
    root = Path(root)
    began = time.perf_counter()
    client = pb.connect(pb.DIRECT)
    try:
        with tempfile.TemporaryDirectory() as workdir:
            for (surface, shape), group in plan.groupby(["surface", "shape"], sort=True):
                _write_group(client, root, surface, shape, group, objects[shape], params, Path(workdir), seed)
    finally:
        pb.disconnect(client)
    rate = len(plan) / max(time.perf_counter() - began, 1e-9)
    log.info("synthesised %d pushes, %.1f pushes/s", len(plan), rate)
    return plan


def _write_group(
    client, root: Path, surface, shape, group: pd.DataFrame, spec, params, workdir, seed
) -> None:
    members = {}
    for k, push in zip(group.index, group.itertuples(), strict=True):
        record = simulate_push(client, push, spec, params, workdir)
        rng = np.random.default_rng([seed, int(k), 1])
        data = h5_bytes(to_streams(record, EPOCH_START_S + 60.0 * int(k), params, rng, push.defect))
        if push.reptype:
            write_file(root / proto.REP_TREE / surface / shape / push.reptype / push.name, data)
        else:
            members[archive_member(surface, shape, push.name)] = data
    if members:
        write_archive(root / surface / shape / f"{shape}_h5.zip", members)
    log.info("%s/%s: %d pushes written", surface, shape, len(group))
