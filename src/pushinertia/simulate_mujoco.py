"""The same cube push in MuJoCo: a second engine behind simulate's push interface.

The world is pybullet's (simulate.py): a uniform cube at the origin, yaw 0, its -x face pushed by
a sphere tip that follows the plan's straight line at constant speed, recorded at the same rate
in the same columns, with the same statuses. What differs is the engine's contact model:
elliptic friction cones (no pyramid facets to favour one turning direction) and one MuJoCo
rollout per push, stepped in C.

The tip is position-controlled in the table plane (stiff x/y servos, as a stiff robot) and free
in z, held only by a weak spring: its contact carries no vertical friction, so it cannot press
the cube down (in Bullet that needs TIP_ANISOTROPY) and the planar quasi-static model applies.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .quasi_static import limit_surface_c
from .simulate import TIP_MASS_KG, Cube, SimParams, finish_push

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


def push_xml(p: SimParams, cube: Cube, tip_xyz) -> str:
    """The MJCF of one push: table plane, cube (free joint; its body frame is the tracked centre),
    tip (x/y servos, free z).

    Every contact is an explicit pair with its own friction, as in simulate.World: cube–table μ,
    tip–cube pusher_friction; the tip never touches the table.
    """
    friction, edge_m = cube.friction, cube.edge_m
    half, dt = edge_m / 2, p.mujoco_timestep_s
    damping = 2.0 * np.sqrt(TIP_KP * TIP_MASS_KG)  # critical: the tip follows without ringing
    z_damping = 2.0 * np.sqrt(TIP_Z_STIFFNESS * TIP_MASS_KG)
    solref = f'solref="{CONTACT_TIME_STEPS * dt:g} 1" solimp="{SOLIMP}"'
    table = p.table_half_extent_m
    limit = p.pusher_max_force_n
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
    <body name="tip" pos="0 0 {tip_xyz[2]:g}" gravcomp="1">
      <joint name="tip_x" type="slide" axis="1 0 0" ref="0"/>
      <joint name="tip_y" type="slide" axis="0 1 0"/>
      <joint name="tip_z" type="slide" axis="0 0 1" stiffness="{TIP_Z_STIFFNESS:g}" damping="{z_damping:g}"/>
      <geom name="tip" type="sphere" size="{p.pusher_radius_m:g}" mass="{TIP_MASS_KG:g}"
            contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <contact>
    {support_pairs}
    <pair geom1="tip" geom2="cube" condim="3" friction="{p.pusher_friction:g} {p.pusher_friction:g} 0 0 0"
          {solref}/>
  </contact>
  <actuator>
    <position joint="tip_x" kp="{TIP_KP:g}" kv="{damping:g}" forcelimited="true"
              forcerange="{-limit:g} {limit:g}"/>
    <position joint="tip_y" kp="{TIP_KP:g}" kv="{damping:g}" forcelimited="true"
              forcerange="{-limit:g} {limit:g}"/>
  </actuator>
  <sensor>{_SENSORS}  </sensor>
</mujoco>"""


def _yaw_and_tilt(quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Yaw and max(|roll|, |pitch|) of (w, x, y, z) quaternions, the ZYX Euler angles."""
    w, x, y, z = quat.T
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return yaw, np.maximum(np.abs(roll), np.abs(pitch))


class MujocoWorld:
    """The MuJoCo engine: one model per push, so no push depends on the one before."""

    def __init__(self, params: SimParams):
        import mujoco  # imported on use: the default engine is pybullet
        from mujoco import rollout

        self.params = params
        self._mujoco, self._rollout = mujoco, rollout
        self.model = None

    def close(self) -> None:
        self.model = None

    def __enter__(self) -> MujocoWorld:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def inertia_diagonal(self, body: str = "cube") -> tuple[float, float, float]:
        """The principal inertia of the last push's body (kg·m²), as the engine uses it."""
        mj = self._mujoco
        index = mj.mj_name2id(self.model, mj.mjtObj.mjOBJ_BODY, body)
        return tuple(float(v) for v in self.model.body_inertia[index])

    def push(self, push: pd.Series) -> tuple[dict[str, np.ndarray], dict]:
        """Simulate one push of the plan, as simulate.simulate_push."""
        mj, p = self._mujoco, self.params
        a = float(push["edge_m"])
        start = np.array([-a / 2 - p.pusher_radius_m - p.approach_gap_m, push["start_m"]])
        lateral = float(push["end_m"] - push["start_m"])
        direction = np.array([np.sqrt(push["length_m"] ** 2 - lateral**2), lateral]) / push["length_m"]
        height = p.pusher_height_fraction * a
        cube = Cube.of(push)
        model = mj.MjModel.from_xml_string(push_xml(p, cube, [*start, height]))
        self.model = model
        data = mj.MjData(model)
        data.qpos[7:9] = start  # the tip's x/y joints follow the cube's free joint (7 coordinates)
        data.ctrl[:] = start
        mj.mj_forward(model, data)
        spec = mj.mjtState.mjSTATE_FULLPHYSICS
        state = np.empty(mj.mj_stateSize(model, spec))
        mj.mj_getState(model, data, state, spec)

        dt, k = p.mujoco_timestep_s, p.steps_per_sample
        n_steps = int(np.ceil(push["length_m"] / push["speed_mps"] / dt))
        n_steps -= n_steps % k
        settle = int(round(SETTLE_S / dt))
        t = np.arange(1, n_steps + 1) * dt
        path = start + (float(push["speed_mps"]) * t)[:, None] * direction
        control = np.concatenate([np.tile(start, (settle, 1)), path])[None]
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
            [t[k - 1 :: k], tip[:, 0], tip[:, 1], np.zeros(len(tip)), centre[:, 0], centre[:, 1], yaw]
            + [force[:, 0], force[:, 1], moment]
        )
        off = np.flatnonzero(np.abs(centre[:, :2]).max(axis=1) > p.table_half_extent_m)
        if len(off):  # as pybullet's loop: the first sample off the table is the last
            rows, point, tilt = rows[: off[0] + 1], point[: off[0] + 1], tilt[: off[0] + 1]
        points = [tuple(xy) for xy in point[:, :2]]
        return finish_push(rows, points, list(tilt), p, cube)
