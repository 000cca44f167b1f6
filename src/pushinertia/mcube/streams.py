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

from ..signals import plateau, pusher_speed_mps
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
# The last rest measures the F/T offset only if it lasts this long (s): shorter, it can be the
# recording's last samples with the rod still moving (a recording cut mid-push ends "at rest").
LAST_REST_MIN_S = 0.05
# The push proper starts once the rod moves faster than this share of its plateau speed.
MOVING_SHARE = 0.2
# The rest's F/T noise is measured only from this many live samples (~40 ms at 250 Hz): a robust
# std of fewer says little.
REST_NOISE_MIN_SAMPLES = 10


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


def push_proper(
    t_s: np.ndarray, tip_x_m: np.ndarray, tip_y_m: np.ndarray, stop_speed_share: float
) -> np.ndarray:
    """(n,) bool: the samples of a push phase in which the rod drives the push, judged from the
    rod's own motion: from its motion onset to the last sample before its stop begins.

    The rod's plateau speed is signals.plateau's (the median over the samples faster than half
    the fastest). The push proper starts at the first sample faster than
    MOVING_SHARE of the plateau (before it, the rod closes the last fraction of a millimetre) and
    ends before the last sample at which the rod still moves at stop_speed_share of the plateau:
    from that sample on the rod brakes (its centred speed there holds the next interval's
    braking). In the stop the robot can brake harder than friction decelerates the object (μ g),
    which then slides on, off the rod: a zero force there is the physics of a stop, no lost
    contact. All samples if the rod never moves.
    """
    speed = pusher_speed_mps(t_s, tip_x_m, tip_y_m)
    level, run = plateau(speed, stop_speed_share)
    inside = np.zeros(len(speed), bool)
    if not level > 0:
        inside[:] = True
        return inside
    start = int(np.flatnonzero(speed > MOVING_SHARE * level)[0])
    inside[start : max(run.stop, start + 1)] = True
    return inside


# ----------------------------------------------------------------------------- the F/T in the rests


@dataclass(frozen=True)
class FTRest:
    """The F/T reading in the rests: before the rod starts moving (the collection script's rest
    at the contact) and after it has stopped (to the end of the recording).

    duration_s : F/T time from the first rest's first live sample to the rod's first move, s (0 if
        it holds none); end_duration_s : the span of the last rest's live samples, s.
    n_samples : live F/T samples in the rest before the rod moves. A sample that repeats a
        neighbour's reading exactly is a held reading (`held_samples`), not a measurement.
    wrench, end_wrench : (3,) median [fx, fy, τz] over each rest, N and N·m, store sign, robot
        frame; NaN where the rest holds no sample.
    noise_n : the F/T's in-plane noise in the first rest, N (`sample_noise` of fx and fy,
        averaged); NaN where the rest holds fewer than REST_NOISE_MIN_SAMPLES live samples.
    inward_normal_rad : the pushed face's inward normal in the robot frame during the rest, rad.
    """

    duration_s: float
    n_samples: int
    wrench: np.ndarray
    end_duration_s: float
    end_wrench: np.ndarray
    inward_normal_rad: float
    noise_n: float = math.nan


def _rest_wrench(ft: np.ndarray, rest: np.ndarray) -> tuple[float, np.ndarray]:
    if not rest.any():
        return 0.0, np.full(3, np.nan)
    times = ft[rest, 0]
    return float(times[-1] - times[0]), np.median(ft[rest, 1:], axis=0)


def ft_rest(streams: dict[str, np.ndarray], face_angle_rad: float) -> FTRest:
    """The F/T reading in the rests before and after the rod moves, from the cleaned raw streams.

    The rests are judged on the raw tip stream as push_phase judges them: the rod's first rest
    ends at its last sample within ONSET_M of its first position before it is first MOVING_M
    away; the last rest begins at its first sample within ONSET_M of its final position after it
    was last MOVING_M away.

    Parameters
    ----------
    streams : tip_pose, object_pose, ft_wrench as `resample` takes them (ft_wrench in the store's
        sign).
    face_angle_rad : the pushed face's inward normal in the tracked object frame, rad; turned
        into the robot frame by the object's median yaw over the first rest.
    """
    tip, ft, obj = streams["tip_pose"], streams["ft_wrench"], streams["object_pose"]
    from_start = np.hypot(tip[:, 1] - tip[0, 1], tip[:, 2] - tip[0, 2])
    from_end = np.hypot(tip[:, 1] - tip[-1, 1], tip[:, 2] - tip[-1, 2])
    moving, away = np.flatnonzero(from_start > MOVING_M), np.flatnonzero(from_end > MOVING_M)
    if not len(moving):  # the rod never moves: no push, no rests to tell apart
        start = stop = float(tip[-1, 0])
    else:
        start = float(tip[np.flatnonzero(from_start[: moving[0]] <= ONSET_M)[-1], 0])
        settled = np.flatnonzero(from_end[away[-1] :] <= ONSET_M)
        stop = float(tip[away[-1] + settled[0], 0]) if len(settled) else float(tip[-1, 0])
    before = obj[:, 0] < start
    yaw = float(np.median(obj[before, 3])) if before.any() else float(obj[0, 3])
    live = ~held_samples(ft)
    first = live & (ft[:, 0] < start)
    duration = max(start - float(ft[first, 0][0]), 0.0) if first.any() else 0.0
    _, wrench = _rest_wrench(ft, first)
    end_duration, end_wrench = _rest_wrench(ft, live & (ft[:, 0] > stop))
    noise = sample_noise(ft[first, 1:3]).mean() if first.sum() >= REST_NOISE_MIN_SAMPLES else math.nan
    return FTRest(
        duration, int(first.sum()), wrench, end_duration, end_wrench, face_angle_rad + yaw, float(noise)
    )


def sample_noise(a: np.ndarray) -> np.ndarray:
    """Per column, the std of a signal's sample-to-sample noise: 1.4826 × the median absolute
    deviation of its first differences, / √2. Neither a step, a spike nor a slow rise (the force
    building up as the rod starts, inside the rest's last 0.1 mm) inflates it, as they would a
    plain or median-based std of the values."""
    d = np.diff(np.asarray(a, float), axis=0)
    return 1.4826 * np.median(np.abs(d - np.median(d, axis=0)), axis=0) / math.sqrt(2)


def is_contact_force(force_xy, inward_normal_rad: float, rod_friction: float, contact_force_n: float) -> bool:
    """True if a force on the object (N, robot frame) can be the rod's contact at rest: no force
    (at most contact_force_n), or a push into the face within the rod–face friction cone
    (half-angle atan(rod_friction)) about the inward normal. A rod cannot pull, nor push
    sideways outside that cone."""
    fx, fy = (float(v) for v in force_xy)
    if not math.isfinite(fx) or not math.isfinite(fy):
        return False
    if math.hypot(fx, fy) <= contact_force_n:
        return True
    off_normal = math.remainder(math.atan2(fy, fx) - inward_normal_rad, 2 * math.pi)
    return abs(off_normal) <= math.atan(rod_friction)


def ft_offset(rest: FTRest, rod_friction: float, contact_force_n: float, min_rest_s: float) -> np.ndarray:
    """The F/T sensor's offset in the first rest, to remove from a recording: (3,) [fx, fy, τz],
    N and N·m, store sign; NaN if that rest holds no sample.

    The reading at rest is the offset plus the rod's contact force, and the rod, stopped by the
    collection script at the contact computed from the tracked pose, can stop a fraction of a
    millimetre inside the face and press on it (a preload, held by the plate's static friction on
    the table). After the push the rod stops and the plate slides on, off the rod: the last rest
    reads the offset alone, unless the plate stopped against the rod (a slow push, a notch of the
    outline), which leaves a contact force there too. So, in order:

    1. the last rest's reading, if it lasts min_rest_s and LAST_REST_MIN_S, is no contact force
       itself (none, or one no contact can exert) and what it leaves of the first rest is a
       contact force (is_contact_force): the offset held through the push, any preload stays;
    2. nothing, if the first rest's reading is itself a contact force: it is a preload (or no
       force at all), a real force on the object;
    3. the first rest's reading, which no contact can exert: the offset, changed by the end of
       the recording (the sensor's reading can step when the rod stops hard).
    """
    if rest.n_samples == 0:
        return np.full(3, np.nan)
    normal = rest.inward_normal_rad
    end = rest.end_wrench
    if rest.end_duration_s >= max(min_rest_s, LAST_REST_MIN_S) and np.isfinite(end).all():
        end_is_offset = math.hypot(*end[:2]) <= contact_force_n or not is_contact_force(
            end[:2], normal, rod_friction, contact_force_n
        )
        if end_is_offset and is_contact_force(
            rest.wrench[:2] - end[:2], normal, rod_friction, contact_force_n
        ):
            return np.asarray(end, float)
    if is_contact_force(rest.wrench[:2], normal, rod_friction, contact_force_n):
        return np.zeros(3)
    return np.asarray(rest.wrench, float)


def remove_ft_offset(ft: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """ft_wrench rows [t, fx, fy, τz] with `offset` (3,) subtracted from every sample (a copy)."""
    out = np.array(ft, dtype=np.float64)
    out[:, 1:] -= np.asarray(offset, float)
    return out


def held_samples(ft: np.ndarray) -> np.ndarray:
    """(n,) bool: F/T samples whose [fx, fy, τz] equals a neighbour's exactly (a held reading).

    A live sensor's noise makes an exact repeat of all three channels rare; the driver's first
    readings after zeroing, and a dropout, show as runs of one held value.
    """
    values = np.asarray(ft, float)[:, 1:]
    same = np.all(np.diff(values, axis=0) == 0, axis=1)
    return np.r_[same, False] | np.r_[False, same]


def ft_repeat_fraction(ft: np.ndarray) -> float:
    """Share of F/T samples that repeat their predecessor's [fx, fy, τz] exactly.

    A live sensor's noise makes an exact repeat of all three channels rare (on the real sample's
    live streams at most 9 %, in one short dropout); a stream whose driver kept publishing one
    held reading repeats nearly every sample (98-99 % in the real sample's ABS files).
    """
    values = np.asarray(ft, float)[:, 1:]
    if len(values) < 2:
        return 0.0
    return float(np.mean(np.all(np.diff(values, axis=0) == 0, axis=1)))
