"""The M-Cube stand-in: the real dataset's format, and plausible physics."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pybullet as pb
import pytest

from pushinertia import mcube, mcube_synth, shapes, signals, store

OBJECTS = shapes.load_objects()
SURFACES = mcube.load_surfaces()


@pytest.fixture(scope="module")
def stand_in(tmp_path_factory):
    root = tmp_path_factory.mktemp("mcube")
    plan = mcube_synth.synthesize(root, 22, seed=3)
    return root, plan


def _push(**fields):
    row = {"shape": "rect1", "surface": "plywood", "friction": 0.26, "side": 0, "s": 0.5}
    row |= {"angle_rad": 0.0, "speed_mmps": 20, "acc_mmps2": 0, "x0_m": 0.3, "y0_m": 0.0}
    row |= {"yaw0_rad": 0.4, "rep": 0}
    row |= fields
    return pd.Series(row)


def _simulate(push, tmp_path):
    client = pb.connect(pb.DIRECT)
    try:
        spec = OBJECTS[push["shape"]]
        return mcube_synth.simulate_mcube_push(client, push, spec, mcube_synth.SynthParams(), tmp_path)
    finally:
        pb.disconnect(client)


def test_file_names_parse_back_to_the_plan(stand_in):
    _, plan = stand_in
    for row in plan.itertuples():
        info = mcube.parse_name(row.name)
        assert (info["surface"], info["shape"], info["side"]) == (row.surface, row.shape, row.side)
        assert info["s"] == pytest.approx(row.s, abs=5e-4)
        assert info["angle_rad"] == pytest.approx(row.angle_rad, abs=5e-4)
        assert abs(info["angle_rad"]) <= mcube_synth.ANGLE_LIMIT_RAD


def test_files_lie_in_the_surface_shape_layout(stand_in):
    root, plan = stand_in
    for row in plan.itertuples():
        assert (root / row.surface / row.shape / row.name).is_file()


def test_streams_are_unsynchronised_250_hz_unix_time_with_duplicate_rows(stand_in):
    root, plan = stand_in
    row = plan[plan["speed_mmps"] == plan["speed_mmps"].min()].iloc[0]
    arrays = mcube.read_push_file(root / row["surface"] / row["shape"] / row["name"])
    starts = []
    for key in ("tip_pose", "object_pose", "ft_wrench"):
        t = arrays[key][:, 0]
        assert t.min() > 1.4e9  # Unix epoch seconds
        steps = np.diff(t)
        assert np.median(steps[steps > 0]) == pytest.approx(1 / 250, rel=0.05)
        assert np.sum(steps == 0) >= 1  # duplicate rows, as in the real streams
        starts.append(t[0])
    assert len(set(starts)) == 3  # each stream has its own clock


def test_push_protocol_of_a_push_does_not_depend_on_how_many_are_drawn():
    five = mcube_synth.synth_plan(5, 1, OBJECTS, SURFACES, 0.05)
    ten = mcube_synth.synth_plan(10, 1, OBJECTS, SURFACES, 0.05)
    pd.testing.assert_frame_equal(five, ten.iloc[:5])


@pytest.mark.parametrize("shape", ["rect1", "tri3", "butter"])
def test_body_has_the_published_mass_and_izz(shape, tmp_path):
    client = pb.connect(pb.DIRECT)
    try:
        spec = OBJECTS[shape]
        body = mcube_synth._object_body(client, spec, (0.3, 0.0), 0.0, tmp_path)
        info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
        assert info[0] == pytest.approx(spec.mass_kg)
        assert info[2][2] == pytest.approx(spec.izz_kgm2)
        # the tracked frame, not the CoM, is where the body was placed
        x, y, yaw = mcube_synth._tracked_pose(client, body, spec)
        assert (x, y, yaw) == pytest.approx((0.3, 0.0, 0.0), abs=1e-9)
    finally:
        pb.disconnect(client)


def test_normal_push_moves_the_plate_along_the_normal_with_the_friction_force(tmp_path):
    push = _push()
    record = _simulate(push, tmp_path)
    moved = record[-1, 4:6] - record[0, 4:6]
    normal = push["yaw0_rad"] + shapes.inward_normal_angle("rect1", 0, 0.5)
    along = moved @ [np.cos(normal), np.sin(normal)]
    assert along == pytest.approx(mcube_synth.PUSH_LENGTH_M, abs=0.004)
    assert abs(moved @ [-np.sin(normal), np.cos(normal)]) < 0.002
    force = np.hypot(record[:, 7], record[:, 8])[len(record) // 4 :].mean()
    assert force / (push["friction"] * OBJECTS["rect1"].mass_kg * 9.81) == pytest.approx(1.0, abs=0.05)


def test_ingested_stand_in_recovers_the_geometry_targets_and_sensible_signals(stand_in, tmp_path):
    root, plan = stand_in
    out = tmp_path / "pushes.h5"
    summary = mcube.ingest(root, out, 100.0)
    pushes = store.read_store(out).pushes
    assert summary.statuses.get("ok", 0) >= len(plan) // 2
    for row in pushes.itertuples():
        name = plan[plan["name"].str.startswith(f"motion_surface={row.surface}_shape={row.object}_")]
        assert len(name) >= 1
        spec = OBJECTS[row.object]
        assert row.mass_kg == spec.mass_kg and row.izz_kgm2 == spec.izz_kgm2
    # a pushed plate moves forward in the face frame
    st = store.read_store(out)
    ok = np.flatnonzero(st.pushes["status"].to_numpy() == "ok")
    forward = [
        signals.derive_signals(st.recording(i), st.pushes["face_angle_rad"].iat[i])["ux"].mean() for i in ok
    ]
    assert np.median(forward) > 0
