"""The pybullet engine: headless Bullet, the method's engine.

The world: a finite table (lateral friction 1.0, so Bullet's product rule makes each contact with
it take the other body's coefficient), the plan's body resting on it, and the pusher, a rigid
body held at its target by a stiff fixed constraint, i.e. position-controlled like a stiff robot,
stepped one physics step at a time.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pybullet as pb

from .base import FOOT_RADIUS_M, Cube, Plate, PushPlan, Samples, World

MAX_SHAPES = 16  # the shapes pybullet's createCollisionShapeArray keeps (it drops the rest)
FOOT_MASS_KG = 1e-6  # a foot link's mass: Bullet's links need one; the plate's is M's
# Rigid feet leave the weight's split among them to the solver, which puts it on a few (a
# support no flat plate has); compliant feet share it as springs do: ~0.03 mm under a 0.3 N foot
FOOT_STIFFNESS_N_PER_M = 1e4
FOOT_DAMPING_NS_PER_M = 30.0

# Planar pushing: the tip's friction acts in the table plane. With full vertical friction the
# solver leaves a sticking tip pressing the cube down by 5-10% of Mg, so |f| exceeds μMg; scaling
# it to exactly 0 degenerates in Bullet (the tip then creeps ~7 mm along the face), 5% does not.
TIP_ANISOTROPY = [1.0, 1.0, 0.05]
# The cube spawns resting on the table but settles ~1 mm, and pushing before that biases |f| by
# ~5%. The pusher's approach gap (simulate.approach_gap_m, 2 mm: 33 ms at the fastest 0.06 m/s)
# gives it that time before contact; a 1 mm drop takes 14 ms.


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


def contact_wrench(client: int, body: int, tip: int, tip_x: float, tip_y: float):
    """Force of the tip on a body (world, N), its z-moment about the tip axis (N·m), contact point.

    Plain floats rather than numpy: this runs at every sample, and numpy's per-call overhead
    would cost more than the physics step.
    """
    fx = fy = moment = 0.0
    point = None
    for cp in pb.getContactPoints(body, tip, physicsClientId=client):
        # contactNormalOnB points from the tip (B) into the body (A): positive force pushes it.
        n, d1, d2 = cp[7], cp[11], cp[13]
        cx = cp[9] * n[0] + cp[10] * d1[0] + cp[12] * d2[0]
        cy = cp[9] * n[1] + cp[10] * d1[1] + cp[12] * d2[1]
        fx += cx
        fy += cy
        moment += (cp[5][0] - tip_x) * cy - (cp[5][1] - tip_y) * cx
        point = cp[5][:2]
    return fx, fy, moment, point


def prism_obj(path: Path, outline: np.ndarray, half_thickness: float, lift: float = 0.0) -> None:
    """A convex outline extruded to ±half_thickness (its bottom raised by lift), as a Wavefront .obj file."""
    k = len(outline)
    heights = (-half_thickness + lift, half_thickness)
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for z in heights for x, y in outline]
    lines += ["f " + " ".join(str(i + 1) for i in reversed(range(k)))]  # bottom
    lines += ["f " + " ".join(str(k + i + 1) for i in range(k))]  # top
    lines += [f"f {i + 1} {(i + 1) % k + 1} {(i + 1) % k + k + 1} {i + k + 1}" for i in range(k)]
    path.write_text("\n".join(lines) + "\n")


class PybulletWorld(World):
    """One pybullet DIRECT client, reset before every push so no push depends on the one before."""

    step_key = "timestep_s"

    def __init__(self, params):
        super().__init__(params)
        self.client = pb.connect(pb.DIRECT)
        self._meshes: dict[str, list[str]] = {}  # a plate's piece files, written once per world
        self._workdir: tempfile.TemporaryDirectory | None = None
        self.body: int | None = None

    def close(self) -> None:
        pb.disconnect(self.client)
        if self._workdir is not None:
            self._workdir.cleanup()
            self._workdir = None

    # ------------------------------------------------------------------ building

    def load(self, plan: PushPlan) -> tuple[int, int, int]:
        """Reset the world and add table, body and pusher; returns (body, pusher, constraint) ids."""
        p, c = self.params, self.client
        table = reset_world(c, plan.step_s, p.solver_iterations, p.gravity_mps2, p.table_half_extent_m)
        if isinstance(plan.body, Cube):
            body = self._cube(plan.body)
        else:
            body = self._plate(plan.body)
        pusher = plan.pusher
        if pusher.shape == "sphere":
            shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=pusher.radius_m, physicsClientId=c)
        else:
            shape = pb.createCollisionShape(
                pb.GEOM_CYLINDER, radius=pusher.radius_m, height=pusher.length_m, physicsClientId=c
            )
        tip, constraint = add_pusher(
            c, shape, pusher.mass_kg, list(plan.start_xyz), pusher.friction, plan.body.friction, table
        )
        if pusher.collision_margin_m is not None:
            pb.changeDynamics(tip, -1, collisionMargin=pusher.collision_margin_m, physicsClientId=c)
        for link in range(pb.getNumJoints(body, physicsClientId=c)):  # a plate's feet: the table's alone
            pb.setCollisionFilterPair(tip, body, -1, link, 0, physicsClientId=c)
        self.body = body
        return body, tip, constraint

    def _cube(self, cube: Cube) -> int:
        c = self.client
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
        return body

    def _plate_shape(self, plate: Plate) -> int:
        """The hull of a one-piece outline; a non-convex outline as its convex pieces' meshes
        (at most 16: pybullet's createCollisionShapeArray keeps no more). Lifted onto its feet,
        if it has feet."""
        c, half, lift = self.client, plate.thickness_m / 2, plate.lift_m
        if len(plate.pieces) == 1:
            points = [(x, y, z) for x, y in plate.pieces[0] for z in (-half + lift, half)]
            return pb.createCollisionShape(pb.GEOM_MESH, vertices=points, physicsClientId=c)
        if len(plate.pieces) > MAX_SHAPES:
            raise ValueError(
                f"plate {plate.name}: {len(plate.pieces)} convex pieces; pybullet keeps {MAX_SHAPES}"
            )
        key = f"{plate.name}_lift{lift:g}"
        files = self._meshes.get(key)
        if files is None:  # the same pieces for every push: written once per world, not per push
            if self._workdir is None:
                self._workdir = tempfile.TemporaryDirectory()
            files = []
            for k, piece in enumerate(plate.pieces):
                files.append(str(Path(self._workdir.name) / f"{key}_{k:02d}.obj"))
                prism_obj(Path(files[-1]), piece, half, lift)
            self._meshes[key] = files
        return pb.createCollisionShapeArray(
            [pb.GEOM_MESH] * len(files),
            fileNames=files,
            meshScales=[[1, 1, 1]] * len(files),
            physicsClientId=c,
        )

    def _feet(self, plate: Plate) -> dict:
        """createMultiBody's link arguments of the plate's feet: sphere compounds of at most
        MAX_SHAPES feet each, fixed to the plate, of FOOT_MASS_KG each (the plate keeps its mass)."""
        c, z = self.client, -plate.thickness_m / 2 + FOOT_RADIUS_M
        feet = [plate.support_xy[k : k + MAX_SHAPES] for k in range(0, len(plate.support_xy), MAX_SHAPES)]
        shapes = [
            pb.createCollisionShapeArray(
                [pb.GEOM_SPHERE] * len(group),
                radii=[FOOT_RADIUS_M] * len(group),
                collisionFramePositions=[[x, y, z] for x, y in group],
                physicsClientId=c,
            )
            for group in feet
        ]
        n = len(shapes)
        return {
            "linkMasses": [FOOT_MASS_KG] * n,
            "linkCollisionShapeIndices": shapes,
            "linkVisualShapeIndices": [-1] * n,
            "linkPositions": [[0.0, 0.0, 0.0]] * n,  # from the base's link frame, the tracked frame
            "linkOrientations": [[0, 0, 0, 1]] * n,
            "linkInertialFramePositions": [[0, 0, 0]] * n,
            "linkInertialFrameOrientations": [[0, 0, 0, 1]] * n,
            "linkParentIndices": [0] * n,
            "linkJointTypes": [pb.JOINT_FIXED] * n,
            "linkJointAxis": [[0, 0, 1]] * n,
        }

    def _plate(self, plate: Plate) -> int:
        """The plate with its mass, CoM and Izz, its tracked frame at plate.xy (Bullet's base
        frame is the CoM's: baseInertialFramePosition puts the outline's origin com_xy from it);
        its feet, if any, as links fixed to it (a link's shapes are its own compound, so the
        outline keeps its thin collision shell, which a URDF's meshes would not)."""
        c = self.client
        feet = self._feet(plate) if plate.support_xy else {}
        body = pb.createMultiBody(
            plate.mass_kg,
            self._plate_shape(plate),
            basePosition=[plate.xy[0], plate.xy[1], plate.thickness_m / 2],
            baseOrientation=pb.getQuaternionFromEuler([0, 0, plate.yaw_rad]),
            baseInertialFramePosition=[plate.com_xy[0], plate.com_xy[1], 0.0],
            physicsClientId=c,
            **feet,
        )
        # Bullet would take the inertia of the hull's bounding box: set the published Izz (thin plate).
        pb.changeDynamics(body, -1, localInertiaDiagonal=list(plate.inertia()), physicsClientId=c)
        margin = {} if plate.collision_margin_m is None else {"collisionMargin": plate.collision_margin_m}
        pb.changeDynamics(body, -1, lateralFriction=plate.friction, **margin, physicsClientId=c)
        for link in range(len(feet.get("linkMasses", ()))):
            pb.changeDynamics(
                body,
                link,
                lateralFriction=plate.friction,
                contactStiffness=FOOT_STIFFNESS_N_PER_M,
                contactDamping=FOOT_DAMPING_NS_PER_M,
                physicsClientId=c,
            )
        return body

    def inertia_diagonal(self, body: int | None = None) -> tuple[float, float, float]:
        """The body's principal inertia, kg·m², as the engine uses it (the last loaded body's)."""
        return pb.getDynamicsInfo(self.body if body is None else body, -1, physicsClientId=self.client)[2]

    # ------------------------------------------------------------------ stepping

    @staticmethod
    def _targets(plan: PushPlan) -> list[list[float]]:
        if plan.speed_mps is None:
            return plan.targets_xy().tolist()
        # the constant-speed form the cube recordings were made with (PushPlan.speed_mps)
        sx, sy = plan.start_xyz[:2]
        step_x, step_y = (float(v) * plan.speed_mps * plan.step_s for v in plan.direction_xy)
        return [[sx + step_x * step, sy + step_y * step] for step in range(1, plan.n_steps + 1)]

    def push(self, plan: PushPlan) -> Samples:
        c = self.client
        body, tip, constraint = self.load(plan)
        for _ in range(int(round(plan.settle_s / plan.step_s))):  # the body settles with the pusher
            pb.stepSimulation(physicsClientId=c)
        k, height, limit = plan.steps_per_sample, plan.start_xyz[2], plan.pusher.max_force_n
        stop, tracked_xy = plan.stop_beyond_m, plan.body.tracked_xy
        rows, points, tilts, held = [], [], [], None
        for step, target in enumerate(self._targets(plan), start=1):
            if target != held:  # a held target (the pusher at rest) is set once
                pb.changeConstraint(constraint, [*target, height], maxForce=limit, physicsClientId=c)
                held = target
            pb.stepSimulation(physicsClientId=c)
            if step % k:
                continue
            tip_pos, tip_orn = pb.getBasePositionAndOrientation(tip, physicsClientId=c)
            com_pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=c)
            roll, pitch, yaw = pb.getEulerFromQuaternion(orn)
            fx, fy, moment, point = contact_wrench(c, body, tip, tip_pos[0], tip_pos[1])
            rows.append((tip_pos[0], tip_pos[1], pb.getEulerFromQuaternion(tip_orn)[2]))
            rows[-1] += (com_pos[0], com_pos[1], yaw, fx, fy, moment)
            points.append(point)
            tilts.append(max(abs(roll), abs(pitch)))
            if stop is not None:
                ox, oy = tracked_xy(com_pos[0], com_pos[1], yaw)
                if abs(ox) > stop or abs(oy) > stop:
                    break  # off the table: nothing more to learn from this push
        # Bullet reports the CoM; the samples hold the tracked centre, as a tracker sees it
        data = np.array(rows, dtype=float).reshape(len(rows), 9)
        centre_x, centre_y = plan.body.tracked_centres(data[:, 3], data[:, 4], data[:, 5])
        t = plan.sample_times_s(len(rows))
        samples = np.column_stack([t, data[:, :3], centre_x, centre_y, data[:, 5:]])
        return Samples(samples, points, tilts)
