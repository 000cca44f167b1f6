"""M-Cube files -> the push store, with a self-check on data that no convention error passes.

For every file: parse its name, read and clean the three streams, undo tracker flips, turn the
wrench into the store's sign, resample onto one time base, cut the push phase (the rod moving),
and check the push against the conventions it was read with:

(a) the **first-contact gap**: where the rod's centre is at the start of the push against where
    the file name and the outline put it (the contact point plus one rod radius along the
    outward normal, moved by the tracked pose). Millimetres if the side numbering, the outline
    and the pose agree; centimetres if one of them is wrong.
(b) the **sign**: the force on the object must, on average over the push, have a positive
    component along the rod's motion.

Before resampling, the F/T reading in the rest before the rod moves is measured (streams.ft_rest):
a sensor offset is subtracted from the whole recording, a contact preload (the rod pressing on the
face) is kept as the real force it is (streams.ft_offset). A recording whose rest is too short to
measure it (no_rest) or whose F/T stream is frozen on one held reading (ft_frozen) is flagged.
Then the inertial force of the tool below the F/T sensor is removed (tool.py,
IngestSettings.tool_mass_kg).

A file that fails gets its own status (contact_gap, force_sign) and a reason. If the median gap
of a surface × shape exceeds the limit, or most of its files pushed within 60° of the face normal
fail the sign check (steeper pushes carry too little force along the motion to vote), the ingest
stops with a ConventionError naming the convention that is wrong: one bad file is data, a whole
object failing is a reader that does not follow the dataset.

Stored per push (dataset "mcube"; store.py): the push phase only, t_s from 0 at its start and
t0_s that start in epoch seconds; targets M, Izz from the objects table and r = CoM - contact in
the face frame (geometry); face_angle_rad the inward normal in the tracked frame.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..features import FeatureSettings
from ..signals import rotate
from ..store import PUSH_COLUMNS, SAMPLE_COLUMNS, PushStore, from_recordings, merge_stores
from . import geometry as geo
from .files import PushFile, deduplicate, find_push_files, read_push_file
from .protocol import (
    GROUP_ID_STRIDE,
    GROUPS,
    ROD_RADIUS_M,
    SHAPES,
    SURFACES,
    MCubeFormatError,
    is_accelerating,
    parse_name,
    push_seed,
    shard_groups,
)
from .streams import (
    ARRAYS,
    FTRest,
    StreamTooShort,
    TrackerJump,
    clean_stream,
    ft_offset,
    ft_repeat_fraction,
    ft_rest,
    push_phase,
    push_proper,
    remove_ft_offset,
    repair_yaw,
    resample,
    store_wrench,
)
from .tool import remove_tool_inertia

log = logging.getLogger(__name__)

DATASET = "mcube"
DEFAULT_SURFACES_CSV = geo.DATA / "mcube_surfaces.csv"
SOURCE = (
    "Yu, Bauza, Fazeli, Rodriguez, More than a Million Ways to Be Pushed (IROS 2016), "
    "MIT M-Cube planar pushing dataset"
)
#: the stand-in's record of the engine each file was simulated in (file name, engine), at the
#: copy's root: a real copy has none, and its pushes' engine is "" (store.PUSH_COLUMNS)
ENGINES_CSV = "engines.csv"
#: columns of the per-file check table
CHECK_COLUMNS = [
    "push_id",
    "path",
    "surface",
    "shape",
    "angle_rad",
    "status",
    "gap_m",
    "force_along_n",
    "flips",
    "rest_s",
    "ft_rest_n",
    "ft_offset_n",
    "ft_repeat_fraction",
    "contact_level_n",
    "contact_lost_fraction",
    "reason",
]
SKIP_COLUMNS = ["path", "surface", "shape", "category", "reason"]
#: pushes at most this far from the face normal (rad; the dataset's 0, ±20°, ±40°, ±60°) vote on
#: the wrench sign convention: the force's share along the rod's motion is at least cos 60° = 0.5
#: even on a frictionless face. Steeper pushes (±80°) slide along the face with ~cos 80° ≈ 0.17
#: of their force along it, which an F/T offset can turn; they are still judged one by one.
SIGN_VOTE_MAX_ANGLE_RAD = math.radians(60) + 1e-3


class ConventionError(RuntimeError):
    """Most files of a surface × shape contradict a reading convention; the message names it."""


@dataclass(frozen=True)
class IngestSettings:
    """How files are read and judged (config `mcube` and `signals`).

    rate_hz : common uniform sample rate of the resampled streams, Hz.
    constant_speed_only : skip accelerating pushes (a != 0 or v = -1), counted as "accelerating".
    savgol_window_s, savgol_polyorder, windows, start_windows : signals.savgol_window_s and
        savgol_polyorder, features.windows and features.physics.start_windows; a push phase of
        fewer samples than the features need at rate_hz (features.FeatureSettings.min_samples)
        gets status "too_short" (min_samples).
    contact_force_n : the F/T force (N) at or below which a rest reads no force (streams.ft_offset;
        config signals.contact_force_n).
    contact_level_n, contact_noise_factor, stop_speed_share, max_contact_loss_fraction : a push
        whose force stays at or below its contact level (`contact_level`: contact_level_n, N,
        or contact_noise_factor × its rest's F/T noise if that is higher) in more than
        max_contact_loss_fraction of its push proper (streams.push_proper: from the rod's motion
        onset to its stop, which begins where its speed falls below stop_speed_share of its
        plateau) gets status "lost_contact"; one whose mean force there stays at its contact
        level, "no_contact".
    max_contact_gap_m : a push whose first-contact gap exceeds this gets status "contact_gap";
        a surface × shape whose median gap exceeds it stops the ingest.
    rod_radius_m : the pusher rod's radius, m.
    ft_offset_min_rest_s : shortest rest (F/T time before the rod moves, s) in which the F/T
        offset is measured; a push with a shorter rest gets status "no_rest". 0 accepts any rest:
        a push with no F/T sample before the rod moves is then read with nothing removed.
    rod_friction : rod–face friction coefficient: a rest force within atan(rod_friction) of the
        inward normal can be the rod pressing on the face (a preload) and is kept, any other is
        removed as the sensor's offset (streams.is_preload).
    max_ft_repeat_fraction : a push whose F/T samples repeat their predecessor exactly in more
        than this share gets status "ft_frozen" (streams.ft_repeat_fraction).
    tool_mass_kg : the mass of the tool hanging below the F/T sensor (the rod and its mount),
        kg: its inertial force tool_mass_kg × a_rod is removed from the F/T's fx, fy before
        anything else reads them (tool.remove_tool_inertia); 0 removes nothing.
    """

    rate_hz: float = 100.0
    constant_speed_only: bool = True
    savgol_window_s: float = 0.1
    contact_force_n: float = 0.05
    contact_level_n: float = 0.15
    contact_noise_factor: float = 3.0
    stop_speed_share: float = 0.9
    max_contact_loss_fraction: float = 0.05
    max_contact_gap_m: float = 0.005
    rod_radius_m: float = ROD_RADIUS_M
    ft_offset_min_rest_s: float = 0.01
    rod_friction: float = 0.25
    max_ft_repeat_fraction: float = 0.5
    tool_mass_kg: float = 0.0
    start_windows: int = 4
    windows: int = 3
    savgol_polyorder: int = 2

    def frozen(self, repeat_fraction: float) -> bool:
        """Whether an F/T stream whose samples repeat their predecessor in this share is frozen."""
        return repeat_fraction > self.max_ft_repeat_fraction

    @property
    def min_samples(self) -> int:
        # a store's usable push must also serve the features: an 11-sample push (a 0.4 m/s
        # pybullet plate in sim_plates_dr) passed the 0.1 s window and stopped rule features.
        # The features' own rule, so the two cannot drift apart
        features = FeatureSettings(
            windows=self.windows,
            savgol_window_s=self.savgol_window_s,
            savgol_polyorder=self.savgol_polyorder,
            start_windows=self.start_windows,
        )
        return features.min_samples(self.rate_hz)


def load_surfaces(path: str | Path = DEFAULT_SURFACES_CSV) -> dict[str, tuple[float, float]]:
    """surface -> (friction_min, friction_max), the surface's dynamic friction range."""
    table = pd.read_csv(path, comment="#")
    missing = [c for c in ("surface", "friction_min", "friction_max") if c not in table]
    if missing:
        raise ValueError(f"surfaces table {path} lacks column(s) {missing}")
    bad = table.loc[~(table["friction_min"] <= table["friction_max"]), "surface"].tolist()
    if bad:
        raise ValueError(f"surfaces table {path}: friction_min > friction_max (or missing) for {bad}")
    return {str(r.surface): (float(r.friction_min), float(r.friction_max)) for r in table.itertuples()}


def listed_friction(friction_range: tuple[float, float]) -> float:
    """A surface's listed μ: the midpoint of its dynamic friction range (load_surfaces)."""
    return sum(friction_range) / 2


# ----------------------------------------------------------------------------- geometry of a push


def targets(spec: geo.ObjectSpec, side: int, s: float) -> dict[str, float]:
    """Ground truth and face geometry of a push at (side, s) of object `spec`.

    Returns
    -------
    dict rx_m, ry_m (r = CoM - contact point, face frame, m), face_angle_rad (inward normal in
    the tracked frame, rad) and start_m (geometry.lateral_offset, m).
    """
    contact = np.array(geo.contact_point(spec, side, s))
    face = geo.inward_normal_angle(spec, side, s)
    r = spec.com_m - contact
    rx, ry = rotate(r[0], r[1], -face)
    return {
        "rx_m": float(rx),
        "ry_m": float(ry),
        "face_angle_rad": face,
        "start_m": geo.lateral_offset(spec, side, s),
    }


def expected_rod_xy(recording: dict, k: int, spec: geo.ObjectSpec, side: int, s: float, radius_m: float):
    """Where the rod's centre should be at sample k, robot frame, m: the contact point of (side, s)
    plus one rod radius along the outward normal, moved by the tracked object pose at k."""
    contact, normal = geo.contact_and_normal(spec, side, s)
    x, y = contact + radius_m * normal
    yaw = float(recording["object_yaw_rad"][k])
    dx, dy = rotate(x, y, yaw)
    return np.array([recording["object_x_m"][k] + dx, recording["object_y_m"][k] + dy])


def contact_gap_m(recording: dict, spec: geo.ObjectSpec, side: int, s: float, radius_m: float) -> float:
    """The first-contact gap at sample 0 of a push phase: rod centre against expected_rod_xy, m."""
    tip = np.array([recording["tip_x_m"][0], recording["tip_y_m"][0]])
    return float(np.hypot(*(tip - expected_rod_xy(recording, 0, spec, side, s, radius_m))))


def force_along_motion_n(recording: dict) -> float:
    """Mean force on the object along the rod's overall motion over a push phase, N."""
    dx = recording["tip_x_m"][-1] - recording["tip_x_m"][0]
    dy = recording["tip_y_m"][-1] - recording["tip_y_m"][0]
    norm = math.hypot(dx, dy)
    if norm == 0:
        return math.nan
    return float(np.mean(recording["fx_n"] * dx / norm + recording["fy_n"] * dy / norm))


# ----------------------------------------------------------------------------- one file


class FileSkipped(Exception):
    """A file the ingest cannot turn into a push: its skip category (a store status) and reason."""

    def __init__(self, category: str, reason: str):
        super().__init__(reason)
        self.category, self.reason = category, reason


def read_streams(entry: PushFile, speed_mmps: float) -> tuple[dict[str, np.ndarray], int]:
    """The file's three streams cleaned, yaw repaired and the wrench in the store's sign; and the
    number of flipped tracker samples corrected."""
    arrays = read_push_file(entry.source)
    streams = {k: clean_stream(arrays[k]) for k in ARRAYS}
    obj = streams["object_pose"]
    repaired = repair_yaw(obj[:, 0], obj[:, 3], speed_mmps)
    obj[:, 3] = repaired.yaw_rad
    tip = streams["tip_pose"]
    tip[:, 3] = np.unwrap(tip[:, 3])
    streams["ft_wrench"][:, 1:] = store_wrench(streams["ft_wrench"][:, 1:])
    return streams, repaired.n_flips


def _row(entry: PushFile, info: dict, spec: geo.ObjectSpec, friction: tuple[float, float]) -> dict:
    geometry = targets(spec, info["side"], info["s"])
    accelerating = is_accelerating(info)
    return {
        "object": spec.shape,
        "shape": spec.kind,
        "surface": info["surface"],
        "friction": listed_friction(friction),
        "mass_kg": spec.mass_kg,
        "izz_kgm2": spec.izz_kgm2,
        "rx_m": geometry["rx_m"],
        "ry_m": geometry["ry_m"],
        "size_m": geo.characteristic_size(spec),
        "speed_mps": math.nan if accelerating else info["speed_mmps"] / 1000.0,
        "acc_mps2": info["acc_mmps2"] / 1000.0 if accelerating else 0.0,
        "start_m": geometry["start_m"],
        "end_m": math.nan,
        "push_angle_rad": info["angle_rad"],
        "face_angle_rad": geometry["face_angle_rad"],
        "seed": push_seed(entry.name),
    }


def file_engines(root) -> dict[str, str]:
    """File name -> the engine that simulated it, from ENGINES_CSV at root; {} where there is none
    (a real copy)."""
    path = Path(root) / ENGINES_CSV
    if not path.is_file():
        return {}
    table = pd.read_csv(path, dtype=str, keep_default_na=False)
    missing = [c for c in ("name", "engine") if c not in table]
    if missing:
        raise MCubeFormatError(f"{path}: lacks column(s) {missing}")
    return dict(zip(table["name"], table["engine"], strict=True))


def _empty_recording() -> dict[str, np.ndarray]:
    return {name: np.zeros(0) for name in SAMPLE_COLUMNS}


def read_push(entry: PushFile, objects, frictions, settings: IngestSettings):
    """(store row without push_id and dataset, recording, check) of one file, or raises FileSkipped.

    check: status, gap_m, force_along_n, flips, reason (see CHECK_COLUMNS).
    """
    if entry.error:
        raise FileSkipped("unreadable", f"{entry.label}: {entry.error}")
    try:
        info = parse_name(entry.label)
    except MCubeFormatError as err:
        raise FileSkipped("malformed_name", str(err)) from None
    if (info["surface"], info["shape"]) != (entry.surface, entry.shape):
        raise FileSkipped(
            "misplaced",
            f"{entry.label}: the name says {info['surface']}/{info['shape']} but the file lies under "
            f"{entry.surface}/{entry.shape}",
        )
    if info["shape"] not in objects or info["surface"] not in frictions:
        raise FileSkipped(
            "unknown_object", f"{entry.label}: no table row for {info['shape']} / {info['surface']}"
        )
    spec = objects[info["shape"]]
    if info["side"] >= geo.side_count(spec):
        raise FileSkipped(
            "malformed_name",
            f"{entry.label}: side {info['side']} but {spec.shape} has sides 0..{geo.side_count(spec) - 1}",
        )
    if is_accelerating(info) and settings.constant_speed_only:
        raise FileSkipped(
            "accelerating",
            f"{entry.label}: accelerating push (a={info['acc_mmps2']:.0f}, v={info['speed_mmps']:.0f})",
        )
    try:
        streams, flips = read_streams(entry, info["speed_mmps"])
    except MCubeFormatError as err:
        raise FileSkipped("unreadable", str(err)) from None
    except TrackerJump as err:
        raise FileSkipped("tracker_jump", f"{entry.label}: {err}") from None
    row = _row(entry, info, spec, frictions[info["surface"]])
    rest = ft_rest(streams, row["face_angle_rad"])
    repeats = ft_repeat_fraction(streams["ft_wrench"])
    offset = ft_offset(rest, settings.rod_friction, settings.contact_force_n, settings.ft_offset_min_rest_s)
    frozen = settings.frozen(repeats)
    if frozen:  # a frozen stream (ft_frozen) measures no offset: its rest's live samples are spikes
        offset = np.full(3, np.nan)
    if np.isfinite(offset).all():
        streams["ft_wrench"] = remove_ft_offset(streams["ft_wrench"], offset)
    # after the rests and the held readings are judged (a removal would break a held reading's
    # exact repeats; in the rests a_rod ≈ 0) and before anything reads the push
    streams["ft_wrench"] = remove_tool_inertia(
        streams["ft_wrench"], streams["tip_pose"], settings.tool_mass_kg
    )
    check = {
        "angle_rad": info["angle_rad"],
        "status": "ok",
        "gap_m": math.nan,
        "force_along_n": math.nan,
        "flips": flips,
        "rest_s": rest.duration_s,
        "ft_rest_n": math.nan if frozen else float(np.hypot(*rest.wrench[:2])),
        "ft_offset_n": float(np.hypot(*offset[:2])),
        "ft_repeat_fraction": repeats,
        "contact_level_n": math.nan,
        "contact_lost_fraction": math.nan,
        "reason": "",
    }
    try:
        full, start = resample(streams, settings.rate_hz)
    except StreamTooShort as err:
        starts = [streams[k][0, 0] for k in ARRAYS if len(streams[k])]
        row["t0_s"] = max(starts) if len(starts) == len(ARRAYS) else math.nan
        return _failed(row, check, "too_short", f"{entry.label}: {err}")
    phase = push_phase(full["tip_x_m"], full["tip_y_m"])
    if phase is None:
        row["t0_s"] = start
        return _failed(row, check, "no_motion", f"{entry.label}: the rod never moves 1 mm")
    recording = {k: v[phase] for k, v in full.items()}
    row["t0_s"] = start + float(recording["t_s"][0])
    recording["t_s"] = recording["t_s"] - recording["t_s"][0]
    if len(recording["t_s"]) < settings.min_samples:
        reason = (
            f"{entry.label}: push phase of {len(recording['t_s'])} samples, fewer than {settings.min_samples}"
        )
        return _failed(row, check, "too_short", reason)
    check.update(
        judge_push(recording, spec, info["side"], info["s"], settings, rest, check["ft_repeat_fraction"])
    )
    row["status"] = check["status"]
    return row, recording, check


def judge_push(
    recording: dict,
    spec: geo.ObjectSpec,
    side: int,
    s: float,
    settings: IngestSettings,
    rest: FTRest | None = None,
    repeat_fraction: float = 0.0,
) -> dict:
    """The self-check of one push phase: status, gap_m, force_along_n, contact_level_n,
    contact_lost_fraction and reason.

    In order: an F/T stream frozen on one reading (ft_frozen, from repeat_fraction), the
    first-contact gap (contact_gap), a rest too short to measure the F/T offset (no_rest, from
    `rest`; not judged if None), a rod that never pushes (no_contact), the force's sign
    (force_sign), contact lost in the push proper (lost_contact: the force at or below
    `contact_level` in more than max_contact_loss_fraction of streams.push_proper); else ok.
    """
    gap = contact_gap_m(recording, spec, side, s, settings.rod_radius_m)
    along = force_along_motion_n(recording)
    proper = push_proper(
        recording["t_s"], recording["tip_x_m"], recording["tip_y_m"], settings.stop_speed_share
    )
    force = np.hypot(recording["fx_n"], recording["fy_n"])[proper]
    level = contact_level(rest, settings)
    lost = float(np.mean(force <= level)) if len(force) else 1.0
    status, reason = "ok", ""
    if settings.frozen(repeat_fraction):
        status = "ft_frozen"
        reason = (
            f"the F/T reading repeats its previous sample exactly in {repeat_fraction:.0%} of the samples "
            f"(limit {settings.max_ft_repeat_fraction:.0%}): the sensor stream is frozen, no force measured"
        )
    elif gap > settings.max_contact_gap_m:
        status = "contact_gap"
        reason = (
            f"the rod starts {1000 * gap:.1f} mm from the named contact "
            f"(limit {1000 * settings.max_contact_gap_m:.1f} mm)"
        )
    elif rest is not None and rest.duration_s < settings.ft_offset_min_rest_s:
        status = "no_rest"
        reason = (
            f"the rod moves {rest.duration_s:.3f} s after the F/T stream starts, shorter than the "
            f"{settings.ft_offset_min_rest_s:.3f} s rest the F/T offset is measured in"
        )
    elif not (len(force) and force.mean() > level):
        status, reason = "no_contact", "the force stays at the contact level: the rod misses the object"
    elif not along > 0:
        status, reason = "force_sign", f"mean force along the rod's motion {along:.3f} N: it pulls the object"
    elif lost > settings.max_contact_loss_fraction:
        status, reason = (
            "lost_contact",
            f"force below contact level ({level:.2f} N) in {lost:.0%} of the push proper, the rod's "
            f"motion before its stop (limit {settings.max_contact_loss_fraction:.0%})",
        )
    return {
        "status": status,
        "gap_m": gap,
        "force_along_n": along,
        "contact_level_n": level,
        "contact_lost_fraction": lost,
        "reason": reason,
    }


def contact_level(rest: FTRest | None, settings: IngestSettings) -> float:
    """The F/T force (N) at or below which a push-proper sample counts as no contact.

    contact_level_n, the rig's reading with the arm moving and no contact (the robot's motion,
    not the sensor's rest noise, sets it: config/README.md), or contact_noise_factor × the
    rest's in-plane F/T noise (FTRest.noise_n) where that is higher: a zero force then reads
    below it in 99 % of its samples (factor 3, the in-plane noise's Rayleigh magnitude). A
    recording without a measurable rest is judged at contact_level_n.
    """
    noise = rest.noise_n if rest is not None else math.nan
    if not math.isfinite(noise):
        return settings.contact_level_n
    return max(settings.contact_level_n, settings.contact_noise_factor * noise)


def _failed(row: dict, check: dict, status: str, reason: str):
    row["status"] = status
    check.update(status=status, reason=reason)
    return row, _empty_recording(), check


# ----------------------------------------------------------------------------- a shard, the store


@dataclass
class IngestResult:
    """What one ingest produced besides the store.

    n_found : push files found (before duplicates are removed).
    checks : one row per file written to the store (CHECK_COLUMNS).
    skipped : one row per file not written (SKIP_COLUMNS): category malformed_name, misplaced,
        unknown_object, duplicate, accelerating, unreadable or tracker_jump, and the reason.
    groups : the self-check figures, one row per surface × shape (check_summary).
    """

    n_found: int
    checks: pd.DataFrame
    skipped: pd.DataFrame
    groups: pd.DataFrame = field(default_factory=pd.DataFrame)

    def skipped_counts(self) -> pd.DataFrame:
        """Skipped files per category: category, n_files."""
        return self.skipped.groupby("category").size().rename("n_files").reset_index()


def build_group(
    root,
    group: int,
    settings: IngestSettings,
    objects_csv: str | Path = geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path = DEFAULT_SURFACES_CSV,
    dataset: str = DATASET,
) -> tuple[PushStore, IngestResult]:
    """The push store of one surface × shape (protocol.GROUPS[group]) of an M-Cube copy at root.

    push_id = group × GROUP_ID_STRIDE + the file's rank among the group's files sorted by name,
    so ids are unique across groups and do not depend on which others exist. Raises
    ConventionError (see `convention_check`).

    dataset : the store's dataset name: mcube, or another for files in the dataset's format
        that are not the dataset (sim_plates, the plates simulated here), whose source says so.
    """
    surface, shape = GROUPS[group]
    objects = geo.load_objects(objects_csv)
    frictions = load_surfaces(surfaces_csv)
    engines = file_engines(root)
    found = find_push_files(root, [surface], [shape])
    kept, dropped = deduplicate(found)
    if len(kept) >= GROUP_ID_STRIDE:
        raise MCubeFormatError(
            f"{root}: {surface}/{shape} holds {len(kept)} pushes, more than {GROUP_ID_STRIDE - 1}"
        )
    skipped = [(d.label, surface, shape, "duplicate", f"duplicate of {k.label}") for d, k in dropped]
    rows, recordings, checks = [], [], []
    for rank, entry in enumerate(kept):
        try:
            row, recording, check = read_push(entry, objects, frictions, settings)
        except FileSkipped as skip:
            skipped.append((entry.label, surface, shape, skip.category, skip.reason))
            continue
        row["push_id"] = group * GROUP_ID_STRIDE + rank
        row["dataset"] = dataset
        row["engine"] = engines.get(entry.name, "")
        rows.append(row)
        recordings.append({k: v.astype(np.float32) for k, v in recording.items()})  # as stored
        checks.append(
            {"push_id": row["push_id"], "path": entry.label, "surface": surface, "shape": shape} | check
        )
    columns = [c for c in PUSH_COLUMNS if c not in ("offset", "n_samples")]
    kinds = {"i": "int64", "f": "float64", "s": object}
    pushes = pd.DataFrame(rows, columns=columns).astype({c: kinds[PUSH_COLUMNS[c]] for c in columns})
    source = SOURCE if dataset == DATASET else f"simulated in the format of: {SOURCE}"
    store = from_recordings(
        pushes, recordings, {"dataset": dataset, "source": source, "rate_hz": settings.rate_hz}
    )
    result = IngestResult(
        n_found=len(found),
        checks=pd.DataFrame(checks, columns=CHECK_COLUMNS),
        skipped=pd.DataFrame(skipped, columns=SKIP_COLUMNS),
    )
    result.groups = check_summary(result.checks, result.skipped, surface, shape)
    convention_check(result.groups, settings.max_contact_gap_m, root)
    return store, result


def build_shard(
    root,
    shard: int,
    n_shards: int,
    settings: IngestSettings,
    objects_csv: str | Path = geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path = DEFAULT_SURFACES_CSV,
    groups: list[int] | None = None,
    dataset: str = DATASET,
) -> tuple[PushStore, IngestResult]:
    """The push store of ingest shard `shard` of `n_shards` (protocol.shard_groups), or of the
    given group indices: its groups' stores merged, their results combined (dataset: as in
    build_group)."""
    stores, results = [], []
    for group in shard_groups(shard, n_shards) if groups is None else groups:
        store, result = build_group(root, group, settings, objects_csv, surfaces_csv, dataset)
        stores.append(store)
        results.append(result)
    return merge_stores(stores), combine_results(results)


def check_summary(checks: pd.DataFrame, skipped: pd.DataFrame, surface: str, shape: str) -> pd.DataFrame:
    """One row for a surface × shape: files read, the gap and sign figures, flips, exclusions.

    Columns: surface, shape, n_files (written to the store), n_ok, n_checked (with a push
    phase), median_gap_mm, max_gap_mm, n_contact_gap, n_force_sign, share_force_sign,
    n_sign_votes and n_sign_against (the checked files that vote on the sign convention and
    those of them failing it: `sign_voters`), n_ft_frozen, n_no_rest, median_ft_offset_n,
    max_ft_offset_n (the F/T offset removed, N, over the files it was measured in),
    n_files_flipped, n_flips, n_tracker_jump (skipped), n_skipped.
    """
    checked = checks[np.isfinite(checks["gap_m"].to_numpy(float))]
    n_checked = len(checked)
    n_sign = int((checks["status"] == "force_sign").sum())
    voters = checked[sign_voters(checked)]
    # a check table written before the F/T offset was measured has no ft_offset_n
    offsets = checks.get("ft_offset_n", pd.Series(dtype=float)).astype(float)
    row = {
        "surface": surface,
        "shape": shape,
        "n_files": len(checks),
        "n_ok": int((checks["status"] == "ok").sum()),
        "n_checked": n_checked,
        "median_gap_mm": 1000 * float(checked["gap_m"].median()) if n_checked else math.nan,
        "max_gap_mm": 1000 * float(checked["gap_m"].max()) if n_checked else math.nan,
        "n_contact_gap": int((checks["status"] == "contact_gap").sum()),
        "n_force_sign": n_sign,
        "share_force_sign": n_sign / n_checked if n_checked else math.nan,
        "n_sign_votes": len(voters),
        "n_sign_against": int((voters["status"] == "force_sign").sum()),
        "n_ft_frozen": int((checks["status"] == "ft_frozen").sum()),
        "n_no_rest": int((checks["status"] == "no_rest").sum()),
        "median_ft_offset_n": float(offsets.median()) if offsets.notna().any() else math.nan,
        "max_ft_offset_n": float(offsets.max()) if offsets.notna().any() else math.nan,
        "n_files_flipped": int((checks["flips"] > 0).sum()),
        "n_flips": int(checks["flips"].sum()),
        "n_tracker_jump": int((skipped["category"] == "tracker_jump").sum()),
        "n_skipped": len(skipped),
    }
    return pd.DataFrame([row])


def sign_voters(checked: pd.DataFrame) -> np.ndarray:
    """Which checked files vote on the wrench sign convention: those pushed within
    SIGN_VOTE_MAX_ANGLE_RAD of the face normal, or all of them if none is (or the table,
    written before the push angle was kept, has no angle_rad)."""
    angle = checked.get("angle_rad", pd.Series(np.nan, index=checked.index)).to_numpy(float)
    near = np.abs(angle) <= SIGN_VOTE_MAX_ANGLE_RAD
    return near if near.any() else np.ones(len(checked), bool)


def convention_check(groups: pd.DataFrame, max_gap_m: float, root) -> None:
    """Stop if a whole surface × shape contradicts a convention of the reader.

    Raises
    ------
    ConventionError naming the surface × shape, the figure and the convention: a median
    first-contact gap above max_gap_m (the side numbering / outline of that shape in
    mcube.geometry, or the pose frame), or most of the files that vote on the sign
    (`sign_voters`) failing it (the ft_wrench sign in mcube.streams).
    """
    problems = []
    for g in groups.itertuples():
        where = f"{g.surface}/{g.shape}"
        if g.n_checked and g.median_gap_mm > 1000 * max_gap_m:
            problems.append(
                f"{where}: median first-contact gap {g.median_gap_mm:.1f} mm over {g.n_checked} files "
                f"(limit {1000 * max_gap_m:.1f} mm): the rod does not start where the file names put "
                f"it, so the outline or side numbering of {g.shape} (pushinertia.mcube.geometry) or "
                "the tracked frame does not match the data"
            )
        if g.n_sign_votes and g.n_sign_against > g.n_sign_votes / 2:
            problems.append(
                f"{where}: {g.n_sign_against} of {g.n_sign_votes} files pushed within "
                f"{math.degrees(SIGN_VOTE_MAX_ANGLE_RAD):.0f}° of the face normal push with the force "
                "against the rod's motion: the ft_wrench sign convention "
                "(pushinertia.mcube.streams.FT_TO_STORE_SIGN: ft_wrench is the object's force on the "
                "rod) does not match the data"
            )
    if problems:
        raise ConventionError(
            f"M-Cube ingest of {root} stopped, a reading convention is wrong: " + "; ".join(problems)
        )


def build_store(
    root,
    settings: IngestSettings | None = None,
    objects_csv: str | Path = geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path = DEFAULT_SURFACES_CSV,
    surfaces=None,
    shapes=None,
) -> tuple[PushStore, IngestResult]:
    """The push store of every surface × shape (or the named subsets) of an M-Cube copy, in memory.

    The workflow ingests shard by shard (`build_shard`) and merges on disk; this is the same for
    a small copy. Raises MCubeFormatError naming the root if it holds no usable push.
    """
    unknown = sorted(set(surfaces or ()) - set(SURFACES)) + sorted(set(shapes or ()) - set(SHAPES))
    if unknown:
        raise ValueError(f"unknown M-Cube surface(s)/shape(s) {unknown}; known: {SURFACES}, {SHAPES}")
    groups = [
        k
        for k, (surface, shape) in enumerate(GROUPS)
        if (not surfaces or surface in surfaces) and (not shapes or shape in shapes)
    ]
    store, result = build_shard(root, 0, 1, settings or IngestSettings(), objects_csv, surfaces_csv, groups)
    require_usable(result, root)
    return store, result


def combine_results(results: list[IngestResult]) -> IngestResult:
    """One IngestResult of several shards' (checks, skipped and groups concatenated)."""
    if not results:
        return IngestResult(0, pd.DataFrame(columns=CHECK_COLUMNS), pd.DataFrame(columns=SKIP_COLUMNS))
    return IngestResult(
        n_found=sum(r.n_found for r in results),
        checks=pd.concat([r.checks for r in results], ignore_index=True),
        skipped=pd.concat([r.skipped for r in results], ignore_index=True),
        groups=pd.concat([r.groups for r in results], ignore_index=True),
    )


def require_usable(result: IngestResult, root) -> None:
    """Raise MCubeFormatError naming the root if no push has status ok, saying why per cause."""
    if (result.checks["status"] == "ok").any():
        return
    why = [f"{c}: {n}" for c, n in sorted(result.skipped["category"].value_counts().items())]
    why += [f"{s}: {n}" for s, n in sorted(result.checks["status"].value_counts().items())]
    raise MCubeFormatError(
        f"no usable M-Cube push under {root}: looked for <root>/<surface>/<shape>/**/*.h5|*.json and "
        f"<shape>_h5.zip; {result.n_found} file(s) found"
        + (f"; not usable ({', '.join(why)})" if why else "")
    )
