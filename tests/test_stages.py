"""Rule entry points on tiny files: the CSVs and HDF5 files they write, and errors naming inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from _factories import make_store

from pushinertia import store
from pushinertia.feature_sets import CENTRE_NAMES, physics_names
from pushinertia.stages import features as features_stages
from pushinertia.stages import mcube as mcube_stages
from pushinertia.stages import results as results_stages
from pushinertia.stages import simulate as simulate_stages
from pushinertia.store import StoreError

ROOT = Path(__file__).resolve().parents[1]

MASSES = np.linspace(0.5, 5.0, 8)


def load_config(name: str) -> dict:
    with open(ROOT / "config" / name) as fh:
        return yaml.safe_load(fh)


@pytest.fixture
def tiny_store(tmp_path) -> Path:
    """32 ok pushes (8 mass levels × 4) and 3 failed ones, written to disk."""
    ids = list(range(35))
    masses = [*np.repeat(MASSES, 4), MASSES[0], MASSES[3], MASSES[7]]
    statuses = ["ok"] * 32 + ["tilted", "no_contact", "tilted"]
    lengths = [40] * 32 + [20, 0, 25]
    path = tmp_path / "results" / "sim" / "pushes.h5"
    store.write_store(path, make_store(ids, masses=masses, statuses=statuses, lengths=lengths))
    return path


def test_planned_pushes_of_default_config_is_36000():
    assert results_stages.planned_pushes(load_config("config.yaml")) == 36_000


def test_planned_pushes_of_test_config_is_32():
    assert results_stages.planned_pushes(load_config("test.yaml")) == 32  # two μ: heldout_friction needs two


def test_cube_grid_and_profiles_stages_write_the_default_tables(tmp_path):
    config = load_config("config.yaml")
    cubes_csv, profiles_csv = tmp_path / "cubes.csv", tmp_path / "profiles.csv"
    simulate_stages.cube_grid(str(cubes_csv), **config["cube_grid"])
    simulate_stages.push_profiles(str(profiles_csv), **config["push_profiles"])
    cubes, table = pd.read_csv(cubes_csv), pd.read_csv(profiles_csv)
    assert len(cubes) * len(table) == results_stages.planned_pushes(config)
    assert list(cubes.columns[:5]) == ["cube_id", "mass_kg", "friction", "edge_m", "izz_kgm2"]
    assert (cubes[["com_x_m", "com_y_m", "insert_fraction"]] == 0).all().all()  # uniform cubes
    assert (table["length_m"] == config["push_profiles"]["length_m"]).all()
    with_insert = tmp_path / "insert.csv"
    simulate_stages.cube_grid(str(with_insert), **config["cube_grid"], insert=config["cube_insert"], seed=1)
    inserted = pd.read_csv(with_insert)
    assert len(inserted) == len(cubes) and (inserted["insert_fraction"] == 0.8).all()
    assert (inserted["izz_kgm2"] < cubes["izz_kgm2"]).all()


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_simulate_shard_writes_the_engine_into_the_store(tmp_path, engine):
    config = load_config("test.yaml")
    cubes_csv, profiles_csv = tmp_path / "cubes.csv", tmp_path / "profiles.csv"
    simulate_stages.cube_grid(str(cubes_csv), **config["cube_grid"])
    simulate_stages.push_profiles(str(profiles_csv), **config["push_profiles"])
    out = tmp_path / "shard.h5"
    cfg = dict(config["simulate"], engine=engine)
    simulate_stages.simulate_shard(str(cubes_csv), str(profiles_csv), str(out), 0, 8, cfg, 0.05, 1)
    written = store.read_store(out)
    assert written.attrs["engine"] == engine
    assert len(written.pushes) == 4 and (written.pushes["status"] == "ok").all()  # 32 pushes / 8


def test_host_rate_times_a_sample_of_the_configs_plan_in_one_job(tmp_path):
    """Rule host_rate: n pushes drawn from the config's plan (no file of the run read), timed
    over the pushes alone; the rate is pushes over those seconds."""
    config = load_config("test.yaml")
    out = tmp_path / "host_rate.csv"
    args = (config["cube_grid"], config["push_profiles"], config["simulate"], 0.05)
    simulate_stages.host_rate(str(out), *args, n_pushes=3, seed=1)
    (row,) = pd.read_csv(out).to_dict("records")
    assert row["engine"] == "pybullet" and row["pushes"] == 3 and row["seconds"] > 0
    assert row["pushes_per_s"] == pytest.approx(3 / row["seconds"])
    simulate_stages.host_rate(str(out), *args, n_pushes=10_000, seed=1)  # at most the plan
    assert pd.read_csv(out)["pushes"].item() == results_stages.planned_pushes(config) == 32
    with pytest.raises(ValueError, match="no push"):
        simulate_stages.host_rate(str(out), *args, n_pushes=0, seed=1)


def test_push_status_counts_pushes_per_status(tiny_store, tmp_path):
    out = tmp_path / "status.csv"
    features_stages.push_status(str(tiny_store), str(out))
    counts = pd.read_csv(out)
    assert list(counts.columns) == ["dataset", "status", "n_pushes"]
    assert counts.to_dict("records") == [
        {"dataset": "sim", "status": "no_contact", "n_pushes": 1},
        {"dataset": "sim", "status": "ok", "n_pushes": 32},
        {"dataset": "sim", "status": "tilted", "n_pushes": 2},
    ]


def test_split_stage_writes_the_split_of_ok_pushes(tiny_store, tmp_path):
    out = tmp_path / "split.csv"
    cfg = load_config("test.yaml")["split"]
    features_stages.split_pushes(str(tiny_store), str(out), seed=5, **cfg)
    table = pd.read_csv(out)
    assert list(table.columns) == ["push_id", "mass_kg", "split", "fold"]
    assert table["push_id"].tolist() == list(range(32))  # failed pushes 32..34 left out
    test = table["split"] == "test"
    # 1 push from each of the 3 lightest and 3 heaviest levels, 1 from each of the 2 middle ones.
    assert test.sum() == 8
    assert table.loc[test].groupby("mass_kg").size().tolist() == [1] * 8
    assert (table.loc[test, "fold"] == -1).all()
    assert table.loc[~test, "fold"].value_counts().sort_index().tolist() == [8, 8, 8]
    # Rerunning gives the same file.
    again = tmp_path / "again.csv"
    features_stages.split_pushes(str(tiny_store), str(again), seed=5, **cfg)
    assert again.read_text() == out.read_text()


def _feature_args(config: dict) -> dict:
    physics = config["features"]["physics"]
    return {
        "settings": {
            "windows": config["features"]["windows"],
            "statistics": config["features"]["statistics"],
            "savgol_window_s": config["signals"]["savgol_window_s"],
            "savgol_polyorder": config["signals"]["savgol_polyorder"],
            **physics,
        }
    }


def test_features_stage_writes_one_row_per_ok_push(tiny_store, tmp_path):
    out = tmp_path / "features" / "noise0.05.h5"
    features_stages.features(
        str(tiny_store), str(out), noise_level=0.05, **_feature_args(load_config("config.yaml"))
    )
    frame = store.read_frame(out)
    assert frame.shape == (32, 73 + len(physics_names(4)) + len(CENTRE_NAMES))
    assert frame["push_id"].tolist() == list(range(32))
    assert np.isfinite(frame.drop(columns="push_id").to_numpy()).all()


def test_features_stage_on_corrupt_store_names_the_store(tmp_path):
    bad = tmp_path / "results" / "sim" / "pushes.h5"
    bad.parent.mkdir(parents=True)
    bad.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\x00garbage" * 64)
    out = tmp_path / "features.h5"
    with pytest.raises(StoreError) as err:
        features_stages.features(
            str(bad), str(out), noise_level=0.05, **_feature_args(load_config("config.yaml"))
        )
    assert str(bad) in str(err.value)
    assert not out.exists()


def test_features_stage_on_missing_store_names_the_store(tmp_path):
    missing = tmp_path / "pushes.h5"
    with pytest.raises(StoreError, match="does not exist") as err:
        features_stages.features(
            str(missing), str(tmp_path / "f.h5"), 0.05, **_feature_args(load_config("config.yaml"))
        )
    assert str(missing) in str(err.value)


def test_merge_shards_stage_writes_one_sorted_store(tmp_path):
    a, b = tmp_path / "shard1.h5", tmp_path / "shard0.h5"
    store.write_store(a, make_store([3, 4, 5]))
    store.write_store(b, make_store([0, 1, 2]))
    out = tmp_path / "pushes.h5"
    simulate_stages.merge_shards([str(a), str(b)], str(out))
    merged = store.read_store(out)
    assert merged.pushes["push_id"].tolist() == [0, 1, 2, 3, 4, 5]
    assert len(merged.samples["t_s"]) == merged.pushes["n_samples"].sum()


def _prediction_csv(path: Path, noise: float, start_m: list[float], ry_pred: list[float]) -> str:
    n = len(start_m)
    frame = pd.DataFrame(
        {
            "push_id": np.arange(n),
            "dataset": "sim",
            "noise_level": noise,
            "object": "cube000",
            "surface": "μ=0.40",
            "friction": 0.4,
            "mass_kg": 1.0,
            "start_m": start_m,
            "gt_mass": 1.0,
            "pred_mass": 1.1,
            "gt_inertia": 1e-3,
            "pred_inertia": 1e-3,
            "gt_com_x": 0.05,
            "pred_com_x": 0.05,
            "gt_com_y": [-s for s in start_m],
            "pred_com_y": ry_pred,
        }
    )
    frame.to_csv(path, index=False)
    return str(path)


def test_results_table_has_one_row_per_noise_level_and_parameter_in_order(tmp_path):
    csvs = [_prediction_csv(tmp_path / f"p{n}.csv", n, [0.0, 0.01], [0.0, -0.01]) for n in (0.12, 0.05)]
    out = {k: str(tmp_path / f"table1.{k}") for k in ("csv", "md", "tex")}
    labels = [{"configuration": "model"}, {"configuration": "model"}]
    results_stages.results_table(csvs, labels, out["csv"], out["md"], out["tex"])
    table = pd.read_csv(out["csv"])
    assert table[["noise_level", "parameter"]].values.tolist() == [
        [level, p] for level in (0.12, 0.05) for p in ("mass", "inertia", "com_x", "com_y")
    ]
    assert set(table["configuration"]) == {"model"}
    # mass is 10% over: APD = 2(1 - 1.1)/2.1 = -9.52%
    assert table.loc[table["parameter"] == "mass", "bias_apd_pct"].to_numpy() == pytest.approx(
        -200 * 0.1 / 2.1
    )


def test_error_by_start_shows_the_face_centre_start_at_200_percent(tmp_path):
    # A centre start has ry = 0: any non-zero estimate is a 200% APD; the absolute error stays small.
    csv = _prediction_csv(tmp_path / "p.csv", 0.05, [0.0, 0.0, 0.02, 0.02], [0.001, -0.001, -0.02, -0.02])
    out = tmp_path / "by_start.csv"
    results_stages.error_by_start([csv], str(out))
    table = pd.read_csv(out).set_index("start_mm")
    assert table.loc[0.0, "mean_abs_apd_pct"] == pytest.approx(200.0)
    assert table.loc[0.0, "mae"] == pytest.approx(1.0)  # mm
    assert table.loc[20.0, "mean_abs_apd_pct"] == pytest.approx(0.0)
    assert set(table["parameter"]) == {"com_y"}


def test_mcube_stages_ingest_shards_and_merge_them_with_their_self_check(tmp_path):
    from _mcube_files import Motion, write_motion

    root = tmp_path / "copy"
    for shape, side in (("rect1", 0), ("rect1", 2), ("hex", 3)):
        write_motion(root, Motion(shape=shape, side=side, s=0.4))
    settings = {"rate_hz": 100.0, "constant_speed_only": True, "savgol_window_s": 0.1}
    shards = {"stores": [], "checks": [], "skipped": [], "groups": []}
    for k in range(2):
        paths = {kind: str(tmp_path / f"{k}_{kind}.{'h5' if kind == 'stores' else 'csv'}") for kind in shards}
        mcube_stages.mcube_ingest_shard(
            str(root),
            k,
            2,
            paths["stores"],
            paths["checks"],
            paths["skipped"],
            paths["groups"],
            str(ROOT / "src/pushinertia/data/mcube_objects.csv"),
            str(ROOT / "src/pushinertia/data/mcube_surfaces.csv"),
            settings,
        )
        for kind in shards:
            shards[kind].append(paths[kind])
    out = {
        name: str(tmp_path / name)
        for name in ("pushes.h5", "checks.csv", "skipped.csv", "counts.csv", "self.csv")
    }
    mcube_stages.mcube_merge(str(root), shards, *out.values())
    merged = store.read_store(out["pushes.h5"])
    assert merged.pushes["object"].tolist() == ["rect1", "rect1", "hex"] and set(merged.pushes["status"]) == {
        "ok"
    }
    self_check = pd.read_csv(out["self.csv"])
    assert self_check[["surface", "shape"]].values.tolist() == [["abs", "rect1"], ["abs", "hex"]]
    assert (self_check["median_gap_mm"] < 0.01).all()


def test_mcube_merge_of_nothing_usable_names_the_root(tmp_path):
    from pushinertia.mcube import ingest

    shards = {"stores": [], "checks": [], "skipped": [], "groups": []}
    empty = store.PushStore(
        pd.DataFrame(columns=list(store.PUSH_COLUMNS)),
        {c: np.zeros(0, np.float32) for c in store.SAMPLE_COLUMNS},
    )
    store.write_store(tmp_path / "s.h5", empty)
    pd.DataFrame(columns=ingest.CHECK_COLUMNS).to_csv(tmp_path / "c.csv", index=False)
    pd.DataFrame(columns=ingest.SKIP_COLUMNS).to_csv(tmp_path / "k.csv", index=False)
    ingest.check_summary(
        pd.read_csv(tmp_path / "c.csv"), pd.read_csv(tmp_path / "k.csv"), "abs", "rect1"
    ).to_csv(tmp_path / "g.csv", index=False)
    for kind, name in (("stores", "s.h5"), ("checks", "c.csv"), ("skipped", "k.csv"), ("groups", "g.csv")):
        shards[kind].append(str(tmp_path / name))
    with pytest.raises(Exception, match="no usable M-Cube push under /data/copy"):
        mcube_stages.mcube_merge("/data/copy", shards, *(str(tmp_path / f"out{k}") for k in range(5)))


def test_coverage_by_speed_counts_each_speeds_pushes_inside_their_intervals(tmp_path):
    frame = pd.read_csv(_prediction_csv(tmp_path / "p.csv", 0.05, [0.0] * 6, [0.0] * 6))
    frame["speed_mps"] = [0.01, 0.01, 0.01, 0.01, 0.06, 0.06]
    # mass is predicted 1.1 for a truth of 1.0: three slow pushes' intervals miss it
    frame["lo_mass"], frame["hi_mass"] = [1.05, 1.05, 1.05, 0.9, 0.9, 0.9], 1.2
    path = tmp_path / "best.csv"
    frame.to_csv(path, index=False)
    out = tmp_path / "coverage.csv"
    results_stages.coverage_by(
        [str(path)], [{"protocol": "paper", "configuration": "best"}], str(out), "speed"
    )
    table = pd.read_csv(out).query("parameter == 'mass'").set_index("speed_mps")
    assert table["coverage_pct"].to_dict() == {0.01: 25.0, 0.06: 100.0}
    assert table["n_test"].to_dict() == {0.01: 4, 0.06: 2}
    assert set(table["protocol"]) == {"paper"} and set(table["configuration"]) == {"best"}


def test_coverage_by_level_counts_each_held_out_levels_pushes_and_leaves_the_others_out(tmp_path):
    frame = pd.read_csv(_prediction_csv(tmp_path / "p.csv", 0.05, [0.0] * 6, [0.0] * 6))
    frame["friction"] = [0.2, 0.2, 0.2, 0.4, 0.4, 0.6]
    frame["lo_mass"], frame["hi_mass"] = [1.05, 1.05, 0.9, 0.9, 0.9, 0.9], 1.2  # truth 1.0
    path = tmp_path / "best.csv"
    frame.to_csv(path, index=False)
    out = tmp_path / "coverage.csv"
    labels = [
        {"protocol": p, "configuration": "best"} for p in ("heldout_friction", "paper", "heldout_objects")
    ]
    results_stages.coverage_by([str(path)] * 3, labels, str(out), "level")
    table = pd.read_csv(out).query("parameter == 'mass'").set_index("held_out")
    assert set(table["protocol"]) == {"heldout_friction"}  # the paper split and cubes have no level
    assert table["coverage_pct"].round(1).to_dict() == {0.2: 33.3, 0.4: 100.0, 0.6: 100.0}
    assert table["n_test"].to_dict() == {0.2: 3, 0.4: 2, 0.6: 1}
    results_stages.coverage_by([str(path)], labels[1:2], str(out), "level")
    assert not len(pd.read_csv(out))  # no held-out level in the run: an empty table
    with pytest.raises(ValueError, match="coverage by 'surface'"):
        results_stages.coverage_by([str(path)], labels[:1], str(out), "surface")


def test_coverage_by_level_states_each_levels_flagged_share_and_the_unflagged_pushes_coverage(tmp_path):
    frame = pd.read_csv(_prediction_csv(tmp_path / "p.csv", 0.05, [0.0] * 6, [0.0] * 6))
    frame["friction"] = [0.2, 0.2, 0.2, 0.2, 0.4, 0.6]
    frame["lo_mass"], frame["hi_mass"] = [1.05, 1.05, 0.9, 0.9, 0.9, 0.9], 1.2  # truth 1.0
    # μ 0.2: both uncovered pushes and one covered flagged; μ 0.6: its one push flagged
    frame["out_of_domain"] = [True, True, True, False, False, True]
    path = tmp_path / "best.csv"
    frame.to_csv(path, index=False)
    out = tmp_path / "coverage.csv"
    label = [{"protocol": "heldout_friction", "configuration": "best"}]
    results_stages.coverage_by([str(path)], label, str(out), "level")
    table = pd.read_csv(out).query("parameter == 'mass'").set_index("held_out")
    assert table["coverage_pct"].to_dict() == {0.2: 50.0, 0.4: 100.0, 0.6: 100.0}
    assert table["flagged_pct"].to_dict() == {0.2: 75.0, 0.4: 0.0, 0.6: 100.0}
    assert table["coverage_unflagged_pct"].iloc[:2].to_dict() == {0.2: 100.0, 0.4: 100.0}
    assert np.isnan(table.at[0.6, "coverage_unflagged_pct"])  # no unflagged push to cover
    # predictions without the flag (a model saved before it): the columns stay, empty
    frame.drop(columns="out_of_domain").to_csv(path, index=False)
    results_stages.coverage_by([str(path)], label, str(out), "level")
    table = pd.read_csv(out)
    assert table["flagged_pct"].isna().all() and table["coverage_unflagged_pct"].isna().all()


def test_coverage_by_mass_counts_the_paper_splits_pushes_per_mass_level_only(tmp_path):
    frame = pd.read_csv(_prediction_csv(tmp_path / "p.csv", 0.05, [0.0] * 6, [0.0] * 6))
    frame["mass_kg"] = [0.5, 0.5, 0.5, 2.0, 5.0, 5.0]
    frame["lo_mass"], frame["hi_mass"] = [1.05, 0.9, 0.9, 0.9, 1.05, 0.9], 1.2  # truth 1.0
    path = tmp_path / "best.csv"
    frame.to_csv(path, index=False)
    out = tmp_path / "coverage.csv"
    labels = [{"protocol": p, "configuration": "best"} for p in ("heldout_mass", "paper")]
    results_stages.coverage_by([str(path)] * 2, labels, str(out), "mass")
    table = pd.read_csv(out).query("parameter == 'mass'").set_index("mass_kg")
    assert set(table["protocol"]) == {"paper"}  # held-out levels have their own table
    assert table["coverage_pct"].round(1).to_dict() == {0.5: 66.7, 2.0: 100.0, 5.0: 50.0}
    assert table["n_test"].to_dict() == {0.5: 3, 2.0: 1, 5.0: 2}
    results_stages.coverage_by([str(path)], labels[:1], str(out), "mass")
    assert not len(pd.read_csv(out))  # no paper protocol in the run: an empty table


@pytest.mark.parametrize("stage", ["checks", "features", "mcube", "results", "simulate", "surface"])
def test_stage_import_leaves_slow_scipy_modules_out(stage):
    """A rule's job imports its stage module before any work: scipy.stats and scipy.signal
    (most of a second and over a second to import) load only in the functions that use them,
    so the run's hundreds of small jobs do not pay for them (the model stage needs
    scikit-learn, which imports scipy.stats itself)."""
    import subprocess
    import sys

    probe = (
        f"import sys; import pushinertia.stages.{stage}; "
        "print(sorted(m for m in ('scipy.stats', 'scipy.signal') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
