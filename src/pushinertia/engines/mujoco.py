"""The MuJoCo engine: the same push plans as pybullet's, in a second contact model.

The world is pybullet's (engines/pybullet.py): the plan's body (a cube at the origin, or an
M-Cube plate where the plan puts it) pushed by a tip or rod that follows the plan's path,
recorded at the same rate in the same columns. What differs is the engine's contact model:
elliptic friction cones (no pyramid facets to favour one turning direction) and one MuJoCo
rollout per push, stepped in C.

The pusher is position-controlled in the table plane (stiff x/y servos, as a stiff robot) and
free in z, held only by a weak spring: its contact carries no vertical friction, so it cannot
press the body down (in Bullet that needs TIP_ANISOTROPY) and the planar quasi-static model
applies.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..quasi_static import limit_surface_c
from .base import FOOT_RADIUS_M, TIP_MASS_KG, Cube, Plate, PushPlan, Samples, World

if TYPE_CHECKING:
    from . import SimParams

#: x/y servo stiffness of the tip (N/m): it lags its path by ≤ 0.3 mm at 30 N
TIP_KP = 1.0e5
#: the spring that keeps the free-z tip at its height (N/m): ≤ 0.1 N of vertical force
TIP_Z_STIFFNESS = 20.0
#: the cube rests this long on the table before the tip moves (s): soft contacts settle
SETTLE_S = 0.1
#: contact stiffness as MuJoCo's time constant, in time steps (2 is its stiffest stable value)
CONTACT_TIME_STEPS = 2
#: contact impedance rising from 0 at touch to 0.95 at 1 mm depth. MuJoCo's default (0.9 at
#: touch) makes a sliding box hop: a cube pulled at 1.2 μMg is airborne 79% of its steps, up to
#: 4.5 mm high, and the tip's force chatters (zero in 13% of samples); from 0 it slides on the
#: table 0.1 mm deep and the centre push's force is steady to 0.1%.
SOLIMP = "0 0.95 0.001"
#: radius of the support spheres (m): small, so the cube sits within 1 mm of the table
SUPPORT_RADIUS_M = 0.0005
#: friction-to-normal impedance ratio: MuJoCo's soft friction creeps, so the supports nearest
#: the centre of rotation resist less than μN: short off-centre pushes turned 6-17% more than
#: the quasi-static model at 1, 1-8% at 10 (100: 0-7%)
IMPRATIO = 10
#: the constraint solver: conjugate gradient costs 0.71 of MuJoCo's default Newton per push on
#: the paper plan (100 pushes alternated) and meets every engine check alike (mirror pushes
#: within 1e-6, forces within 0.08 N of Newton's); looser tolerances than the default moved
#: the force by up to 1.5 N
SOLVER = "CG"

# one sensor block per push; the slices below follow this order
_SENSORS = """
    <contact geom1="tip" geom2="cube" data="found force pos" reduce="netforce" num="1"/>
    <framepos objtype="xbody" objname="cube"/>
    <framequat objtype="xbody" objname="cube"/>
    <framepos objtype="body" objname="tip"/>
"""
_FORCE, _POINT, _CUBE_XYZ, _CUBE_QUAT, _TIP_XYZ = (
    slice(1, 4),
    slice(4, 7),
    slice(7, 10),
    slice(10, 14),
    slice(14, 17),
)


def support_points(edge_m: float, n: int) -> list[tuple[float, float]]:
    """An n × n grid of equal loads under the cube's base, spread so that the mean distance of
    its points from the centre is the uniform square's (quasi_static.limit_surface_c): the
    friction moment the quasi-static model assumes. Cell centres alone fall short by 6.5% at
    n = 3 (2% at 4), and the cube then turned 11% more than the model."""
    cells = (np.arange(n) + 0.5) / n - 0.5
    x, y = np.meshgrid(cells, cells)
    scale = float(limit_surface_c(1.0)) / float(np.hypot(x, y).mean())
    points = np.column_stack([x.ravel(), y.ravel()]) * scale * edge_m
    return [(float(px), float(py)) for px, py in points]


def _support(p: SimParams, friction: float, edge_m: float, contact: str) -> tuple[str, str]:
    """(geoms in the cube body, contact pairs) of the cube's support on the table: the box's own
    corners (mujoco_support_grid 0), or an n × n grid of small massless spheres under its base."""
    n = p.mujoco_support_grid
    mu = f'friction="{friction:g} {friction:g} 0 0 0"'
    if n == 0:
        return "", f'<pair geom1="cube" geom2="table" condim="3" {mu} {contact}/>'
    r, half = SUPPORT_RADIUS_M, edge_m / 2
    geoms = "".join(
        f'<geom name="s{i}" type="sphere" size="{r:g}" pos="{x:g} {y:g} {r - half:g}" mass="0"'
        ' contype="0" conaffinity="0"/>'
        for i, (x, y) in enumerate(support_points(edge_m, n))
    )
    pairs = "".join(f'<pair geom1="s{i}" geom2="table" condim="3" {mu} {contact}/>' for i in range(n * n))
    return geoms, pairs


def _cube_geoms(cube: Cube) -> str:
    """The cube's box, and its insert: MuJoCo sums their inertias about the body's CoM itself."""
    half = cube.edge_m / 2
    shell = cube.mass_kg * (1.0 - cube.insert_fraction)
    box = (
        f'<geom name="cube" type="box" size="{half:g} {half:g} {half:g}" mass="{shell:g}"'
        ' contype="0" conaffinity="0"/>'
    )
    if cube.uniform:
        return box
    b, (x, y) = cube.insert_edge_m / 2, cube.insert_xy
    core = cube.mass_kg * cube.insert_fraction
    return box + (
        f'<geom name="insert" type="box" size="{b:g} {b:g} {b:g}" pos="{x:g} {y:g} 0" mass="{core:g}"'
        ' contype="0" conaffinity="0"/>'
    )


def _tip(z_m: float, geom: str, mass_kg: float, limit_n: float) -> tuple[str, str]:
    """(body, actuators) of the pusher tip at height z_m: x/y position servos, critically
    damped so the tip follows without ringing, and a soft free z; `geom` is its shape's
    attributes."""
    damping = 2.0 * np.sqrt(TIP_KP * mass_kg)
    z_damping = 2.0 * np.sqrt(TIP_Z_STIFFNESS * mass_kg)
    body = f"""<body name="tip" pos="0 0 {z_m:g}" gravcomp="1">
      <joint name="tip_x" type="slide" axis="1 0 0" ref="0"/>
      <joint name="tip_y" type="slide" axis="0 1 0"/>
      <joint name="tip_z" type="slide" axis="0 0 1" stiffness="{TIP_Z_STIFFNESS:g}" damping="{z_damping:g}"/>
      <geom name="tip" {geom} mass="{mass_kg:g}" contype="0" conaffinity="0"/>
    </body>"""
    servo = f'kp="{TIP_KP:g}" kv="{damping:g}" forcelimited="true" forcerange="{-limit_n:g} {limit_n:g}"'
    actuators = f"""<actuator>
    <position joint="tip_x" {servo}/>
    <position joint="tip_y" {servo}/>
  </actuator>"""
    return body, actuators


def push_xml(p: SimParams, cube: Cube, tip_xyz) -> str:
    """The MJCF of one push: table plane, cube (free joint; its body frame is the tracked centre),
    tip (x/y servos, free z).

    Every contact is an explicit pair with its own friction, as in pybullet.PybulletWorld: cube–table μ,
    tip–cube pusher_friction; the tip never touches the table.
    """
    friction, edge_m = cube.friction, cube.edge_m
    half, dt = edge_m / 2, p.mujoco_timestep_s
    solref = f'solref="{CONTACT_TIME_STEPS * dt:g} 1" solimp="{SOLIMP}"'
    table = p.table_half_extent_m
    tip, actuators = _tip(
        tip_xyz[2], f'type="sphere" size="{p.pusher_radius_m:g}"', TIP_MASS_KG, p.pusher_max_force_n
    )
    support, support_pairs = _support(p, friction, edge_m, solref)
    return f"""<mujoco>
  <option timestep="{dt:g}" cone="elliptic" impratio="{IMPRATIO:g}" integrator="implicitfast"
          solver="{SOLVER}"
          gravity="0 0 {-p.gravity_mps2:g}">
    <flag energy="disable"/>
  </option>
  <worldbody>
    <geom name="table" type="plane" size="{table:g} {table:g} 0.1" contype="0" conaffinity="0"/>
    <body name="cube" pos="0 0 {half:g}">
      <freejoint/>
      {_cube_geoms(cube)}{support}
    </body>
    {tip}
  </worldbody>
  <contact>
    {support_pairs}
    <pair geom1="tip" geom2="cube" condim="3" friction="{p.pusher_friction:g} {p.pusher_friction:g} 0 0 0"
          {solref}/>
  </contact>
  {actuators}
  <sensor>{_SENSORS}  </sensor>
</mujoco>"""


def _yaw_and_tilt(quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Yaw and max(|roll|, |pitch|) of (w, x, y, z) quaternions, the ZYX Euler angles."""
    w, x, y, z = quat.T
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return yaw, np.maximum(np.abs(roll), np.abs(pitch))


def _mesh_vertices(piece: np.ndarray, half: float, lift: float = 0.0) -> str:
    return " ".join(f"{x:.17g} {y:.17g} {z:.17g}" for z in (-half + lift, half) for x, y in piece)


def plate_xml(p: SimParams, plate: Plate, pusher, tip_xyz) -> str:
    """The MJCF of one plate push: table plane, the plate (free joint; its body frame is the
    tracked frame, the published mass, CoM and Izz as its inertial), and the rod (x/y servos,
    free z), as push_xml's cube.

    Each convex piece of the outline is a mesh (MuJoCo collides its hull) resting on the table
    with the plate's μ, the rod touching it with the rod's friction; the rod never touches the
    table. With plate.support_xy the outline is lifted onto sphere feet: the table touches the
    feet only (the plate's μ), the rod the outline only.
    """
    half, dt = plate.thickness_m / 2, p.mujoco_timestep_s
    solref = f'solref="{CONTACT_TIME_STEPS * dt:g} 1" solimp="{SOLIMP}"'
    table, mu, rod_mu = p.table_half_extent_m, plate.friction, pusher.friction
    (cx, cy), (ixx, iyy, izz) = plate.com_xy, plate.inertia()
    quat = f"{np.cos(plate.yaw_rad / 2):.17g} 0 0 {np.sin(plate.yaw_rad / 2):.17g}"
    n = len(plate.pieces)
    lift, feet, foot_z = plate.lift_m, plate.support_xy, -half + FOOT_RADIUS_M
    meshes = "".join(
        f'<mesh name="m{i}" vertex="{_mesh_vertices(piece, half, lift)}"/>'
        for i, piece in enumerate(plate.pieces)
    )
    geoms = "".join(
        f'<geom name="p{i}" type="mesh" mesh="m{i}" contype="0" conaffinity="0"/>' for i in range(n)
    ) + "".join(
        f'<geom name="f{j}" type="sphere" size="{FOOT_RADIUS_M:g}" pos="{x:.17g} {y:.17g} {foot_z:.17g}"'
        ' contype="0" conaffinity="0"/>'
        for j, (x, y) in enumerate(feet)
    )
    table_pairs = [
        f'<pair geom1="{g}" geom2="table" condim="3" friction="{mu:g} {mu:g} 0 0 0" {solref}/>'
        for g in [f"f{j}" for j in range(len(feet))] or [f"p{i}" for i in range(n)]
    ]
    rod_pairs = [
        f'<pair geom1="tip" geom2="p{i}" condim="3" friction="{rod_mu:g} {rod_mu:g} 0 0 0" {solref}/>'
        for i in range(n)
    ]
    # without feet, each piece's two pairs side by side (the order MuJoCo's contacts were tested in)
    pairs = (
        "".join(table_pairs + rod_pairs)
        if feet
        else "".join(a + b for a, b in zip(table_pairs, rod_pairs, strict=True))
    )
    if pusher.shape == "sphere":
        tip_geom = f'type="sphere" size="{pusher.radius_m:g}"'
    else:
        tip_geom = f'type="cylinder" size="{pusher.radius_m:g} {pusher.length_m / 2:g}"'
    tip, actuators = _tip(tip_xyz[2], tip_geom, pusher.mass_kg, pusher.max_force_n)
    sensors = _SENSORS.replace('geom2="cube"', 'body2="cube"')
    return f"""<mujoco>
  <option timestep="{dt:g}" cone="elliptic" impratio="{IMPRATIO:g}" integrator="implicitfast"
          solver="{SOLVER}"
          gravity="0 0 {-p.gravity_mps2:g}">
    <flag energy="disable"/>
  </option>
  <asset>{meshes}</asset>
  <worldbody>
    <geom name="table" type="plane" size="{table:g} {table:g} 0.1" contype="0" conaffinity="0"/>
    <body name="cube" pos="{plate.xy[0]:.17g} {plate.xy[1]:.17g} {half:g}" quat="{quat}">
      <freejoint/>
      <inertial pos="{cx:.17g} {cy:.17g} 0" mass="{plate.mass_kg:.17g}"
                diaginertia="{ixx:.17g} {iyy:.17g} {izz:.17g}"/>
      {geoms}
    </body>
    {tip}
  </worldbody>
  <contact>{pairs}</contact>
  {actuators}
  <sensor>{sensors}  </sensor>
</mujoco>"""


class MujocoWorld(World):
    """The MuJoCo engine: one model per push, so no push depends on the one before."""

    step_key = "mujoco_timestep_s"

    def __init__(self, params: SimParams):
        import mujoco  # imported on use: the default engine is pybullet
        from mujoco import rollout

        super().__init__(params)
        self._mujoco, self._rollout = mujoco, rollout
        self.model = None

    def close(self) -> None:
        self.model = None

    def inertia_diagonal(self, body: str | None = None) -> tuple[float, float, float]:
        """The principal inertia of the last push's body (kg·m²), as the engine uses it."""
        mj = self._mujoco
        index = mj.mj_name2id(self.model, mj.mjtObj.mjOBJ_BODY, body or "cube")
        return tuple(float(v) for v in self.model.body_inertia[index])

    def load(self, plan: PushPlan):
        """The plan's model (the body is named "cube" whatever its shape, the pusher "tip")."""
        if isinstance(plan.body, Cube):
            xml = push_xml(self.params, plan.body, plan.start_xyz)
        else:
            xml = plate_xml(self.params, plan.body, plan.pusher, plan.start_xyz)
        self.model = self._mujoco.MjModel.from_xml_string(xml)
        return self.model

    def push(self, plan: PushPlan) -> Samples:
        """Simulate one push plan in one rollout; the samples as pybullet's World.push gives them."""
        mj = self._mujoco
        model = self.load(plan)
        start = np.asarray(plan.start_xyz[:2])
        data = mj.MjData(model)
        data.qpos[7:9] = start  # the tip's x/y joints follow the body's free joint (7 coordinates)
        data.ctrl[:] = start
        mj.mj_forward(model, data)
        spec = mj.mjtState.mjSTATE_FULLPHYSICS
        state = np.empty(mj.mj_stateSize(model, spec))
        mj.mj_getState(model, data, state, spec)

        dt, k = plan.step_s, plan.steps_per_sample
        # soft contacts settle at least SETTLE_S, the plan's own rest included
        settle = int(round(max(plan.settle_s, SETTLE_S) / dt))
        control = np.concatenate([np.tile(start, (settle, 1)), plan.targets_xy()])[None]
        _, sensed = self._rollout.rollout(model, data, state[None], control)
        sensed = sensed[0, settle + k - 1 :: k]  # the sample at every k-th step of the push

        yaw, tilt = _yaw_and_tilt(sensed[:, _CUBE_QUAT])
        tip, centre, force, point = (
            sensed[:, _TIP_XYZ],
            sensed[:, _CUBE_XYZ],
            sensed[:, _FORCE],
            sensed[:, _POINT],
        )
        # z-moment of the force about the tip's axis, from the force-weighted contact point
        moment = (point[:, 0] - tip[:, 0]) * force[:, 1] - (point[:, 1] - tip[:, 1]) * force[:, 0]
        rows = np.column_stack(
            [plan.sample_times_s(len(sensed)), tip[:, 0], tip[:, 1], np.zeros(len(tip))]
            + [centre[:, 0], centre[:, 1], yaw, force[:, 0], force[:, 1], moment]
        )
        if plan.stop_beyond_m is not None:
            off = np.flatnonzero(np.abs(centre[:, :2]).max(axis=1) > plan.stop_beyond_m)
            if len(off):  # as pybullet's loop: the first sample off the table is the last
                rows, point, tilt = rows[: off[0] + 1], point[: off[0] + 1], tilt[: off[0] + 1]
        points = [tuple(xy) for xy in point[:, :2]]
        return Samples(rows, points, list(tilt))
