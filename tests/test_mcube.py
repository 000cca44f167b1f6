"""The M-Cube reader: names, files, cleaning, resampling, targets and the ingested push store."""

from __future__ import annotations

import zipfile

import numpy as np
import pandas as pd
import pytest
from _mcube_files import (
    T_START,
    Motion,
    file_bytes,
    h5_bytes,
    json_bytes,
    push_name,
    streams,
    write_push,
    write_zip,
)

from pushinertia import mcube, shapes, signals, store
from pushinertia.signals import rotate

RATE = 100.0  # Hz: the common time base in these tests (the raw streams run at ~250 Hz)


def ingest(root, tmp_path, **kwargs):
    out = tmp_path / "out" / "pushes.h5"
    summary = mcube.ingest(root, out, RATE, **kwargs)
    return summary, store.read_store(out)


def one_push(tmp_path, motion: Motion, name=None, **kwargs):
    """Ingest a root holding one push of `motion`; returns (summary, store, derived signals)."""
    root = tmp_path / "root"
    name = name or push_name(shape=motion.shape, side=motion.side, s=motion.s)
    write_push(root, name, streams(motion))
    summary, pushes = ingest(root, tmp_path, **kwargs)
    derived = signals.derive_signals(pushes.recording(0), float(pushes.pushes["face_angle_rad"].iat[0]))
    return summary, pushes, derived


# ----------------------------------------------------------------------------- names


def test_parse_name_reads_every_field_of_a_real_format_name():
    info = mcube.parse_name("/x/abs/tri2/" + push_name("abs", "tri2", 0, 150, 2, 0.725, -1.396))
    assert info == {
        "surface": "abs",
        "shape": "tri2",
        "acc_mmps2": 0.0,
        "speed_mmps": 150.0,
        "side": 2,
        "s": 0.725,
        "angle_rad": -1.396,
        "rep": None,
    }


def test_parse_name_reads_the_rep_suffix_and_json_extension():
    info = mcube.parse_name(push_name("pu", "ellip3", 1500, -1, 0, 0.1, 0.7, rep=12, ext="json"))
    assert info["rep"] == 12 and info["acc_mmps2"] == 1500.0 and info["speed_mmps"] == -1.0
    assert mcube.is_accelerating(info)
    assert not mcube.is_accelerating(mcube.parse_name(push_name()))


@pytest.mark.parametrize(
    "name",
    [
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.00_s=0.500_t=0.000.h5",  # %.2f, not %.3f
        "motion_surface=abs_shape=rect1_a=0.0_v=20_i=0.000_s=0.500_t=0.000.h5",  # a not %.0f
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500.h5",  # no t
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=0.000.txt",
        "motion_surface=abs_shape=cube9_a=0_v=20_i=0.000_s=0.500_t=0.000.h5",
        "motion_surface=steel_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=0.000.h5",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=1.500_s=0.500_t=0.000.h5",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=1.500_t=0.000.h5",
        "motion_surface=abs_shape=rect1_a=0_v=20_i=0.000_s=0.500_t=1.600.h5",
    ],
    ids=["2-decimals", "a-decimals", "no-t", "txt", "shape", "surface", "side", "s", "t"],
)
def test_malformed_names_raise_naming_the_file(name):
    with pytest.raises(mcube.MCubeFormatError, match=name.replace(".", r"\.")):
        mcube.parse_name(name)


def test_push_seed_depends_on_the_name_only_and_is_stable():
    a, b = push_name(s=0.5), push_name(s=0.501)
    assert mcube.push_seed(a) == mcube.push_seed(a)
    assert mcube.push_seed(a) != mcube.push_seed(b)
    assert mcube.push_seed(a) == 77481679  # a changed hash would reshuffle every push's noise


# ----------------------------------------------------------------------------- reading files


def test_h5_and_json_files_hold_the_same_three_arrays(tmp_path):
    raw = streams(Motion())
    h5 = write_push(tmp_path, push_name(ext="h5"), raw)
    js = write_push(tmp_path, push_name(ext="json"), raw)
    for path in (h5, js):
        arrays = mcube.read_push_file(path)
        assert sorted(arrays) == sorted(mcube.ARRAYS)
        for key in mcube.ARRAYS:
            assert arrays[key].dtype == np.float64 and arrays[key].shape[1] == 4
            assert np.array_equal(arrays[key], raw[key])


@pytest.mark.parametrize("subfolder", [None, "rect1_h5"], ids=["flat", "subfolder"])
def test_zipped_members_read_like_files(tmp_path, subfolder):
    raw = streams(Motion())
    names = [push_name(ext="h5"), push_name(s=0.25, ext="json")]
    archive = write_zip(tmp_path, "abs", "rect1", {n: file_bytes(n, raw) for n in names}, subfolder)
    found = mcube.find_push_files(tmp_path)
    assert [e.name for e in found] == sorted(names)
    assert all(e.path == archive and e.member.endswith(e.name) for e in found)
    for entry in found:
        assert np.array_equal(mcube.read_push_file(entry.source)["object_pose"], raw["object_pose"])


def test_find_push_files_walks_surface_and_shape_folders_sorted_by_name(tmp_path):
    raw = streams(Motion())
    write_push(tmp_path, push_name("pu", "hex", side=3), raw)
    write_push(tmp_path, push_name("abs", "rect1", s=0.9), raw)
    write_zip(tmp_path, "abs", "tri1", {push_name("abs", "tri1"): h5_bytes(raw), "__MACOSX/._x.h5": b"junk"})
    (tmp_path / "abs" / "rect1" / "notes.txt").write_text("not a push")
    (tmp_path / "abs" / "rect1" / "rect1_json.zip").write_bytes(b"not walked")
    unzipped = tmp_path / "abs" / "rect1" / "rect1_h5"  # an archive unzipped in place
    unzipped.mkdir()
    (unzipped / push_name("abs", "rect1", s=0.8)).write_bytes(h5_bytes(raw))
    names = [e.name for e in mcube.find_push_files(tmp_path)]
    assert names == sorted(names) and len(names) == 4
    assert [e.shape for e in mcube.find_push_files(tmp_path, surfaces=["abs"])] == ["rect1", "rect1", "tri1"]
    assert [e.shape for e in mcube.find_push_files(tmp_path, shapes=["hex"])] == ["hex"]


def test_find_push_files_refuses_a_missing_root_naming_it(tmp_path):
    with pytest.raises(mcube.MCubeFormatError, match="nowhere"):
        mcube.find_push_files(tmp_path / "nowhere")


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


@pytest.mark.parametrize("case", list(_bad_files(streams(Motion()))))
def test_read_push_file_raises_naming_the_file(tmp_path, case):
    data, message = _bad_files(streams(Motion()))[case]
    ext = "json" if case in ("empty array", "truncated json", "not an object") else "h5"
    path = write_push(tmp_path, push_name(ext=ext), data=data)
    with pytest.raises(mcube.MCubeFormatError, match=message) as err:
        mcube.read_push_file(path)
    assert str(path) in str(err.value)


# ----------------------------------------------------------------------------- cleaning, resampling


def test_clean_stream_sorts_drops_duplicates_and_unwraps_yaw():
    t = T_START + np.array([0.0, 0.004, 0.008, 0.012])
    yaw = np.array([3.10, -3.13, -3.09, 3.12])  # 3.10, 3.153, 3.193 and a step back to 3.12
    rows = np.column_stack([t, [1, 2, 3, 4], [0, 0, 0, 0], yaw])
    raw = np.vstack([rows[2], rows[0], rows[1], rows[1], rows[3], rows[0], [t[3], np.nan, 0, 0]])
    clean = mcube.clean_stream(raw)
    assert np.array_equal(clean[:, 0], t)
    assert np.array_equal(clean[:, 1], [1, 2, 3, 4])
    assert clean[:, 3] == pytest.approx([3.10, -3.13 + 2 * np.pi, -3.09 + 2 * np.pi, 3.12])
    wrench = mcube.clean_stream(np.column_stack([t, yaw, yaw, yaw]), angle_column=None)
    assert np.array_equal(wrench[:, 3], yaw)  # the moment is not an angle


def test_resample_puts_unsynchronised_streams_on_one_uniform_base_over_their_overlap():
    motion = Motion(duration_s=0.3)
    raw = streams(motion)
    recording, t0 = mcube.resample(mcube.clean_streams(raw), RATE)
    starts = [raw[k][:, 0].min() for k in mcube.ARRAYS]
    stops = [raw[k][:, 0].max() for k in mcube.ARRAYS]
    assert t0 == max(starts) and isinstance(t0, float)
    t = recording["t_s"]
    assert t[0] == 0.0 and np.allclose(np.diff(t), 1 / RATE)
    assert t0 + t[-1] <= min(stops) < t0 + t[-1] + 1 / RATE
    rel = t0 - T_START + t  # the true motion's clock
    # epoch timestamps resolve 0.24 µs: at cm/s that is nm
    assert recording["object_x_m"] == pytest.approx(motion.object_pose(rel)[:, 0], abs=1e-8)
    assert recording["tip_y_m"] == pytest.approx(motion.tip_xy(rel)[:, 1], abs=1e-8)
    assert recording["fx_n"] == pytest.approx(motion.wrench(rel)[:, 0], abs=1e-6)
    assert list(recording) == list(store.SAMPLE_COLUMNS)


def test_resample_refuses_streams_that_do_not_overlap_enough():
    raw = mcube.clean_streams(streams(Motion(duration_s=0.3)))
    with pytest.raises(mcube.StreamTooShort):
        mcube.resample({**raw, "ft_wrench": raw["ft_wrench"][:1]}, RATE)
    late = raw["tip_pose"].copy()
    late[:, 0] += 10.0
    with pytest.raises(mcube.StreamTooShort, match="overlap"):
        mcube.resample({**raw, "tip_pose": late}, RATE)
    with pytest.raises(mcube.StreamTooShort):
        mcube.resample(raw, RATE, min_samples=1000)


# ----------------------------------------------------------------------------- geometry of a push


@pytest.mark.parametrize(
    "shape, side, s, expected",
    [
        # bottom side at its middle, normal +y: r = (h/2, 0)
        ("rect1", 0, 0.5, (0.045, 0.0)),
        # rect2 side 1 (x = w/2 from y = -h/2 up, normal -x) at s=0.25: contact (0.045, -0.028125);
        # face x = -x and face y = -y of the object, so r = (0.045, -0.028125)
        ("rect2", 1, 0.25, (0.045, -0.028125)),
        # tri2 side 2: from (0.045, 0.045 - 0.1259) up to (0.045, 0.045), normal -x; contact at
        # s=0.25 is (0.045, 0.045 - 0.75 * 0.1259); r = CoM - contact, face x = -x, face y = -y
        ("tri2", 2, 0.25, (0.045 + 0.00542, -(0.00309 - 0.045 + 0.75 * 0.1259))),
        # ellipse at φ = π/2: contact (0, b), normal -y: r = (b, 0)
        ("ellip2", 0, 0.25, (0.1309 / 2, 0.0)),
    ],
)
def test_targets_r_is_com_minus_contact_in_the_face_frame(shape, side, s, expected):
    got = mcube.targets(shapes.load_objects()[shape], side, s)
    assert (got["rx_m"], got["ry_m"]) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    "motion",
    [Motion(), Motion(shape="tri3", side=1, s=0.3, omega_radps=0.7), Motion(shape="ellip2", s=0.6)],
    ids=["rect1", "tri3-rotating", "ellip2"],
)
def test_first_contact_from_the_tip_and_from_the_geometry_agree(motion):
    recording, _ = mcube.resample(mcube.clean_streams(streams(motion)), RATE)
    spec = shapes.load_objects()[motion.shape]
    from_tip = mcube.first_contact_from_tip(recording, motion.face_angle_rad)
    from_pose = mcube.first_contact_from_pose(recording, spec, motion.side, motion.s)
    assert np.hypot(*(from_tip - from_pose)) < 1e-6
    count = shapes.side_count(spec)
    other = ((motion.side + 1) % count, motion.s) if count > 1 else (0, motion.s + 0.25)
    wrong = mcube.first_contact_from_pose(recording, spec, *other)
    assert np.hypot(*(from_tip - wrong)) > 1e-2  # the check sees a wrong side convention


# ----------------------------------------------------------------------------- ingest


def test_ingest_of_a_known_translation_gives_the_known_face_frame_signals_and_r(tmp_path):
    motion = Motion(velocity_mps=(0.02, 0.005), yaw0_rad=0.3)
    summary, pushes, derived = one_push(tmp_path, motion)
    row = pushes.pushes.iloc[0]
    assert row["status"] == "ok" and summary.statuses == {"ok": 1}
    assert (row["rx_m"], row["ry_m"]) == pytest.approx((0.045, 0.0), abs=1e-12)
    assert row["face_angle_rad"] == pytest.approx(np.pi / 2)
    ux, uy = rotate(0.02, 0.005, -(0.3 + np.pi / 2))
    for name, value in {"ux": ux, "uy": uy, "upx": ux, "upy": uy, "omega": 0.0, "fx": 2.0, "fy": 0.3}.items():
        assert derived[name] == pytest.approx(np.full(len(derived[name]), value), abs=2e-4), name
    assert summary.contact_gap_m["gap_m"].max() < 1e-6


def test_ingest_of_a_rotation_gives_the_known_omega_and_tip_velocity(tmp_path):
    motion = Motion(shape="rect2", side=1, s=0.25, velocity_mps=(0.0, 0.0), omega_radps=0.8)
    _, pushes, derived = one_push(tmp_path, motion)
    assert derived["omega"] == pytest.approx(np.full(len(derived["omega"]), 0.8), abs=1e-3)
    # the tip rides on the object: its velocity is ω × q, q the tip centre in the object frame
    q = motion.tip_offset()
    upx, upy = rotate(-0.8 * q[1], 0.8 * q[0], -motion.face_angle_rad)
    assert derived["upx"] == pytest.approx(np.full(len(derived["upx"]), upx), abs=1e-4)
    assert derived["upy"] == pytest.approx(np.full(len(derived["upy"]), upy), abs=1e-4)
    row = pushes.pushes.iloc[0]
    assert (row["rx_m"], row["ry_m"]) == pytest.approx((0.045, -0.028125), abs=1e-12)


def test_yaw_crossing_plus_minus_pi_is_unwrapped_before_resampling(tmp_path):
    motion = Motion(yaw0_rad=np.pi - 0.05, omega_radps=0.5, velocity_mps=(0.01, 0.0))
    _, pushes, derived = one_push(tmp_path, motion)
    raw_yaw = streams(motion)["object_pose"][:, 3]
    assert raw_yaw.min() < -3.0 and raw_yaw.max() > 3.0  # the file really wraps
    recording = pushes.recording(0)
    t0 = float(pushes.pushes["t0_s"].iat[0])
    truth = motion.object_pose(t0 - T_START + recording["t_s"].astype(float))[:, 2]
    assert recording["object_yaw_rad"] == pytest.approx(truth, abs=1e-5)
    assert derived["omega"] == pytest.approx(np.full(len(derived["omega"]), 0.5), abs=1e-3)
    assert derived["ux"] == pytest.approx(np.cos(-truth - np.pi / 2) * 0.01, abs=2e-4)


def test_ingest_fills_the_store_metadata_from_the_name_and_the_tables(tmp_path):
    name = push_name("plywood", "tri2", 0, 150, 2, 0.25, -0.349, rep=3)
    motion = Motion(shape="tri2", side=2, s=0.25)
    _, pushes, _ = one_push(tmp_path, motion, name=name)
    row = pushes.pushes.iloc[0]
    assert pushes.attrs["dataset"] == "mcube"
    assert (row["dataset"], row["object"], row["shape"], row["surface"]) == (
        "mcube",
        "tri2",
        "polygon",
        "plywood",
    )
    assert row["friction"] == pytest.approx(0.26)
    assert (row["mass_kg"], row["izz_kgm2"]) == (0.983, 2.11e-3)
    assert row["speed_mps"] == pytest.approx(0.150)
    assert row["push_angle_rad"] == pytest.approx(-0.349)
    assert row["face_angle_rad"] == pytest.approx(np.pi)
    assert row["start_m"] == pytest.approx((0.5 - 0.25) * 0.1259)
    assert np.isnan(row["end_m"])
    assert row["size_m"] == pytest.approx(np.sqrt(0.1259 * 0.1510 / 2))
    assert row["seed"] == mcube.push_seed(name)
    assert row["t0_s"] == pytest.approx(T_START + 0.0029, abs=1e-3)  # the latest-starting stream
    assert row["t0_s"] > 1.4e9 and row["n_samples"] > 20


def test_every_file_form_is_ingested_and_duplicate_copies_count_once(tmp_path):
    root = tmp_path / "root"
    raw = streams(Motion(duration_s=0.2))
    loose = [push_name("abs", "rect1", s=0.1), push_name("abs", "rect1", s=0.2, ext="json")]
    for name in loose:
        write_push(root, name, raw)
    write_push(root, push_name("abs", "rect1", s=0.1, ext="json"), raw)  # same push as an .h5
    write_zip(root, "abs", "rect1", {push_name("abs", "rect1", s=0.1): h5_bytes(raw)})  # and zipped
    write_zip(root, "delrin", "hex", {push_name("delrin", "hex", s=0.3): h5_bytes(raw)}, "hex_h5")
    write_zip(root, "pu", "ellip1", {push_name("pu", "ellip1", s=0.4, ext="json"): json_bytes(raw)})
    summary, pushes = ingest(root, tmp_path)
    assert pushes.pushes["object"].tolist() == ["rect1", "rect1", "hex", "ellip1"]  # sorted by name
    assert pushes.pushes["push_id"].tolist() == [0, 1, 2, 3]
    assert summary.n_found == 6
    assert summary.skipped["category"].tolist() == ["duplicate", "duplicate"]
    assert all(p.endswith(".h5") or "json" in p for p in summary.skipped["path"])


def test_accelerating_pushes_are_skipped_by_default_and_kept_on_request(tmp_path):
    root = tmp_path / "root"
    raw = streams(Motion(duration_s=0.2))
    write_push(root, push_name(speed=20), raw)
    write_push(root, push_name(acc=500, speed=-1), raw)
    summary, pushes = ingest(root, tmp_path)
    assert len(pushes) == 1 and pushes.pushes["speed_mps"].iat[0] == pytest.approx(0.02)
    assert summary.skipped["category"].tolist() == ["accelerating"]
    assert "a=500" in summary.skipped["reason"].iat[0]
    summary, pushes = ingest(root, tmp_path, constant_speed_only=False)
    assert len(pushes) == 2 and summary.skipped.empty
    assert np.isnan(pushes.pushes.set_index("push_id").loc[1, "speed_mps"])  # a=0 sorts first


def test_bad_files_are_skipped_with_their_reasons_and_the_rest_ingested(tmp_path):
    root = tmp_path / "root"
    raw = streams(Motion(duration_s=0.2))
    write_push(root, push_name(s=0.5), raw)
    folder = root / "abs" / "rect1"
    bad = {name: data for name, (data, _) in _bad_files(raw).items()}
    for i, (case, data) in enumerate(bad.items()):
        ext = "json" if case in ("empty array", "truncated json", "not an object") else "h5"
        (folder / push_name(s=0.1 + 0.01 * i, ext=ext)).write_bytes(data)
    (folder / "motion_surface=abs_shape=rect1_a=0_v=20_i=0.00_s=0.5_t=0.0.h5").write_bytes(h5_bytes(raw))
    write_push(root, push_name("abs", "hex", side=0), raw)
    (root / "abs" / "hex" / push_name("abs", "rect1", s=0.7)).write_bytes(h5_bytes(raw))  # misplaced
    (root / "abs" / "tri1").mkdir()
    (root / "abs" / "tri1" / push_name("abs", "tri1", side=3)).write_bytes(h5_bytes(raw))  # no side 3
    (root / "abs" / "tri2").mkdir()
    (root / "abs" / "tri2" / "tri2_h5.zip").write_bytes(b"PK\x03\x04 truncated")
    summary, pushes = ingest(root, tmp_path)
    assert len(pushes) == 2 and set(pushes.pushes["status"]) == {"ok"}
    counts = summary.skipped["category"].value_counts().to_dict()
    assert counts == {"unreadable": len(bad) + 1, "malformed_name": 2, "misplaced": 1}
    reasons = " | ".join(summary.skipped["reason"])
    for text in ("lacks array", "is empty", "empty file", "truncated", "(n, 4)", "sides 0..2", "tri2_h5.zip"):
        assert text in reasons
    assert all(str(root) in p for p in summary.skipped["path"])
    assert summary.skipped_counts().set_index("category")["n_files"].to_dict() == counts


def test_a_push_too_short_to_resample_is_kept_with_status_too_short(tmp_path):
    root = tmp_path / "root"
    write_push(root, push_name(s=0.5), streams(Motion(duration_s=0.3)))
    write_push(root, push_name(s=0.6), streams(Motion(duration_s=0.03)))  # ~3 samples at 100 Hz
    summary, pushes = ingest(root, tmp_path, min_samples=11)
    frame = pushes.pushes
    assert frame.loc[np.isclose(frame["start_m"], 0.0), "status"].tolist() == ["ok"]
    short = frame.loc[np.isclose(frame["start_m"], (0.5 - 0.6) * 0.09)].iloc[0]
    assert short["status"] == "too_short" and short["n_samples"] == 0 and short["t0_s"] > 1.4e9
    assert summary.statuses == {"ok": 1, "too_short": 1}


def test_a_root_with_nothing_usable_raises_naming_the_root(tmp_path):
    root = tmp_path / "empty_copy"
    (root / "abs" / "rect1").mkdir(parents=True)
    with pytest.raises(mcube.MCubeFormatError, match="empty_copy.*0 file"):
        mcube.ingest(root, tmp_path / "out.h5", RATE)
    (root / "abs" / "rect1" / push_name()).write_bytes(b"")
    write_push(root, push_name(acc=500, speed=-1), streams(Motion()))
    with pytest.raises(mcube.MCubeFormatError, match=r"empty_copy.*accelerating: 1.*unreadable: 1"):
        mcube.ingest(root, tmp_path / "out.h5", RATE)
    assert not (tmp_path / "out.h5").exists()


def test_push_ids_agree_between_shards_so_the_stores_merge(tmp_path):
    root = tmp_path / "root"
    raw = streams(Motion(duration_s=0.2))
    for surface, shape in [("abs", "rect1"), ("pu", "rect1"), ("abs", "hex")]:
        write_push(root, push_name(surface, shape, s=0.4), raw)
    write_push(root, push_name("pu", "rect1", s=0.4, ext="json"), raw)  # a duplicate in shard pu
    whole = mcube.ingest(root, tmp_path / "all.h5", RATE)
    parts = [mcube.ingest(root, tmp_path / f"{s}.h5", RATE, surfaces=[s]) for s in ("abs", "pu")]
    assert whole.statuses == {"ok": 3} and [p.statuses for p in parts] == [{"ok": 2}, {"ok": 1}]
    assert [len(p.skipped) for p in parts] == [0, 1]  # each shard reports only its own files
    merged = store.merge_stores([store.read_store(tmp_path / f"{s}.h5") for s in ("abs", "pu")])
    alone = store.read_store(tmp_path / "all.h5")
    pd.testing.assert_frame_equal(merged.pushes, alone.pushes)


def test_an_unknown_shard_filter_is_refused_naming_it(tmp_path):
    with pytest.raises(ValueError, match="steel"):
        mcube.ingest(tmp_path, tmp_path / "out.h5", RATE, surfaces=["steel"])


def test_the_tables_hold_every_dataset_shape_and_surface():
    assert sorted(shapes.load_objects()) == sorted(mcube.SHAPES)
    frictions = mcube.load_surfaces()
    assert sorted(frictions) == sorted(mcube.SURFACES)
    assert frictions["plywood"] == (0.24, 0.28)


def test_zip_member_label_names_archive_and_member(tmp_path):
    archive = write_zip(tmp_path, "abs", "rect1", {push_name(): b""}, "sub")
    (entry,) = mcube.find_push_files(tmp_path)
    assert entry.label == f"{archive}::sub/{push_name()}"
    with pytest.raises(mcube.MCubeFormatError, match="empty file"):
        mcube.read_push_file(entry.source)
    assert zipfile.is_zipfile(archive)
