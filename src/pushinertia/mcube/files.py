"""Finding and reading the raw M-Cube push files: loose .h5 / .json files and ``<shape>_h5.zip``.

Layout (mcubelab/pdproc ``README.md``): ``<root>/<surface>/<shape>/<shape>_h5.zip``; the JSON
files and images come in other archives. Some archives (the pu surface's) hold an extra inner
folder, and an unzipped copy may lie several folders below ``<shape>``, so both are searched at
any depth. The authors' recording trees are accepted too: ``<root>/straight_push/<surface>/<shape>``
and, for the repeat experiments, ``<root>/straight_push_rep/<surface>/<shape>/<reptype>``.
"""

from __future__ import annotations

import io
import json
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import numpy as np

from .protocol import PUSH_TREE, REP_TREE, REP_TYPES, SHAPES, SURFACES, MCubeFormatError
from .streams import ARRAYS

_SUFFIXES = (".h5", ".json")


@dataclass(frozen=True)
class PushFile:
    """One push file: a file on disk (member None) or a member of a zip archive at `path`.

    surface and shape are the folders it was found under; reptype the repeat experiment's
    folder (REP_TYPES) on its path, or "". `error` is set (member None) for an archive that
    could not be listed.
    """

    surface: str
    shape: str
    path: Path
    member: str | None = None
    error: str | None = None
    reptype: str = ""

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
    return (entry.name, entry.reptype, str(entry.path), entry.member or "")


def shape_folders(root, surface: str, shape: str) -> list[Path]:
    """The folders that may hold pushes of (surface, shape) under `root`, existing ones only."""
    root = Path(root)
    candidates = [
        root / surface / shape,
        root / PUSH_TREE / surface / shape,
        root / REP_TREE / surface / shape,
    ]
    return [folder for folder in candidates if folder.is_dir()]


def find_push_files(root, surfaces=None, shapes=None) -> list[PushFile]:
    """Every push file of the given surfaces and shapes under `root`, sorted by base name.

    surfaces / shapes default to all the dataset's. Missing folders are not an error; a root
    that is not a directory is.
    """
    root = Path(root)
    if not root.is_dir():
        raise MCubeFormatError(f"M-Cube root {root} is not a directory")
    entries = []
    for surface in surfaces or SURFACES:
        for shape in shapes or SHAPES:
            for folder in shape_folders(root, surface, shape):
                entries += _shape_folder(folder, surface, shape)
    return sorted(entries, key=_sort_key)


def _reptype(parts) -> str:
    return next((p for p in parts if p in REP_TYPES), "")


def _hidden(parts) -> bool:
    return "__MACOSX" in parts or any(p.startswith(".") for p in parts)


def _shape_folder(folder: Path, surface: str, shape: str) -> list[PushFile]:
    found = []
    for item in sorted(folder.rglob("*")):
        parts = item.relative_to(folder).parts
        if not item.is_file() or _hidden(parts):
            continue
        if item.suffix in _SUFFIXES:
            found.append(PushFile(surface, shape, item, reptype=_reptype(parts[:-1])))
        elif item.name.endswith("_h5.zip"):
            found += _archive_members(item, surface, shape, _reptype(parts[:-1]))
    return found


def _archive_members(archive: Path, surface: str, shape: str, reptype: str) -> list[PushFile]:
    try:
        with zipfile.ZipFile(archive) as zf:
            members = [info.filename for info in zf.infolist() if not info.is_dir()]
    except (zipfile.BadZipFile, OSError, EOFError) as err:
        return [PushFile(surface, shape, archive, error=f"unreadable zip archive: {err}")]
    keep = []
    for member in members:
        parts = PurePosixPath(member).parts
        if not _hidden(parts) and PurePosixPath(member).suffix in _SUFFIXES:
            keep.append(PushFile(surface, shape, archive, member, reptype=reptype or _reptype(parts[:-1])))
    return keep


def deduplicate(entries: list[PushFile]) -> tuple[list[PushFile], list[tuple[PushFile, PushFile]]]:
    """One entry per push (surface, shape, repeat experiment, base name without extension).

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
        key = (entry.surface, entry.shape, entry.reptype, PurePosixPath(entry.name).stem)
        if key in best:
            dropped.append((entry, best[key]))
        else:
            best[key] = entry
    return sorted(best.values(), key=_sort_key), dropped


def read_push_file(source) -> dict[str, np.ndarray]:
    """The three raw arrays of one push file, exactly as stored.

    Parameters
    ----------
    source : path of a .h5 or .json push file, or (zip archive path, member name).

    Returns
    -------
    dict tip_pose, object_pose, ft_wrench -> (n, 4) float64 arrays (see `streams`).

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
