"""Headless pybullet simulation of one quasi-static cube push, recorded as real instruments would.

The world: a finite table (lateral friction 1.0, so Bullet's product rule makes the cube–table
friction equal the cube's μ), a uniform cube at the origin with yaw 0, and a small rigid sphere tip
held by a stiff fixed constraint, i.e. position-controlled like a stiff robot. The tip pushes the
cube's -x face, so the face frame (x = inward normal, y along the face) starts aligned with the
world frame and the face angle in the object frame is 0.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pybullet as pb

from .grid import insert_inertia
from .signals import contact_fraction, rotate
from .store import SAMPLE_COLUMNS

log = logging.getLogger(__name__)

#: the physics engines a config may name (simulate.engine); pybullet is the method's
ENGINES = ("pybullet", "mujoco")
FACE_ANGLE_RAD = 0.0  # the pushed face's inward normal is the cube's +x axis
# A light tip lags its constraint target under load (15 mm at 29 N with 0.05 kg): the solver
# converges poorly across a large mass ratio. 1 kg keeps the lag well under a millimetre.
TIP_MASS_KG = 1.0
# Planar pushing: the tip's friction acts in the table plane. With full vertical friction the
# solver leaves a sticking tip pressing the cube down by 5-10% of Mg, so |f| exceeds μMg; scaling
# it to exactly 0 degenerates in Bullet (the tip then creeps ~7 mm along the face), 5% does not.
TIP_ANISOTROPY = [1.0, 1.0, 0.05]
# The cube spawns resting on the table but settles ~1 mm, and pushing before that biases |f| by
# ~5%. The pusher's approach gap (simulate.approach_gap_m, 2 mm: 33 ms at the fastest 0.06 m/s)
# gives it that time before contact; a 1 mm drop takes 14 ms.


@dataclass(frozen=True)
class SimParams:
    """Simulation settings (config `simulate`); lengths m, times s, forces N."""

    timestep_s: float = 0.01
    solver_iterations: int = 20
    sample_rate_hz: float = 100.0
    pusher_radius_m: float = 0.005
    pusher_friction: float = 0.5
    pusher_height_fraction: float = 0.25
    pusher_max_force_n: float = 500.0
    approach_gap_m: float = 0.002
    table_half_extent_m: float = 1.0
    max_tilt_rad: float = 0.2
    max_contact_loss_fraction: float = 0.05
    contact_force_n: float = 0.05
    gravity_mps2: float = 9.81
    engine: str = "pybullet"
    mujoco_timestep_s: float = 0.005
    mujoco_support_grid: int = 3

    @classmethod
    def from_config(cls, simulate: dict, contact_force_n: float) -> SimParams:
        keys = {k: v for k, v in simulate.items() if k in cls.__dataclass_fields__}
        return cls(**keys, contact_force_n=contact_force_n)

    def __post_init__(self):
        if self.engine not in ENGINES:
            raise ValueError(f"config key simulate.engine: {self.engine!r} is not one of {list(ENGINES)}")

    @property
    def step_key(self) -> str:
        """The config key of the engine's time step."""
        return "mujoco_timestep_s" if self.engine == "mujoco" else "timestep_s"

    @property
    def steps_per_sample(self) -> int:
        step = getattr(self, self.step_key)
        steps = 1.0 / (self.sample_rate_hz * step)
        if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
            raise ValueError(
                f"simulate.sample_rate_hz × simulate.{self.step_key} must be 1/k for a whole k "
                f"(got rate {self.sample_rate_hz} Hz, step {step} s)"
            )
        return int(round(steps))


def reset_world(
    client: int, timestep_s: float, solver_iterations: int, gravity_mps2: float, table_half_m: float
) -> int:
    """Empty the world and add the table; returns its id.

    The table's lateral friction is 1.0, so Bullet's product rule makes each contact with it
    take the other body's coefficient.
    """
    pb.resetSimulation(physicsClientId=client)
    pb.setPhysicsEngineParameter(
        fixedTimeStep=timestep_s,
        numSolverIterations=solver_iterations,
        deterministicOverlappingPairs=1,
        physicsClientId=client,
    )
    pb.setGravity(0, 0, -gravity_mps2, physicsClientId=client)
    shape = pb.createCollisionShape(
        pb.GEOM_BOX, halfExtents=[table_half_m, table_half_m, 0.05], physicsClientId=client
    )
    table = pb.createMultiBody(0, shape, basePosition=[0, 0, -0.05], physicsClientId=client)
    pb.changeDynamics(table, -1, lateralFriction=1.0, physicsClientId=client)
    return table


def add_pusher(
    client: int, shape: int, mass_kg: float, xyz: list, friction: float, object_friction: float, table: int
) -> tuple[int, int]:
    """A position-controlled pusher: a body held at xyz by a stiff fixed constraint.

    Returns (pusher, constraint). Bullet multiplies the two bodies' coefficients, so the pusher
    gets friction / object_friction: the pusher–object friction is `friction` whatever the
    object–table μ. Its friction acts in the table plane (TIP_ANISOTROPY), and it never touches
    the table.
    """
    pusher = pb.createMultiBody(mass_kg, shape, basePosition=xyz, physicsClientId=client)
    pb.changeDynamics(
        pusher,
        -1,
        lateralFriction=friction / object_friction,
        anisotropicFriction=TIP_ANISOTROPY,
        physicsClientId=client,
    )
    pb.setCollisionFilterPair(pusher, table, -1, -1, 0, physicsClientId=client)
    constraint = pb.createConstraint(
        pusher, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], xyz, physicsClientId=client
    )
    return pusher, constraint


@dataclass(frozen=True)
class Cube:
    """The pushed body of a plan row: a uniform cube, or one with a dense insert (grid.cube_grid).

    com_xy is the CoM in the cube frame from the centroid, which is the tracked frame (as a real
    tracker's, which sees the geometry); the insert holds insert_fraction of the mass.
    """

    mass_kg: float
    friction: float
    edge_m: float
    com_xy: tuple[float, float] = (0.0, 0.0)
    insert_fraction: float = 0.0
    insert_edge_m: float = 0.0
    insert_xy: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def of(cls, push: pd.Series) -> Cube:
        get = push.get  # plans of uniform cubes may lack the insert columns
        return cls(
            float(push["mass_kg"]),
            float(push["friction"]),
            float(push["edge_m"]),
            (float(get("com_x_m", 0.0)), float(get("com_y_m", 0.0))),
            float(get("insert_fraction", 0.0)),
            float(get("insert_edge_m", 0.0)),
            (float(get("insert_x_m", 0.0)), float(get("insert_y_m", 0.0))),
        )

    @property
    def uniform(self) -> bool:
        return self.insert_fraction == 0.0

    def inertia(self) -> tuple[float, float, float]:
        """(Ixx, Iyy, Izz) about the CoM, cube axes (grid.insert_inertia)."""
        ixx, iyy, izz = insert_inertia(
            self.mass_kg, self.edge_m, self.insert_fraction, self.insert_edge_m, self.insert_xy, self.com_xy
        )
        return float(ixx), float(iyy), float(izz)

    def com_world(self, centre_xy, yaw: float) -> np.ndarray:
        """The CoM in the world frame, from the tracked centre and yaw."""
        return np.asarray(centre_xy, dtype=float) + np.array(rotate(*self.com_xy, yaw))


class World:
    """One pybullet DIRECT client, reset before every push so no push depends on the one before."""

    def __init__(self, params: SimParams):
        self.params = params
        self.client = pb.connect(pb.DIRECT)

    def close(self) -> None:
        pb.disconnect(self.client)

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def build(self, cube: Cube, tip_xyz: np.ndarray):
        """Reset the world and add table, cube and tip; returns (cube, tip, constraint) ids."""
        p, c = self.params, self.client
        table = reset_world(c, p.timestep_s, p.solver_iterations, p.gravity_mps2, p.table_half_extent_m)
        half = cube.edge_m / 2
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[half] * 3, physicsClientId=c)
        # Bullet derives the inertia of a box from its shape and mass: uniform density. A cube
        # with an insert gets its CoM (the inertial frame) and its inertia about it set instead.
        body = pb.createMultiBody(
            cube.mass_kg,
            shape,
            basePosition=[0.0, 0.0, half],
            baseInertialFramePosition=[*cube.com_xy, 0.0],
            physicsClientId=c,
        )
        if not cube.uniform:
            pb.changeDynamics(body, -1, localInertiaDiagonal=list(cube.inertia()), physicsClientId=c)
        pb.changeDynamics(body, -1, lateralFriction=cube.friction, physicsClientId=c)
        tip_shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=p.pusher_radius_m, physicsClientId=c)
        tip, constraint = add_pusher(
            c, tip_shape, TIP_MASS_KG, tip_xyz.tolist(), p.pusher_friction, cube.friction, table
        )
        return body, tip, constraint

    def inertia_diagonal(self, body: int) -> tuple[float, float, float]:
        """The body's principal inertia, kg·m², as the engine uses it."""
        return pb.getDynamicsInfo(body, -1, physicsClientId=self.client)[2]

    def push(self, push: pd.Series) -> tuple[dict[str, np.ndarray], dict]:
        return _bullet_push(self, push)


def open_world(params: SimParams):
    """The world of params.engine: simulate.World (pybullet) or simulate_mujoco.MujocoWorld."""
    if params.engine == "mujoco":
        from .simulate_mujoco import MujocoWorld

        return MujocoWorld(params)
    return World(params)


def contact_wrench(client: int, cube: int, tip: int, tip_x: float, tip_y: float):
    """Force of the tip on a body (world, N), its z-moment about the tip axis (N·m), contact point.

    Plain floats rather than numpy: this runs at every sample, and numpy's per-call overhead
    would cost more than the physics step.
    """
    fx = fy = moment = 0.0
    point = None
    for cp in pb.getContactPoints(cube, tip, physicsClientId=client):
        # contactNormalOnB points from the tip (B) into the cube (A): positive force pushes the cube.
        n, d1, d2 = cp[7], cp[11], cp[13]
        cx = cp[9] * n[0] + cp[10] * d1[0] + cp[12] * d2[0]
        cy = cp[9] * n[1] + cp[10] * d1[1] + cp[12] * d2[1]
        fx += cx
        fy += cy
        moment += (cp[5][0] - tip_x) * cy - (cp[5][1] - tip_y) * cx
        point = cp[5][:2]
    return fx, fy, moment, point


def simulate_push(world, push: pd.Series) -> tuple[dict[str, np.ndarray], dict]:
    """Simulate one push of the plan in the world's engine; returns the recording (store sample
    columns) and its info.

    info holds the status, the targets rx_m, ry_m (r = CoM − first contact, face frame) and t0_s.
    The recording starts at the first sample whose F/T force exceeds contact_force_n, as a robot
    that starts logging on contact would.
    """
    return world.push(push)


def _bullet_push(world: World, push: pd.Series) -> tuple[dict[str, np.ndarray], dict]:
    p, c = world.params, world.client
    a = float(push["edge_m"])
    height = p.pusher_height_fraction * a
    start = np.array([-a / 2 - p.pusher_radius_m - p.approach_gap_m, push["start_m"], height])
    lateral = float(push["end_m"] - push["start_m"])
    direction = np.array([np.sqrt(push["length_m"] ** 2 - lateral**2), lateral, 0.0]) / push["length_m"]
    body = Cube.of(push)
    cube, tip, constraint = world.build(body, start)
    cx, cy = body.com_xy

    k = p.steps_per_sample
    n_steps = int(np.ceil(push["length_m"] / push["speed_mps"] / p.timestep_s))
    n_steps -= n_steps % k
    rows, contact_points, tilts = [], [], []
    sx, sy, sz = (float(v) for v in start)
    step_x, step_y = (float(v) * push["speed_mps"] * p.timestep_s for v in direction[:2])
    table = p.table_half_extent_m
    for step in range(1, n_steps + 1):
        target = [sx + step_x * step, sy + step_y * step, sz]
        pb.changeConstraint(constraint, target, maxForce=p.pusher_max_force_n, physicsClientId=c)
        pb.stepSimulation(physicsClientId=c)
        if step % k:
            continue
        tip_pos, tip_orn = pb.getBasePositionAndOrientation(tip, physicsClientId=c)
        com_pos, obj_orn = pb.getBasePositionAndOrientation(cube, physicsClientId=c)
        roll, pitch, yaw = pb.getEulerFromQuaternion(obj_orn)
        # Bullet reports the CoM; the recording holds the tracked centre, as a tracker sees it
        ox, oy = com_pos[0], com_pos[1]
        if cx or cy:
            dx, dy = rotate(cx, cy, yaw)
            ox, oy = ox - dx, oy - dy
        fx, fy, moment, point = contact_wrench(c, cube, tip, tip_pos[0], tip_pos[1])
        rows.append(
            (step * p.timestep_s, tip_pos[0], tip_pos[1], pb.getEulerFromQuaternion(tip_orn)[2])
            + (ox, oy, yaw, fx, fy, moment)
        )
        contact_points.append(point)
        tilts.append(max(abs(roll), abs(pitch)))
        if abs(ox) > table or abs(oy) > table:
            break  # off the table: nothing more to learn from this push

    return finish_push(rows, contact_points, tilts, p, body)


def finish_push(rows, contact_points: list, tilts: list, p: SimParams, cube: Cube):
    """(recording, info) of a push from its sample rows, contact points and tilts, any engine.

    rows: [t, tip x, y, yaw, tracked centre x, y, yaw, fx, fy, τz] per sample; contact_points:
    the contact (x, y) per sample (None or anything where there is none); tilts:
    max(|roll|, |pitch|).
    """
    a = cube.edge_m
    data = np.asarray(rows, dtype=float).reshape(len(rows), 10)
    in_contact = np.hypot(data[:, 7], data[:, 8]) > p.contact_force_n if len(data) else np.zeros(0, bool)
    info = {
        "status": "ok",
        "rx_m": np.nan,
        "ry_m": np.nan,
        "t0_s": np.nan,
        "face_angle_rad": FACE_ANGLE_RAD,
    }
    if not in_contact.any():
        info["status"] = "no_contact"
        return _recording(data[:0]), info
    first = int(np.argmax(in_contact))
    info["t0_s"] = float(data[first, 0])
    # r = CoM − first contact point, in the face frame at that instant (the true CoM, which the
    # tracked centre misses by the insert's offset).
    com = cube.com_world(data[first, 4:6], data[first, 6])
    r_world = com - np.asarray(contact_points[first])
    rx, ry = rotate(r_world[0], r_world[1], -(data[first, 6] + FACE_ANGLE_RAD))
    info["rx_m"], info["ry_m"] = float(rx), float(ry)

    obj_xy = data[:, 4:6]
    if np.abs(obj_xy).max() > p.table_half_extent_m - a / 2:
        info["status"] = "left_table"
    elif max(tilts[first:]) > p.max_tilt_rad:
        info["status"] = "tilted"
    recording = _recording(data[first:])
    if (
        info["status"] == "ok"
        and 1.0 - contact_fraction(recording, p.contact_force_n) > p.max_contact_loss_fraction
    ):
        info["status"] = "lost_contact"
    recording["t_s"] = recording["t_s"] - recording["t_s"][0]
    return recording, info


def _recording(data: np.ndarray) -> dict[str, np.ndarray]:
    """Columns of the sample rows, which are in store.SAMPLE_COLUMNS order."""
    return {name: data[:, i].copy() for i, name in enumerate(SAMPLE_COLUMNS)}


def push_seed(seed: int, push_id: int) -> int:
    """A push's own seed, from the run seed and its id only (never its shard)."""
    return int(np.random.SeedSequence([seed, push_id]).generate_state(1)[0])


def simulate_pushes(plan: pd.DataFrame, params: SimParams, seed: int, dataset: str = "sim"):
    """Simulate every push of `plan`; returns (metadata frame in store schema, recordings).

    Logs progress (pushes done of total, and the rate) about every 10% of the shard.
    """
    recordings, infos = [], []
    began = time.perf_counter()
    every = max(1, len(plan) // 10)
    with open_world(params) as world:
        for i, (_, push) in enumerate(plan.iterrows(), start=1):
            recording, info = simulate_push(world, push)
            recordings.append(recording)
            infos.append(info)
            if i % every == 0 or i == len(plan):
                elapsed = time.perf_counter() - began
                log.info("simulated %d/%d pushes, %.1f pushes/s", i, len(plan), i / max(elapsed, 1e-9))
    info = pd.DataFrame(infos)
    pushes = pd.DataFrame(
        {
            "push_id": plan["push_id"].to_numpy(),
            "dataset": dataset,
            "object": [f"cube{int(c):03d}" for c in plan["cube_id"]],
            "shape": "cube",
            "surface": [f"μ={m:.2f}" for m in plan["friction"]],
            "friction": plan["friction"].to_numpy(),
            "mass_kg": plan["mass_kg"].to_numpy(),
            "izz_kgm2": plan["izz_kgm2"].to_numpy(),
            "rx_m": info["rx_m"].to_numpy(),
            "ry_m": info["ry_m"].to_numpy(),
            "size_m": plan["edge_m"].to_numpy(),
            "speed_mps": plan["speed_mps"].to_numpy(),
            "acc_mps2": 0.0,
            "start_m": plan["start_m"].to_numpy(),
            "end_m": plan["end_m"].to_numpy(),
            "push_angle_rad": plan["push_angle_rad"].to_numpy(),
            "face_angle_rad": info["face_angle_rad"].to_numpy(),
            "t0_s": info["t0_s"].to_numpy(),
            "seed": [push_seed(seed, int(i)) for i in plan["push_id"]],
            "status": info["status"].to_numpy(),
        }
    )
    return pushes, recordings
