"""The HDF5 push store: exact round trips, merging shards, and errors that name the file."""

from __future__ import annotations

import h5py
import numpy as np
import pandas as pd
import pytest
from _factories import constant_velocity_recording, make_store, push_rows

from pushinertia import store
from pushinertia.store import PUSH_COLUMNS, SAMPLE_COLUMNS, StoreError

ATTRS = {"dataset": "sim", "note": "surface μ=0.40, Izz in kg·m²", "version_tag": 3}


@pytest.fixture
def small():
    # Six pushes, one failed (zero samples), ids deliberately not in order.
    return make_store(
        [5, 2, 9, 0, 7, 3],
        masses=[0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
        statuses=["ok", "ok", "tilted", "ok", "no_contact", "ok"],
        lengths=[41, 40, 12, 55, 0, 43],
        attrs=ATTRS,
    )


@pytest.fixture
def written(tmp_path, small):
    path = tmp_path / "pushes.h5"
    store.write_store(path, small)
    return path


def test_round_trip_is_exact_for_every_column_dtype_and_attribute(written, small):
    back = store.read_store(written)
    assert len(back) == len(small) == 6
    assert list(back.pushes.columns) == list(PUSH_COLUMNS)
    for column, kind in PUSH_COLUMNS.items():
        got, want = back.pushes[column], small.pushes[column]
        if kind == "s":
            assert got.dtype == object, column
            assert got.tolist() == want.tolist(), column
        else:
            assert got.dtype == (np.int64 if kind == "i" else np.float64), column
            np.testing.assert_array_equal(got.to_numpy(), want.to_numpy(), err_msg=column)
    assert back.pushes["surface"].str.contains("μ").all()
    assert set(back.samples) == set(SAMPLE_COLUMNS)
    for column in SAMPLE_COLUMNS:
        assert back.samples[column].dtype == np.float32, column
        np.testing.assert_array_equal(back.samples[column], small.samples[column], err_msg=column)
    assert back.attrs == {**ATTRS, "schema_version": store.SCHEMA_VERSION}


def test_the_engine_column_round_trips_and_a_store_written_before_it_reads_as_no_engine(written, small):
    assert store.read_store(written).pushes["engine"].tolist() == small.pushes["engine"].tolist()
    assert set(small.pushes["engine"]) == {"pybullet", "mujoco"}
    with h5py.File(written, "a") as h5:  # a schema-2 store: no engine column
        del h5["pushes/engine"]
    assert store.read_store(written).pushes["engine"].tolist() == [""] * len(small)


def test_metadata_only_read_skips_samples(written, small):
    back = store.read_store(written, samples=False)
    assert back.samples == {}
    assert back.pushes["push_id"].tolist() == small.pushes["push_id"].tolist()


def test_offsets_and_sample_counts_are_consistent(small):
    counts = small.pushes["n_samples"].to_numpy()
    offsets = small.pushes["offset"].to_numpy()
    assert counts.tolist() == [41, 40, 12, 55, 0, 43]
    assert offsets[0] == 0
    np.testing.assert_array_equal(offsets[1:], np.cumsum(counts)[:-1])
    for values in small.samples.values():
        assert len(values) == counts.sum()


def test_recording_returns_the_rows_own_slice():
    pushes = push_rows([10, 11, 12])
    recs = [constant_velocity_recording(n, 0.02, phase=p) for n, p in [(20, 1.0), (33, 2.0), (25, 3.0)]]
    built = store.from_recordings(pushes, recs, {})
    for row, rec in enumerate(recs):
        got = built.recording(row)
        assert set(got) == set(SAMPLE_COLUMNS)
        for column in SAMPLE_COLUMNS:
            np.testing.assert_array_equal(got[column], rec[column].astype(np.float32), err_msg=column)


def test_from_recordings_rejects_count_mismatch():
    with pytest.raises(ValueError, match="3 metadata rows but 2 recordings"):
        store.from_recordings(push_rows([1, 2, 3]), [constant_velocity_recording(5, 0.01)] * 2, {})


def _shards():
    a = make_store([6, 7, 8], lengths=[20, 21, 22])
    b = make_store([0, 1, 2], lengths=[30, 31, 32])
    c = make_store([3, 4, 5], lengths=[40, 41, 42])
    return a, b, c


@pytest.mark.parametrize("order", [(0, 1, 2), (2, 1, 0), (1, 0, 2)])
def test_merge_sorts_by_push_id_whatever_the_shard_order(order):
    shards = _shards()
    merged = store.merge_stores([shards[i] for i in order])
    assert merged.pushes["push_id"].tolist() == list(range(9))
    expected_len = {6: 20, 7: 21, 8: 22, 0: 30, 1: 31, 2: 32, 3: 40, 4: 41, 5: 42}
    assert merged.pushes["n_samples"].tolist() == [expected_len[i] for i in range(9)]
    np.testing.assert_array_equal(
        merged.pushes["offset"].to_numpy()[1:], np.cumsum(merged.pushes["n_samples"])[:-1]
    )
    # Each push keeps its own samples and metadata after the reordering.
    by_id = {int(s.pushes["push_id"].iat[r]): (s, r) for s in shards for r in range(len(s))}
    for row in range(len(merged)):
        source, source_row = by_id[int(merged.pushes["push_id"].iat[row])]
        for column in SAMPLE_COLUMNS:
            np.testing.assert_array_equal(merged.recording(row)[column], source.recording(source_row)[column])
        assert merged.pushes["mass_kg"].iat[row] == source.pushes["mass_kg"].iat[source_row]
        assert merged.pushes["surface"].iat[row] == source.pushes["surface"].iat[source_row]


def test_merge_rejects_duplicate_push_ids():
    a = make_store([0, 1, 2])
    b = make_store([2, 3])
    with pytest.raises(StoreError, match=r"more than one store.*\[2\]"):
        store.merge_stores([a, b])


def test_merge_of_nothing_raises():
    with pytest.raises(ValueError, match="no stores"):
        store.merge_stores([])


def test_read_missing_file_names_it(tmp_path):
    path = tmp_path / "nowhere" / "pushes.h5"
    with pytest.raises(StoreError, match="does not exist") as err:
        store.read_store(path)
    assert str(path) in str(err.value)


def test_read_garbage_file_names_it(tmp_path):
    path = tmp_path / "garbage.h5"
    path.write_bytes(b"this is not an HDF5 file\x00\x01\x02" * 100)
    with pytest.raises(StoreError, match="unreadable or corrupt") as err:
        store.read_store(path)
    assert str(path) in str(err.value)


def test_read_truncated_file_names_it(written):
    data = written.read_bytes()
    written.write_bytes(data[: len(data) // 2])
    with pytest.raises(StoreError) as err:
        store.read_store(written)
    assert str(written) in str(err.value)


def test_read_file_lacking_a_metadata_column_names_file_and_key(written):
    with h5py.File(written, "a") as h5:
        del h5["pushes/mass_kg"]
    with pytest.raises(StoreError, match="/pushes/mass_kg") as err:
        store.read_store(written, samples=False)
    assert str(written) in str(err.value)


def test_read_file_lacking_a_sample_column_names_file_and_key(written):
    with h5py.File(written, "a") as h5:
        del h5["samples/fx_n"]
    with pytest.raises(StoreError, match="/samples/fx_n") as err:
        store.read_store(written)
    assert str(written) in str(err.value)


def test_read_file_lacking_a_group_names_it(written):
    with h5py.File(written, "a") as h5:
        del h5["samples"]
    with pytest.raises(StoreError, match="no /samples group") as err:
        store.read_store(written)
    assert str(written) in str(err.value)


def test_read_file_whose_samples_disagree_with_n_samples_names_it(written):
    with h5py.File(written, "a") as h5:
        shorter = h5["samples/fy_n"][()][:-1]
        del h5["samples/fy_n"]
        h5["samples"].create_dataset("fy_n", data=shorter)
    with pytest.raises(StoreError, match="metadata says 191") as err:
        store.read_store(written)
    assert str(written) in str(err.value)
    # The metadata alone is still readable.
    assert len(store.read_store(written, samples=False)) == 6


def test_read_file_whose_n_samples_disagree_with_samples_names_it(written):
    with h5py.File(written, "a") as h5:
        h5["pushes/n_samples"][0] += 1
    with pytest.raises(StoreError, match="metadata says 192") as err:
        store.read_store(written)
    assert str(written) in str(err.value)


def test_write_store_leaves_no_part_file(tmp_path, small):
    path = tmp_path / "sub" / "pushes.h5"
    store.write_store(path, small)
    store.write_store(path, small)  # overwriting too
    assert sorted(p.name for p in path.parent.iterdir()) == ["pushes.h5"]


def test_write_store_rejects_unknown_status(tmp_path, small):
    small.pushes.loc[1, "status"] = "exploded"
    path = tmp_path / "pushes.h5"
    with pytest.raises(StoreError, match="exploded") as err:
        store.write_store(path, small)
    assert str(path) in str(err.value)
    assert not path.exists()
    assert not path.with_name(path.name + ".part").exists()


def test_read_store_rejects_unknown_status(written):
    with h5py.File(written, "a") as h5:
        statuses = h5["pushes/status"].asstr()[()].tolist()
        statuses[0] = "melted"
        del h5["pushes/status"]
        h5["pushes"].create_dataset("status", data=statuses, dtype=h5py.string_dtype())
    with pytest.raises(StoreError, match="melted") as err:
        store.read_store(written, samples=False)
    assert str(written) in str(err.value)


def test_write_store_rejects_missing_metadata_column(tmp_path, small):
    small.pushes = small.pushes.drop(columns="izz_kgm2")
    with pytest.raises(StoreError, match="izz_kgm2"):
        store.write_store(tmp_path / "pushes.h5", small)


def test_samples_are_float32_and_gzip_compressed_on_disk(written):
    with h5py.File(written, "r") as h5:
        for column in SAMPLE_COLUMNS:
            dataset = h5["samples"][column]
            assert dataset.dtype == np.float32, column
            assert dataset.compression == "gzip", column
            assert dataset.shuffle, column
        assert h5["pushes/push_id"].dtype == np.int64
        assert h5["pushes/mass_kg"].dtype == np.float64


def test_frame_round_trip_keeps_column_order_and_values(tmp_path):
    frame = pd.DataFrame(
        {
            "push_id": np.array([3, 1, 2], dtype=np.int64),
            "zeta": [0.5, -1.25, 3.0],
            "alpha": [1e-9, 2.0, 7.5],
        }
    )
    path = tmp_path / "features.h5"
    store.write_frame(path, frame)
    back = store.read_frame(path)
    assert list(back.columns) == ["push_id", "zeta", "alpha"]
    pd.testing.assert_frame_equal(back, frame)
    assert not path.with_name(path.name + ".part").exists()


@pytest.mark.parametrize("content", [None, b"garbage" * 50])
def test_read_frame_of_missing_or_corrupt_file_names_it(tmp_path, content):
    path = tmp_path / "features.h5"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(StoreError) as err:
        store.read_frame(path)
    assert str(path) in str(err.value)


def test_read_file_whose_offsets_are_not_the_running_sum_names_it(written):
    with h5py.File(written, "a") as h5:
        h5["pushes/offset"][1] += 1
    with pytest.raises(StoreError, match="offsets") as err:
        store.read_store(written)
    assert str(written) in str(err.value)


def test_store_of_no_pushes_has_no_rows_and_round_trips(tmp_path):
    empty = store.from_recordings(make_store([0]).pushes.iloc[:0], [], ATTRS)
    assert len(empty) == 0
    path = tmp_path / "empty.h5"
    store.write_store(path, empty)
    assert len(store.read_store(path)) == 0


def test_failed_write_leaves_neither_store_nor_part_file(tmp_path, small):
    broken = store.PushStore(small.pushes, {"t_s": small.samples["t_s"]}, ATTRS)
    path = tmp_path / "pushes.h5"
    with pytest.raises(StoreError, match="fx_n"):
        store.write_store(path, broken)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("order", [(0, 1, 2), (2, 1, 0)])
def test_merge_on_disk_equals_the_merge_in_memory(tmp_path, order):
    shards = _shards()
    paths = []
    for k in order:
        paths.append(tmp_path / f"shard{k}.h5")
        store.write_store(paths[-1], shards[k])
    empty = tmp_path / "empty.h5"
    store.write_store(empty, make_store([], lengths=[]))
    out = tmp_path / "merged.h5"
    assert store.merge_store_files([*paths, empty], out) == 9
    on_disk, in_memory = store.read_store(out), store.merge_stores(list(shards))
    pd.testing.assert_frame_equal(on_disk.pushes, in_memory.pushes[on_disk.pushes.columns], check_dtype=False)
    for column in SAMPLE_COLUMNS:
        np.testing.assert_array_equal(on_disk.samples[column], in_memory.samples[column])
    assert not list(tmp_path.glob("*.part"))


def test_merge_on_disk_refuses_overlapping_shards_naming_one(tmp_path):
    a, b = tmp_path / "a.h5", tmp_path / "b.h5"
    store.write_store(a, make_store([0, 1, 5]))
    store.write_store(b, make_store([2, 3]))
    with pytest.raises(StoreError, match=r"a\.h5|b\.h5"):
        store.merge_store_files([a, b], tmp_path / "out.h5")
    assert not (tmp_path / "out.h5").exists()
