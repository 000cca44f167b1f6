"""Evidence for the ingest's rejections: for each file the reader refused, a measured quantity
other than the one its rule thresholds, so that this check can disagree with the reader.

The reader's rules threshold one number each (ingest.judge_push); the corroborations here read
the file's raw streams again and measure something else that must hold if the reason is true:

- ft_frozen (the reader: the share of F/T samples repeating their predecessor): while the F/T
  holds its most common reading, the **plate moves** (a point of its outline, tracked pose, mm).
  A plate sliding on a surface is driven by a force that starts, changes and stops with it; a
  live sensor cannot read one constant wrench through that.
- no_rest (the reader: the F/T time before the rod's first 0.1 mm): the rod's **speed onset**
  (tip_pose, first sample faster than streams.MOVING_SHARE of the named push speed) precedes
  the F/T's first live sample by less than the shortest rest, and **it matters**: the F/T
  offsets measured in the same surface × shape's files that do have a rest reach at least
  OFFSET_SHARE of the friction force μMg (their 90th percentile), so a push without a rest
  carries an unknown offset of that size.
- lost_contact (the reader: the force at or below its contact level): **kinematics**, the rod's
  centre farther than the first-contact tolerance (IngestSettings.max_contact_gap_m) from the
  object's outline (mcube.geometry, moved by the tracked pose) in more than
  max_contact_loss_fraction of the push proper: the rod slid off the face or left it.
- force_sign (the reader: the mean force along the rod's motion after its offset removal): the
  rod **still pulls** with the reading of each rest (before and after the push) removed, so no
  choice of the offset turns it into a push.

Any other status has no corroboration defined: it is not justified (never assumed). The object's
geometry is used here, in a check; never in features.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..physics import G
from ..signals import pusher_speed_mps, rotate
from . import geometry as geo
from .files import PushFile, find_push_files
from .ingest import listed_friction
from .protocol import MCubeFormatError, parse_name
from .streams import (
    MOVING_M,
    MOVING_SHARE,
    StreamTooShort,
    TrackerJump,
    ft_rest,
    held_samples,
    push_phase,
    push_proper,
    resample,
)
from .tool import remove_tool_inertia

#: an F/T offset counts for a push's mass once it reaches this share of the friction force μMg:
#: the steady force over μg is the mass, so the share is the mass error it leaves, here the
#: 10 % mass target (issue 30)
OFFSET_SHARE = 0.1
#: the offsets of a set are judged at this quantile: a push without a rest may carry any of them
OFFSET_QUANTILE = 0.9
#: the held reading must fill at least this share of its span to be "one value"
HELD_SHARE_MIN = 0.5
#: the statuses with a corroboration
CORROBORATED = ("ft_frozen", "no_rest", "lost_contact", "force_sign")
COLUMNS = [
    "path",
    "surface",
    "shape",
    "status",
    "justified",
    "evidence",
    "held_share",
    "n_readings",
    "held_span_s",
    "plate_motion_mm",
    "rod_travel_mm",
    "rest_before_onset_s",
    "set_offset_n",
    "friction_force_n",
    "off_face_fraction",
    "max_face_gap_mm",
    "plate_travel_mm",
    "force_along_first_rest_n",
    "force_along_last_rest_n",
]


def outline_gap_m(x_m: np.ndarray, y_m: np.ndarray, outline: np.ndarray, radius_m: float) -> np.ndarray:
    """(n,) distance from points (object frame, m) to a closed outline ((k, 2), m), less the rod
    radius: about 0 for a rod touching the object, growing as it leaves it."""
    p = np.column_stack([x_m, y_m])[:, None, :]
    a, d = outline[None], (np.roll(outline, -1, axis=0) - outline)[None]
    t = np.clip(((p - a) * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
    nearest = a + t[..., None] * d
    return np.hypot(*(p - nearest).transpose(2, 0, 1)).min(axis=1) - radius_m


def _outline_points(outline: np.ndarray, pose: np.ndarray) -> np.ndarray:
    x, y = rotate(outline[:, 0], outline[:, 1], pose[3])
    return np.column_stack([x + pose[1], y + pose[2]])


def frozen_evidence(streams: dict[str, np.ndarray], outline: np.ndarray) -> dict:
    """The plate's motion while the F/T holds its most common reading.

    streams : cleaned raw tip_pose, object_pose, ft_wrench rows [t, ...] (ingest.read_streams).
    outline : (k, 2) the object's outline, object frame, m.

    Returns held_share (the reading's share of the F/T samples in its span), n_readings (distinct
    readings in that span), held_span_s, plate_motion_mm (the largest displacement of a point of
    the outline from its place at the span's start, tracked pose), rod_travel_mm, justified.
    """
    ft, obj, tip = streams["ft_wrench"], streams["object_pose"], streams["tip_pose"]
    if not len(ft):
        return {"held_share": 0.0, "n_readings": 0, "justified": False}
    values, inverse, counts = np.unique(ft[:, 1:], axis=0, return_inverse=True, return_counts=True)
    held = np.flatnonzero(inverse.ravel() == int(np.argmax(counts)))
    t0, t1 = float(ft[held[0], 0]), float(ft[held[-1], 0])
    span = (ft[:, 0] >= t0) & (ft[:, 0] <= t1)
    poses = obj[(obj[:, 0] >= t0) & (obj[:, 0] <= t1)]
    motion = 0.0
    if len(poses):
        start = _outline_points(outline, poses[0])
        motion = max(float(np.hypot(*(_outline_points(outline, p) - start).T).max()) for p in poses)
    rod = tip[(tip[:, 0] >= t0) & (tip[:, 0] <= t1)]
    travel = float(np.hypot(rod[:, 1] - rod[0, 1], rod[:, 2] - rod[0, 2]).max()) if len(rod) else 0.0
    share = len(held) / int(span.sum())
    return {
        "held_share": share,
        "n_readings": len(np.unique(ft[span, 1:], axis=0)),
        "held_span_s": t1 - t0,
        "plate_motion_mm": 1000 * motion,
        "rod_travel_mm": 1000 * travel,
        "justified": bool(share >= HELD_SHARE_MIN and motion >= MOVING_M),
    }


def speed_onset_s(tip: np.ndarray, speed_mps: float, rate_hz: float) -> float:
    """The time (tip clock, s) the rod first moves faster than MOVING_SHARE of speed_mps, its
    positions interpolated onto a uniform grid at rate_hz; NaN if it never does."""
    t = np.arange(tip[0, 0], tip[-1, 0], 1.0 / rate_hz)
    if len(t) < 3:
        return math.nan
    x, y = np.interp(t, tip[:, 0], tip[:, 1]), np.interp(t, tip[:, 0], tip[:, 2])
    fast = np.flatnonzero(pusher_speed_mps(t, x, y) > MOVING_SHARE * speed_mps)
    return float(t[fast[0]]) if len(fast) else math.nan


def no_rest_evidence(
    streams: dict[str, np.ndarray],
    speed_mps: float,
    set_offsets_n: np.ndarray,
    friction_force_n: float,
    min_rest_s: float,
    rate_hz: float,
) -> dict:
    """Whether the F/T saw the rod at rest, and what an unmeasured offset could be.

    set_offsets_n : the F/T offsets (N, in-plane) the reader measured in the same surface ×
        shape's files with a rest. friction_force_n : μMg of the object on the surface, N.

    Returns rest_before_onset_s (the rod's speed onset less the F/T's first live sample, s; <= 0:
    the F/T starts after the rod moves), set_offset_n (the OFFSET_QUANTILE of set_offsets_n),
    friction_force_n, justified (that rest shorter than min_rest_s and that offset at least
    OFFSET_SHARE × friction_force_n; False without a measured offset in the set).
    """
    ft = streams["ft_wrench"]
    live = ft[~held_samples(ft)]
    onset = speed_onset_s(streams["tip_pose"], speed_mps, rate_hz)
    rest = onset - float(live[0, 0]) if len(live) else -math.inf
    offsets = np.asarray(set_offsets_n, float)
    offsets = offsets[np.isfinite(offsets)]
    size = float(np.quantile(offsets, OFFSET_QUANTILE)) if len(offsets) else math.nan
    return {
        "rest_before_onset_s": rest,
        "set_offset_n": size,
        "friction_force_n": friction_force_n,
        "justified": bool(rest < min_rest_s and size >= OFFSET_SHARE * friction_force_n),
    }


def _push(streams: dict[str, np.ndarray], rate_hz: float) -> dict[str, np.ndarray] | None:
    """The push phase of the streams resampled at rate_hz; None without one."""
    try:
        full, _ = resample(streams, rate_hz)
    except StreamTooShort:
        return None
    phase = push_phase(full["tip_x_m"], full["tip_y_m"])
    return None if phase is None else {k: v[phase] for k, v in full.items()}


def contact_evidence(recording: dict[str, np.ndarray], outline: np.ndarray, settings) -> dict:
    """Where the rod is against the object's outline in the push proper (streams.push_proper).

    recording : one push phase (store sample columns, robot frame). settings : IngestSettings.

    Returns off_face_fraction (the push proper's share with the rod's centre farther than
    max_contact_gap_m from the outline, beyond its radius), max_face_gap_mm, rod_travel_mm and
    plate_travel_mm (over the push proper), justified (off_face_fraction above
    max_contact_loss_fraction).
    """
    t, tx, ty = recording["t_s"], recording["tip_x_m"], recording["tip_y_m"]
    ox, oy = recording["object_x_m"], recording["object_y_m"]
    proper = push_proper(t, tx, ty, settings.stop_speed_share)
    px, py = rotate(tx - ox, ty - oy, -recording["object_yaw_rad"])
    gap = outline_gap_m(px[proper], py[proper], outline, settings.rod_radius_m)
    off = float(np.mean(gap > settings.max_contact_gap_m)) if len(gap) else math.nan
    k = np.flatnonzero(proper)
    return {
        "off_face_fraction": off,
        "max_face_gap_mm": 1000 * float(gap.max()) if len(gap) else math.nan,
        "rod_travel_mm": 1000 * float(np.hypot(np.diff(tx[k]), np.diff(ty[k])).sum()),
        "plate_travel_mm": 1000 * float(np.hypot(ox[k[-1]] - ox[k[0]], oy[k[-1]] - oy[k[0]])),
        "justified": bool(off > settings.max_contact_loss_fraction),
    }


def force_sign_evidence(
    streams: dict[str, np.ndarray], face_angle_rad: float, settings
) -> tuple[dict, dict[str, np.ndarray] | None]:
    """The mean force along the rod's motion over the push phase with each rest's F/T reading
    (streams.ft_rest: before the rod moves, after it stops) removed, N (NaN: no such rest).

    Returns (numbers with justified: every finite one <= 0 and at least one finite, the push
    phase as read with nothing removed, or None).
    """
    from .ingest import force_along_motion_n  # the reader's own measure of the sign

    rest = ft_rest(streams, face_angle_rad)
    along = {}
    for name, reading in (("first", rest.wrench), ("last", rest.end_wrench)):
        if not np.isfinite(reading).all():
            along[name] = math.nan
            continue
        ft = streams["ft_wrench"].copy()
        ft[:, 1:] -= reading
        ft = remove_tool_inertia(ft, streams["tip_pose"], settings.tool_mass_kg)
        recording = _push({**streams, "ft_wrench": ft}, settings.rate_hz)
        along[name] = force_along_motion_n(recording) if recording is not None else math.nan
    finite = [v for v in along.values() if math.isfinite(v)]
    numbers = {
        "force_along_first_rest_n": along["first"],
        "force_along_last_rest_n": along["last"],
        "justified": bool(finite) and all(v <= 0 for v in finite),
    }
    return numbers, _push(streams, settings.rate_hz)


def _text(status: str, n: dict) -> str:
    """The evidence in words, with its numbers."""
    if status == "ft_frozen":
        return (
            f"the F/T holds one reading in {n['held_share']:.0%} of its samples over "
            f"{n['held_span_s']:.2f} s "
            f"({n['n_readings']} distinct readings) while the plate moves {n['plate_motion_mm']:.1f} mm "
            f"and the rod {n['rod_travel_mm']:.1f} mm"
        )
    if status == "no_rest":
        rest = n["rest_before_onset_s"]
        when = (
            f"the F/T's first live sample comes {-1000 * rest:.1f} ms after the rod's speed onset"
            if rest <= 0
            else f"the F/T's live samples start {1000 * rest:.1f} ms before the rod's speed onset"
        )
        return (
            f"{when}; this set's rests show offsets up to {n['set_offset_n']:.2f} N "
            f"({OFFSET_QUANTILE:.0%} quantile) against μMg {n['friction_force_n']:.2f} N"
        )
    if status == "lost_contact":
        return (
            f"the rod is off the object's outline in {n['off_face_fraction']:.0%} of the push proper "
            f"(up to {n['max_face_gap_mm']:.1f} mm away); the plate travels {n['plate_travel_mm']:.1f} mm "
            f"while the rod travels {n['rod_travel_mm']:.1f} mm"
        )
    if status == "force_sign":
        return (
            f"mean force along the rod's motion {n['force_along_first_rest_n']:.3f} N with the first rest's "
            f"reading removed, {n['force_along_last_rest_n']:.3f} N with the last rest's"
        )
    return f"no corroboration defined for status {status}"


def corroborate(
    entry: PushFile, status: str, spec: geo.ObjectSpec, friction: float, set_offsets_n, settings
) -> dict:
    """The evidence row (COLUMNS, without path, surface, shape) of one file the reader rejected
    with `status`.

    friction : the surface's μ (mid of its listed range). set_offsets_n : the reader's F/T offsets
    (N) in the same surface × shape's files with a rest. settings : ingest.IngestSettings.
    """
    from .ingest import read_streams, targets  # ingest imports nothing of this module

    row = {"status": status, "justified": False}
    if status not in CORROBORATED:
        return row | {"evidence": _text(status, {})}
    info = parse_name(entry.label)
    try:
        streams, _ = read_streams(entry, info["speed_mmps"])
    except (MCubeFormatError, TrackerJump) as err:
        return row | {"evidence": f"the raw file cannot be read again: {err}"}
    outline = geo.outline(spec)
    numbers: dict = {}
    if status == "ft_frozen":
        numbers = frozen_evidence(streams, outline)
    elif status == "no_rest":
        numbers = no_rest_evidence(
            streams,
            info["speed_mmps"] / 1000.0,
            set_offsets_n,
            friction * spec.mass_kg * G,
            settings.ft_offset_min_rest_s,
            settings.rate_hz,
        )
    elif status == "force_sign":
        face = targets(spec, info["side"], info["s"])["face_angle_rad"]
        numbers, _ = force_sign_evidence(streams, face, settings)
    recording = _push(streams, settings.rate_hz)
    if recording is not None:
        contact = contact_evidence(recording, outline, settings)
        if status == "lost_contact":
            numbers = contact
        else:  # where the rod is, for every rejection: a no_rest push can also have slid off
            numbers |= {k: v for k, v in contact.items() if k != "justified" and k not in numbers}
    justified = bool(numbers.pop("justified", False))
    try:
        text = _text(status, numbers)
    except KeyError:  # the streams held too little to measure it (an empty F/T, no push phase)
        text = f"the evidence for {status} could not be measured from the streams"
    off = numbers.get("off_face_fraction", math.nan)
    if status != "lost_contact" and off > settings.max_contact_loss_fraction:
        text += f"; besides, the rod is off the object's outline in {off:.0%} of the push proper"
    return row | numbers | {"justified": justified, "evidence": text}


def corroborate_files(
    root,
    checks: pd.DataFrame,
    skipped: pd.DataFrame,
    settings,
    objects_csv=geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv=None,
) -> pd.DataFrame:
    """One evidence row (COLUMNS) per file of an M-Cube copy at root that the reader rejected:
    the check table's rows of a status other than ok, and the files skipped before the store
    (no corroboration defined: not justified).

    checks, skipped : the ingest's tables (ingest.CHECK_COLUMNS, SKIP_COLUMNS), paths as the
    ingest of the same root wrote them. settings : ingest.IngestSettings.
    """
    from .ingest import DEFAULT_SURFACES_CSV, load_surfaces

    objects = geo.load_objects(objects_csv)
    frictions = load_surfaces(surfaces_csv or DEFAULT_SURFACES_CSV)
    entries = {e.label: e for e in find_push_files(root)}
    rested = ~checks["status"].isin(["no_rest", "ft_frozen"])
    rows = []
    for check in checks[checks["status"] != "ok"].to_dict("records"):
        entry = entries.get(check["path"])
        where = {"path": check["path"], "surface": check["surface"], "shape": check["shape"]}
        if entry is None:
            rows.append(where | {"status": check["status"], "justified": False, "evidence": "file not found"})
            continue
        same = rested & (checks["surface"] == check["surface"]) & (checks["shape"] == check["shape"])
        offsets = checks.loc[same, "ft_offset_n"].to_numpy(float)
        friction = listed_friction(frictions[check["surface"]])
        spec = objects[check["shape"]]
        rows.append(where | corroborate(entry, check["status"], spec, friction, offsets, settings))
    for skip in skipped.to_dict("records"):
        rows.append(
            {"path": skip["path"], "surface": skip["surface"], "shape": skip["shape"]}
            | {"status": skip["category"], "justified": False, "evidence": _text(skip["category"], {})}
        )
    out = pd.DataFrame(rows, columns=COLUMNS)
    out["justified"] = out["justified"].astype(bool)
    return out
