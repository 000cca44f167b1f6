"""The M-Cube stand-in: the dataset's protocol and format, plausible physics, and a reader check that
fails when any one of the reader's conventions is flipped."""

from __future__ import annotations

import sys
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pybullet as pb
import pytest

from pushinertia import engines
from pushinertia.mcube import files, geometry, ingest, protocol, recorded, standin
from pushinertia.mcube import streams as st

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import real_protocol  # noqa: E402  (bench/real_protocol.py measured the data file the stand-in draws)

OBJECTS = geometry.load_objects()
SURFACES = ingest.load_surfaces()
SETTINGS = ingest.IngestSettings(rate_hz=100.0, constant_speed_only=False)


@pytest.fixture(scope="module")
def stand_in(tmp_path_factory):
    """Two pushes per surface × shape; a tenth accelerating or with tracker flips, a few repeats and jumps."""
    root = tmp_path_factory.mktemp("mcube")
    params = standin.SynthParams(
        accelerating_fraction=0.1, repeat_fraction=0.05, flip_fraction=0.1, jump_fraction=0.05
    )
    plan = standin.synthesize(root, 88, seed=3, params=params)
    return root, plan


def _push(**fields):
    row = {"shape": "rect1", "surface": "plywood", "friction": 0.26, "side": 0, "s": 0.5}
    row |= {"angle_rad": 0.0, "speed_mmps": 20, "acc_mmps2": 0, "x0_m": 0.3, "y0_m": 0.0}
    row |= {"yaw0_rad": 0.4, "rep": None, "reptype": "", "defect": "none"}
    return pd.Series(row | fields)


def test_the_plan_uses_the_dataset_grids_with_repeats_from_0000():
    params = standin.SynthParams()
    plan = standin.synth_plan(3000, 1, OBJECTS, SURFACES, params)
    steady = plan[plan["acc_mmps2"] == 0]
    assert set(steady["speed_mmps"]) == set(protocol.SPEEDS_MMPS)
    accelerating = plan[plan["acc_mmps2"] > 0]
    assert set(accelerating["speed_mmps"]) == {-1} and set(accelerating["acc_mmps2"]) <= set(
        protocol.ACCELERATIONS_MMPS2
    )
    assert 0.03 < (accelerating["reptype"] == "").sum() / len(plan) < 0.07  # repeats accelerate too
    assert set(np.round(plan["angle_rad"], 3)) == set(np.round(protocol.PUSH_ANGLES_RAD, 3))
    polygons = plan[~plan["shape"].map(lambda s: OBJECTS[s].round)]
    assert set(np.round(polygons["s"], 3)) <= set(protocol.POLYGON_POSITIONS)
    reps = plan[plan["reptype"] != ""]
    assert (
        len(reps)
        and (
            reps["name"].str.contains("_rep=0000").groupby([reps["surface"], reps["shape"]]).sum() == 1
        ).all()
    )
    assert plan["name"].is_unique
    assert 0.02 < (plan["defect"] == "flip").mean() < 0.06


def test_a_push_plan_does_not_depend_on_how_many_are_drawn():
    params = standin.SynthParams()
    five = standin.synth_plan(5, 1, OBJECTS, SURFACES, params)
    ten = standin.synth_plan(10, 1, OBJECTS, SURFACES, params)
    pd.testing.assert_frame_equal(five, ten.iloc[:5])


def test_a_randomised_plan_draws_both_engines_and_contact_parameters_within_their_ranges():
    plain = standin.synth_plan(400, 1, OBJECTS, SURFACES, standin.SynthParams())
    mixed = standin.synth_plan(400, 1, OBJECTS, SURFACES, standin.SynthParams(randomise=True))
    assert set(plain["engine"]) == {"pybullet"} and set(plain["rod_friction"]) == {standin.ROD_FRICTION}
    assert set(plain["support_spread"]) == {1.0} and set(plain["support"]) == {"hull"}  # the default
    lo, top = standin.SUPPORT_SPREAD_RANGE  # from the uniform footprint to the outer feet at the rim
    assert mixed["support_spread"].between(lo, top).all() and mixed["support_spread"].std() > (top - lo) / 5
    assert 0.4 < (mixed["engine"] == "mujoco").mean() < 0.6  # evenly, of engines.ENGINES
    lo, hi = standin.ROD_FRICTION_RANGE
    assert mixed["rod_friction"].between(lo, hi).all() and mixed["rod_friction"].std() > (hi - lo) / 5
    for surface, part in mixed.groupby("surface"):
        assert part["friction"].between(*SURFACES[surface]).all()  # μ within the listed range
    # the randomisation draws from its own stream: every other column of a push is the same
    same = [c for c in plain.columns if c not in ("engine", "rod_friction", "support_spread")]
    pd.testing.assert_frame_equal(plain[same], mixed[same])
    drawn = standin.synth_plan(400, 1, OBJECTS, SURFACES, standin.SynthParams(support=standin.DRAWN))
    assert 0.4 < (drawn["support"] == "footprint").mean() < 0.6 and set(drawn["support"]) == set(
        standin.SUPPORTS
    )
    pd.testing.assert_frame_equal(plain.drop(columns="support"), drawn.drop(columns="support"))


def test_the_reader_stores_each_stand_in_push_with_the_engine_that_simulated_it(tmp_path):
    plan = standin.synthesize(tmp_path, 8, seed=5, params=standin.SynthParams(randomise=True))
    assert set(plan["engine"]) == {"pybullet", "mujoco"}
    pushes, _ = ingest.build_store(tmp_path, SETTINGS)
    # a stored push's seed is its file name's (protocol.push_seed)
    engine_of = {protocol.push_seed(n): e for n, e in zip(plan["name"], plan["engine"], strict=True)}
    assert len(pushes.pushes) >= 6
    assert pushes.pushes["engine"].tolist() == [engine_of[s] for s in pushes.pushes["seed"]]
    (tmp_path / ingest.ENGINES_CSV).unlink()  # a real copy has no record: no engine
    assert set(ingest.build_store(tmp_path, SETTINGS)[0].pushes["engine"]) == {""}


def test_files_lie_in_the_datasets_layout(stand_in):
    root, plan = stand_in
    for row in plan.itertuples():
        if row.reptype:
            assert (root / protocol.REP_TREE / row.surface / row.shape / row.reptype / row.name).is_file()
            continue
        archive = root / row.surface / row.shape / f"{row.shape}_h5.zip"
        member = f"{row.shape}_h5/{row.name}" if row.surface == "pu" else row.name  # pu: an inner folder
        with zipfile.ZipFile(archive) as zf:
            assert member in zf.namelist()
    found = files.find_push_files(root)
    assert sorted(e.name for e in found) == sorted(plan["name"])
    for row in plan.itertuples():
        assert protocol.parse_name(row.name)["side"] == row.side


def test_an_archive_is_the_same_byte_for_byte_whenever_it_is_written(tmp_path, monkeypatch):
    members = {"rect1_h5/a.h5": standin.h5_bytes({"x": np.arange(8.0).reshape(2, 4)}), "b.h5": b"b"}
    standin.write_archive(tmp_path / "first.zip", members)
    later = zipfile.time.time() + 86_400
    monkeypatch.setattr(zipfile.time, "time", lambda: later)  # a day later, by zip's clock
    standin.write_archive(tmp_path / "second.zip", members)
    assert (tmp_path / "first.zip").read_bytes() == (tmp_path / "second.zip").read_bytes()
    with zipfile.ZipFile(tmp_path / "second.zip") as zf:
        assert {m: zf.read(m) for m in zf.namelist()} == members


RECORDED = standin.SynthParams().recorded


def _rest_figures(root):
    """Per stand-in file: each stream's start and rate, and the F/T median before the rod moves."""
    rows = []
    for entry in files.find_push_files(root):
        arrays = files.read_push_file(entry.source)
        streams = {k: st.clean_stream(arrays[k]) for k in st.ARRAYS}
        tip, ft = streams["tip_pose"], streams["ft_wrench"]
        phase = st.push_phase(tip[:, 1], tip[:, 2])
        onset = tip[phase.start, 0]
        rest = st.store_wrench(ft[ft[:, 0] < onset - 0.01, 1:])
        row = {"name": entry.name, "out_of_order": np.any(np.diff(arrays["object_pose"][:, 0]) < 0)}
        for key, a in streams.items():
            row[f"{key}_start"] = a[0, 0]
            row[f"{key}_interval"] = (a[-1, 0] - a[0, 0]) / (len(a) - 1)
        row["rest_s"] = onset - min(a[0, 0] for a in streams.values())
        row["ft_rest_n"] = len(rest)
        row["offset_n"] = float(np.hypot(*np.median(rest[:, :2], axis=0))) if len(rest) >= 3 else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def test_streams_keep_the_recorded_rates_each_on_its_own_clock_in_unix_time(stand_in):
    figures = _rest_figures(stand_in[0])
    # the tracker's rare dropouts (up to 0.4 s) make a file's mean interval vary most
    for key, stream, rel in (
        ("tip_pose", "tip", 0.05),
        ("object_pose", "object", 0.15),
        ("ft_wrench", "ft", 0.05),
    ):
        drawn = RECORDED.mean_interval_s(stream)
        assert figures[f"{key}_interval"].median() == pytest.approx(drawn, rel=rel), key
    assert figures["ft_wrench_interval"].median() == pytest.approx(1 / 250, rel=0.02)  # the F/T's 250 Hz
    assert (figures["tip_pose_start"] > 1.4e9).all()  # Unix epoch seconds
    # own clocks: the tracker starts first, the rod's and the F/T's streams later, never together
    assert (figures["object_pose_start"] <= figures[["tip_pose_start", "ft_wrench_start"]].min(axis=1)).all()
    starts = figures[["object_pose_start", "tip_pose_start", "ft_wrench_start"]]
    assert (starts.nunique(axis=1) == 3).mean() > 0.6  # the same start only where one begins with logging
    assert figures["out_of_order"].mean() > 0.5  # tracker rows out of time order, as recorded


def test_the_rod_rests_at_the_face_before_it_moves_as_long_as_recorded(stand_in):
    figures = _rest_figures(stand_in[0])
    low, high = RECORDED.quantiles["rest_s"][[0, -1]]
    assert figures["rest_s"].between(low - 0.01, high + 0.01).all()
    assert figures["rest_s"].median() == pytest.approx(RECORDED.median("rest_s"), abs=0.04)
    assert (figures["ft_rest_n"] >= 3).mean() > 0.6  # most files give the reader an F/T rest


def test_the_ft_reads_an_offset_in_the_rest_as_large_as_the_recordings(stand_in):
    # the plate is at rest and the rod touches it without pushing: what the F/T reads is its offset
    figures = _rest_figures(stand_in[0])
    # an accelerating push moves the plate before its rod is 0.1 mm on: constant speeds only
    offsets = figures.loc[figures["name"].str.contains("_a=0_"), "offset_n"].dropna()
    q = RECORDED.quantiles["offset_inplane_n"]
    assert q[4] < offsets.median() < q[6]  # within the real rests' quartiles
    assert q[-1] > offsets.quantile(0.9) > 0.3  # as large as the largest real ones, hardly larger


def test_the_robots_ramp_reaches_the_speed_and_stops_5_cm_on():
    t = np.arange(0, 1.0, 1e-4)
    travel = standin.ramped_travel_m(0.1, t, ramp_s=0.05, stop_s=0.054)
    speed = np.gradient(travel, t)
    assert travel[0] == 0 and speed[1] < 1e-3  # from rest, no step in speed
    assert speed[t.searchsorted(0.05) + 5] == pytest.approx(0.1, rel=1e-3)  # at speed after ramp_s
    assert np.gradient(speed, t)[t < 0.049].max() == pytest.approx(0.1 / 0.05, rel=0.01)
    assert travel[-1] == pytest.approx(protocol.PUSH_LENGTH_M) and abs(speed[-1]) < 1e-9
    assert travel.max() == pytest.approx(protocol.PUSH_LENGTH_M)  # no overshoot
    with pytest.raises(ValueError, match="longer than the push"):
        standin.ramped_travel_m(2.0, t, ramp_s=0.05, stop_s=0.05)


def test_a_protocol_table_without_a_quantity_is_named(tmp_path):
    table = recorded.DEFAULT_PROTOCOL_CSV.read_text().splitlines()
    path = tmp_path / "protocol.csv"
    path.write_text("\n".join(line for line in table if not line.startswith("ft_rest_s")))
    with pytest.raises(ValueError, match="ft_rest_s"):
        recorded.load_protocol(path)


def test_ft_wrench_opposes_the_rods_motion_as_the_object_pushes_back(stand_in):
    root, _ = stand_in
    entry = next(e for e in files.find_push_files(root) if "_v=20_" in e.name or "_v=10_" in e.name)
    arrays = files.read_push_file(entry.source)
    tip, ft = arrays["tip_pose"], arrays["ft_wrench"]
    motion = tip[-1, 1:3] - tip[0, 1:3]
    along = ft[:, 1:3] @ (motion / np.hypot(*motion))
    assert np.mean(along[np.abs(along) > 0.1]) < 0


@pytest.mark.parametrize("engine", list(engines.ENGINES))
@pytest.mark.parametrize("shape", ["rect1", "tri3", "butter"])
def test_the_body_has_the_published_mass_and_izz_and_its_tracked_frame_where_placed(shape, engine):
    spec, params = OBJECTS[shape], standin.SynthParams(engine=engine)
    plan = standin.plate_plan(_push(shape=shape, x0_m=0.3, y0_m=0.0, yaw0_rad=0.0), spec, params)
    with engines.open_world(standin.world_params(params)) as world:
        handles = world.load(plan)
        assert world.inertia_diagonal()[2] == pytest.approx(spec.izz_kgm2)
        if engine == "pybullet":
            body = handles[0]
            mass = pb.getDynamicsInfo(body, -1, physicsClientId=world.client)[0]
            com, orn = pb.getBasePositionAndOrientation(body, physicsClientId=world.client)
            yaw = pb.getEulerFromQuaternion(orn)[2]
            tracked = plan.body.tracked(com[0], com[1], yaw)
        else:
            import mujoco

            data = mujoco.MjData(handles)
            mujoco.mj_forward(handles, data)
            mass, tracked = handles.body_mass[1], (*data.xpos[1][:2], 0.0)
        assert mass == pytest.approx(spec.mass_kg)
        assert tracked == pytest.approx((0.3, 0.0, 0.0), abs=1e-9)


def test_convex_strips_of_the_butterfly_cover_its_area_within_a_percent():
    outline = geometry.vertices("butter")
    pieces = standin.convex_strips(outline)
    assert sum(geometry.polygon_area(p) for p in pieces) == pytest.approx(geometry.area("butter"), rel=0.01)
    assert all(geometry.polygon_area(p) > 0 for p in pieces)


@pytest.mark.parametrize("engine", list(engines.ENGINES))
def test_a_normal_push_rests_touching_then_moves_the_plate_5_cm_sticking_with_force_mu_m_g(engine):
    push, params = _push(), standin.SynthParams(engine=engine)
    record = standin.simulate_plate_push(push, OBJECTS["rect1"], params)
    figures = standin.push_figures(push, params)
    rest = record[:, 0] < figures["rest_s"]
    assert rest.sum() > 10
    assert np.abs(record[rest, 4:7] - record[0, 4:7]).max() < 1e-4  # the plate rests with the rod
    assert np.hypot(record[rest, 7], record[rest, 8]).max() < 0.05  # touching, not pushing
    moved = record[-1, 4:6] - record[0, 4:6]
    normal = push["yaw0_rad"] + geometry.inward_normal_angle("rect1", 0, 0.5)
    along = moved @ [np.cos(normal), np.sin(normal)]
    assert along == pytest.approx(protocol.PUSH_LENGTH_M, abs=0.004)
    assert abs(moved @ [-np.sin(normal), np.cos(normal)]) < 0.003  # Bullet drifts ~2 mm sideways
    begin = figures["rest_s"] + figures["ramp_s"] + 0.2  # after the acceleration
    pushing = (record[:, 0] > begin) & (record[:, 0] < begin + 1.5)
    force = np.hypot(record[pushing, 7], record[pushing, 8]).mean()
    assert force / (push["friction"] * OBJECTS["rect1"].mass_kg * 9.81) == pytest.approx(1.0, abs=0.05)
    t = record[pushing, 0]
    plate_speed = np.hypot(*np.gradient(record[pushing, 4:6], t, axis=0).T).mean()
    assert plate_speed == pytest.approx(push["speed_mmps"] / 1000, rel=0.03)  # sticking: at the rod's speed


def test_the_reader_accepts_the_stand_in_with_millimetre_gaps_and_no_sign_failures(stand_in):
    root, plan = stand_in
    pushes, result = ingest.build_store(root, SETTINGS)
    groups = result.groups
    # a tracker dropout across the rod's onset blurs the plate's start pose, as in the recordings
    assert result.checks["gap_m"].median() < 1e-3 and groups["median_gap_mm"].max() < 5.0
    # the F/T offsets drawn from the real rests turn the weakest pushes' mean force, until the
    # reader removes the offset measured in the rest
    assert groups["n_force_sign"].sum() <= len(plan) // 10
    assert (result.checks["status"] == "ok").sum() >= len(plan) // 5
    assert result.checks["flips"].sum() > 0  # the flipped files were repaired
    jumped = result.skipped.loc[result.skipped["category"] == "tracker_jump", "path"].str.split("::").str[-1]
    planted = set(plan.loc[plan["defect"] == "jump", "name"])
    # the planted jumps, and a few more where a tracker dropout spans a fast turn (as recorded)
    assert planted and planted <= set(jumped) and len(set(jumped) - planted) <= 2
    flipped = set(plan.loc[plan["defect"] == "flip", "name"])
    assert flipped and not flipped & set(jumped)  # and the flips repaired, not skipped
    assert set(pushes.pushes["object"]) == set(protocol.SHAPES)
    assert set(pushes.pushes["engine"]) == {"pybullet"}  # SynthParams' engine, from engines.csv
    for row in pushes.pushes.itertuples():
        spec = OBJECTS[row.object]
        assert (row.mass_kg, row.izz_kgm2) == (spec.mass_kg, spec.izz_kgm2)


def test_a_reader_that_takes_ft_wrench_as_the_force_on_the_object_is_stopped(stand_in, monkeypatch):
    monkeypatch.setattr(st, "FT_TO_STORE_SIGN", 1.0)
    with pytest.raises(ingest.ConventionError, match="ft_wrench sign convention"):
        ingest.build_store(stand_in[0], SETTINGS, shapes=["rect1", "hex"])


def test_a_reader_with_the_old_side_numbering_is_stopped(stand_in, monkeypatch):
    # the previous reader's rectangles: counter-clockwise from (-a, -b), side 0 the edge y = -b
    def old_vertices(shape, objects=None):
        spec = geometry.spec_of(shape, objects)
        a, b = spec.x_extent_m / 2, spec.y_extent_m / 2
        return np.array([[-a, -b], [a, -b], [a, b], [-a, b]])

    monkeypatch.setattr(geometry, "vertices", old_vertices)
    with pytest.raises(ingest.ConventionError, match=r"median first-contact gap .*side numbering of rect1"):
        ingest.build_store(stand_in[0], SETTINGS, shapes=["rect1"])


def test_a_table_with_rect3_turned_90_degrees_is_stopped(stand_in, tmp_path):
    table = geometry.DEFAULT_OBJECTS_CSV.read_text().replace(
        "rect3,rectangle,1.2508,0.002744,0.0,0.0,0.013,0.13501,0.08994",
        "rect3,rectangle,1.2508,0.002744,0.0,0.0,0.013,0.08994,0.13501",
    )
    path = tmp_path / "mcube_objects.csv"
    path.write_text(table)
    (tmp_path / "mcube_butter_outline.csv").write_text(
        (geometry.DATA / "mcube_butter_outline.csv").read_text()
    )
    with pytest.raises(ingest.ConventionError, match=r"rect3: median first-contact gap"):
        ingest.build_store(stand_in[0], SETTINGS, objects_csv=path, shapes=["rect3"])


def test_the_real_protocol_bench_measures_a_real_push_within_what_the_data_file_holds():
    path = sorted((real_protocol.SAMPLE / "abs" / "rect1").glob("*.h5"))[0]
    figures, intervals = real_protocol.measure_file(path)
    assert figures["push_length_m"] == pytest.approx(protocol.PUSH_LENGTH_M, abs=2e-4)
    assert figures["plateau_speed_mps"] == pytest.approx(0.075, rel=0.02)  # the name's v = 75 mm/s
    assert 0.03 < figures["time_to_speed_s"] < 0.08  # the robot's ramp, far from 100 m/s²
    assert figures["rest_s"] > 0.05 and figures["final_rest_s"] > 0.2  # rests before and after
    for name in ("rest_s", "time_to_speed_s", "deceleration_s", "final_rest_s", "tip_rest_s", "ft_rest_s"):
        low, high = RECORDED.quantiles[name][[0, -1]]
        assert low - 1e-5 <= figures[name] <= high + 1e-5, name  # the file keeps 6 digits
    assert np.median(intervals["ft_wrench"]) == pytest.approx(0.004, rel=0.01)  # the F/T's 250 Hz
