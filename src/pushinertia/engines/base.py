"""The world interface every engine implements, and what the engines share.

A push is described once, engine-neutrally, as a `PushPlan`: the body (a `Cube` of the cube grid
or a `Plate` of the M-Cube set, each with its mass, inertia, CoM, friction and start pose), the
`Pusher` (a position-controlled tip or rod) and the path of its target, step by step. An engine
builds the plan's bodies in its own terms (`World.load`) and steps it (`World.push`), returning
the `Samples` it measured: per sample [t, tip x, y, yaw, tracked centre x, y, yaw, fx, fy, τz],
the contact point and the tilt. `finish_push` turns a cube push's samples into the store's
recording and its info (status, targets rx, ry, t0), alike for every engine.

Frames: world frame, table top at z = 0. The tracked frame of a body is its geometric frame (the
cube's centroid, the plate's outline origin), as a tracker that sees the geometry reports it;
the CoM sits com_xy from it. Forces are the pusher's on the body, N, world frame.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..grid import insert_inertia
from ..signals import contact_fraction, rotate
from ..store import SAMPLE_COLUMNS

if TYPE_CHECKING:
    from . import SimParams

FACE_ANGLE_RAD = 0.0  # the cube's pushed face's inward normal is the cube's +x axis
# A light tip lags its constraint target under load (15 mm at 29 N with 0.05 kg in Bullet): the
# solver converges poorly across a large mass ratio. 1 kg keeps the lag well under a millimetre.
TIP_MASS_KG = 1.0
#: a plate's feet (Plate.support_xy) are spheres of this radius; the outline is lifted by their
#: diameter, so the table touches the feet only and the rod, at mid-plane, the outline only
FOOT_RADIUS_M = 0.001


# ----------------------------------------------------------------------------- bodies


@dataclass(frozen=True)
class Cube:
    """The pushed body of a cube-grid plan row: a uniform cube, or one with a dense insert
    (grid.cube_grid), resting at the origin with yaw 0.

    com_xy is the CoM in the cube frame from the centroid, which is the tracked frame (as a real
    tracker's, which sees the geometry); the insert holds insert_fraction of the mass. Lengths m,
    mass kg.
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
        """(Ixx, Iyy, Izz) about the CoM, cube axes, kg·m² (grid.insert_inertia)."""
        ixx, iyy, izz = insert_inertia(
            self.mass_kg, self.edge_m, self.insert_fraction, self.insert_edge_m, self.insert_xy, self.com_xy
        )
        return float(ixx), float(iyy), float(izz)

    def com_world(self, centre_xy, yaw: float) -> np.ndarray:
        """The CoM in the world frame (m), from the tracked centre (m) and yaw (rad)."""
        return np.asarray(centre_xy, dtype=float) + np.array(rotate(*self.com_xy, yaw))

    def tracked_xy(self, com_x: float, com_y: float, yaw: float) -> tuple[float, float]:
        """The tracked centre (m, world) of one sample from the CoM's, as plain floats: this runs
        at every sample, where numpy's per-call overhead would cost more than the physics step."""
        cx, cy = self.com_xy
        if cx or cy:
            dx, dy = rotate(cx, cy, yaw)
            return com_x - dx, com_y - dy
        return com_x, com_y

    def tracked_centres(self, com_x: np.ndarray, com_y: np.ndarray, yaw: np.ndarray):
        """The tracked centres (x, y arrays, m, world) of samples, each as tracked_xy gives it."""
        xy = [self.tracked_xy(*v) for v in zip(com_x.tolist(), com_y.tolist(), yaw.tolist(), strict=True)]
        return np.array(xy, dtype=float).reshape(len(xy), 2).T


@dataclass(frozen=True, eq=False)
class Plate:
    """A flat plate (an M-Cube object): a convex outline, or convex pieces of a non-convex one,
    extruded to thickness_m, resting at xy with yaw_rad.

    pieces : (k, 2) float arrays, m, tracked frame; one piece for a convex outline (the engines
        collide its hull), several for a non-convex one (their union is the outline).
    com_xy : the CoM from the tracked frame's origin, m. The inertia is the published Izz's thin
        plate: (Izz/2, Izz/2, Izz) about the CoM, kg·m².
    name : names the pieces (an engine may cache what it builds from them under it).
    collision_margin_m : Bullet pads convex meshes with a ~1 mm shell; this shrinks it (Bullet only).
    support_xy : where the plate rests on the table, tracked frame, m: feet (FOOT_RADIUS_M
        spheres) spread over its footprint, so the table carries its weight there. Empty: the
        outline's hull rests on the table, and both engines then carry it on a few of the hull's
        rim vertices (a corner support no flat plate on a flat table has; docs/engines.md).
    """

    name: str
    pieces: tuple[np.ndarray, ...]
    thickness_m: float
    mass_kg: float
    izz_kgm2: float
    com_xy: tuple[float, float]
    friction: float
    xy: tuple[float, float]
    yaw_rad: float
    collision_margin_m: float | None = None
    support_xy: tuple[tuple[float, float], ...] = ()

    def inertia(self) -> tuple[float, float, float]:
        return self.izz_kgm2 / 2, self.izz_kgm2 / 2, self.izz_kgm2

    @property
    def lift_m(self) -> float:
        """How far the outline's bottom sits above the table: the feet's diameter, or 0."""
        return 2 * FOOT_RADIUS_M if self.support_xy else 0.0

    def tracked(self, com_x, com_y, yaw):
        """The tracked frame's (x, y, yaw) from the CoM's (floats or arrays): off it by the CoM offset."""
        dx, dy = rotate(self.com_xy[0], self.com_xy[1], yaw)
        return com_x - dx, com_y - dy, yaw

    def tracked_xy(self, com_x: float, com_y: float, yaw: float) -> tuple[float, float]:
        x, y, _ = self.tracked(com_x, com_y, yaw)
        return x, y

    def tracked_centres(self, com_x: np.ndarray, com_y: np.ndarray, yaw: np.ndarray):
        """The tracked centres (x, y arrays, m, world) of samples, all at once."""
        x, y, _ = self.tracked(com_x, com_y, yaw)
        return x, y


@dataclass(frozen=True)
class Pusher:
    """The position-controlled pusher: a sphere tip (cube pushes) or an upright cylinder rod (the
    M-Cube probe), held at its target by a stiff servo of at most max_force_n (N).

    friction is the pusher–body coefficient; the pusher never touches the table. Lengths m.
    """

    shape: str  # "sphere" or "cylinder"
    radius_m: float
    friction: float
    max_force_n: float
    mass_kg: float = TIP_MASS_KG
    length_m: float = 0.0  # the cylinder's
    collision_margin_m: float | None = None  # Bullet only; None keeps Bullet's default


# ----------------------------------------------------------------------------- the push plan


@dataclass(frozen=True, eq=False)
class PushPlan:
    """One push, engine-neutral: the body, the pusher and the path of the pusher's target.

    The target starts at start_xyz (m, world; z is the pusher's height, held) and is at
    start + travel_m[i] · direction_xy after physics step i + 1 (step_s each), once the body has
    rested settle_s with the pusher at the start. A sample is taken every steps_per_sample steps,
    its time t = step · step_s from the first step after the rest. stop_beyond_m: the push ends at
    the first sample whose tracked centre is farther than that from the origin along x or y (off
    the table), or None.

    speed_mps: the constant speed of a cube push, whose per-step target pybullet forms as
    start + step · (direction · speed · step_s), the arithmetic its recordings were made with (it
    rounds differently from start + travel · direction in the last bit); None for other paths.
    """

    body: Cube | Plate
    pusher: Pusher
    start_xyz: tuple[float, float, float]
    direction_xy: np.ndarray
    travel_m: np.ndarray
    step_s: float
    steps_per_sample: int = 1
    settle_s: float = 0.0
    stop_beyond_m: float | None = None
    speed_mps: float | None = None

    @property
    def n_steps(self) -> int:
        return len(self.travel_m)

    def targets_xy(self) -> np.ndarray:
        """(n_steps, 2) the pusher's target after each step, m, world."""
        return np.asarray(self.start_xyz[:2]) + self.travel_m[:, None] * self.direction_xy

    def sample_times_s(self, n_samples: int) -> np.ndarray:
        """The times of the first n_samples samples, s from the first step after the rest."""
        k = self.steps_per_sample
        return np.arange(1, n_samples * k + 1)[k - 1 :: k] * self.step_s


def cube_plan(push: pd.Series, params: SimParams) -> PushPlan:
    """The plan of one cube-grid push (profiles.push_plan row) at the engine's step.

    The tip starts approach_gap_m before the cube's -x face at start_m along it, at
    pusher_height_fraction of the edge, and moves length_m at speed_mps towards end_m; the
    number of steps is whole samples. The push stops once the cube's centre is off the table.
    """
    p = params
    a = float(push["edge_m"])
    step_s, k = p.step_s, p.steps_per_sample
    start = (-a / 2 - p.pusher_radius_m - p.approach_gap_m, push["start_m"], p.pusher_height_fraction * a)
    lateral = float(push["end_m"] - push["start_m"])
    direction = np.array([np.sqrt(push["length_m"] ** 2 - lateral**2), lateral]) / push["length_m"]
    n_steps = int(np.ceil(push["length_m"] / push["speed_mps"] / step_s))
    n_steps -= n_steps % k
    speed = float(push["speed_mps"])
    return PushPlan(
        body=Cube.of(push),
        pusher=Pusher("sphere", p.pusher_radius_m, p.pusher_friction, p.pusher_max_force_n),
        start_xyz=tuple(float(v) for v in start),
        direction_xy=direction,
        travel_m=speed * (np.arange(1, n_steps + 1) * step_s),
        step_s=step_s,
        steps_per_sample=k,
        stop_beyond_m=p.table_half_extent_m,
        speed_mps=push["speed_mps"],
    )


# ----------------------------------------------------------------------------- what a push records


@dataclass
class Samples:
    """What an engine measured in a push, one entry per sample.

    rows : (n, 10) float, [t s, tip x m, tip y m, tip yaw rad, tracked centre x m, y m, yaw rad,
        fx N, fy N, τz N·m] with the pusher's force on the body (world) and its z-moment about
        the tip's axis.
    contact_points : (x, y) of the contact, m, world (None where there is none).
    tilts : max(|roll|, |pitch|) of the body, rad.
    """

    rows: np.ndarray
    contact_points: list
    tilts: list


def finish_push(samples: Samples, p: SimParams, cube: Cube):
    """(recording, info) of a cube push from its samples, any engine.

    The recording holds the store's sample columns from the first sample whose force exceeds
    contact_force_n, as a robot that starts logging on contact would, t from there. info holds
    the status (ok, no_contact, left_table, tilted, lost_contact), the targets rx_m, ry_m
    (r = CoM − first contact, face frame), t0_s and face_angle_rad.
    """
    rows, contact_points, tilts = samples.rows, samples.contact_points, samples.tilts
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


# ----------------------------------------------------------------------------- the interface


class World(ABC):
    """One engine's world. Every push starts from an empty world (no push depends on the one
    before); a world may hold what outlives pushes (a client, built meshes) until close().

    Subclasses set `step_key`: the config key (of `simulate`) of their physics time step.
    """

    step_key: str = "timestep_s"

    def __init__(self, params: SimParams):
        self.params = params

    def close(self) -> None:  # noqa: B027 (an engine with nothing to release keeps it)
        """Release the engine's resources."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @abstractmethod
    def load(self, plan: PushPlan):
        """Empty the world and build the plan's table, body and pusher; returns the engine's handles."""

    @abstractmethod
    def push(self, plan: PushPlan) -> Samples:
        """Load the plan and step it: the samples of the push."""

    @abstractmethod
    def inertia_diagonal(self, body=None) -> tuple[float, float, float]:
        """The body's principal inertia, kg·m², as the engine uses it."""
