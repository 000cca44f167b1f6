"""The evidence for the reader's rejections (mcube.evidence) can disagree with the reader: a
doctored real file whose data contradict its rejection reason is not justified."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pushinertia.mcube import IngestSettings, ingest
from pushinertia.mcube import evidence as ev
from pushinertia.mcube.files import read_push_file

ROOT = Path(__file__).resolve().parents[1] / "resources" / "mcube_real_sample"
LOST = "motion_surface=plywood_shape=rect1_a=0_v=100_i=2.000_s=0.100_t=0.698.json"
FROZEN = "motion_surface=abs_shape=rect1_a=0_v=75_i=2.000_s=0.800_t=0.000.h5"
SETTINGS = IngestSettings()


def _write(tmp_path: Path, name: str, arrays: dict) -> Path:
    """The arrays as an M-Cube JSON push file under tmp_path/<surface>/rect1 (as the name says)."""
    surface = name.split("_shape=")[0].removeprefix("motion_surface=")
    folder = tmp_path / surface / "rect1"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / (Path(name).stem + ".json")
    path.write_text(json.dumps({k: np.asarray(v).tolist() for k, v in arrays.items()}))
    return path


def _judge(tmp_path: Path, path: Path, status: str) -> pd.Series:
    """The evidence row of the file at path, rejected with `status`."""
    parts = path.relative_to(tmp_path).parts
    checks = pd.DataFrame(
        [{"path": str(path), "surface": parts[0], "shape": parts[1], "status": status, "ft_offset_n": 1.7}]
    )
    skipped = pd.DataFrame(columns=ingest.SKIP_COLUMNS)
    return ev.corroborate_files(tmp_path, checks, skipped, SETTINGS).iloc[0]


def _plate_follows_rod(arrays: dict) -> dict:
    """The object pose replaced by the rod's motion: the plate moves with the rod, unturned."""
    tip, obj = arrays["tip_pose"], arrays["object_pose"].copy()
    order = np.argsort(tip[:, 0])
    for j in (1, 2):
        moved = np.interp(obj[:, 0], tip[order, 0], tip[order, j]) - tip[order[0], j]
        obj[:, j] = arrays["object_pose"][0, j] + moved
    obj[:, 3] = arrays["object_pose"][0, 3]
    return {**arrays, "object_pose": obj}


def test_a_lost_contact_whose_plate_keeps_moving_with_the_rod_is_not_justified(tmp_path):
    arrays = read_push_file(ROOT / "plywood" / "rect1" / LOST)
    as_recorded = _judge(tmp_path, _write(tmp_path, LOST, arrays), "lost_contact")
    assert as_recorded["justified"] and as_recorded["off_face_fraction"] > 0.2
    doctored = _judge(tmp_path, _write(tmp_path, LOST, _plate_follows_rod(arrays)), "lost_contact")
    assert not doctored["justified"]
    assert doctored["off_face_fraction"] == 0.0
    assert doctored["plate_travel_mm"] == pytest.approx(doctored["rod_travel_mm"], rel=0.05)


def test_a_frozen_ft_whose_plate_does_not_move_is_not_justified(tmp_path):
    arrays = read_push_file(ROOT / "abs" / "rect1" / FROZEN)
    as_recorded = _judge(tmp_path, _write(tmp_path, FROZEN, arrays), "ft_frozen")
    assert as_recorded["justified"] and as_recorded["plate_motion_mm"] > 10.0
    still = arrays["object_pose"].copy()
    still[:, 1:] = still[0, 1:]  # the tracker reads the plate where it started, throughout
    doctored = _judge(tmp_path, _write(tmp_path, FROZEN, {**arrays, "object_pose": still}), "ft_frozen")
    assert not doctored["justified"]
    assert doctored["plate_motion_mm"] == 0.0 and doctored["held_share"] > 0.98


def _streams(
    n_rest: int = 50, pull_n: float = 0.0, offset_n: float = 0.0, ft_from: int = 0, ft_to: int | None = None
) -> dict:
    """A straight push along +x at 100 mm/s, 250 Hz: n_rest samples at rest, 0.5 s of motion,
    0.3 s at rest; the F/T (store sign) reads offset_n in x throughout plus pull_n while the rod
    moves (negative: pulling), a little noise, from sample ft_from to ft_to."""
    rng = np.random.default_rng(7)
    n_move, n_end = 125, 75
    t = np.arange(n_rest + n_move + n_end) / 250.0
    x = np.concatenate([np.zeros(n_rest), np.linspace(0, 0.05, n_move), np.full(n_end, 0.05)])
    moving = np.r_[np.zeros(n_rest), np.ones(n_move), np.zeros(n_end)]
    tip = np.column_stack([t, x, np.zeros_like(t), np.zeros_like(t)])
    obj = np.column_stack([t, x + 0.05, np.zeros_like(t), np.zeros_like(t)])
    fx = offset_n + pull_n * moving + 0.01 * rng.standard_normal(len(t))
    ft = np.column_stack([t, fx, 0.01 * rng.standard_normal(len(t)), np.zeros_like(t)])[ft_from:ft_to]
    return {"tip_pose": tip, "object_pose": obj, "ft_wrench": ft}


def test_no_rest_is_justified_only_without_a_rest_and_with_offsets_that_matter():
    judge = ev.no_rest_evidence
    args = (0.1, np.array([0.05, 1.6, 1.7, 0.02]), 2.1, SETTINGS.ft_offset_min_rest_s, SETTINGS.rate_hz)
    without = judge(_streams(ft_from=60), *args)  # the F/T starts 40 ms into the motion
    assert without["rest_before_onset_s"] < 0 and without["justified"]
    rested = judge(_streams(), *args)  # a 0.2 s rest before the rod moves
    assert rested["rest_before_onset_s"] == pytest.approx(0.2, abs=0.02) and not rested["justified"]
    tiny = judge(_streams(ft_from=60), 0.1, np.array([0.02, 0.05]), 2.1, 0.01, 100.0)
    assert not tiny["justified"]  # offsets of 2 % of μMg: a push without a rest loses little
    unknown = judge(_streams(ft_from=60), 0.1, np.array([]), 2.1, 0.01, 100.0)
    assert math.isnan(unknown["set_offset_n"]) and not unknown["justified"]


def test_force_sign_is_justified_only_if_the_rod_pulls_with_each_rests_reading_removed():
    face = 0.0  # the face's inward normal along +x, the rod's motion
    offset_only, _ = ev.force_sign_evidence(_streams(pull_n=0.5, offset_n=-1.0), face, SETTINGS)
    # a 1 N offset against a 0.5 N push reads as pulling; with either rest removed it pushes
    assert offset_only["force_along_first_rest_n"] > 0.3 and not offset_only["justified"]
    pulls, _ = ev.force_sign_evidence(_streams(pull_n=-0.5), face, SETTINGS)
    assert pulls["force_along_first_rest_n"] < -0.3 and pulls["force_along_last_rest_n"] < -0.3
    assert pulls["justified"]
    # the F/T recorded only while the rod moved: no rest to deal with the offset in, no verdict
    unseen, _ = ev.force_sign_evidence(_streams(pull_n=-0.5, ft_from=60, ft_to=160), face, SETTINGS)
    assert math.isnan(unseen["force_along_first_rest_n"]) and math.isnan(unseen["force_along_last_rest_n"])
    assert not unseen["justified"]


def test_a_status_without_a_corroboration_and_a_skipped_file_are_not_justified(tmp_path):
    arrays = read_push_file(ROOT / "plywood" / "rect1" / LOST)
    row = _judge(tmp_path, _write(tmp_path, LOST, arrays), "contact_gap")
    assert not row["justified"] and "no corroboration" in row["evidence"]
    skipped = pd.DataFrame(
        [{"path": "x.h5", "surface": "abs", "shape": "rect1", "category": "tracker_jump", "reason": "r"}]
    )
    checks = pd.DataFrame(columns=ingest.CHECK_COLUMNS)
    out = ev.corroborate_files(tmp_path, checks, skipped, SETTINGS)
    assert out["status"].tolist() == ["tracker_jump"] and not out["justified"].any()


def test_the_outline_gap_is_zero_at_the_face_and_the_distance_beyond_a_corner():
    square = np.array([[0.05, 0.05], [-0.05, 0.05], [-0.05, -0.05], [0.05, -0.05]])
    r = 0.00475
    gap = ev.outline_gap_m(
        np.array([0.05 + r, 0.05 + 0.03, 0.0]), np.array([0.0, 0.05 + 0.04, 0.0]), square, r
    )
    assert gap[0] == pytest.approx(0.0, abs=1e-12)  # touching the face
    assert gap[1] == pytest.approx(0.05 - r)  # 30 and 40 mm beyond the corner: 50 mm
    assert gap[2] == pytest.approx(0.05 - r)  # at the centre: 50 mm from every face


def test_a_lost_contact_without_a_push_phase_to_measure_is_not_justified(tmp_path):
    arrays = read_push_file(ROOT / "plywood" / "rect1" / LOST)
    parked = arrays["tip_pose"].copy()
    parked[:, 1:] = parked[0, 1:]  # the rod never moves: no push proper to judge the contact in
    row = _judge(tmp_path, _write(tmp_path, LOST, {**arrays, "tip_pose": parked}), "lost_contact")
    assert not row["justified"] and "could not be measured" in row["evidence"]
