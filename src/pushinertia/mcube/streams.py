"""The three raw M-Cube streams: their sign conventions, cleaning, tracker flips, resampling, push phase.

Sources: peterkty/pnpush ``catkin_ws/src/pnpush_planning/src/analyze/parse_bagfile_to_rawjson.py``
(how the raw files were written) and mcubelab/pdproc ``scripts/preprocess.py`` (how the
dataset's authors clean them).

Each file holds three arrays of rows, each with its own Unix timestamps (s) at ~250 Hz, sorted
or not, with repeated rows:

- ``tip_pose`` [t, x, y, yaw]: the rod (robot Cartesian state, m and rad), robot frame.
- ``object_pose`` [t, x, y, yaw]: the tracked (Vicon) object frame in the robot frame; yaw in
  (-π, π], with occasional tracker flips of ±π/2, ±π, ±3π/2 for a few samples.
- ``ft_wrench`` [t, fx, fy, τz]: the F/T reading turned into the robot frame (the sensor hangs
  upside down: [-fx, fy, -τz] of the sensor), i.e. the wrench **of the object on the rod**: while
  pushing, its force opposes the rod's motion. The push store holds the wrench of the rod on the
  object (store.py, as the simulation writes it), so `store_wrench` negates all three.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..store import SAMPLE_COLUMNS

ARRAYS = ("tip_pose", "object_pose", "ft_wrench")
#: store sample columns filled from each raw array's columns 1..3
STORE_COLUMNS = {
    "tip_pose": ("tip_x_m", "tip_y_m", "tip_yaw_rad"),
    "object_pose": ("object_x_m", "object_y_m", "object_yaw_rad"),
    "ft_wrench": ("fx_n", "fy_n", "mz_nm"),
}
#: ft_wrench is the object's wrench on the rod; the store's is the rod's on the object
FT_TO_STORE_SIGN = -1.0
# Push phase: the rod counts as moving once it is this far from its rest position, and the
# phase is widened back to the last sample still within ONSET_M of rest (the start transient
# carries the mass information, so it must not be cut).
MOVING_M = 0.001
ONSET_M = 0.0001


class StreamTooShort(ValueError):
    """The three streams are too short, or overlap too little, to resample."""


class TrackerJump(ValueError):
    """An object-yaw jump that is no tracker flip (not near a multiple of π/2): the file is unusable."""


def store_wrench(ft: np.ndarray) -> np.ndarray:
    """ft_wrench values [fx, fy, τz] (object on rod) -> the store's (rod on object), same frame."""
    return FT_TO_STORE_SIGN * np.asarray(ft, dtype=np.float64)


def clean_stream(a: np.ndarray) -> np.ndarray:
    """One stream sorted by time, without non-finite rows or repeated timestamps.

    Parameters
    ----------
    a : (n, 4) rows [t, ...], t in s.

    Returns
    -------
    (m, 4) float64 copy with strictly increasing t; of rows sharing a timestamp the first (in
    file order) is kept, as pdproc does.
    """
    a = np.asarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 4:
        raise ValueError(f"a stream must be (n, 4) rows; got shape {a.shape}")
    a = a[np.isfinite(a).all(axis=1)]
    a = a[np.argsort(a[:, 0], kind="stable")]
    return a[np.r_[True, np.diff(a[:, 0]) > 0]] if len(a) else a.copy()


def flip_threshold_rad(dt_s: np.ndarray, speed_mmps: float) -> np.ndarray:
    """Largest yaw step between two tracker samples that is a real rotation, rad (pdproc's rule).

    0.14 rad per 4 ms, clipped to [0.07, 0.25] rad, widened ×1.25 for 75 < v < 200 mm/s and
    ×1.5 for v ≥ 200 mm/s or an accelerating push (v < 0).
    """
    thresh = np.clip(0.14 * np.asarray(dt_s, float) / 0.004, 0.07, 0.25)
    if 75 < speed_mmps < 200:
        return thresh * 1.25
    if speed_mmps >= 200 or speed_mmps < 0:
        return thresh * 1.5
    return thresh


@dataclass(frozen=True)
class YawRepair:
    """Object yaw unwrapped and with tracker flips undone; n_flips samples were corrected."""

    yaw_rad: np.ndarray
    n_flips: int


def repair_yaw(t_s: np.ndarray, yaw_rad: np.ndarray, speed_mmps: float) -> YawRepair:
    """Unwrap a tracker's yaw and undo its flips, sample by sample.

    Each step from the last good value is first wrapped to (-π, π] (a 2π jump is no flip). A
    step within `flip_threshold_rad` is a rotation. A larger step within the threshold of a
    multiple of π/2 (±π/2, ±π; ±3π/2 wraps to ∓π/2) is a flip: that multiple is removed, so a run
    of flipped samples is corrected as a whole. Any other jump is not repairable.

    Raises
    ------
    TrackerJump naming the sample, the time and the jump in degrees.
    """
    t = np.asarray(t_s, float)
    raw = np.asarray(yaw_rad, float)
    out = np.empty_like(raw)
    if not len(raw):
        return YawRepair(out, 0)
    thresholds = flip_threshold_rad(np.diff(t), speed_mmps)
    out[0] = raw[0]
    flips = 0
    quarter = math.pi / 2
    for k in range(1, len(raw)):
        step = math.remainder(raw[k] - out[k - 1], 2 * math.pi)
        thresh = thresholds[k - 1]
        if abs(step) > thresh:
            turns = round(step / quarter)
            rest = step - turns * quarter
            if turns == 0 or abs(rest) > thresh:
                raise TrackerJump(
                    f"object yaw jumps {math.degrees(step):.1f}° at sample {k} (t = {t[k] - t[0]:.3f} s), "
                    f"not within {math.degrees(thresh):.1f}° of a multiple of 90°: not a tracker flip"
                )
            step = rest
            flips += 1
        out[k] = out[k - 1] + step
    return YawRepair(out, flips)


def resample(streams: dict[str, np.ndarray], rate_hz: float, min_samples: int = 2):
    """The three cleaned streams linearly interpolated onto one uniform time base.

    Parameters
    ----------
    streams : tip_pose, object_pose, ft_wrench, each (n, 4) with strictly increasing t (s) and
        continuous yaw; ft_wrench already in the store's sign (`store_wrench`).
    rate_hz : sample rate of the common time base, Hz.
    min_samples : fewest samples the result may have.

    Returns
    -------
    (recording, t0_s): recording maps store.SAMPLE_COLUMNS to (n,) float64 arrays (t_s from 0
    at the start of the streams' overlap, robot frame); t0_s is that start in epoch seconds.

    Raises
    ------
    StreamTooShort if a stream has fewer than 2 samples, the streams do not overlap, or the
    overlap holds fewer than `min_samples` samples.
    """
    if not rate_hz > 0:
        raise ValueError(f"rate_hz must be positive; got {rate_hz}")
    for key in ARRAYS:
        t = streams[key][:, 0]
        if len(t) < 2:
            raise StreamTooShort(f"{key} has {len(t)} distinct sample(s)")
        if not np.all(np.diff(t) > 0):
            raise ValueError(f"{key} times are not strictly increasing: clean the stream first")
    start = max(float(streams[k][0, 0]) for k in ARRAYS)
    stop = min(float(streams[k][-1, 0]) for k in ARRAYS)
    n = int(math.floor((stop - start) * rate_hz + 1e-6)) + 1 if stop > start else 0
    if n < max(min_samples, 2):
        raise StreamTooShort(
            f"the streams overlap for {max(stop - start, 0.0):.4f} s: {n} sample(s) at {rate_hz} Hz, "
            f"fewer than {max(min_samples, 2)}"
        )
    t = np.arange(n) / rate_hz
    recording = {"t_s": t}
    for key, names in STORE_COLUMNS.items():
        a = streams[key]
        rel = a[:, 0] - start
        for j, name in enumerate(names, start=1):
            recording[name] = np.interp(t, rel, a[:, j])
    return {name: recording[name] for name in SAMPLE_COLUMNS}, start


def push_phase(tip_x_m: np.ndarray, tip_y_m: np.ndarray) -> slice | None:
    """The samples of a recording in which the rod pushes: from the end of the first rest to the
    start of the last, judged from the rod's own position only.

    The phase begins at the last sample within ONSET_M of the first position before the rod is
    first MOVING_M away from it, and ends at the first sample within ONSET_M of the final
    position after the rod was last MOVING_M away from it. None if the rod never moves MOVING_M.
    """
    x, y = np.asarray(tip_x_m, float), np.asarray(tip_y_m, float)
    from_start = np.hypot(x - x[0], y - y[0])
    from_end = np.hypot(x - x[-1], y - y[-1])
    moving = np.flatnonzero(from_start > MOVING_M)
    if not len(moving):
        return None
    first = int(moving[0])
    begin = int(np.flatnonzero(from_start[:first] <= ONSET_M)[-1])
    away = np.flatnonzero(from_end > MOVING_M)
    last = int(away[-1]) if len(away) else len(x) - 1
    settled = np.flatnonzero(from_end[last:] <= ONSET_M)
    stop = last + int(settled[0]) if len(settled) else len(x) - 1
    return slice(begin, max(stop, begin + 1) + 1)


def rod_moving(t_s: np.ndarray, tip_x_m: np.ndarray, tip_y_m: np.ndarray, share: float = 0.2) -> np.ndarray:
    """Samples at which the rod moves faster than `share` of its median speed over the recording.

    The contact-quality check judges these only: at the edges of a push phase the rod is still
    closing the last fraction of a millimetre, or has stopped while the plate slides on, and a
    zero force there is no loss of contact.
    """
    t = np.asarray(t_s, float)
    if len(t) < 3:
        return np.ones(len(t), bool)
    speed = np.hypot(np.gradient(np.asarray(tip_x_m, float), t), np.gradient(np.asarray(tip_y_m, float), t))
    return speed > share * np.median(speed)
