"""The M-Cube reader: names, files, streams, flips, targets, the self-check and the ingested store."""

from __future__ import annotations

import zipfile
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from _mcube_files import (
    T_START,
    Motion,
    file_bytes,
    h5_bytes,
    json_bytes,
    named_streams,
    push_name,
    streams,
    write_motion,
    write_push,
    write_zip,
)

from pushinertia import signals, store
from pushinertia.mcube import files, geometry, ingest, protocol, standin
from pushinertia.mcube import streams as st
from pushinertia.signals import rotate

RATE = 100.0  # Hz: the common time base in these tests (the raw streams run at ~250 Hz)


def read(root, **settings):
    """build_store of a root with IngestSettings(rate_hz=RATE, **settings): (store, result)."""
    return ingest.build_store(root, ingest.IngestSettings(rate_hz=RATE, **settings))


def one_push(tmp_path, motion: Motion, name=None, **settings):
    """Ingest a root holding one push of `motion`; returns (result, store, derived signals)."""
    root = tmp_path / "root"
    name = name or push_name(shape=motion.shape, side=motion.side, s=motion.s)
    write_push(root, name, streams(motion))
    pushes, result = read(root, **settings)
    derived = signals.derive_signals(pushes.recording(0), float(pushes.pushes["face_angle_rad"].iat[0]))
    return result, pushes, derived


def statuses(result) -> dict:
    return result.checks["status"].value_counts().to_dict()


# ----------------------------------------------------------------------------- names, protocol


def test_parse_name_reads_every_field_of_a_real_format_name():
    info = protocol.parse_name("/x/abs/tri2/" + push_name("abs", "tri2", 0, 150, 2, 0.7, -1.396))
    assert info == {
        "surface": "abs",
        "shape": "tri2",
        "acc_mmps2": 0.0,
        "speed_mmps": 150.0,
        "side": 2,
        "s": 0.7,
        "angle_rad": -1.396,
        "rep": None,
    }


def test_the_name_format_is_the_collection_scripts():
    name = push_name("pu", "ellip3", 1500, -1, 0, 0.1, protocol.PUSH_ANGLES_RAD[0], rep=0)
    assert name == "motion_surface=pu_shape=ellip3_a=1500_v=-1_i=0.000_s=0.100_t=-1.396_rep=0000.h5"
    info = protocol.parse_name(name)
    assert info["rep"] == 0 and info["acc_mmps2"] == 1500.0 and info["speed_mmps"] == -1.0
    assert protocol.is_accelerating(info) and not protocol.is_accelerating(protocol.parse_name(push_name()))


@pytest.mark.parametrize(
    "name",
    [
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.00_s=0.500_t=0.000.h5",  # %.2f, not %.3f
        "motion_surface=abs_shape=rect1_a=0.0_v=20_i=0.000_s=0.500_t=0.000.h5",  # a not %.0f
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500.h5",  # no t
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=0.000.txt",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=0.000_rep=12.h5",  # not %04d
        "motion_surface=abs_shape=cube9_a=0_v=20_i=0.000_s=0.500_t=0.000.h5",
        "motion_surface=steel_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=0.000.h5",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=1.500_s=0.500_t=0.000.h5",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=1.500_t=0.000.h5",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=1.600.h5",
    ],
    ids=["2-decimals", "a-decimals", "no-t", "txt", "rep", "shape", "surface", "side", "s", "t"],
)
def test_malformed_names_raise_naming_the_file(name):
    with pytest.raises(protocol.MCubeFormatError, match=name.replace(".", r"\.")):
        protocol.parse_name(name)


def test_push_seed_depends_on_the_name_only_and_is_stable():
    a, b = push_name(s=0.5), push_name(s=0.501)
    assert protocol.push_seed(a) == protocol.push_seed(a)
    assert protocol.push_seed(a) != protocol.push_seed(b)
    assert protocol.push_seed(a) == 77481679  # a changed hash would reshuffle every push's noise


def test_the_protocol_grids_are_the_collection_scripts():
    assert protocol.SPEEDS_MMPS == (10, 20, 50, 75, 100, 150, 200, 300, 400, 500)
    assert protocol.ACCELERATIONS_MMPS2 == (100, 200, 500, 750, 1000, 1500, 2000, 2500)
    assert protocol.POLYGON_POSITIONS == pytest.approx(np.linspace(0, 1, 11))
    assert len(protocol.ROUND_POSITIONS) == 40 and protocol.ROUND_POSITIONS[1] == 1 / 40
    assert [f"{t:.3f}" for t in protocol.PUSH_ANGLES_RAD][:2] == ["-1.396", "-1.047"]
    assert protocol.ROD_RADIUS_M == 0.00475


def test_an_accelerating_push_travels_5_cm_in_the_time_its_acceleration_gives():
    slow = {"acc_mmps2": 100, "speed_mmps": -1}
    assert protocol.push_duration_s(slow) == pytest.approx(1.0)  # ½ · 0.1 m/s² · (1 s)² = 5 cm
    assert protocol.rod_travel_m(slow, np.array([-0.5, 0.5, 1.0, 2.0])) == pytest.approx(
        [0, 0.0125, 0.05, 0.05]
    )
    steady = {"acc_mmps2": 0, "speed_mmps": 50}
    assert protocol.push_duration_s(steady) == pytest.approx(1.0)
    assert protocol.rod_travel_m(steady, np.array([0.5])) == pytest.approx([0.025])


def test_shards_cover_every_surface_and_shape_once_whatever_their_number():
    assert len(protocol.GROUPS) == 44
    assert [protocol.shard_groups(k, 44) for k in range(3)] == [[0], [1], [2]]
    for n in (1, 4, 44):
        groups = [g for k in range(n) for g in protocol.shard_groups(k, n)]
        assert groups == list(range(44))
    with pytest.raises(ValueError, match="1..44"):
        protocol.shard_groups(0, 45)


# ----------------------------------------------------------------------------- finding, reading files


def test_h5_and_json_files_hold_the_same_three_arrays(tmp_path):
    raw = streams(Motion())
    h5 = write_push(tmp_path, push_name(ext="h5"), raw)
    js = write_push(tmp_path, push_name(ext="json"), raw)
    for path in (h5, js):
        arrays = files.read_push_file(path)
        assert sorted(arrays) == sorted(st.ARRAYS)
        for key in st.ARRAYS:
            assert arrays[key].dtype == np.float64 and arrays[key].shape[1] == 4
            assert np.array_equal(arrays[key], raw[key])


@pytest.mark.parametrize("subfolder", [None, "rect1_h5", "rect1_h5/deeper"], ids=["flat", "inner", "deeper"])
def test_zipped_members_read_like_files_at_any_depth(tmp_path, subfolder):
    raw = streams(Motion())
    names = [push_name(ext="h5"), push_name(s=0.2, ext="json")]
    archive = write_zip(tmp_path, "abs", "rect1", {n: file_bytes(n, raw) for n in names}, subfolder)
    found = files.find_push_files(tmp_path)
    assert [e.name for e in found] == sorted(names)
    assert all(e.path == archive and e.member.endswith(e.name) for e in found)
    for entry in found:
        assert np.array_equal(files.read_push_file(entry.source)["object_pose"], raw["object_pose"])


def test_find_push_files_walks_shape_folders_at_any_depth_and_the_repeat_tree(tmp_path):
    raw = streams(Motion())
    write_push(tmp_path, push_name("pu", "hex", side=3), raw)
    write_push(tmp_path, push_name("abs", "rect1", s=0.9), raw)
    write_zip(tmp_path, "abs", "tri1", {push_name("abs", "tri1"): h5_bytes(raw), "__MACOSX/._x.h5": b"junk"})
    (tmp_path / "abs" / "rect1" / "notes.txt").write_text("not a push")
    (tmp_path / "abs" / "rect1" / "rect1_json.zip").write_bytes(b"not walked")
    unzipped = tmp_path / "abs" / "rect1" / "rect1_h5" / "inner"  # an archive unzipped in place
    unzipped.mkdir(parents=True)
    (unzipped / push_name("abs", "rect1", s=0.8)).write_bytes(h5_bytes(raw))
    rep = tmp_path / protocol.REP_TREE / "abs" / "rect1" / "normal"
    rep.mkdir(parents=True)
    (rep / push_name("abs", "rect1", 1000, -1, 0, 0.7, 0.0, rep=0)).write_bytes(h5_bytes(raw))
    found = files.find_push_files(tmp_path)
    names = [e.name for e in found]
    assert names == sorted(names) and len(names) == 5
    assert [e.reptype for e in found if "_rep=" in e.name] == ["normal"]
    assert [e.shape for e in files.find_push_files(tmp_path, surfaces=["abs"])] == ["rect1"] * 3 + ["tri1"]
    assert [e.shape for e in files.find_push_files(tmp_path, shapes=["hex"])] == ["hex"]


def test_find_push_files_refuses_a_missing_root_naming_it(tmp_path):
    with pytest.raises(protocol.MCubeFormatError, match="nowhere"):
        files.find_push_files(tmp_path / "nowhere")


def _bad_files(raw):
    good = h5_bytes(raw)
    return {
        "missing array": (h5_bytes({k: v for k, v in raw.items() if k != "ft_wrench"}), "lacks array"),
        "wrong shape": (h5_bytes({**raw, "tip_pose": raw["tip_pose"][:, :3]}), r"shape \(\d+, 3\)"),
        "empty array": (json_bytes({**raw, "object_pose": np.zeros((0, 4))}), "is empty"),
        "empty file": (b"", "empty file"),
        "truncated h5": (good[: len(good) // 2], "truncated"),
        "truncated json": (json_bytes(raw)[:-200], "truncated"),
        "not an object": (b"[1, 2, 3]", "not an object"),
    }


JSON_CASES = ("empty array", "truncated json", "not an object")


@pytest.mark.parametrize("case", list(_bad_files(streams(Motion()))))
def test_read_push_file_raises_naming_the_file(tmp_path, case):
    data, message = _bad_files(streams(Motion()))[case]
    path = write_push(tmp_path, push_name(ext="json" if case in JSON_CASES else "h5"), data=data)
    with pytest.raises(protocol.MCubeFormatError, match=message) as err:
        files.read_push_file(path)
    assert str(path) in str(err.value)


def test_zip_member_label_names_archive_and_member(tmp_path):
    archive = write_zip(tmp_path, "abs", "rect1", {push_name(): b""}, "sub")
    (entry,) = files.find_push_files(tmp_path)
    assert entry.label == f"{archive}::sub/{push_name()}"
    with pytest.raises(protocol.MCubeFormatError, match="empty file"):
        files.read_push_file(entry.source)
    assert zipfile.is_zipfile(archive)


# ----------------------------------------------------------------------------- streams


def test_clean_stream_sorts_and_drops_repeated_timestamps_and_non_finite_rows():
    t = T_START + np.array([0.0, 0.004, 0.008, 0.012])
    rows = np.column_stack([t, [1, 2, 3, 4], [0, 0, 0, 0], [0.1, 0.2, 0.3, 0.4]])
    raw = np.vstack([rows[2], rows[0], rows[1], rows[1], rows[3], rows[0], [t[3], np.nan, 0, 0]])
    clean = st.clean_stream(raw)
    assert np.array_equal(clean[:, 0], t)
    assert np.array_equal(clean[:, 1], [1, 2, 3, 4])


def test_the_wrench_is_negated_the_file_holds_the_objects_force_on_the_rod():
    assert st.store_wrench([[1.0, -2.0, 0.5]]) == pytest.approx(np.array([[-1.0, 2.0, -0.5]]))


def test_repair_yaw_unwraps_a_crossing_of_pi():
    t = np.arange(4) * 0.004
    yaw = np.array([3.10, -3.13, -3.09, 3.12])
    repaired = st.repair_yaw(t, yaw, 20)
    assert repaired.yaw_rad == pytest.approx([3.10, -3.13 + 2 * np.pi, -3.09 + 2 * np.pi, 3.12])
    assert repaired.n_flips == 0


@pytest.mark.parametrize("flip", [np.pi / 2, -np.pi / 2, np.pi, 3 * np.pi / 2])
def test_a_run_of_tracker_flips_is_undone_and_counted(flip):
    t = np.arange(40) * 0.004
    truth = 0.3 + 0.5 * t
    yaw = truth.copy()
    yaw[10:16] += flip
    repaired = st.repair_yaw(t, np.angle(np.exp(1j * yaw)), 20)
    assert repaired.yaw_rad == pytest.approx(truth, abs=1e-12)
    assert repaired.n_flips == 6  # every flipped sample, each against the last good one


def test_a_jump_that_is_no_flip_is_refused_naming_the_jump():
    t = np.arange(20) * 0.004
    yaw = np.full(20, 0.2)
    yaw[12:] += 0.7
    with pytest.raises(st.TrackerJump, match=r"40\.1° at sample 12"):
        st.repair_yaw(t, yaw, 20)


def test_the_flip_threshold_is_pdprocs_rule():
    assert st.flip_threshold_rad(np.array([0.004, 0.001, 0.1]), 20) == pytest.approx([0.14, 0.07, 0.25])
    assert st.flip_threshold_rad(np.array([0.004]), 100) == pytest.approx([0.175])
    assert st.flip_threshold_rad(np.array([0.004]), 300) == pytest.approx([0.21])
    assert st.flip_threshold_rad(np.array([0.004]), -1) == pytest.approx([0.21])


def test_resample_puts_unsynchronised_streams_on_one_uniform_base_over_their_overlap():
    motion = Motion(duration_s=0.3)
    raw = {k: st.clean_stream(v) for k, v in streams(motion).items()}
    recording, t0 = st.resample(raw, RATE)
    starts = [raw[k][:, 0].min() for k in st.ARRAYS]
    stops = [raw[k][:, 0].max() for k in st.ARRAYS]
    assert t0 == max(starts) and isinstance(t0, float)
    t = recording["t_s"]
    assert t[0] == 0.0 and np.allclose(np.diff(t), 1 / RATE)
    assert t0 + t[-1] <= min(stops) < t0 + t[-1] + 1 / RATE
    rel = t0 - T_START + t  # the true motion's clock
    assert recording["object_x_m"] == pytest.approx(motion.object_pose(rel)[:, 0], abs=1e-8)
    assert recording["tip_y_m"] == pytest.approx(motion.tip_xy(rel)[:, 1], abs=1e-8)
    assert list(recording) == list(store.SAMPLE_COLUMNS)


def test_resample_refuses_streams_that_do_not_overlap_enough():
    raw = {k: st.clean_stream(v) for k, v in streams(Motion(duration_s=0.3)).items()}
    with pytest.raises(st.StreamTooShort):
        st.resample({**raw, "ft_wrench": raw["ft_wrench"][:1]}, RATE)
    late = raw["tip_pose"].copy()
    late[:, 0] += 10.0
    with pytest.raises(st.StreamTooShort, match="overlap"):
        st.resample({**raw, "tip_pose": late}, RATE)
    with pytest.raises(st.StreamTooShort):
        st.resample(raw, RATE, min_samples=1000)


def test_the_push_phase_is_the_rod_moving_between_its_rests():
    t = np.arange(300) / 100.0
    travel = np.clip(t - 0.5, 0, 2.0) * 0.025  # rest 0.5 s, 5 cm at 25 mm/s, rest 0.5 s
    phase = st.push_phase(0.3 + 0.6 * travel, -0.1 + 0.8 * travel)
    assert (phase.start, phase.stop) == (50, 251)
    assert st.push_phase(np.full(50, 0.3), np.full(50, 0.1)) is None


# ----------------------------------------------------------------------------- geometry of a push


@pytest.mark.parametrize(
    "shape, side, s, expected",
    [
        # side 0 is the edge y = +b at its middle, inward normal -y: r = (b, 0)
        ("rect1", 0, 0.5, (0.045, 0.0)),
        # rect3 (long side along x) side 0 at s = 0.25: contact (a/2, b); face x = -y, face y = +x
        ("rect3", 0, 0.25, (0.04497, -0.0675050 / 2)),
        # tri2 side 2 from (d, d - a) up to (d, d), inward -x: contact (d, d - 0.75 a)
        ("tri2", 2, 0.25, (0.045 + 0.00541556, -(0.00309479 - 0.045 + 0.75 * 0.12587))),
        # ellipse at φ = π/2: contact (0, b), inward -y: r = (b, 0)
        ("ellip2", 0, 0.25, (0.13089 / 2, 0.0)),
        # hexagon side 0 at its middle: r is the apothem along the normal
        ("hex", 0, 0.5, (0.0605 * np.sqrt(3) / 2, 0.0)),
    ],
)
def test_targets_r_is_com_minus_contact_in_the_face_frame(shape, side, s, expected):
    got = ingest.targets(geometry.load_objects()[shape], side, s)
    assert (got["rx_m"], got["ry_m"]) == pytest.approx(expected, abs=1e-9)


# ----------------------------------------------------------------------------- ingest


def test_ingest_of_a_known_translation_gives_the_known_face_frame_signals_and_r(tmp_path):
    result, pushes, derived = one_push(tmp_path, Motion(velocity_face_mps=(0.02, 0.005), yaw0_rad=0.3))
    row = pushes.pushes.iloc[0]
    assert row["status"] == "ok" and statuses(result) == {"ok": 1}
    assert (row["rx_m"], row["ry_m"]) == pytest.approx((0.045, 0.0), abs=1e-12)
    assert row["face_angle_rad"] == pytest.approx(-np.pi / 2)
    expected = {
        "ux": 0.02,
        "uy": 0.005,
        "upx": 0.02,
        "upy": 0.005,
        "omega": 0.0,
        "fx": 2.0,
        "fy": 0.3,
        "m": 0.01,
    }
    for name, value in expected.items():
        assert derived[name] == pytest.approx(np.full(len(derived[name]), value), abs=2e-4), name
    check = result.checks.iloc[0]
    assert check["gap_m"] < 1e-6 and check["force_along_n"] > 1.9


def test_ingest_of_a_rotation_gives_the_known_omega_and_rod_velocity(tmp_path):
    motion = Motion(shape="rect2", side=1, s=0.25, velocity_face_mps=(0.0, 0.0), omega_radps=0.8)
    q = motion.rod_offset()  # the rod rides on the object: its velocity is ω × q
    upx, upy = rotate(-0.8 * q[1], 0.8 * q[0], -motion.face_angle_rad)
    motion = replace(motion, force_face_n=(upx / np.hypot(upx, upy), upy / np.hypot(upx, upy)))
    result, pushes, derived = one_push(tmp_path, motion)
    assert statuses(result) == {"ok": 1}
    turning = slice(6, None)  # after the differentiator's window has left the rest before the push
    for name, value in (("omega", 0.8), ("upx", upx), ("upy", upy)):
        tolerance = 1e-3 if name == "omega" else 1e-4
        assert derived[name][turning] == pytest.approx(
            np.full(len(derived[name][turning]), value), abs=tolerance
        )
    row = pushes.pushes.iloc[0]
    # rect2 side 1 is the edge x = -a from (-a, b) down; s = 0.25 is at y = b/2; face x = +x, y = +y
    assert (row["rx_m"], row["ry_m"]) == pytest.approx((0.08991 / 2, -0.11258 / 4), abs=1e-12)


def test_yaw_crossing_plus_minus_pi_is_unwrapped_before_resampling(tmp_path):
    motion = Motion(yaw0_rad=np.pi - 0.05, omega_radps=0.5, velocity_face_mps=(0.02, 0.0))
    _, pushes, derived = one_push(tmp_path, motion)
    raw_yaw = streams(motion)["object_pose"][:, 3]
    assert raw_yaw.min() < -3.0 and raw_yaw.max() > 3.0  # the file really wraps
    recording = pushes.recording(0)
    t0 = float(pushes.pushes["t0_s"].iat[0])
    truth = motion.object_pose(t0 - T_START + recording["t_s"].astype(float))[:, 2]
    assert recording["object_yaw_rad"] == pytest.approx(truth, abs=1e-5)
    assert derived["omega"] == pytest.approx(np.full(len(derived["omega"]), 0.5), abs=1e-3)


def test_ingest_fills_the_store_metadata_from_the_name_and_the_tables(tmp_path):
    name = push_name("plywood", "tri2", 0, 150, 2, 0.25, -0.349)
    _, pushes, _ = one_push(tmp_path, Motion(shape="tri2", side=2, s=0.25), name=name)
    row = pushes.pushes.iloc[0]
    assert pushes.attrs["dataset"] == "mcube"
    assert (row["dataset"], row["object"], row["shape"], row["surface"]) == (
        "mcube",
        "tri2",
        "triangle",
        "plywood",
    )
    assert row["friction"] == pytest.approx(0.26)
    assert (row["mass_kg"], row["izz_kgm2"]) == (0.9826, 0.002108)
    assert row["speed_mps"] == pytest.approx(0.150) and row["acc_mps2"] == 0.0
    assert row["push_angle_rad"] == pytest.approx(-0.349)
    assert row["face_angle_rad"] == pytest.approx(np.pi)
    assert row["start_m"] == pytest.approx((0.5 - 0.25) * 0.12587)
    assert np.isnan(row["end_m"])
    assert row["size_m"] == pytest.approx(np.sqrt(0.12587 * 0.1510 / 2))
    assert row["seed"] == protocol.push_seed(name)
    # the push starts where the rod leaves its rest (the store holds no rest)
    assert row["t0_s"] == pytest.approx(T_START + Motion().rest_s, abs=0.01)
    assert row["n_samples"] > 20


def test_rests_are_cut_and_not_judged_as_lost_contact(tmp_path):
    motion = Motion(rest_s=0.5, duration_s=0.4)
    result, pushes, derived = one_push(tmp_path, motion)
    assert statuses(result) == {"ok": 1}  # the rests hold no force, yet the push is ok
    t0 = float(pushes.pushes["t0_s"].iat[0])
    assert t0 - T_START == pytest.approx(motion.rest_s, abs=0.02)  # the store starts at the push
    assert len(derived["fx"]) == pytest.approx(motion.duration_s * RATE, abs=2)
    assert result.checks["gap_m"].iat[0] < 2e-4  # the rod closed at most 0.1 mm before the cut


def test_every_file_form_is_ingested_and_duplicate_copies_count_once(tmp_path):
    root = tmp_path / "root"
    names = {k: push_name("abs", "rect1", s=s) for k, s in (("a", 0.1), ("b", 0.2))}
    write_push(root, names["a"], named_streams(names["a"]))
    write_push(root, names["b"].replace(".h5", ".json"), named_streams(names["b"]))
    write_push(root, names["a"].replace(".h5", ".json"), named_streams(names["a"]))  # same push as an .h5
    write_zip(root, "abs", "rect1", {names["a"]: h5_bytes(named_streams(names["a"]))})  # and zipped
    hex_name, ellip_name = push_name("delrin", "hex", s=0.3), push_name("pu", "ellip1", s=0.4, ext="json")
    write_zip(root, "delrin", "hex", {hex_name: h5_bytes(named_streams(hex_name))}, "hex_h5")
    write_zip(root, "pu", "ellip1", {ellip_name: json_bytes(named_streams(ellip_name))})
    for reptype in ("normal", "speed"):  # the same repeat name in two experiments: two pushes
        folder = root / protocol.REP_TREE / "abs" / "rect1" / reptype
        folder.mkdir(parents=True)
        rep = push_name("abs", "rect1", 1000, -1, 0, 0.7, 0.0, rep=0)
        (folder / rep).write_bytes(h5_bytes(named_streams(rep)))
    pushes, result = read(root, constant_speed_only=False)
    assert pushes.pushes["object"].tolist() == ["rect1"] * 4 + ["hex", "ellip1"]
    assert result.n_found == 8
    assert result.skipped["category"].tolist() == ["duplicate", "duplicate"]
    assert pushes.pushes["push_id"].is_unique and pushes.pushes["push_id"].is_monotonic_increasing


def test_push_ids_depend_on_the_surface_and_shape_never_on_the_shard_count(tmp_path):
    root = tmp_path / "root"
    for surface, shape in [("abs", "rect1"), ("pu", "rect1"), ("abs", "hex")]:
        name = push_name(surface, shape, s=0.4)
        write_push(root, name, named_streams(name, duration_s=0.2))
    settings = ingest.IngestSettings(rate_hz=RATE)
    whole, _ = ingest.build_shard(root, 0, 1, settings)
    parts = [ingest.build_shard(root, k, 4, settings)[0] for k in range(4)]
    merged = store.merge_stores(parts)
    pd.testing.assert_frame_equal(merged.pushes, whole.pushes)
    group = protocol.GROUPS.index(("pu", "rect1"))
    assert group * protocol.GROUP_ID_STRIDE in whole.pushes["push_id"].tolist()


def test_files_in_the_dataset_format_that_are_not_the_dataset_are_named_so(tmp_path):
    root = tmp_path / "root"
    name = push_name("abs", "rect1", s=0.4)
    write_push(root, name, named_streams(name, duration_s=0.2))
    settings = ingest.IngestSettings(rate_hz=RATE)
    real, _ = ingest.build_shard(root, 0, 1, settings)
    plates, _ = ingest.build_shard(root, 0, 1, settings, dataset="sim_plates")
    assert real.pushes["dataset"].tolist() == ["mcube"] and real.attrs["dataset"] == "mcube"
    assert plates.pushes["dataset"].tolist() == ["sim_plates"] and plates.attrs["dataset"] == "sim_plates"
    assert plates.attrs["source"] == f"simulated in the format of: {real.attrs['source']}"
    columns = [c for c in real.pushes.columns if c != "dataset"]
    pd.testing.assert_frame_equal(plates.pushes[columns], real.pushes[columns])


def test_accelerating_pushes_are_skipped_by_default_and_kept_on_request(tmp_path):
    root = tmp_path / "root"
    write_push(root, push_name(speed=20), streams(Motion(duration_s=0.2)))
    write_push(root, push_name(acc=500, speed=-1), streams(Motion(duration_s=0.2)))
    pushes, result = read(root)
    assert len(pushes) == 1 and pushes.pushes["speed_mps"].iat[0] == pytest.approx(0.02)
    assert result.skipped["category"].tolist() == ["accelerating"]
    assert "a=500" in result.skipped["reason"].iat[0]
    pushes, result = read(root, constant_speed_only=False)
    assert len(pushes) == 2 and result.skipped.empty
    accelerating = pushes.pushes[np.isnan(pushes.pushes["speed_mps"])].iloc[0]
    assert accelerating["acc_mps2"] == pytest.approx(0.5) and accelerating["status"] == "ok"


def test_an_accelerating_push_gives_its_growing_velocity_in_the_signals(tmp_path):
    motion = Motion(velocity_face_mps=(0.0, 0.0), accel_face_mps2=(0.5, 0.0), duration_s=0.4)
    name = push_name(acc=500, speed=-1)
    result, pushes, derived = one_push(tmp_path, motion, name=name, constant_speed_only=False)
    assert statuses(result) == {"ok": 1}
    row = pushes.pushes.iloc[0]
    assert np.isnan(row["speed_mps"]) and row["acc_mps2"] == pytest.approx(0.5)
    moving = (float(row["t0_s"]) - T_START - motion.rest_s) + pushes.recording(0)["t_s"].astype(float)
    inner = slice(6, -5)  # away from the ends, where the differentiator has one-sided windows or the rest
    assert derived["ux"][inner] == pytest.approx(0.5 * moving[inner], abs=1e-3)
    assert derived["upx"][inner] == pytest.approx(0.5 * moving[inner], abs=1e-3)
    assert derived["uy"] == pytest.approx(np.zeros(len(derived["uy"])), abs=1e-4)


def test_bad_files_are_skipped_with_their_reasons_and_the_rest_ingested(tmp_path):
    root = tmp_path / "root"
    raw = streams(Motion(duration_s=0.2))  # s = 0.5
    write_push(root, push_name(s=0.5), raw)
    folder = root / "abs" / "rect1"
    bad = {name: data for name, (data, _) in _bad_files(raw).items()}
    for i, (case, data) in enumerate(bad.items()):
        (folder / push_name(s=0.1 + 0.01 * i, ext="json" if case in JSON_CASES else "h5")).write_bytes(data)
    (folder / "motion_surface=abs_shape=rect1_a=0_v=20_i=0.00_s=0.5_t=0.0.h5").write_bytes(h5_bytes(raw))
    write_push(root, push_name("abs", "hex", side=0), streams(Motion(shape="hex", duration_s=0.2)))
    (root / "abs" / "hex" / push_name("abs", "rect1", s=0.7)).write_bytes(h5_bytes(raw))  # misplaced
    (root / "abs" / "tri1").mkdir()
    (root / "abs" / "tri1" / push_name("abs", "tri1", side=3)).write_bytes(h5_bytes(raw))  # no side 3
    (root / "abs" / "tri2").mkdir()
    (root / "abs" / "tri2" / "tri2_h5.zip").write_bytes(b"PK\x03\x04 truncated")
    pushes, result = read(root)
    assert len(pushes) == 2 and set(pushes.pushes["status"]) == {"ok"}
    counts = result.skipped["category"].value_counts().to_dict()
    assert counts == {"unreadable": len(bad) + 1, "malformed_name": 2, "misplaced": 1}
    reasons = " | ".join(result.skipped["reason"])
    for text in ("lacks array", "is empty", "empty file", "truncated", "(n, 4)", "sides 0..2", "tri2_h5.zip"):
        assert text in reasons
    assert all(str(root) in p for p in result.skipped["path"])
    assert result.skipped_counts().set_index("category")["n_files"].to_dict() == counts


def test_a_push_too_short_to_resample_is_kept_with_status_too_short(tmp_path):
    root = tmp_path / "root"
    write_push(root, push_name(s=0.5), streams(Motion(duration_s=0.3)))
    write_push(root, push_name(s=0.6), named_streams(push_name(s=0.6), duration_s=0.07))  # 1.4 mm, ~7 samples
    pushes, result = read(root, savgol_window_s=0.1)  # 11 samples at 100 Hz
    frame = pushes.pushes
    assert frame.loc[np.isclose(frame["start_m"], 0.0), "status"].tolist() == ["ok"]
    short = frame.loc[np.isclose(frame["start_m"], (0.5 - 0.6) * 0.09)].iloc[0]
    assert short["status"] == "too_short" and short["n_samples"] == 0 and short["t0_s"] > 1.4e9
    assert statuses(result) == {"ok": 1, "too_short": 1}


def test_a_tracker_flip_is_corrected_and_counted_and_a_jump_skips_the_file(tmp_path):
    root = tmp_path / "root"
    flipped = streams(Motion())
    flipped["object_pose"][30:36, 3] = np.angle(np.exp(1j * (flipped["object_pose"][30:36, 3] + np.pi / 2)))
    write_push(root, push_name(s=0.5), flipped)
    jumped = named_streams(push_name(s=0.6))
    jumped["object_pose"][40:, 3] += 0.6
    write_push(root, push_name(s=0.6), jumped)
    pushes, result = read(root)
    assert statuses(result) == {"ok": 1}
    assert result.checks["flips"].iat[0] >= 2 and result.groups["n_files_flipped"].iat[0] == 1
    assert result.skipped["category"].tolist() == ["tracker_jump"]
    assert "not a tracker flip" in result.skipped["reason"].iat[0]
    truth = Motion().yaw0_rad
    assert pushes.recording(0)["object_yaw_rad"] == pytest.approx(
        np.full(pushes.pushes["n_samples"].iat[0], truth)
    )


def test_a_file_whose_rod_starts_off_the_named_contact_gets_status_contact_gap(tmp_path):
    root = tmp_path / "root"
    for s in (0.3, 0.4, 0.5):
        write_motion(root, Motion(s=s))
    # the file says s = 0.6 but the rod starts at s = 0.1: 4.5 cm away
    write_push(root, push_name(s=0.6), streams(Motion(s=0.1)))
    pushes, result = read(root)
    check = result.checks.set_index("push_id").loc[pushes.pushes["push_id"].iat[3]]
    assert check["status"] == "contact_gap" and check["gap_m"] == pytest.approx(0.045, abs=1e-4)
    assert "45.0 mm" in check["reason"]
    assert statuses(result) == {"ok": 3, "contact_gap": 1}


def test_a_file_whose_force_pulls_gets_status_force_sign(tmp_path):
    root = tmp_path / "root"
    for s in (0.3, 0.4, 0.5):
        write_motion(root, Motion(s=s))
    write_motion(root, Motion(s=0.6, force_face_n=(-2.0, 0.3)))
    _, result = read(root)
    assert statuses(result) == {"ok": 3, "force_sign": 1}
    assert result.groups["n_force_sign"].iat[0] == 1


def test_a_file_whose_rod_never_pushes_gets_status_no_contact(tmp_path):
    root = tmp_path / "root"
    for s in (0.3, 0.4):
        write_motion(root, Motion(s=s))
    write_motion(root, Motion(s=0.6, force_face_n=(0.0, 0.0), moment_nm=0.0))
    _, result = read(root)
    assert statuses(result) == {"ok": 2, "no_contact": 1}
    assert "misses the object" in result.checks.loc[result.checks["status"] == "no_contact", "reason"].iat[0]


def test_a_root_with_nothing_usable_raises_naming_the_root_and_why(tmp_path):
    root = tmp_path / "empty_copy"
    (root / "abs" / "rect1").mkdir(parents=True)
    with pytest.raises(protocol.MCubeFormatError, match="empty_copy.*0 file"):
        read(root)
    (root / "abs" / "rect1" / push_name()).write_bytes(b"")
    write_push(root, push_name(acc=500, speed=-1), streams(Motion()))
    write_push(root, push_name(s=0.6), named_streams(push_name(s=0.6), duration_s=0.03))  # 0.6 mm
    with pytest.raises(
        protocol.MCubeFormatError, match=r"empty_copy.*accelerating: 1.*unreadable: 1.*no_motion: 1"
    ):
        read(root)


def test_an_unknown_surface_filter_is_refused_naming_it(tmp_path):
    with pytest.raises(ValueError, match="steel"):
        ingest.build_store(tmp_path, surfaces=["steel"])


def test_the_tables_hold_every_dataset_shape_and_surface():
    assert sorted(geometry.load_objects()) == sorted(protocol.SHAPES)
    frictions = ingest.load_surfaces()
    assert sorted(frictions) == sorted(protocol.SURFACES)
    assert frictions["plywood"] == (0.24, 0.28)


# ----------------------------------------------------------------------------- conventions flipped


def _good_root(tmp_path, shape="rect1", n=4):
    root = tmp_path / "root"
    for k in range(n):
        write_motion(root, Motion(shape=shape, side=k % geometry.side_count(shape), s=0.3 + 0.1 * k))
    return root


def test_files_with_the_wrench_sign_of_the_store_stop_the_ingest_naming_the_sign(tmp_path, monkeypatch):
    root = _good_root(tmp_path)
    monkeypatch.setattr(
        st, "FT_TO_STORE_SIGN", 1.0
    )  # a reader that takes ft_wrench as the force on the object
    with pytest.raises(ingest.ConventionError, match=r"abs/rect1: 4 of 4 files .*ft_wrench sign"):
        read(root)


#: an 80° push: the rod slides along the face (the object moves mostly sideways) with a weak
#: normal force that an F/T offset left in it turns against the motion
STEEP = Motion(velocity_face_mps=(0.004, 0.02), force_face_n=(0.3, -0.15))


def _write_steep(root, n, angle=1.396):
    for k in range(n):
        motion = replace(STEEP, s=0.2 + 0.1 * k)
        write_push(root, push_name(side=motion.side, s=motion.s, angle=angle), streams(motion))


def test_steep_pushes_failing_the_sign_are_data_not_a_wrong_convention(tmp_path):
    root = _good_root(tmp_path, n=2)
    _write_steep(root, 3)  # 3 of 5 files against the motion: more than half
    _, result = read(root)
    assert statuses(result) == {"ok": 2, "force_sign": 3}
    steep = result.checks[result.checks["angle_rad"].abs() > 1.2]
    assert len(steep) == 3 and (steep["status"] == "force_sign").all()
    group = result.groups.iloc[0]
    assert (group["n_force_sign"], group["n_sign_votes"], group["n_sign_against"]) == (3, 2, 0)


def test_a_group_of_only_steep_pushes_votes_with_all_of_them(tmp_path):
    root = tmp_path / "root"
    _write_steep(root, 3)
    with pytest.raises(ingest.ConventionError, match=r"abs/rect1: 3 of 3 files pushed within 60°"):
        read(root)
    # a 60° push still votes: the dataset's angles are rounded to 1.047 rad
    votes = ingest.sign_voters(pd.DataFrame({"angle_rad": [1.047, -1.047, 1.396]}))
    assert votes.tolist() == [True, True, False]


def test_a_shifted_side_numbering_stops_the_ingest_naming_the_outline(tmp_path, monkeypatch):
    root = _good_root(tmp_path)
    original = geometry.vertices
    monkeypatch.setattr(
        geometry, "vertices", lambda shape, objects=None: np.roll(original(shape, objects), 1, axis=0)
    )
    with pytest.raises(
        ingest.ConventionError, match=r"abs/rect1: median first-contact gap .*side numbering of rect1"
    ):
        read(root)


# ----------------------------------------------------------------------------- the F/T in the rests

#: the real sample's plywood offset state (N, N, N·m; store sign, robot frame): no contact can
#: exert it on a face whose inward normal is 92° away, as Motion()'s is
OFFSET = (1.56, 0.55, 0.0035)


def _rest(wrench, end=None, normal_rad=0.0, duration_s=0.2):
    """An FTRest: `wrench` over the first rest, `end` over the last (None: no last rest)."""
    end_wrench = np.full(3, np.nan) if end is None else np.asarray(end, float)
    return st.FTRest(
        duration_s, 50, np.asarray(wrench, float), 0.0 if end is None else 0.3, end_wrench, normal_rad
    )


def test_a_rod_pushes_into_the_face_within_its_friction_cone_and_never_pulls():
    mu = 0.25  # cone half-angle 14.0°
    assert st.is_contact_force((1.0, 0.0), 0.0, mu, 0.05)
    assert st.is_contact_force(np.array(rotate(1.0, 0.0, np.radians(13.5))), 0.0, mu, 0.05)
    assert not st.is_contact_force(np.array(rotate(1.0, 0.0, np.radians(15.0))), 0.0, mu, 0.05)
    assert not st.is_contact_force((-1.0, 0.0), 0.0, mu, 0.05)  # a pull
    assert st.is_contact_force((-0.03, 0.02), 0.0, mu, 0.05)  # no force: no contact, or a light one
    assert st.is_contact_force((0.0, 2.0), np.pi / 2, mu, 0.05)  # the normal turns with the face


def test_an_offset_read_before_and_after_the_push_is_the_offset_removed():
    offset = st.ft_offset(_rest(OFFSET, end=OFFSET, normal_rad=-1.27), 0.25, 0.05, 0.01)
    assert offset == pytest.approx(np.array(OFFSET))


def test_a_preload_the_rod_presses_on_the_face_stays_a_force_on_the_object():
    preload = np.r_[rotate(0.8, 0.05, 0.7), 0.0]  # 0.8 N into the face at 0.7 rad, 3.6° off its normal
    assert st.ft_offset(_rest(preload, end=(0.01, -0.02, 0.0), normal_rad=0.7), 0.25, 0.05, 0.01) == (
        pytest.approx(np.array([0.01, -0.02, 0.0]))
    )
    assert st.ft_offset(_rest(preload, normal_rad=0.7), 0.25, 0.05, 0.01) == pytest.approx(np.zeros(3))


def test_an_offset_beside_a_preload_is_told_apart_by_the_last_rest():
    preload = np.r_[rotate(1.5, 0.0, 2.1), 0.0]
    offset = st.ft_offset(_rest(preload + np.array(OFFSET), end=OFFSET, normal_rad=2.1), 0.25, 0.05, 0.01)
    assert offset == pytest.approx(np.array(OFFSET))  # the preload stays


def test_an_offset_that_steps_when_the_rod_stops_is_measured_in_the_first_rest():
    before = (-0.12, 0.19, 0.0)  # no contact force on a face whose normal is at 0 rad (it pulls)
    offset = st.ft_offset(_rest(before, end=OFFSET, normal_rad=0.0), 0.25, 0.05, 0.01)
    assert offset == pytest.approx(np.array(before))


def test_a_rest_without_a_sample_has_no_offset_to_remove():
    rest = st.FTRest(0.0, 0, np.full(3, np.nan), 0.3, np.zeros(3), 0.0)
    assert np.isnan(st.ft_offset(rest, 0.25, 0.05, 0.01)).all()


def test_an_ft_offset_in_the_rest_is_removed_from_the_whole_recording(tmp_path):
    motion = Motion(rest_s=0.2)
    clean, store_clean, derived_clean = one_push(tmp_path / "clean", motion)
    root = tmp_path / "offset" / "root"
    write_push(root, push_name(), streams(motion, ft_offset=OFFSET))
    pushes, result = read(root)
    check = result.checks.iloc[0]
    assert check["status"] == "ok" and check["ft_offset_n"] == pytest.approx(np.hypot(*OFFSET[:2]), abs=1e-4)
    assert check["ft_rest_n"] == pytest.approx(check["ft_offset_n"]) and check["rest_s"] > 0.15
    for column in ("fx_n", "fy_n", "mz_nm"):
        assert pushes.recording(0)[column] == pytest.approx(store_clean.recording(0)[column], abs=1e-4)
    assert clean.checks["ft_offset_n"].iat[0] < 1e-4  # no offset, nothing removed


def test_a_push_whose_rod_moves_as_recording_starts_gets_status_no_rest(tmp_path):
    root = tmp_path / "root"
    for s in (0.3, 0.4):
        write_motion(root, Motion(s=s))
    write_motion(root, Motion(s=0.6, rest_s=0.0))
    _, result = read(root)
    assert statuses(result) == {"ok": 2, "no_rest": 1}
    reason = result.checks.loc[result.checks["status"] == "no_rest", "reason"].iat[0]
    assert "shorter than the 0.010 s rest the F/T offset is measured in" in reason
    _, accepted = read(root, ft_offset_min_rest_s=0.0)  # no minimum: read as recorded
    assert statuses(accepted) == {"ok": 3}


def test_a_frozen_ft_stream_gets_status_ft_frozen(tmp_path):
    root = tmp_path / "root"
    for s in (0.3, 0.4):
        write_motion(root, Motion(s=s))
    arrays = streams(Motion(s=0.6))
    ft = arrays["ft_wrench"]
    ft[:, 1:] = ft[0, 1:]  # the driver kept publishing one held reading
    ft[len(ft) // 2, 1:] = (-30.0, -20.0, 1.0)  # and one spike, as the real frozen files show
    write_push(root, push_name(s=0.6), arrays)
    _, result = read(root)
    assert statuses(result) == {"ok": 2, "ft_frozen": 1}
    frozen = result.checks.loc[result.checks["status"] == "ft_frozen"].iloc[0]
    assert frozen["ft_repeat_fraction"] > 0.95 and "frozen" in frozen["reason"]


def test_a_live_sensors_readings_are_not_held_but_a_run_of_one_reading_is():
    ft = np.column_stack([np.arange(6.0), np.array([[1.0, 2.0, 0.1], [1.1, 2.0, 0.1]] * 3)])
    assert not st.held_samples(ft).any() and st.ft_repeat_fraction(ft) == 0.0
    ft[2:5, 1:] = ft[2, 1:]
    assert st.held_samples(ft).tolist() == [False, False, True, True, True, False]
    assert st.ft_repeat_fraction(ft) == pytest.approx(2 / 5)


def test_a_last_rest_with_the_plate_stopped_against_the_rod_is_no_offset():
    preload = np.r_[rotate(1.5, 0.0, 0.4), 0.0]
    residual = np.r_[rotate(0.4, 0.02, 0.4), 0.0]  # still pressing on the face after the push
    offset = st.ft_offset(_rest(preload, end=residual, normal_rad=0.4), 0.25, 0.05, 0.01)
    assert offset == pytest.approx(np.zeros(3))  # both are forces on the object: nothing removed


# ----------------------------------------------------------------------------- the contact check

SPEED_MPS = 0.1  # the real sample's push speed
RAMP_S, STOP_S = 0.052, 0.053  # the robot's ramps to and from it, as recorded (docs/mcube.md)


def pushed_plate(force_n, t_end_s: float = 0.62):
    """A push phase of rect1 pushed straight in along side 0's normal by the recorded rod
    profile (ramp, 100 mm/s, stop after 50 mm), the plate riding on the rod; the force along
    the normal is force_n(t, travel) (N), t from the rod's onset. Returns (recording, spec)."""
    spec = geometry.spec_of("rect1")
    t = np.arange(0.0, t_end_s, 1.0 / RATE)
    travel = standin.ramped_travel_m(SPEED_MPS, t, RAMP_S, STOP_S)
    face = geometry.inward_normal_angle(spec, 0, 0.5)
    nx, ny = np.cos(face), np.sin(face)
    recording = {
        "t_s": t,
        "object_x_m": travel * nx,
        "object_y_m": travel * ny,
        "object_yaw_rad": np.zeros_like(t),
    }
    start = ingest.expected_rod_xy(recording, 0, spec, 0, 0.5, protocol.ROD_RADIUS_M)
    force = np.asarray(force_n(t, travel), float)
    recording |= {
        "tip_x_m": start[0] + travel * nx,
        "tip_y_m": start[1] + travel * ny,
        "fx_n": force * nx,
        "fy_n": force * ny,
    }
    return recording, spec


def judge(recording, spec, rest=None, **settings):
    return ingest.judge_push(recording, spec, 0, 0.5, ingest.IngestSettings(rate_hz=RATE, **settings), rest)


def braking_s() -> float:
    """When the rod's stop begins, s from its onset (standin.ramped_travel_m)."""
    return (protocol.PUSH_LENGTH_M - SPEED_MPS * STOP_S / 2) / SPEED_MPS + RAMP_S / 2


def test_the_push_proper_runs_from_the_rods_onset_to_the_start_of_its_stop():
    recording, _ = pushed_plate(lambda t, d: np.ones_like(t))
    t = recording["t_s"]
    inside = st.push_proper(t, recording["tip_x_m"], recording["tip_y_m"], 0.9)
    first, last = t[inside][0], t[inside][-1]
    # the rod reaches 0.2 of its speed 0.2 × 52 ms after its onset
    assert first == pytest.approx(0.2 * RAMP_S, abs=1.5 / RATE)
    # and it ends within a sample before the stop begins, none of the stop inside
    assert braking_s() - 1.5 / RATE <= last < braking_s()
    assert inside[(t > 0.3) & (t < braking_s() - 0.02)].all()


def test_a_force_that_drops_to_zero_only_in_the_rods_stop_is_ok():
    """The robot brakes at 1.9 m/s² (100 mm/s in 53 ms), harder than friction stops a plate of
    μ < 0.19: the plate slides on, off the rod, and the force is zero through the whole stop.
    That is no lost contact."""
    recording, spec = pushed_plate(lambda t, d: np.where(t < braking_s(), 1.2, 0.0))
    t = recording["t_s"]
    speed = signals.pusher_speed_mps(t, recording["tip_x_m"], recording["tip_y_m"])
    moving = speed > 0.2 * SPEED_MPS
    # the stop holds more than the tolerated share of the samples in which the rod moves
    assert (moving & (t >= braking_s())).sum() > 0.05 * moving.sum()
    check = judge(recording, spec)
    assert check["status"] == "ok", check["reason"]
    assert check["contact_lost_fraction"] == 0.0


def test_a_force_that_drops_to_zero_half_way_through_the_push_is_lost_contact():
    """The rod slides off the face's end half way and the plate stops: the force is zero while
    the rod still moves at its push speed."""
    recording, spec = pushed_plate(lambda t, d: np.where(d < 0.025, 1.2, 0.0))
    check = judge(recording, spec)
    assert check["status"] == "lost_contact"
    # half the push proper at no force: the share the reason gives
    assert check["contact_lost_fraction"] == pytest.approx(0.5, abs=0.06)
    assert "force below contact level" in check["reason"]


def test_a_noisy_zero_force_in_the_push_is_lost_contact():
    """No contact as a moving rig's F/T reads it over the last 40 % of the push: a noise of
    0.06-0.24 N in any direction (the real sample's pushes read 0.12-0.24 N median once the rod
    slid off the face), never at the former 0.05 N level, yet no force."""
    rng = np.random.default_rng(3)
    recording, spec = pushed_plate(lambda t, d: np.where(d < 0.03, 1.2, 0.0))
    n = len(recording["t_s"])
    size, angle = rng.uniform(0.06, 0.24, n), rng.uniform(-np.pi, np.pi, n)
    recording["fx_n"] = recording["fx_n"] + size * np.cos(angle)
    recording["fy_n"] = recording["fy_n"] + size * np.sin(angle)
    assert judge(recording, spec, contact_level_n=0.05)["status"] == "ok"  # the former level misses it
    check = judge(recording, spec)
    assert check["status"] == "lost_contact", check["reason"]
    assert 0.05 < check["contact_lost_fraction"] < 0.4  # of the no-contact 40 %, those at the level


def test_a_noisier_rest_raises_the_contact_level_to_its_noise_factor():
    rng = np.random.default_rng(4)
    quiet = st.FTRest(0.2, 50, np.zeros(3), 0.3, np.zeros(3), 0.0, noise_n=0.01)
    noisy = replace(quiet, noise_n=0.2)
    settings = ingest.IngestSettings()
    assert ingest.contact_level(quiet, settings) == settings.contact_level_n
    assert ingest.contact_level(noisy, settings) == pytest.approx(settings.contact_noise_factor * 0.2)
    assert ingest.contact_level(None, settings) == settings.contact_level_n
    # a zero force at that noise reads below 3 σ in 99 % of its samples
    zero_force = np.hypot(*rng.normal(0.0, 0.2, (2, 20000)))
    assert np.mean(zero_force <= ingest.contact_level(noisy, settings)) == pytest.approx(0.989, abs=0.005)


def test_the_rest_noise_is_the_sample_noise_a_slow_rise_does_not_inflate():
    rng = np.random.default_rng(5)
    n = 60
    rising = np.linspace(0.0, 1.5, n)[:, None]  # the force building up in the rest's last 0.1 mm
    noise = rng.normal(0.0, 0.02, (n, 2))
    assert st.sample_noise(noise + rising) == pytest.approx([0.02, 0.02], rel=0.35)
    assert (1.4826 * np.median(np.abs(rising - np.median(rising)))) > 0.5  # a MAD of the values would not


def test_a_usable_push_has_the_samples_its_physics_features_need():
    # the 0.1 s smoothing window is 11 samples at 100 Hz, the physics features' 4 start windows
    # need 12: an 11-sample plate push (sim_plates_dr, 0.4 m/s) once passed as ok and stopped
    # rule features
    from pushinertia.feature_sets import min_push_samples, physics_features
    from pushinertia.features import FeatureSettings

    settings = ingest.IngestSettings
    assert settings(savgol_window_s=0.1, rate_hz=100.0).min_samples == min_push_samples(4) == 12
    assert settings(start_windows=6).min_samples == 18
    assert settings(savgol_window_s=0.3, rate_hz=100.0).min_samples == 31  # the window rules
    assert settings(windows=7).min_samples == 14  # two samples per feature window
    # the reader keeps exactly the pushes the features serve (predict's rule too), whatever
    # the settings: one rule, not two that agree at the defaults
    for kw in ({}, {"windows": 7}, {"start_windows": 6}, {"savgol_window_s": 0.3}):
        features = FeatureSettings(**kw).min_samples(250.0)
        assert settings(rate_hz=250.0, **kw).min_samples == features
    assert FeatureSettings().min_samples(100.0) >= min_push_samples(FeatureSettings().start_windows)
    n = settings().min_samples
    stacked = np.ones((len(signals.SIGNALS), n))
    assert np.isfinite(physics_features(stacked, np.arange(n) / 100.0)).all()
    with pytest.raises(ValueError, match="too few"):
        physics_features(stacked[:, : n - 1], np.arange(n - 1) / 100.0)
