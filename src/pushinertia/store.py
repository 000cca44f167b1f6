"""The push store: the one HDF5 schema that every dataset is written in and read from.

Layout (the only module that touches h5py)::

    /pushes/<column>    one row per push (metadata, ground truth, protocol, status, offset, n_samples)
    /samples/<column>   per-sample recordings of all pushes, concatenated; push i owns
                        samples[offset[i] : offset[i] + n_samples[i]]
    attrs: schema_version, dataset

Samples are raw instrument readings in the world (table or robot) frame, float32:

    t_s            time since the push's first sample, s (absolute start in pushes/t0_s)
    tip_x_m, tip_y_m, tip_yaw_rad              pusher tip pose
    object_x_m, object_y_m, object_yaw_rad     tracked object frame (its geometric centre)
    fx_n, fy_n     force the tip applies to the object, N, world frame
    mz_nm          z-moment about the F/T sensor's axis, N·m
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

SCHEMA_VERSION = 3  # 2: acc_mps2 (0 for a constant-speed push); 3: engine ("" in older stores)

SAMPLE_COLUMNS = (
    "t_s",
    "tip_x_m",
    "tip_y_m",
    "tip_yaw_rad",
    "object_x_m",
    "object_y_m",
    "object_yaw_rad",
    "fx_n",
    "fy_n",
    "mz_nm",
)

#: metadata column -> kind ("i" int64, "f" float64, "s" utf-8 string)
PUSH_COLUMNS = {
    "push_id": "i",
    "dataset": "s",
    "engine": "s",
    "object": "s",
    "shape": "s",
    "surface": "s",
    "friction": "f",
    "mass_kg": "f",
    "izz_kgm2": "f",
    "rx_m": "f",
    "ry_m": "f",
    "size_m": "f",
    "speed_mps": "f",
    "acc_mps2": "f",
    "start_m": "f",
    "end_m": "f",
    "push_angle_rad": "f",
    "face_angle_rad": "f",
    "t0_s": "f",
    "seed": "i",
    "status": "s",
    "offset": "i",
    "n_samples": "i",
}

#: columns a store of an older schema may lack, and the value its pushes read as: a push whose
#: engine is unrecorded reads "" (as a real push's, which no engine simulated)
OPTIONAL_COLUMNS = {"engine": ""}

#: statuses a push can have; only "ok" pushes are used for training and testing. no_motion,
#: contact_gap, force_sign, ft_frozen and no_rest are the M-Cube ingest's self-check (mcube.ingest).
STATUSES = (
    "ok",
    "no_contact",
    "lost_contact",
    "tilted",
    "left_table",
    "too_short",
    "unreadable",
    "no_motion",
    "contact_gap",
    "force_sign",
    "ft_frozen",
    "no_rest",
)


class StoreError(RuntimeError):
    """A push store that is missing, corrupt or not in the schema; the message names the file."""


@dataclass
class PushStore:
    """Metadata (one row per push) and the concatenated per-sample arrays."""

    pushes: pd.DataFrame
    samples: dict[str, np.ndarray]
    attrs: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.pushes)

    def recording(self, row: int) -> dict[str, np.ndarray]:
        """The samples of the push in metadata row `row` (a view, not a copy)."""
        return next(self.recordings([row]))

    def recordings(self, rows) -> Iterator[dict[str, np.ndarray]]:
        """The samples of the pushes in metadata rows `rows`, in that order (views).

        Reads the offsets once: pandas' per-row lookups cost a features pass more than
        slicing the samples.
        """
        offsets = self.pushes["offset"].to_numpy()
        counts = self.pushes["n_samples"].to_numpy()
        for row in rows:
            start = int(offsets[row])
            stop = start + int(counts[row])
            yield {name: values[start:stop] for name, values in self.samples.items()}


def from_recordings(pushes: pd.DataFrame, recordings: list[dict], attrs: dict) -> PushStore:
    """Build a store from per-push recordings (dicts of equal-length arrays), in row order."""
    if len(pushes) != len(recordings):
        raise ValueError(f"{len(pushes)} metadata rows but {len(recordings)} recordings")
    counts = np.array([len(r["t_s"]) for r in recordings], dtype=np.int64)
    pushes = pushes.reset_index(drop=True).copy()
    pushes["n_samples"] = counts
    pushes["offset"] = (np.cumsum(counts) - counts).astype(np.int64)
    samples = {
        name: np.concatenate([np.asarray(r[name], dtype=np.float32) for r in recordings])
        if recordings
        else np.zeros(0, np.float32)
        for name in SAMPLE_COLUMNS
    }
    return PushStore(pushes, samples, dict(attrs))


def _check_columns(pushes: pd.DataFrame, where: str) -> None:
    missing = [c for c in PUSH_COLUMNS if c not in pushes.columns]
    if missing:
        raise StoreError(f"{where}: push table lacks column(s) {missing}")
    bad = sorted(set(pushes["status"]) - set(STATUSES))
    if bad:
        raise StoreError(f"{where}: unknown status value(s) {bad}; known: {STATUSES}")


@contextmanager
def _replacing(path: str | Path) -> Iterator[Path]:
    """A temporary name beside `path` to write to; renamed to `path` only once the write is done,
    so a killed run never leaves a half-written file under the real name."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    tmp.replace(path)


def write_store(path: str | Path, store: PushStore) -> None:
    """Write `store` to `path` (float32 samples, gzip-compressed, shuffled)."""
    _check_columns(store.pushes, str(path))
    with _replacing(path) as tmp:
        _write_store(tmp, store)


def _write_store(tmp: Path, store: PushStore) -> None:
    missing = [c for c in SAMPLE_COLUMNS if c not in store.samples]
    if missing:
        raise StoreError(f"{tmp}: samples lack column(s) {missing}")
    with h5py.File(tmp, "w") as h5:
        _write_table(h5, store.pushes, store.attrs)
        group = h5.create_group("samples")
        for column in SAMPLE_COLUMNS:
            data = np.asarray(store.samples[column], dtype=np.float32)
            group.create_dataset(column, data=data, **_compression(len(data)))


def _compression(n: int) -> dict:
    return {"compression": "gzip", "compression_opts": 4, "shuffle": True} if n else {}


def _write_table(h5, pushes: pd.DataFrame, attrs: dict) -> None:
    for key, value in attrs.items():
        h5.attrs[key] = value
    h5.attrs["schema_version"] = SCHEMA_VERSION  # last: attrs read from an older store carry theirs
    table = h5.create_group("pushes")
    for column, kind in PUSH_COLUMNS.items():
        values = pushes[column].to_numpy()
        if kind == "s":
            table.create_dataset(column, data=values.astype(object), dtype=h5py.string_dtype())
        else:
            table.create_dataset(column, data=values.astype(np.int64 if kind == "i" else float))


def merge_store_files(paths: list[str | Path], out_path: str | Path) -> int:
    """Merge push stores of one dataset on disk, one input in memory at a time; returns the pushes.

    The inputs' push ids must be sorted within each and form disjoint ranges (as the simulation's
    and the M-Cube ingest's shards do), so each input becomes one contiguous block of the output,
    in push-id order. Written under a temporary name, like write_store.
    """
    tables = [(Path(p), read_store(p, samples=False)) for p in paths]
    if not tables:
        raise ValueError("no stores to merge")
    tables = [t for t in tables if len(t[1])] or tables[:1]
    tables.sort(key=lambda t: int(t[1].pushes["push_id"].min()) if len(t[1]) else 0)
    last = None
    for path, part in tables:
        ids = part.pushes["push_id"].to_numpy()
        if len(ids) and (np.any(np.diff(ids) <= 0) or (last is not None and ids[0] <= last)):
            raise StoreError(f"{path}: push ids are not sorted, or overlap another store's; cannot merge")
        last = ids[-1] if len(ids) else last
    pushes = pd.concat([part.pushes for _, part in tables], ignore_index=True)
    counts = pushes["n_samples"].to_numpy(np.int64)
    pushes["offset"] = np.cumsum(counts) - counts
    total = int(counts.sum())
    with _replacing(out_path) as tmp, h5py.File(tmp, "w") as h5:
        _write_table(h5, pushes, tables[0][1].attrs)
        group = h5.create_group("samples")
        columns = {
            c: group.create_dataset(c, shape=(total,), dtype=np.float32, **_compression(total))
            for c in SAMPLE_COLUMNS
        }
        at = 0
        for path, _ in tables:
            part = read_store(path)
            n = len(part.samples["t_s"])
            for column, dataset in columns.items():
                if n:
                    dataset[at : at + n] = part.samples[column]
            at += n
    return len(pushes)


def is_store(path: str | Path) -> bool:
    """Whether the HDF5 file `path` is in the push-store layout (a foreign .h5 is not); raises
    StoreError naming it if it is not readable HDF5 (empty, truncated, another format)."""
    try:
        with h5py.File(path, "r") as h5:
            return "pushes" in h5 and "samples" in h5
    except (OSError, ValueError) as err:
        raise StoreError(f"{path}: unreadable or truncated HDF5 file: {err}") from None


def read_store(path: str | Path, samples: bool = True) -> PushStore:
    """Read a push store; `samples=False` reads only the metadata table."""
    path = Path(path)
    if not path.exists():
        raise StoreError(f"push store {path} does not exist")
    try:
        with h5py.File(path, "r") as h5:
            for group in ("pushes", "samples"):
                if group not in h5:
                    raise StoreError(f"push store {path} has no /{group} group")
            table = {}
            for column, kind in PUSH_COLUMNS.items():
                if column not in h5["pushes"] and column in OPTIONAL_COLUMNS:
                    table[column] = None
                    continue
                if column not in h5["pushes"]:
                    raise StoreError(f"push store {path} lacks /pushes/{column}")
                data = h5["pushes"][column]
                table[column] = data.asstr()[()] if kind == "s" else data[()]
            arrays = {}
            if samples:
                for column in SAMPLE_COLUMNS:
                    if column not in h5["samples"]:
                        raise StoreError(f"push store {path} lacks /samples/{column}")
                    arrays[column] = h5["samples"][column][()]
            attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in h5.attrs.items()}
    except StoreError:
        raise
    except (OSError, KeyError, ValueError) as err:
        raise StoreError(f"push store {path} is unreadable or corrupt: {err}") from err
    pushes = pd.DataFrame(table)
    for column, value in OPTIONAL_COLUMNS.items():
        if table[column] is None:
            pushes[column] = value
    for column, kind in PUSH_COLUMNS.items():
        if kind == "s":
            pushes[column] = pushes[column].astype(object)
    _check_columns(pushes, str(path))
    if samples:
        total = int(pushes["n_samples"].sum())
        lengths = {len(v) for v in arrays.values()}
        if lengths != {total}:
            raise StoreError(f"push store {path}: sample arrays hold {lengths} rows, metadata says {total}")
        counts = pushes["n_samples"].to_numpy()
        if not np.array_equal(pushes["offset"].to_numpy(), np.cumsum(counts) - counts):
            raise StoreError(f"push store {path}: offsets are not the running sum of n_samples")
    return PushStore(pushes, arrays, attrs)


def merge_stores(stores: list[PushStore]) -> PushStore:
    """Concatenate stores of one dataset into one, sorted by push_id, offsets recomputed."""
    if not stores:
        raise ValueError("no stores to merge")
    recordings, rows = [], []
    for store in stores:
        for row in range(len(store)):
            recordings.append(store.recording(row))
        rows.append(store.pushes)
    pushes = pd.concat(rows, ignore_index=True)
    if pushes["push_id"].duplicated().any():
        dupes = pushes.loc[pushes["push_id"].duplicated(), "push_id"].tolist()[:10]
        raise StoreError(f"push ids occur in more than one store, e.g. {dupes}")
    order = np.argsort(pushes["push_id"].to_numpy(), kind="stable")
    return from_recordings(pushes.iloc[order], [recordings[i] for i in order], stores[0].attrs)


def write_frame(path: str | Path, frame: pd.DataFrame) -> None:
    """Write a numeric frame (e.g. features) as one HDF5 dataset per column, in column order."""
    with _replacing(path) as tmp, h5py.File(tmp, "w") as h5:
        h5.attrs["columns"] = list(frame.columns)
        for column in frame.columns:
            h5.create_dataset(column, data=frame[column].to_numpy(), compression="gzip", shuffle=True)


def read_frame(path: str | Path) -> pd.DataFrame:
    """Read a frame written by write_frame."""
    path = Path(path)
    try:
        with h5py.File(path, "r") as h5:
            columns = [str(c) for c in h5.attrs["columns"]]
            return pd.DataFrame({c: h5[c][()] for c in columns}, columns=columns)
    except (OSError, KeyError) as err:
        raise StoreError(f"table {path} is missing, unreadable or corrupt: {err}") from err
