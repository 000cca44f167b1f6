"""The M-Cube reader on real recordings: the 58 files of resources/mcube_real_sample.

Every file's status and the words of its reason are the reader's regression record
(tests/data/mcube_real_sample_statuses.csv, with what the data show for each rejection); the
other tests assert what physics and the authors' protocol guarantee on real data.
"""

from __future__ import annotations

import math
from pathlib import Path, PurePath

import numpy as np
import pandas as pd
import pytest

from pushinertia import signals, store
from pushinertia.feature_sets import physics_features, physics_names
from pushinertia.mcube import GROUPS, ROD_RADIUS_M, IngestSettings, build_group, ingest, load_surfaces
from pushinertia.mcube import evidence as ev
from pushinertia.mcube import streams as st
from pushinertia.mcube.files import find_push_files, read_push_file
from pushinertia.mcube.protocol import parse_name

ROOT = Path(__file__).resolve().parents[1] / "resources" / "mcube_real_sample"
RECORD = Path(__file__).parent / "data" / "mcube_real_sample_statuses.csv"
SAMPLE_GROUPS = (("abs", "rect1"), ("plywood", "hex"), ("plywood", "rect1"))
G = 9.81


@pytest.fixture(scope="module")
def sample():
    """(stores, checks) of the three groups, read with the default settings."""
    stores, checks = {}, []
    for group in SAMPLE_GROUPS:
        store, result = build_group(ROOT, GROUPS.index(group), IngestSettings())
        stores[group] = store
        checks.append(result.checks.assign(file=result.checks["path"].map(lambda p: PurePath(p).name)))
    return stores, pd.concat(checks, ignore_index=True)


def test_every_real_file_gets_its_recorded_status_and_reason(sample):
    _, checks = sample
    record = pd.read_csv(RECORD, comment="#", keep_default_na=False)
    assert sorted(checks["file"]) == sorted(record["file"])  # all 58, each once
    got = checks.set_index("file")
    for row in record.itertuples():
        assert got.at[row.file, "status"] == row.status, row.file
        assert row.reason_words in got.at[row.file, "reason"], row.file
        assert (row.status == "ok") == (row.why == ""), (
            f"{row.file}: a rejection says why, an ok file nothing"
        )


#: the evidence column each status's record value is, and its scale to the record's unit
MEASURES = {
    "plate_motion_mm": ("plate_motion_mm", 1.0),
    "rest_before_onset_ms": ("rest_before_onset_s", 1000.0),
    "off_face_pct": ("off_face_fraction", 100.0),
}
#: the record's tolerance per measure: tracker and F/T noise move them little; a changed
#: definition moves them more
TOLERANCES = {"plate_motion_mm": 0.5, "rest_before_onset_ms": 2.0, "off_face_pct": 3.0}


@pytest.fixture(scope="module")
def evidence(sample):
    """The evidence of every rejected real file (mcube.evidence), read again from the raw files."""
    _, checks = sample
    skipped = pd.DataFrame(columns=ingest.SKIP_COLUMNS)
    out = ev.corroborate_files(ROOT, checks.drop(columns="file"), skipped, IngestSettings())
    return out.assign(file=out["path"].map(lambda p: PurePath(p).name)).set_index("file")


def test_every_real_rejection_has_its_recorded_evidence(sample, evidence):
    _, checks = sample
    record = pd.read_csv(RECORD, comment="#", keep_default_na=False)
    rejected = record[record["status"] != "ok"]
    assert sorted(evidence.index) == sorted(rejected["file"])  # every rejection, only those
    for row in rejected.itertuples():
        got = evidence.loc[row.file]
        assert got["status"] == row.status, row.file
        assert str(bool(got["justified"])) == row.justified, (row.file, got["evidence"])
        column, scale = MEASURES[row.measure]
        assert scale * got[column] == pytest.approx(float(row.value), abs=TOLERANCES[row.measure]), row.file


def test_a_frozen_ft_holds_one_reading_while_the_plate_moves(evidence):
    """A live F/T cannot read one constant wrench while the rod drives a sliding plate: in every
    ft_frozen file one reading fills >= 99 % of its span while the plate moves millimetres (a
    point of its outline; the tracker's noise is a tenth of a millimetre)."""
    frozen = evidence[evidence["status"] == "ft_frozen"]
    assert len(frozen) == 14
    assert (frozen["held_share"] >= 0.98).all() and (frozen["n_readings"] <= 4).all()
    assert (frozen["plate_motion_mm"] > 4.0).all() and (frozen["rod_travel_mm"] > 45.0).all()


def test_a_push_without_a_rest_could_carry_an_offset_near_its_friction_force(evidence):
    """The F/T sees no rest before the rod's speed onset, and the same set's rests show offsets
    (1.6-1.7 N, the sensor's) of the order of μMg (2.1 N for rect1 on plywood): a mass read from
    such a push's steady force could be off by most of itself."""
    no_rest = evidence[evidence["status"] == "no_rest"]
    assert len(no_rest) == 10
    assert (no_rest["rest_before_onset_s"] < IngestSettings().ft_offset_min_rest_s).all()
    share = no_rest["set_offset_n"] / no_rest["friction_force_n"]
    assert (share > 0.5).all() and (share < 1.0).all()


def test_a_lost_contact_is_the_rod_leaving_the_plates_outline_while_it_moves_on(evidence):
    """Kinematics only (tracked poses and the outline): in each lost_contact file the rod's centre
    leaves the outline by centimetres for a fifth to a third of the push proper, and the plate
    travels a fraction of the rod's path."""
    lost = evidence[evidence["status"] == "lost_contact"]
    assert len(lost) == 4 and lost["justified"].all()
    assert (lost["off_face_fraction"] > 0.1).all() and (lost["max_face_gap_mm"] > 10.0).all()
    assert (lost["plate_travel_mm"] < 0.25 * lost["rod_travel_mm"]).all()


def test_the_rod_stays_on_the_outline_in_every_usable_real_push(sample):
    """The evidence's contact measure agrees with the reader on the pushes it kept: the rod's
    centre is never farther than the first-contact tolerance from the outline in the push proper
    (so a lost_contact corroboration is no artefact of the outline or the frames)."""
    _, checks = sample
    objects = ingest.geo.load_objects()
    settings = IngestSettings()
    for check in checks[checks["status"] == "ok"].itertuples():
        entry = next(e for e in find_push_files(ROOT, [check.surface], [check.shape]) if e.name == check.file)
        streams, _ = ingest.read_streams(entry, parse_name(entry.label)["speed_mmps"])
        full, _ = st.resample(streams, settings.rate_hz)
        phase = st.push_phase(full["tip_x_m"], full["tip_y_m"])
        recording = {k: v[phase] for k, v in full.items()}
        contact = ev.contact_evidence(recording, ingest.geo.outline(objects[check.shape]), settings)
        assert contact["off_face_fraction"] == 0.0 and not contact["justified"], check.file
        assert contact["max_face_gap_mm"] < 2.0, check.file


def test_the_rod_starts_at_the_named_contact_on_real_files(sample):
    """The authors' conventions (outline, side numbering, pose frame) put the rod's centre at the
    contact plus one rod radius: a convention error would put it centimetres off."""
    _, checks = sample
    median_gap_mm = 1000 * checks.groupby(["surface", "shape"])["gap_m"].median()
    assert len(median_gap_mm) == 3 and (median_gap_mm < 0.9).all(), median_gap_mm.to_dict()


def test_the_tracked_centre_from_the_rod_is_r_plus_its_radius_on_every_usable_real_push(sample):
    """The learner's geo_centre features (signals.tracked_centre, from the tracked pose and the
    rod's) and the targets r share one frame: the plates are uniform, so their CoM is the
    tracked origin and the centre from the rod at the push's first sample is r, plus the rod's
    radius along the normal. r is the authors' named contact; the rod reaches it within the
    first contact's gap (measured: along the face 0.08 mm median, 0.75 mm at most; along the
    normal −0.25 to +1.0 mm). A frame or sign error would be centimetres."""
    stores, _ = sample
    n = 0
    for pushes in stores.values():
        for i, row in enumerate(pushes.pushes.itertuples()):
            if row.status != "ok":
                continue
            recording = {c: np.asarray(v, float) for c, v in pushes.recording(i).items()}
            x, y = signals.tracked_centre(recording, row.face_angle_rad)
            assert abs(y - row.ry_m) < 1.0e-3, (row.push_id, y, row.ry_m)
            assert abs(x - row.rx_m - ROD_RADIUS_M) < 1.5e-3, (row.push_id, x, row.rx_m)
            n += 1
    assert n >= 30


def test_a_frozen_ft_stream_holds_a_few_readings_where_a_live_one_holds_one_per_sample(sample):
    _, checks = sample
    for check in checks.itertuples():
        ft = read_push_file(next(ROOT.glob(f"*/*/{check.file}")))["ft_wrench"]
        distinct = len(np.unique(ft[:, 1:], axis=0))
        if check.status == "ft_frozen":
            assert distinct <= 4 < len(ft) / 50, check.file
        else:
            assert distinct > 0.9 * len(ft), check.file


def _rests():
    """(file, FTRest, push direction in the robot frame, rad) of every live real file."""
    objects = ingest.geo.load_objects()
    out = []
    for surface, shape in SAMPLE_GROUPS:
        for entry in find_push_files(ROOT, [surface], [shape]):
            info = parse_name(entry.label)
            streams, _ = ingest.read_streams(entry, info["speed_mmps"])
            if st.ft_repeat_fraction(streams["ft_wrench"]) > IngestSettings().max_ft_repeat_fraction:
                continue
            face = ingest.targets(objects[shape], info["side"], info["s"])["face_angle_rad"]
            tip = streams["tip_pose"]
            direction = math.atan2(tip[-1, 2] - tip[0, 2], tip[-1, 1] - tip[0, 1])
            out.append((entry.name, st.ft_rest(streams, face), direction))
    return out


def test_the_plywood_offset_is_one_vector_of_the_sensor_whatever_the_push_direction():
    """The rest readings the reader removes as offsets (over 1 N, from rests long enough) are one
    vector in the robot frame while the pushes point every way: no contact force does that, a
    sensor offset does. Tolerance 0.3 N: the shortest rests hold 3-5 samples of a noisy rest."""
    settings = IngestSettings()
    offsets, directions = [], []
    for _, rest, direction in _rests():
        offset = st.ft_offset(
            rest, settings.rod_friction, settings.contact_force_n, settings.ft_offset_min_rest_s
        )
        long_enough = rest.duration_s >= settings.ft_offset_min_rest_s
        if long_enough and np.isfinite(offset).all() and math.hypot(*offset[:2]) > 1.0:
            offsets.append(offset[:2])
            directions.append(direction)
    offsets = np.array(offsets)
    assert len(offsets) >= 5
    spread = np.hypot(*(offsets - np.median(offsets, axis=0)).T)
    assert spread.max() < 0.3  # N, against offsets of 1.6-1.7 N
    span = np.ptp(np.unwrap(np.sort(directions)))
    assert span > math.radians(180)  # the pushes that carry it point over more than half a turn


def test_a_rest_reading_kept_as_a_preload_pushes_into_the_face_and_is_gone_after_the_push():
    """The rod can stop inside the face and press on it; the plate's static friction holds it.
    Such a preload lies in the rod's friction cone and vanishes once the rod has stopped and the
    plate has slid off it."""
    settings = IngestSettings()
    kept = 0
    for name, rest, _ in _rests():
        offset = st.ft_offset(
            rest, settings.rod_friction, settings.contact_force_n, settings.ft_offset_min_rest_s
        )
        if rest.duration_s < settings.ft_offset_min_rest_s or math.hypot(*rest.wrench[:2]) < 0.3:
            continue
        preload = rest.wrench[:2] - offset[:2]
        if math.hypot(*preload) < 0.3:
            continue  # all of the reading was the offset
        kept += 1
        assert st.is_contact_force(preload, rest.inward_normal_rad, settings.rod_friction, 0.0), name
    assert kept >= 4


#: real pushes whose steady push force is not sliding friction, each with what its data show;
#: the test asserts that each still exceeds the bound, so an entry cannot outlive its cause
NOT_SLIDING_FRICTION = {
    "motion_surface=plywood_shape=hex_a=0_v=150_i=1.000_s=0.000_t=-0.349.json": (
        "stick-slip: over the rod's plateau the force swings 0.4-9 N at about 11 Hz and its median "
        "is 0.5 Mg, twice the surface's listed μ, while the plate's speed gains 0.02 m/s (M Δu / T "
        "≈ 0.08 N); its rest offset is 0.03 N. The push phase's last half read 0.29 Mg only "
        "because it held the rod's stop (docs/estimator.md)"
    ),
}


def test_after_the_offset_the_steady_push_force_is_at_most_sliding_friction(sample):
    """Quasi-static pushing: the table's friction on a sliding plate is at most μMg, so is the
    push's normal force (phys_steady_fx, over the steady part: the last half of the rod's
    plateau). Tolerance 10 %: the listed μ ranges are the authors' ±7-8 %. The pushes of
    NOT_SLIDING_FRICTION are not quasi-static; they must still break the bound."""
    stores, checks = sample
    files = dict(zip(checks["push_id"], checks["file"], strict=True))
    surfaces = load_surfaces()
    k = physics_names(4).index("phys_steady_fx")
    excepted = set()
    for (surface, _shape), pushes in stores.items():
        mu_max = surfaces[surface][1]
        ratios = []
        for i, row in enumerate(pushes.pushes.itertuples()):
            if row.status != "ok":
                continue
            recording = {c: np.asarray(v, float) for c, v in pushes.recording(i).items()}
            derived = signals.derive_signals(recording, row.face_angle_rad)
            ratio = physics_features(derived, recording["t_s"])[k] / (row.mass_kg * G)
            name = files[row.push_id]
            if name in NOT_SLIDING_FRICTION:
                assert ratio > 1.10 * mu_max, (name, ratio)
                excepted.add(name)
                continue
            ratios.append(ratio)
        if not ratios:
            continue
        assert max(ratios) <= 1.10 * mu_max, (surface, max(ratios))
        assert np.median(ratios) > 0  # the rod pushes the plate
    assert excepted == set(NOT_SLIDING_FRICTION)


def test_the_real_samples_store_writes_and_reads_back_with_every_status(sample, tmp_path):
    stores, _ = sample
    for (surface, shape), pushes in stores.items():
        path = tmp_path / f"{surface}_{shape}.h5"
        store.write_store(path, pushes)
        back = store.read_store(path)
        assert back.pushes["status"].tolist() == pushes.pushes["status"].tolist()
        assert set(back.pushes["engine"]) == {""}  # no engine simulated a real push
