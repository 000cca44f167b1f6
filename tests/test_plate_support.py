"""How a stand-in plate rests on the table: on feet over its footprint that share its weight as a
flat plate's support does, in both engines; on its hull, on a few rim vertices (the artefact the
feet replace). bench/plate_support.py measures what each support does to a push's c / ρ."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pybullet as pb
import pytest

from pushinertia import engines
from pushinertia.engines.pybullet import MAX_SHAPES
from pushinertia.mcube import geometry, standin
from pushinertia.physics import inside_polygon

OBJECTS = geometry.load_objects()
TOP_SPREAD = standin.SUPPORT_SPREAD_RANGE[1]


def _outline(shape: str) -> np.ndarray:
    return standin.plate_outline(OBJECTS[shape])


def _plan(shape: str, engine: str, support: str = "footprint", spread: float = 1.0):
    push = {"shape": shape, "surface": "plywood", "friction": 0.26, "side": 0, "s": 0.5, "angle_rad": 0.0}
    push |= {"speed_mmps": 20, "acc_mmps2": 0, "x0_m": 0.3, "y0_m": 0.0, "yaw0_rad": 0.4}
    push |= {"rep": None, "reptype": "", "defect": "none", "support_spread": spread}
    params = dataclasses.replace(standin.SynthParams(engine=engine), support=support)
    return standin.plate_plan(pd.Series(push), OBJECTS[shape], params), params


@pytest.mark.parametrize("shape", sorted(OBJECTS))
@pytest.mark.parametrize("spread", [1.0, TOP_SPREAD])
def test_the_feet_lie_inside_the_outline_and_spread_over_it(shape, spread):
    outline = _outline(shape)
    feet = np.array(standin.footprint_feet(outline, spread))
    assert len(feet) >= 9 and inside_polygon(feet, outline).all()
    # over the whole footprint: their centre near the area's centroid, on every side of it
    centroid = geometry.polygon_centroid(outline)
    size = np.ptp(outline, axis=0)
    assert np.all(np.abs(feet.mean(axis=0) - centroid) < 0.12 * size)
    assert np.all(feet.min(axis=0) < centroid - 0.2 * size) and np.all(
        feet.max(axis=0) > centroid + 0.2 * size
    )


def test_a_wider_spread_moves_a_square_plates_feet_out_to_its_rim():
    outline = _outline("rect1")
    uniform = np.array(standin.footprint_feet(outline, 1.0))
    rim = np.array(standin.footprint_feet(outline, TOP_SPREAD))
    assert np.hypot(*rim.T).mean() == pytest.approx(TOP_SPREAD * np.hypot(*uniform.T).mean())
    half = np.ptp(outline, axis=0) / 2
    assert np.abs(rim).max(axis=0) == pytest.approx(0.98 * half)  # the outer feet at the edges


def _resting_forces(shape: str, engine: str, support: str) -> tuple[np.ndarray, np.ndarray]:
    """The table's contacts with the plate after it settles: their points (tracked frame, m) and
    normal forces (N)."""
    plan, params = _plan(shape, engine, support)
    with engines.open_world(standin.world_params(params)) as world:
        handle = world.load(plan)
        if engine == "pybullet":
            body, tip, _ = handle
            for _ in range(300):
                pb.stepSimulation(physicsClientId=world.client)
            contacts = [
                c for c in pb.getContactPoints(bodyA=body, physicsClientId=world.client) if c[2] != tip
            ]
            points = np.array([c[5][:2] for c in contacts])
            forces = np.array([c[9] for c in contacts])
        else:
            import mujoco

            model, data = handle, mujoco.MjData(handle)
            for _ in range(300):
                mujoco.mj_step(model, data)
            table = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "table")
            rows = [k for k in range(data.ncon) if table in (data.contact[k].geom1, data.contact[k].geom2)]
            points = np.array([data.contact[k].pos[:2] for k in rows])
            wrench = np.zeros(6)
            forces = []
            for k in rows:
                mujoco.mj_contactForce(model, data, k, wrench)
                forces.append(wrench[0])
            forces = np.array(forces)
    x, y = plan.body.xy
    yaw = plan.body.yaw_rad
    local = (points - [x, y]) @ np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    return local, forces


@pytest.mark.parametrize("engine", list(engines.ENGINES))
def test_a_square_plate_on_its_footprint_shares_its_weight_among_its_feet(engine):
    points, forces = _resting_forces("rect1", engine, "footprint")
    weight = OBJECTS["rect1"].mass_kg * 9.81
    feet = standin.footprint_feet(_outline("rect1"))
    assert forces.sum() == pytest.approx(weight, rel=0.01)
    assert len(forces) >= len(feet)
    # each foot carries its share (compliant feet; rigid ones would leave the split to the solver)
    per_foot = [forces[np.hypot(*(points - f).T) < 2e-3].sum() for f in feet]
    assert np.allclose(per_foot, weight / len(feet), rtol=0.15)


@pytest.mark.parametrize("engine", list(engines.ENGINES))
def test_on_its_hull_a_square_plate_rests_on_its_rim(engine):
    """The artefact the feet replace: the weight's mean distance from the centre is the rim's."""
    points, forces = _resting_forces("rect1", engine, "hull")
    mean_r = (forces * np.hypot(*points.T)).sum() / forces.sum()
    footprint_r = np.hypot(*np.array(standin.footprint_feet(_outline("rect1"))).T).mean()
    assert forces.sum() == pytest.approx(OBJECTS["rect1"].mass_kg * 9.81, rel=0.01)
    assert mean_r > 1.4 * footprint_r


def test_pybullet_keeps_every_convex_piece_of_the_butterfly():
    plan, params = _plan("butter", "pybullet", "hull")
    assert 1 < len(plan.body.pieces) <= MAX_SHAPES
    with engines.open_world(standin.world_params(params)) as world:
        body, _, _ = world.load(plan)
        shapes = pb.getCollisionShapeData(body, -1, physicsClientId=world.client)
    assert len(shapes) == len(plan.body.pieces)
    too_many = dataclasses.replace(plan.body, pieces=plan.body.pieces * 2)
    with engines.open_world(standin.world_params(params)) as world:
        with pytest.raises(ValueError, match="butter: 32 convex pieces"):
            world.load(dataclasses.replace(plan, body=too_many))


def test_in_pybullet_the_rod_touches_the_outline_never_a_foot():
    plan, params = _plan("rect1", "pybullet", spread=TOP_SPREAD)
    contact, normal_out = geometry.contact_and_normal(OBJECTS["rect1"], 0, 0.5)
    at_face = tuple(contact - 0.0005 * normal_out)  # a foot sticking out of the pushed face
    feet = dataclasses.replace(plan.body, support_xy=(*plan.body.support_xy, at_face))
    with engines.open_world(standin.world_params(params)) as world:
        body, tip, _ = world.load(dataclasses.replace(plan, body=feet))
        links = set()
        for _ in range(400):
            pb.stepSimulation(physicsClientId=world.client)
            links |= {c[4] for c in pb.getContactPoints(bodyA=tip, bodyB=body, physicsClientId=world.client)}
    assert links == {-1}
