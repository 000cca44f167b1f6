"""Reader for the MIT M-Cube planar pushing dataset: raw push files -> one push store.

Source: Yu, Bauza, Fazeli and Rodriguez, "More than a Million Ways to Be Pushed" (IROS 2016), and
the authors' dataset tools. Object and surface figures are read from resources/mcube_objects.csv
(via `shapes.load_objects`) and resources/mcube_surfaces.csv; none are repeated here.

Raw layout: ``<root>/<surface>/<shape>/`` holds one file per push, or the zip archive
``<shape>_h5.zip`` (flat, or with a subfolder inside), named::

    motion_surface=<surface>_shape=<shape>_a=<acc>_v=<speed>_i=<side>_s=<pos>_t=<angle>[_rep=NNNN].h5|.json

acc in mm/s² and speed in mm/s written %.0f (a=0: constant speed; v=-1: an accelerating push);
side (%.3f) the pushed side (polygons: the edge from vertex i to i+1, see `shapes`); pos (%.3f)
the contact's fraction along it (ellipses: the parametric angle / 2π); angle (%.3f) the push
direction from the contact normal, rad. Each file carries three arrays of rows [t, a, b, c]:
``tip_pose`` [t, x, y, yaw], ``object_pose`` [t, x, y, yaw] and ``ft_wrench`` [t, fx, fy, τz]; t
in Unix epoch seconds, lengths m, angles rad, forces N, moments N·m, all in the robot frame. The
streams (~250 Hz each) are not synchronised and contain duplicate rows; the pusher (a steel rod
of radius 4.75 mm) touches the object from the first sample on.

The store it writes (dataset "mcube") follows store.py: samples resampled onto one uniform time
base, t_s from 0, t0_s the absolute (epoch) start. Targets: M and Izz from the objects table;
r = CoM - first contact point in the face frame (x = inward normal of the pushed side at the
contact, y = x turned +90°), m; face_angle_rad = that normal's direction in the tracked frame.
"""

from __future__ import annotations

import io
import json
import logging
import math
import re
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

import numpy as np
import pandas as pd

from . import shapes as geo
from .signals import contact_fraction, rotate
from .store import PUSH_COLUMNS, SAMPLE_COLUMNS, PushStore, from_recordings, write_store

log = logging.getLogger(__name__)

DATASET = "mcube"
SURFACES = ("abs", "delrin", "plywood", "pu")
SHAPES = ("rect1", "rect2", "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2", "ellip3", "hex", "butter")
ARRAYS = ("tip_pose", "object_pose", "ft_wrench")
PUSHER_RADIUS_M = 0.00475  # steel rod pusher (IROS 2016 paper)
MAX_PUSH_ANGLE_RAD = 1.396  # |t| <= 80°, written %.3f
DEFAULT_SURFACES_CSV = geo.DEFAULT_OBJECTS_CSV.with_name("mcube_surfaces.csv")
SOURCE = (
    "Yu, Bauza, Fazeli, Rodriguez, More than a Million Ways to Be Pushed (IROS 2016), "
    "MIT M-Cube planar pushing dataset"
)

_NAME = re.compile(
    r"motion_surface=(?P<surface>[^_]+)_shape=(?P<shape>[^_]+)"
    r"_a=(?P<acc>-?\d+)_v=(?P<speed>-?\d+)"
    r"_i=(?P<side>-?\d+\.\d{3})_s=(?P<s>-?\d+\.\d{3})_t=(?P<angle>-?\d+\.\d{3})"
    r"(?:_rep=(?P<rep>\d+))?\.(?:h5|json)"
)
_SUFFIXES = (".h5", ".json")


class MCubeFormatError(ValueError):
    """A malformed M-Cube file name, file or root; the message names it."""


class StreamTooShort(ValueError):
    """The three streams are too short, or overlap too little, to resample."""


# ----------------------------------------------------------------------------- file names


def parse_name(path) -> dict:
    """The push parameters encoded in an M-Cube file name.

    Parameters
    ----------
    path : str or Path, a zip member name or a PushFile.label ('<archive>::<member>'); only
        the base name is parsed.

    Returns
    -------
    dict with surface (str), shape (str), acc_mmps2 (float, mm/s²), speed_mmps (float, mm/s;
    -1 for an accelerating push), side (int), s (float, fraction of the side or of 2π),
    angle_rad (float, push direction from the contact normal) and rep (int or None).

    Raises
    ------
    MCubeFormatError naming the file if the name does not follow the dataset's pattern, names
    an unknown surface or shape, or holds a fractional side, s outside [0, 1] or |t| > 1.396.
    """
    name = PurePosixPath(str(path).split("::")[-1].replace("\\", "/")).name
    match = _NAME.fullmatch(name)
    if match is None:
        raise MCubeFormatError(
            f"{path}: not an M-Cube push file name (motion_surface=<surface>_shape=<shape>_a=%.0f"
            "_v=%.0f_i=%.3f_s=%.3f_t=%.3f[_rep=NNNN].h5|.json)"
        )
    g = match.groupdict()
    side = float(g["side"])
    info = {
        "surface": g["surface"],
        "shape": g["shape"],
        "acc_mmps2": float(g["acc"]),
        "speed_mmps": float(g["speed"]),
        "side": int(side),
        "s": float(g["s"]),
        "angle_rad": float(g["angle"]),
        "rep": None if g["rep"] is None else int(g["rep"]),
    }
    problems = []
    if info["surface"] not in SURFACES:
        problems.append(f"unknown surface {info['surface']!r} (known: {', '.join(SURFACES)})")
    if info["shape"] not in SHAPES:
        problems.append(f"unknown shape {info['shape']!r} (known: {', '.join(SHAPES)})")
    if side != int(side) or side < 0:
        problems.append(f"side i={g['side']} is not a whole number >= 0")
    if not 0.0 <= info["s"] <= 1.0:
        problems.append(f"s={g['s']} is outside [0, 1]")
    if abs(info["angle_rad"]) > MAX_PUSH_ANGLE_RAD + 5e-4:
        problems.append(f"t={g['angle']} is outside ±{MAX_PUSH_ANGLE_RAD} rad")
    if problems:
        raise MCubeFormatError(f"{path}: " + "; ".join(problems))
    return info


def is_accelerating(info: dict) -> bool:
    """True for an accelerating push (a != 0, or the v = -1 marker) of a parse_name dict."""
    return info["acc_mmps2"] != 0 or info["speed_mmps"] == -1


def push_seed(name: str) -> int:
    """A push's seed from its file base name only (stable across roots, archives and runs)."""
    return int(np.random.SeedSequence(list(name.encode("utf-8"))).generate_state(1)[0])


# ----------------------------------------------------------------------------- finding files


@dataclass(frozen=True)
class PushFile:
    """One push file: a file on disk (member None) or a member of a zip archive at `path`.

    surface and shape are the directory names it was found under. `error` is set (and member is
    None) for an archive that could not be listed.
    """

    surface: str
    shape: str
    path: Path
    member: str | None = None
    error: str | None = None

    @property
    def name(self) -> str:
        """The push file's base name."""
        return PurePosixPath(self.member).name if self.member else self.path.name

    @property
    def source(self):
        """What read_push_file takes: the path, or (archive path, member)."""
        return self.path if self.member is None else (self.path, self.member)

    @property
    def label(self) -> str:
        """Printable location: the path, or '<archive>::<member>'."""
        return str(self.path) if self.member is None else f"{self.path}::{self.member}"


def _sort_key(entry: PushFile):
    return (entry.name, str(entry.path), entry.member or "")


def find_push_files(root, surfaces=None, shapes=None) -> list[PushFile]:
    """Every push file under ``<root>/<surface>/<shape>/``, sorted by base name.

    Looks in each shape directory (and its immediate subdirectories, e.g. an unzipped archive)
    for .h5 and .json files, and inside ``<shape>_h5.zip`` (flat or with subfolders; macOS
    ``__MACOSX``/``._*`` entries are ignored). surfaces / shapes default to all the dataset's.
    Missing directories are not an error; a root that is not a directory is.
    """
    root = Path(root)
    if not root.is_dir():
        raise MCubeFormatError(f"M-Cube root {root} is not a directory")
    entries = []
    for surface in surfaces or SURFACES:
        for shape in shapes or SHAPES:
            folder = root / surface / shape
            if folder.is_dir():
                entries += _shape_folder(folder, surface, shape)
    return sorted(entries, key=_sort_key)


def _shape_folder(folder: Path, surface: str, shape: str) -> list[PushFile]:
    found = []
    for item in sorted(folder.iterdir()):
        if item.is_dir():
            found += [
                PushFile(surface, shape, f)
                for f in sorted(item.iterdir())
                if f.is_file() and f.suffix in _SUFFIXES and not f.name.startswith(".")
            ]
        elif item.suffix in _SUFFIXES and not item.name.startswith("."):
            found.append(PushFile(surface, shape, item))
        elif item.name == f"{shape}_h5.zip":
            found += _archive_members(item, surface, shape)
    return found


def _archive_members(archive: Path, surface: str, shape: str) -> list[PushFile]:
    try:
        with zipfile.ZipFile(archive) as zf:
            members = [info.filename for info in zf.infolist() if not info.is_dir()]
    except (zipfile.BadZipFile, OSError, EOFError) as err:
        return [PushFile(surface, shape, archive, error=f"unreadable zip archive: {err}")]
    keep = []
    for member in members:
        parts = PurePosixPath(member).parts
        if "__MACOSX" in parts or parts[-1].startswith("."):
            continue
        if PurePosixPath(member).suffix in _SUFFIXES:
            keep.append(PushFile(surface, shape, archive, member))
    return keep


def deduplicate(entries: list[PushFile]) -> tuple[list[PushFile], list[tuple[PushFile, PushFile]]]:
    """One entry per push (surface and shape folder, base name without extension).

    Preference: a loose .h5 file, then a zipped .h5, then loose .json, then zipped .json. Returns
    (kept entries sorted by name, [(dropped, kept instead), ...]).
    """

    def rank(e: PushFile) -> int:
        return (0 if e.name.endswith(".h5") else 2) + (0 if e.member is None else 1)

    best: dict[tuple, PushFile] = {}
    dropped = []
    for entry in sorted(entries, key=lambda e: (rank(e), _sort_key(e))):
        if entry.error is not None:  # an unlistable archive: kept, to be reported
            best[("archive", entry.label)] = entry
            continue
        key = (entry.surface, entry.shape, PurePosixPath(entry.name).stem)
        if key in best:
            dropped.append((entry, best[key]))
        else:
            best[key] = entry
    return sorted(best.values(), key=_sort_key), dropped


# ----------------------------------------------------------------------------- reading one file


def read_push_file(source) -> dict[str, np.ndarray]:
    """The three raw arrays of one push file.

    Parameters
    ----------
    source : path of a .h5 or .json push file, or (zip archive path, member name).

    Returns
    -------
    dict tip_pose, object_pose, ft_wrench -> (n, 4) float64 arrays exactly as stored (rows
    [t (epoch s), x (m), y (m), yaw (rad)] and [t, fx (N), fy (N), τz (N·m)], robot frame).

    Raises
    ------
    MCubeFormatError naming the file for an empty, truncated or unreadable file, a missing
    array, or an array that is empty or not (n, 4) numbers.
    """
    label = f"{source[0]}::{source[1]}" if isinstance(source, tuple) else str(source)
    name = source[1] if isinstance(source, tuple) else str(source)
    try:
        if isinstance(source, tuple):
            with zipfile.ZipFile(source[0]) as zf:
                raw = zf.read(source[1])
        else:
            raw = Path(source).read_bytes()
    except (OSError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as err:
        raise MCubeFormatError(f"{label}: cannot read the file: {err}") from err
    if not raw:
        raise MCubeFormatError(f"{label}: empty file (0 bytes)")
    suffix = PurePosixPath(name).suffix
    if suffix == ".h5":
        arrays = _h5_arrays(raw, label)
    elif suffix == ".json":
        arrays = _json_arrays(raw, label)
    else:
        raise MCubeFormatError(f"{label}: not a .h5 or .json push file")
    missing = [k for k in ARRAYS if k not in arrays]
    if missing:
        raise MCubeFormatError(f"{label}: lacks array(s) {missing} (has {sorted(arrays)})")
    return {k: _checked(arrays[k], k, label) for k in ARRAYS}


def _h5_arrays(raw: bytes, label: str) -> dict:
    """The datasets of an M-Cube .h5 file, from its bytes.

    The only h5py use outside store.py: reading a foreign raw format, not the push store.
    """
    import h5py

    try:
        with h5py.File(io.BytesIO(raw), "r") as h5:
            return {k: h5[k][()] for k in ARRAYS if k in h5 and isinstance(h5[k], h5py.Dataset)}
    except (OSError, ValueError, KeyError, TypeError, RuntimeError) as err:
        raise MCubeFormatError(f"{label}: unreadable or truncated HDF5 file: {err}") from err


def _json_arrays(raw: bytes, label: str) -> dict:
    try:
        data = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as err:
        raise MCubeFormatError(f"{label}: unreadable or truncated JSON file: {err}") from err
    if not isinstance(data, dict):
        raise MCubeFormatError(f"{label}: JSON push file is not an object of arrays")
    return {k: data[k] for k in ARRAYS if k in data}


def _checked(values, key: str, label: str) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise MCubeFormatError(f"{label}: array {key} is not numeric rows: {err}") from err
    if array.size == 0:
        raise MCubeFormatError(f"{label}: array {key} is empty")
    if array.ndim != 2 or array.shape[1] != 4:
        raise MCubeFormatError(f"{label}: array {key} has shape {array.shape}, expected (n, 4)")
    return array


# ----------------------------------------------------------------------------- cleaning, resampling


def clean_stream(a: np.ndarray, angle_column: int | None = 3) -> np.ndarray:
    """One stream sorted by time, without non-finite rows or repeated timestamps, yaw unwrapped.

    Parameters
    ----------
    a : (n, 4) rows [t, ...], t in s.
    angle_column : column holding an angle in rad to unwrap (3, the yaw, for poses; None for
        the wrench).

    Returns
    -------
    (m, 4) float64 copy with strictly increasing t; of rows sharing a timestamp the first (in
    file order) is kept.
    """
    a = np.asarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 4:
        raise ValueError(f"a stream must be (n, 4) rows; got shape {a.shape}")
    a = a[np.isfinite(a).all(axis=1)]
    a = a[np.argsort(a[:, 0], kind="stable")]
    a = a[np.r_[True, np.diff(a[:, 0]) > 0]] if len(a) else a.copy()
    if angle_column is not None and len(a):
        a[:, angle_column] = np.unwrap(a[:, angle_column])
    return a


def clean_streams(arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """clean_stream of each array of read_push_file (yaw unwrapped in the two poses)."""
    return {k: clean_stream(arrays[k], None if k == "ft_wrench" else 3) for k in ARRAYS}


def resample(streams: dict[str, np.ndarray], rate_hz: float, min_samples: int = 2):
    """The three cleaned streams linearly interpolated onto one uniform time base.

    Parameters
    ----------
    streams : tip_pose, object_pose, ft_wrench as returned by `clean_streams` (strictly
        increasing t, yaw already unwrapped).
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
    columns = {
        "tip": ("tip_pose", ("tip_x_m", "tip_y_m", "tip_yaw_rad")),
        "object": ("object_pose", ("object_x_m", "object_y_m", "object_yaw_rad")),
        "ft": ("ft_wrench", ("fx_n", "fy_n", "mz_nm")),
    }
    recording = {"t_s": t}
    for key, names in columns.values():
        a = streams[key]
        rel = a[:, 0] - start
        for j, name in enumerate(names, start=1):
            recording[name] = np.interp(t, rel, a[:, j])
    return {name: recording[name] for name in SAMPLE_COLUMNS}, start


# ----------------------------------------------------------------------------- geometry of a push


def targets(spec: geo.ObjectSpec, side: int, s: float) -> dict[str, float]:
    """Ground truth and face geometry of a push at (side, s) of object `spec`.

    Returns
    -------
    dict rx_m, ry_m (r = CoM - contact point, face frame, m), face_angle_rad (inward normal
    in the tracked frame, rad) and start_m (the contact's face-frame offset from the middle of
    the side, m; see shapes.lateral_offset).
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


def first_contact_from_pose(recording: dict, spec: geo.ObjectSpec, side: int, s: float) -> np.ndarray:
    """First contact point, robot frame, m: the shape's contact point moved by the first object pose."""
    x, y = geo.contact_point(spec, side, s)
    yaw = float(recording["object_yaw_rad"][0])
    dx, dy = rotate(x, y, yaw)
    return np.array([recording["object_x_m"][0] + dx, recording["object_y_m"][0] + dy], dtype=float)


def first_contact_from_tip(
    recording: dict, face_angle_rad: float, pusher_radius_m: float = PUSHER_RADIUS_M
) -> np.ndarray:
    """First contact point, robot frame, m: the first tip position pushed out by the rod radius
    along the face's inward normal (the pusher touches the object from the first sample on)."""
    normal = float(recording["object_yaw_rad"][0]) + face_angle_rad
    return np.array(
        [
            recording["tip_x_m"][0] + pusher_radius_m * np.cos(normal),
            recording["tip_y_m"][0] + pusher_radius_m * np.sin(normal),
        ],
        dtype=float,
    )


# ----------------------------------------------------------------------------- tables, ingest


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


@dataclass
class IngestSummary:
    """What `ingest` did.

    n_found : push files and archive members found under the root (all surfaces and shapes).
    statuses : pushes written to the store, per status.
    skipped : one row per file not written: path, category (malformed_name, misplaced,
        unknown_object, duplicate, accelerating, unreadable) and reason; the caller writes it out.
    contact_gap_m : per ok push, push_id, path and gap_m, the distance between the first
        contact derived from the tip and from the geometry (see first_contact_from_*). Small
        (mm) gaps confirm the side/vertex conventions of `shapes` on a real copy.
    """

    root: str
    out_h5: str | None
    n_found: int
    statuses: dict[str, int]
    skipped: pd.DataFrame
    contact_gap_m: pd.DataFrame = field(default_factory=pd.DataFrame)

    def skipped_counts(self) -> pd.DataFrame:
        """Skipped files per category: category, n_files."""
        return self.skipped.groupby("category").size().rename("n_files").reset_index()


class _Skip(Exception):
    def __init__(self, category: str, reason: str):
        super().__init__(reason)
        self.category, self.reason = category, reason


def build_store(
    root,
    rate_hz: float,
    constant_speed_only: bool = True,
    objects_csv: str | Path = geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path = DEFAULT_SURFACES_CSV,
    surfaces=None,
    shapes=None,
    min_samples: int = 11,
    pusher_radius_m: float = PUSHER_RADIUS_M,
    contact_force_n: float = 0.05,
    max_contact_loss_fraction: float = 0.05,
) -> tuple[PushStore, IngestSummary]:
    """The push store of an M-Cube copy at `root`, and the summary; see `ingest`."""
    objects = geo.load_objects(objects_csv)
    frictions = load_surfaces(surfaces_csv)
    unknown = sorted(set(surfaces or ()) - set(SURFACES)) + sorted(set(shapes or ()) - set(SHAPES))
    if unknown:
        raise ValueError(f"unknown M-Cube surface(s)/shape(s) {unknown}; known: {SURFACES}, {SHAPES}")

    def wanted(entry: PushFile) -> bool:
        return (not surfaces or entry.surface in surfaces) and (not shapes or entry.shape in shapes)

    found = find_push_files(root)  # ids come from the full listing, whatever the filters
    kept, dropped = deduplicate(found)
    skipped = [(d.label, "duplicate", f"duplicate of {k.label}") for d, k in dropped if wanted(d)]
    rows, recordings, gaps = [], [], []
    for push_id, entry in enumerate(kept):
        if not wanted(entry):
            continue
        try:
            row, recording, gap = _one_push(
                entry,
                objects,
                frictions,
                rate_hz,
                constant_speed_only,
                min_samples,
                pusher_radius_m,
                (contact_force_n, max_contact_loss_fraction),
            )
        except _Skip as skip:
            skipped.append((entry.label, skip.category, skip.reason))
            continue
        row["push_id"] = push_id
        rows.append(row)
        recordings.append({k: v.astype(np.float32) for k, v in recording.items()})  # as stored
        if gap is not None:
            gaps.append((push_id, entry.label, gap))
    skipped_frame = pd.DataFrame(skipped, columns=["path", "category", "reason"])
    if not any(r["status"] == "ok" for r in rows):
        why = "; ".join(f"{c}: {n}" for c, n in sorted(skipped_frame["category"].value_counts().items()))
        short = sum(r["status"] != "ok" for r in rows)
        raise MCubeFormatError(
            f"no usable M-Cube push file under {root}: looked for <root>/<surface>/<shape>/*.h5|*.json "
            f"and <shape>_h5.zip; {len(found)} file(s) found"
            + (f", skipped ({why})" if why else "")
            + (f", {short} too short" if short else "")
        )
    pushes = pd.DataFrame(rows)[[c for c in PUSH_COLUMNS if c not in ("offset", "n_samples")]]
    store = from_recordings(pushes, recordings, {"dataset": DATASET, "source": SOURCE, "rate_hz": rate_hz})
    summary = IngestSummary(
        root=str(root),
        out_h5=None,
        n_found=len(found),
        statuses={str(k): int(n) for k, n in store.pushes["status"].value_counts().items()},
        skipped=skipped_frame,
        contact_gap_m=pd.DataFrame(gaps, columns=["push_id", "path", "gap_m"]),
    )
    return store, summary


def _one_push(
    entry: PushFile, objects, frictions, rate_hz, constant_speed_only, min_samples, radius, contact
):
    """(store row without push_id, recording, contact gap or None) of one file, or raises _Skip."""
    if entry.error:
        raise _Skip("unreadable", f"{entry.label}: {entry.error}")
    try:
        info = parse_name(entry.label)
    except MCubeFormatError as err:
        raise _Skip("malformed_name", str(err)) from None
    if (info["surface"], info["shape"]) != (entry.surface, entry.shape):
        raise _Skip(
            "misplaced",
            f"{entry.label}: the name says {info['surface']}/{info['shape']} but the file lies under "
            f"{entry.surface}/{entry.shape}",
        )
    if info["shape"] not in objects or info["surface"] not in frictions:
        raise _Skip("unknown_object", f"{entry.label}: no table row for {info['shape']} / {info['surface']}")
    spec = objects[info["shape"]]
    if info["side"] >= geo.side_count(spec):
        raise _Skip(
            "malformed_name",
            f"{entry.label}: side {info['side']} but {spec.shape} has sides 0..{geo.side_count(spec) - 1}",
        )
    accelerating = is_accelerating(info)
    if accelerating and constant_speed_only:
        raise _Skip(
            "accelerating",
            f"{entry.label}: accelerating push (a={info['acc_mmps2']:.0f}, v={info['speed_mmps']:.0f})",
        )
    try:
        streams = clean_streams(read_push_file(entry.source))
    except MCubeFormatError as err:
        raise _Skip("unreadable", str(err)) from None
    geometry = targets(spec, info["side"], info["s"])
    lo, hi = frictions[info["surface"]]
    row = {
        "dataset": DATASET,
        "object": spec.shape,
        "shape": spec.kind,
        "surface": info["surface"],
        "friction": (lo + hi) / 2,
        "mass_kg": spec.mass_kg,
        "izz_kgm2": spec.izz_kgm2,
        "rx_m": geometry["rx_m"],
        "ry_m": geometry["ry_m"],
        "size_m": geo.characteristic_size(spec),
        "speed_mps": np.nan if accelerating else info["speed_mmps"] / 1000.0,
        "start_m": geometry["start_m"],
        "end_m": np.nan,
        "push_angle_rad": info["angle_rad"],
        "face_angle_rad": geometry["face_angle_rad"],
        "seed": push_seed(entry.name),
    }
    try:
        recording, t0 = resample(streams, rate_hz, min_samples)
    except StreamTooShort:
        starts = [streams[k][0, 0] for k in ARRAYS if len(streams[k])]
        row.update(status="too_short", t0_s=max(starts) if len(starts) == len(ARRAYS) else np.nan)
        return row, {name: np.zeros(0) for name in SAMPLE_COLUMNS}, None
    contact_force_n, max_loss = contact
    lost = 1.0 - contact_fraction(recording, contact_force_n) > max_loss
    row.update(status="lost_contact" if lost else "ok", t0_s=t0)
    tip = first_contact_from_tip(recording, geometry["face_angle_rad"], radius)
    pose = first_contact_from_pose(recording, spec, info["side"], info["s"])
    return row, recording, float(np.hypot(*(tip - pose)))


def ingest(root, out_h5, rate_hz: float, **options) -> IngestSummary:
    """Read an M-Cube copy at `root` into one push store at `out_h5` (dataset "mcube").

    Parameters
    ----------
    root : directory holding <surface>/<shape>/ folders.
    out_h5 : push store to write (store.write_store).
    options : the keyword arguments of `build_store`, described here.
    rate_hz : the common uniform sample rate of the resampled recordings, Hz.
    constant_speed_only : skip accelerating pushes (a != 0 or v = -1), counted as "accelerating".
    objects_csv, surfaces_csv : the objects and surfaces tables (resources/).
    surfaces, shapes : optional subsets to ingest (e.g. one shard). push_id is the row index
        of the file among ALL push files under root sorted by base name (duplicates removed),
        so ids agree between shards of one root and store.merge_stores can join them.
    min_samples : a push whose streams overlap for fewer samples gets status "too_short" (and no
        samples); 11 fits the default Savitzky–Golay window.
    pusher_radius_m : rod radius, for the contact_gap_m check only.
    contact_force_n, max_contact_loss_fraction : a push whose F/T force stays below
        contact_force_n (N) in more than this share of its samples gets status "lost_contact",
        the same sensor-side check as the simulation's.

    Unreadable, truncated, empty, misnamed, misplaced and duplicate files are skipped and listed
    in summary.skipped (path, category, reason); nothing is written for them.

    Raises
    ------
    MCubeFormatError naming the root if it holds no usable push (no status "ok").
    """
    store, summary = build_store(root, rate_hz, **options)
    write_store(out_h5, store)
    summary.out_h5 = str(out_h5)
    log.info(
        "M-Cube %s: %d file(s) found, %s written to %s, %d skipped %s",
        root,
        summary.n_found,
        summary.statuses,
        out_h5,
        len(summary.skipped),
        summary.skipped_counts().to_dict("records"),
    )
    return summary
