"""`pushinertia predict` and the Estimator API: a bundle trained by the train stage on a small
synthetic store, its model card, every input kind and every bad-input case."""

from __future__ import annotations

import io
import json
import os
import shutil
import site
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _factories import FEATURE_SETTINGS, constant_velocity_recording, make_store, tiny_variant, train_model
from _mcube_files import file_bytes, named_streams, push_name, write_push
from _workflow import copy_package

from pushinertia import Estimator, cli, evaluation, store
from pushinertia import card as cards
from pushinertia.card import CardError, card_path
from pushinertia.features import FeatureSettings
from pushinertia.inputs import CSV_COLUMNS, InputError
from pushinertia.metrics import PARAMETERS
from pushinertia.model_file import load_bundle, save_bundle
from pushinertia.stages import features as features_stages

MASSES = np.linspace(0.5, 5.0, 8)
NOISE = 0.05
SETTINGS = FEATURE_SETTINGS
VARIANT = tiny_variant(5)


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> dict[str, Path]:
    """A store of 40 pushes, its features at noise 0.05, the paper split and a trained bundle."""
    work = tmp_path_factory.mktemp("predict")
    store_h5 = work / "pushes.h5"
    store.write_store(store_h5, make_store(range(40), masses=np.repeat(MASSES, 5), lengths=[150] * 40))
    features_h5, split_csv, folds_csv = work / "features.h5", work / "split.csv", work / "folds.csv"
    features_stages.features(str(store_h5), str(features_h5), NOISE, SETTINGS)
    features_stages.split_pushes(str(store_h5), str(split_csv), 0.2, 1, 0.05, 3, 7)
    features_stages.protocol_folds(
        str(store_h5), str(split_csv), str(folds_csv), "paper", 3, 7, "friction", "object"
    )
    files = {"work": work, "store": store_h5, "features": features_h5, "folds": folds_csv}
    return files | {"model": _train(files, "model", VARIANT)}


def _train(files: dict, name: str, variant: dict, copies_h5: Path | None = None) -> Path:
    """Rule train's stage on the fixture's store, features and folds; returns the model file."""
    return train_model(
        files["features"],
        files["store"],
        files["folds"],
        files["work"],
        name,
        variant,
        NOISE,
        "best",
        copies_h5,
    )


def test_train_predicts_the_test_pushes_as_the_saved_bundle_does(trained):
    """Rule train writes the paper protocol's predictions itself: they must be those of the
    bundle it saved, read back, for exactly the split's test pushes."""
    written = pd.read_csv(trained["work"] / "model_paper.csv")
    folds = pd.read_csv(trained["folds"])
    test = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
    assert len(test) and sorted(written["push_id"].unique()) == sorted(test)
    assert (written[["fold", "protocol", "variant"]] == [-1, "paper", "best"]).all(axis=None)
    pushes = store.read_store(trained["store"], samples=False).pushes
    again = evaluation.predict_test(
        load_bundle(trained["model"]), store.read_frame(trained["features"]), pushes, test
    )
    assert any(c.startswith("lo_") for c in again.columns)
    pd.testing.assert_frame_equal(written[list(again.columns)], again, check_dtype=False)
    fits = pd.read_csv(trained["work"] / "model_paper_fits.csv")
    assert -1 in fits["fold"].tolist()  # the final fit is recorded


def _csv(path: Path, recording: dict) -> Path:
    pd.DataFrame({c: recording[c] for c in CSV_COLUMNS}).to_csv(path, index=False)
    return path


def test_a_variant_of_three_noise_draws_trains_on_rule_feature_draws_file_and_says_so(trained):
    work = trained["work"]
    copies = work / "features_draws3.h5"
    features_stages.features(str(trained["store"]), str(copies), NOISE, SETTINGS, draws=(1, 2))
    drawn = store.read_frame(copies)
    assert sorted(drawn["draw"].unique()) == [1, 2]
    assert len(drawn) == 2 * len(store.read_frame(trained["features"]))
    variant = dict(VARIANT, noise_draws=3)
    model = _train(trained, "drawn", variant, copies)
    assert json.loads(card_path(model).read_text())["variant"]["noise_draws"] == 3
    plain = load_bundle(trained["model"]).estimator.predict(
        evaluation.design(store.read_frame(trained["features"]), [0, 1, 2], load_bundle(model).columns)
    )
    assert not np.allclose(
        load_bundle(model).estimator.predict(
            evaluation.design(store.read_frame(trained["features"]), [0, 1, 2], load_bundle(model).columns)
        ),
        plain,
    )
    # the file must hold exactly the draws asked for, and be given
    with pytest.raises(ValueError, match=r"features_draws3.h5 holds noise draws \[1, 2\], noise_draws 4"):
        _train(trained, "bad", dict(VARIANT, noise_draws=4), copies)
    with pytest.raises(ValueError, match="noise_draws 3 needs the file of the extra draws"):
        _train(trained, "bad", variant)


def test_the_card_records_data_settings_learner_scores_and_versions(trained):
    card = json.loads(card_path(trained["model"]).read_text())
    assert card["dataset"] == "sim" and card["protocol"] == "paper" and card["noise_level"] == NOISE
    assert len(card["store"]["sha256"]) == 64
    assert card["features"]["settings"]["statistics"] == SETTINGS["statistics"]
    assert card["variant"]["learner"] == "random_forest" and card["variant"]["params"] == {"n_estimators": 5}
    assert set(card["cv_mean_abs_apd_pct"]) == {"mass", "inertia", "com_x", "com_y", "friction"}
    assert {"numpy", "scikit-learn", "pushinertia", "python"} <= set(card["versions"])
    assert card["domain"]["speed_mps"][0] < card["domain"]["speed_mps"][1]
    assert card["domain"]["sample_rate_hz"] == pytest.approx([100.0, 100.0], rel=1e-3)


def test_the_card_states_the_true_values_its_training_pushes_span(trained):
    # the split's training pushes, each parameter in its display unit
    card = json.loads(card_path(trained["model"]).read_text())
    folds = pd.read_csv(trained["folds"])
    pushes = store.read_store(trained["store"], samples=False).pushes.set_index("push_id")
    train = pushes.loc[folds.loc[folds["role"] != "test", "push_id"]]
    assert set(card["targets"]) == {"mass", "inertia", "com_x", "com_y", "friction"}
    assert card["targets"]["mass"] == {
        "range": [train["mass_kg"].min(), train["mass_kg"].max()],
        "unit": "kg",
    }
    assert card["targets"]["com_y"]["range"] == pytest.approx(
        [1000 * train["ry_m"].min(), 1000 * train["ry_m"].max()]
    )
    assert card["targets"]["com_y"]["unit"] == "mm"
    # and what pushed them: the training pushes' objects by shape, engines and surfaces
    assert card["objects"] == {
        "n_objects": train["object"].nunique(),
        "shapes": {"cube": train["object"].nunique()},
        "engines": sorted(train["engine"].unique()),
        "surfaces": sorted(train["surface"].unique()),
    }


def test_the_training_objects_count_objects_not_pushes():
    meta = pd.DataFrame(
        {
            "object": ["rect1", "rect1", "rect1", "hex", "tri1", "tri2"],
            "shape": ["rectangle", "rectangle", "rectangle", "hexagon", "triangle", "triangle"],
            "engine": ["pybullet", "mujoco", "pybullet", "pybullet", "mujoco", "pybullet"],
            "surface": ["abs", "abs", "plywood", "abs", "pu", "abs"],
        }
    )
    assert cards.training_objects(meta) == {
        "n_objects": 4,
        "shapes": {"rectangle": 1, "hexagon": 1, "triangle": 2},
        "engines": ["mujoco", "pybullet"],
        "surfaces": ["abs", "plywood", "pu"],
    }


def test_predictions_of_the_stores_test_pushes_equal_the_workflows(trained):
    bundle = load_bundle(trained["model"])
    folds = pd.read_csv(trained["folds"])
    ids = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
    expected = evaluation.predict_test(
        bundle,
        store.read_frame(trained["features"]),
        store.read_store(trained["store"], samples=False).pushes,
        ids,
    )
    got = Estimator.load(trained["model"]).predict(trained["store"]).set_index("push")
    got = got.loc[[str(i) for i in ids]]
    for name, column in (("mass", "mass_kg"), ("com_y", "ry_m"), ("friction", "friction")):
        np.testing.assert_allclose(got[column], expected[f"pred_{name}"], rtol=1e-12)
        np.testing.assert_allclose(got[f"{column}_lo"], expected[f"lo_{name}"], rtol=1e-12)
        np.testing.assert_allclose(got[f"gt_{column}"], expected[f"gt_{name}"])


def test_a_csv_of_raw_channels_predicts_as_its_recording(trained, tmp_path):
    recording = constant_velocity_recording(150, 0.02, phase=0.3)
    est = Estimator.load(trained["model"])
    direct = est.predict(recording, face_angle_rad=0.0)
    from_csv = est.predict(_csv(tmp_path / "push.csv", recording), face_angle_rad=0.0)
    columns = ["mass_kg", "izz_kgm2", "rx_m", "ry_m", "friction", "mass_kg_lo", "mass_kg_hi"]
    np.testing.assert_allclose(from_csv[columns].to_numpy(), direct[columns].to_numpy(), rtol=1e-6)
    assert (from_csv["mass_kg_lo"] < from_csv["mass_kg"]).all() and (
        from_csv["mass_kg"] < from_csv["mass_kg_hi"]
    ).all()


def test_a_push_outside_the_training_domain_is_predicted_with_a_warning(trained):
    fast = constant_velocity_recording(150, 0.2)
    row = Estimator.load(trained["model"]).predict(fast, face_angle_rad=0.0).iloc[0]
    assert "speed_mps" in row["warnings"] and "outside the training range" in row["warnings"]
    slow = constant_velocity_recording(150, 0.02)
    assert Estimator.load(trained["model"]).predict(slow, face_angle_rad=0.0).iloc[0]["warnings"] == ""


def test_an_estimate_outside_the_true_values_the_model_trained_on_is_warned(trained, tmp_path):
    # the card's targets narrowed below the estimate: the warning names the parameter, its value
    # in the card's unit and the range, and no other parameter
    slow = constant_velocity_recording(150, 0.02)
    estimate = Estimator.load(trained["model"]).predict(slow, face_angle_rad=0.0).iloc[0]
    model = tmp_path / "narrow.skops"
    model.write_bytes(trained["model"].read_bytes())
    card = json.loads(card_path(trained["model"]).read_text())
    card["targets"]["mass"]["range"] = [10 * estimate["mass_kg"], 20 * estimate["mass_kg"]]
    card["targets"]["com_y"]["range"] = [1000 * estimate["ry_m"] - 50, 1000 * estimate["ry_m"] + 50]
    card_path(model).write_text(json.dumps(card))
    warnings = Estimator.load(model).predict(slow, face_angle_rad=0.0).iloc[0]["warnings"]
    assert warnings == (
        f"mass estimate {estimate['mass_kg']:.4g} kg outside the true values it trained on "
        f"[{10 * estimate['mass_kg']:.4g}, {20 * estimate['mass_kg']:.4g}] kg: extrapolated"
    )


def test_an_mcube_file_round_trips_with_the_objects_truth(trained, tmp_path):
    name = push_name(surface="abs", shape="rect1", speed=20, side=0, s=0.5)
    path = write_push(tmp_path, name, named_streams(name, duration_s=1.5))
    table, failures = Estimator.load(trained["model"]).predict_each(path)
    assert not failures, failures
    assert len(table) == 1 and table["push"].iat[0] == name
    assert table["gt_mass_kg"].iat[0] > 0 and np.isfinite(table["mass_kg"].iat[0])


def _bad_inputs(folder: Path, good: dict) -> dict[str, str]:
    """file name -> a phrase its error must hold."""
    (folder / "notes.csv").write_text("a,b\n1,2\n")
    (folder / "empty.csv").write_text("")
    (folder / "random.h5").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 20)
    mm = {**good, **{c: good[c] * 1000 for c in ("tip_x_m", "tip_y_m", "object_x_m", "object_y_m")}}
    _csv(folder / "millimetres.csv", mm)
    _csv(folder / "degrees.csv", {**good, "object_yaw_rad": np.degrees(good["object_yaw_rad"]) + 30})
    _csv(folder / "short.csv", {c: v[:8] for c, v in good.items()})
    nan = {**good, "fx_n": np.where(np.arange(len(good["t_s"])) == 5, np.nan, good["fx_n"])}
    _csv(folder / "nan.csv", nan)
    name = push_name(surface="abs", shape="rect1", speed=20, side=0, s=0.5)
    whole = file_bytes(name, named_streams(name, duration_s=1.5))
    (folder / name).write_bytes(whole[: len(whole) // 3])
    return {
        "notes.csv": "lacks column",
        "empty.csv": "not a readable CSV",
        "random.h5": "truncated",
        "millimetres.csv": "millimetres",
        "degrees.csv": "degrees",
        "short.csv": "too short",
        "nan.csv": "NaN",
        name: "truncated",
    }


def test_every_bad_input_fails_naming_the_file_and_why_and_the_rest_are_predicted(trained, tmp_path, capsys):
    good = constant_velocity_recording(150, 0.02)
    _csv(tmp_path / "good.csv", good)
    expected = _bad_inputs(tmp_path, good)
    code = cli.main(
        ["predict", str(tmp_path), "--model", str(trained["model"]), "--face-angle", "0", "--format", "csv"]
    )
    out, err = capsys.readouterr()
    assert code == 1
    table = pd.read_csv(io.StringIO(out))
    assert table["push"].tolist() == ["good"]
    assert len([line for line in err.splitlines() if line.startswith("failed:")]) == len(expected)
    for name, phrase in expected.items():
        lines = [line for line in err.splitlines() if line.startswith("failed:") and name in line]
        assert lines, f"no failure line for {name}:\n{err}"
        assert phrase in lines[0], lines[0]


def test_a_raw_recording_without_its_face_angle_or_with_degrees_is_refused(trained, tmp_path):
    est = Estimator.load(trained["model"])
    path = _csv(tmp_path / "push.csv", constant_velocity_recording(150, 0.02))
    with pytest.raises(InputError, match="face angle"):
        est.predict(path)
    table, failures = est.predict_each(constant_velocity_recording(150, 0.02))
    assert len(table) == 0 and "face angle" in failures[0].reason
    with pytest.raises(InputError, match="degrees"):
        est.predict(path, face_angle_rad=90.0)


def test_the_command_prints_a_table_csv_or_json_and_exits_0(trained, capsys):
    for fmt in ("table", "csv", "json"):
        assert (
            cli.main(["predict", str(trained["store"]), "--model", str(trained["model"]), "--format", fmt])
            == 0
        )
        out = capsys.readouterr().out
        if fmt == "json":
            rows = json.loads(out)
            assert len(rows) == 40 and {"mass_kg", "mass_kg_lo", "mass_kg_hi", "friction"} <= set(rows[0])
        else:
            assert "mass_kg" in out and "ry_m_hi" in out


@pytest.mark.parametrize(
    ("edit", "phrase"),
    [
        (lambda card: card["features"].update(version=999), "features version"),
        (lambda card: card["features"]["settings"].update(statistics=["mean", "kurtosis"]), "kurtosis"),
        (lambda card: card["features"]["settings"].update(smoothing="gauss"), "cannot reproduce"),
        (lambda card: card["features"]["columns"].append("fx_w9_mean"), "fx_w9_mean"),
        (lambda card: card.update(card_version=0), "card version"),
    ],
)
def test_a_card_this_code_cannot_reproduce_is_refused(trained, tmp_path, capsys, edit, phrase):
    model = tmp_path / "model.skops"
    shutil.copy(trained["model"], model)
    card = json.loads(card_path(trained["model"]).read_text())
    edit(card)
    card_path(model).write_text(json.dumps(card))
    with pytest.raises(CardError, match=phrase):
        Estimator.load(model)
    assert cli.main(["predict", str(trained["store"]), "--model", str(model)]) == 2
    assert phrase in capsys.readouterr().err


def test_a_card_that_counts_its_window_in_samples_predicts_as_before(trained, tmp_path):
    """Cards written before signals.savgol_window_s held the window in samples at their rate."""
    model = tmp_path / "model.skops"
    shutil.copy(trained["model"], model)
    card = json.loads(card_path(trained["model"]).read_text())
    settings = card["features"]["settings"]
    settings["savgol_window"] = round(settings.pop("savgol_window_s") * 100) + 1
    card_path(model).write_text(json.dumps(card))
    old = Estimator.load(model)
    assert old.settings_ == Estimator.load(trained["model"]).settings_
    new = Estimator.load(trained["model"])
    assert old.min_samples == new.min_samples == 12  # 11 for the window, 12 for the start windows
    pd.testing.assert_frame_equal(old.predict(trained["store"]), new.predict(trained["store"]))


def test_a_model_without_its_card_is_refused(trained, tmp_path):
    model = tmp_path / "model.skops"
    shutil.copy(trained["model"], model)
    with pytest.raises(CardError, match="no model card"):
        Estimator.load(model)


def test_a_plain_install_in_a_fresh_venv_gives_a_working_command(trained, tmp_path):
    """`pip install .` (not editable) into a new venv: its `pushinertia predict` gives the same
    estimates as the checkout's. The venv sees this environment's libraries through a .pth line
    (no network here), never the checkout's package."""
    fresh = tmp_path / "venv"
    subprocess.run([sys._base_executable, "-m", "venv", "--without-pip", str(fresh)], check=True, timeout=120)
    fresh_site = next((fresh / "lib").glob("python*/site-packages"))
    (fresh_site / "deps.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    python = fresh / "bin" / "python"
    source = copy_package(tmp_path / "source")
    # the fresh venv's own package, not one a PYTHONPATH of this shell points at
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    install = [
        str(python),
        "-m",
        "pip",
        "install",
        "-q",
        "--no-deps",
        "--no-build-isolation",
        "--no-index",
        str(source),
    ]
    done = subprocess.run(install, capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    where = subprocess.run(
        [str(python), "-c", "import pushinertia; print(pushinertia.__file__)"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
    )
    assert where.stdout.startswith(str(fresh_site)), where.stdout + where.stderr
    command = [
        str(fresh / "bin" / "pushinertia"),
        "predict",
        str(trained["store"]),
        "--model",
        str(trained["model"]),
    ]
    run = subprocess.run(
        [*command, "--format", "json"], capture_output=True, text=True, cwd=tmp_path, timeout=300, env=env
    )
    assert run.returncode == 0, run.stderr[-3000:]
    got = pd.DataFrame(json.loads(run.stdout))
    want = Estimator.load(trained["model"]).predict(trained["store"])
    np.testing.assert_allclose(got["mass_kg"], want["mass_kg"], rtol=1e-12)


def test_a_new_push_takes_the_widths_of_its_own_measured_speeds_group(trained, tmp_path):
    bundle = load_bundle(trained["model"])
    one = np.atleast_2d(bundle.widths)[0]
    bundle.edges, bundle.widths = (0.03,), np.vstack([one, 2 * one])  # slower than 0.03 m/s: group 0
    model = tmp_path / "grouped.skops"
    save_bundle(bundle, model)
    card_path(model).write_text(card_path(trained["model"]).read_text())
    est = Estimator.load(model)
    mass = PARAMETERS["mass"][0]
    for speed, group in ((0.02, 0), (0.05, 1)):
        row = est.predict(constant_velocity_recording(150, speed), face_angle_rad=0.0).iloc[0]
        assert row["interval_group"] == group
        np.testing.assert_allclose(np.log(row[f"{mass}_hi"] / row[mass]), (1 + group) * one[0])


def test_the_model_card_holds_the_widths_of_every_speed_group_and_their_edges(trained):
    card = json.loads(card_path(trained["model"]).read_text())["intervals"]
    assert card["group_feature"] == "phys_speed_mps" and card["group_edges"] == []  # 40 pushes: one group
    assert len(card["half_widths"]) == 1 and len(card["half_widths"][0]) == len(PARAMETERS)
    grouped = cards.model_card(
        dataset="sim",
        store_path=trained["store"],
        protocol="paper",
        noise_level=NOISE,
        settings=FeatureSettings.from_dict(SETTINGS),
        variant=VARIANT,
        columns=[],
        coverage=0.9,
        widths=np.ones((3, 5)),
        cv=pd.DataFrame(),
        domain={},
        n_train=0,
        seed=0,
        edges=(0.015, 0.03),
    )["intervals"]
    assert grouped["group_edges"] == [0.015, 0.03] and np.shape(grouped["half_widths"]) == (3, 5)


def test_predict_scores_every_push_and_flags_one_unlike_the_training_pushes(trained, capsys):
    est = Estimator.load(trained["model"])
    like = constant_velocity_recording(150, 0.02)
    # forty times the push force of any training push, at the same motion: no cube of the
    # training set is pushed like that, whatever the coarse ranges say of speed and duration
    strong = dict(like, fx_n=40 * like["fx_n"], fy_n=40 * like["fy_n"], mz_nm=40 * like["mz_nm"])
    table = est.predict([like, strong], face_angle_rad=0.0)
    assert list(table.columns[-3:]) == ["domain_score", "out_of_domain", "warnings"]  # no --friction
    threshold = load_bundle(trained["model"]).domain.threshold
    assert table["domain_score"].iloc[1] > threshold and table["out_of_domain"].tolist() == [False, True]
    assert "out of domain" in table["warnings"].iloc[1] and "out of domain" not in table["warnings"].iloc[0]
    assert cli.main(["card", str(trained["model"])]) == 0
    assert f"above {threshold:.4g}" in capsys.readouterr().out


def test_the_card_records_the_flags_threshold_and_how_it_was_set(trained):
    flag = json.loads(card_path(trained["model"]).read_text())["out_of_domain"]
    bundle = load_bundle(trained["model"])
    assert flag["threshold"] == bundle.domain.threshold and flag["share"] == 0.01
    assert flag["n_features"] == len(bundle.columns) and flag["n_folds"] == 3
    assert "out-of-fold" in flag["calibration"] and flag["method"] == "mahalanobis"


def test_a_cross_test_carries_each_pushs_domain_score_and_flag(trained, tmp_path):
    from pushinertia.stages import model as model_stages

    out = tmp_path / "cross.csv"
    model_stages.cross_test(
        str(trained["model"]), str(trained["features"]), str(trained["store"]), str(out), NOISE, "sim", "best"
    )
    written = pd.read_csv(out)
    frame = store.read_frame(trained["features"]).set_index("push_id").loc[written["push_id"]]
    bundle = load_bundle(trained["model"])
    np.testing.assert_allclose(written["domain_score"], bundle.domain_score(frame))
    assert written["out_of_domain"].dtype == bool
    assert written["out_of_domain"].tolist() == list(bundle.out_of_domain(frame))


def test_a_cross_test_marks_each_estimate_outside_the_true_values_its_model_trained_on(trained, tmp_path):
    # the card's mass range narrowed to the middle of the estimates: those beyond it by more
    # than the 5 % slack are marked, the rest not; a parameter the card spans is never marked
    from pushinertia.stages import model as model_stages

    args = (str(trained["model"]), str(trained["features"]), str(trained["store"]))
    plain = tmp_path / "plain.csv"
    model_stages.cross_test(*args, str(plain), NOISE, "sim", "best")
    assert not any(c.startswith("extrapolated_") for c in pd.read_csv(plain))  # no card: no marks
    mass = pd.read_csv(plain)["pred_mass"].to_numpy()
    lo, hi = np.quantile(mass, [0.25, 0.75])
    card = json.loads(card_path(trained["model"]).read_text())
    card["targets"]["mass"]["range"] = [float(lo), float(hi)]
    narrowed = tmp_path / "narrow.json"
    narrowed.write_text(json.dumps(card))
    out = tmp_path / "cross.csv"
    model_stages.cross_test(*args, str(out), NOISE, "sim", "best", card_json=str(narrowed))
    written = pd.read_csv(out)
    slack = cards.DOMAIN_TOLERANCE * max(abs(lo), abs(hi))
    expected = (mass < lo - slack) | (mass > hi + slack)
    assert 0 < expected.sum() < len(mass)
    assert written["extrapolated_mass"].tolist() == expected.tolist()
    assert written["extrapolated_com_x"].dtype == bool and not written["extrapolated_com_x"].any()
    # the one rule: each marked push is one `pushinertia predict` warns of, and only those
    for row, marked in zip(written.itertuples(), written["extrapolated_mass"], strict=True):
        assert bool(cards.outside_targets(card, {"mass": row.pred_mass})) == marked


def test_a_model_saved_before_the_flag_predicts_with_it_empty_and_says_so(trained, tmp_path, caplog):
    bundle = load_bundle(trained["model"])
    vars(bundle).pop("domain")  # as an older version saved it
    model = tmp_path / "old.skops"
    save_bundle(bundle, model)
    card = json.loads(card_path(trained["model"]).read_text())
    card.pop("out_of_domain")
    card_path(model).write_text(json.dumps(card))
    with caplog.at_level("WARNING"):
        table = Estimator.load(model).predict(constant_velocity_recording(150, 0.02), face_angle_rad=0.0)
    assert "saved without an out-of-domain score" in caplog.text
    assert table["domain_score"].isna().all() and table["out_of_domain"].isna().all()
    assert np.isfinite(table[PARAMETERS["mass"][0]]).all()
