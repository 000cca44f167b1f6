"""The command explains itself: --version, python -m, help that states columns, units, frames,
exit codes and the recording contract; `check` and `card`; the shipped example recording; a
model without intervals refused by predict."""

from __future__ import annotations

import argparse
import io
import json
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _factories import FEATURE_SETTINGS, constant_velocity_recording, make_store, tiny_variant, train_model

from pushinertia import __version__, cli, store
from pushinertia.card import DOMAIN, card_path
from pushinertia.inputs import CONTACT_FORCE_N, CSV_COLUMNS, CSV_MEANINGS
from pushinertia.metrics import PARAMETERS
from pushinertia.simulate import SimParams
from pushinertia.stages import features as features_stages

EXAMPLE = resources.files("pushinertia") / "data" / "example_push.csv"
ROOT = Path(__file__).resolve().parents[1]
SETTINGS = FEATURE_SETTINGS
VARIANT = tiny_variant(3)


def _train(work: Path, name: str, variant: dict) -> Path:
    return train_model(
        work / "features.h5", work / "pushes.h5", work / "folds.csv", work, name, variant, 0.0, name
    )


@pytest.fixture(scope="module")
def models(tmp_path_factory) -> dict[str, Path]:
    """A calibrated model and a comparison one (calibration_folds 0: no intervals), trained by
    rule train's stage on 40 synthetic pushes."""
    work = tmp_path_factory.mktemp("cli")
    pushes = work / "pushes.h5"
    store.write_store(
        pushes, make_store(range(40), masses=np.repeat(np.linspace(0.5, 5, 8), 5), lengths=[150] * 40)
    )
    features_stages.features(str(pushes), str(work / "features.h5"), 0.0, SETTINGS)
    features_stages.split_pushes(str(pushes), str(work / "split.csv"), 0.2, 1, 0.05, 3, 7)
    features_stages.protocol_folds(
        str(pushes), str(work / "split.csv"), str(work / "folds.csv"), "paper", 3, 7, "friction", "object"
    )
    return {
        "work": work,
        "best": _train(work, "best", VARIANT),
        "comparison": _train(work, "comparison", dict(VARIANT, calibration_folds=0)),
    }


def _csv(path: Path, recording: dict) -> Path:
    pd.DataFrame({c: recording[c] for c in CSV_COLUMNS}).to_csv(path, index=False)
    return path


def test_version_and_python_m_name_the_installed_version():
    done = subprocess.run(
        [sys.executable, "-m", "pushinertia", "--version"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0 and done.stdout.strip() == f"pushinertia {cli.version()}"
    assert cli.version() == __version__  # the metadata and the package agree


def _help_text(capsys, *command: str) -> str:
    with pytest.raises(SystemExit) as stop:
        cli.main([*command, "--help"])
    assert stop.value.code == 0
    return capsys.readouterr().out


def test_predict_help_states_columns_units_frames_contract_and_exit_codes(capsys):
    text = _help_text(capsys, "predict")
    for column in CSV_COLUMNS:
        assert CSV_MEANINGS[column] in text
    for column, _unit, _factor in PARAMETERS.values():
        assert f"  {column}  " in text and cli.OUTPUTS[column] in text
    assert "ry > 0 puts the CoM left of the push direction" in text
    assert "face frame" in text and "world" in text and "kg·m²" in text
    sim = SimParams()
    assert f"radius {sim.pusher_radius_m * 1000:g} mm" in text
    assert f"{sim.sample_rate_hz:g} Hz" in text and f"{CONTACT_FORCE_N:g} N" in text
    assert "the approach is not included" in text
    for code, meaning in cli.EXIT_CODES["predict"]:
        assert f"{code}  {meaning}" in text


def test_the_contact_threshold_is_the_simulators():
    assert CONTACT_FORCE_N == SimParams().contact_force_n


def test_every_option_of_every_command_has_help():
    top = cli.parser()
    commands = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
    for name, sub in commands.choices.items():
        for action in sub._actions:
            assert action.help, f"{name} {action.option_strings or action.dest} has no help"


def test_the_top_help_lists_every_commands_exit_codes(capsys):
    text = _help_text(capsys)
    for command, codes in cli.EXIT_CODES.items():
        assert f"{command}:" in text
        for code, meaning in codes:
            assert f"{code}  {meaning}" in text


def test_check_accepts_the_shipped_example_at_the_simulators_rate(capsys):
    assert cli.main(["check", str(EXAMPLE), "--format", "json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["samples"] > 500 and row["rate_hz"] == pytest.approx(SimParams().sample_rate_hz, rel=1e-3)
    assert row["approach_s"] == 0 and row["warnings"] == ""
    assert row["tip_speed_mps"] == pytest.approx(0.02, rel=0.02)
    # the steady force of a sliding push is about μMg (the example's 0.4 × 2 kg × g)
    assert row["force_n"] == pytest.approx(0.4 * 2.0 * 9.81, rel=0.1)


def test_the_shipped_example_is_what_its_script_makes(tmp_path):
    out = tmp_path / "example.csv"
    done = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "example_push.py"), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    made, shipped = pd.read_csv(out), pd.read_csv(EXAMPLE)
    assert list(shipped.columns) == list(CSV_COLUMNS)
    pd.testing.assert_frame_equal(made, shipped, rtol=1e-5, atol=1e-7)


def test_check_says_why_a_recording_is_unusable_and_flags_an_approach(tmp_path, capsys):
    good = constant_velocity_recording(150, 0.02)
    approach = {c: np.concatenate([v[:1].repeat(20), v]) for c, v in good.items()}
    approach["t_s"] = np.arange(170) * 0.01
    approach["fx_n"][:20] = approach["fy_n"][:20] = 0.0
    _csv(tmp_path / "approach.csv", approach)
    mm = {**good, **{c: good[c] * 1000 for c in ("tip_x_m", "tip_y_m", "object_x_m", "object_y_m")}}
    _csv(tmp_path / "millimetres.csv", mm)
    assert cli.main(["check", str(tmp_path), "--format", "csv"]) == 1
    out, err = capsys.readouterr()
    table = pd.read_csv(io.StringIO(out)).fillna("")
    assert table["push"].tolist() == ["approach"]
    assert table["approach_s"].iat[0] == pytest.approx(0.2)
    assert "holds the approach" in table["warnings"].iat[0]
    assert "failed:" in err and "millimetres" in err
    assert cli.main(["check", str(tmp_path / "millimetres.csv")]) == 2


def test_check_with_a_model_shows_its_view_and_warns_outside_its_domain(models, tmp_path, capsys):
    slow = _csv(tmp_path / "slow.csv", constant_velocity_recording(150, 0.02))
    fast = _csv(tmp_path / "fast.csv", constant_velocity_recording(150, 0.2))
    code = cli.main(["check", str(slow), str(fast), "--model", str(models["best"]), "--format", "json"])
    assert code == 0  # usable: outside the domain is a warning
    rows = {r["push"]: r for r in json.loads(capsys.readouterr().out)}
    assert {f"model_{k}" for k in DOMAIN} <= set(rows["slow"])
    assert rows["slow"]["model_sample_rate_hz"] == pytest.approx(100, rel=1e-3)
    assert "outside the training range" not in rows["slow"]["warnings"]
    assert (
        "speed_mps" in rows["fast"]["warnings"] and "outside the training range" in rows["fast"]["warnings"]
    )
    # a push the model was trained on is in its domain by every measure; the slow push above,
    # noise-free like the training pushes but a speed and phase no training push combines, lies
    # off their thin cloud (out_of_domain)
    folds = pd.read_csv(models["work"] / "folds.csv")
    trained = int(folds.loc[folds["role"] != "test", "push_id"].iloc[0])
    speed = float(make_store([trained]).pushes["speed_mps"].iloc[0])
    seen = _csv(tmp_path / "seen.csv", constant_velocity_recording(150, speed, phase=float(trained)))
    assert cli.main(["check", str(seen), "--model", str(models["best"]), "--format", "json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["warnings"] == "" and row["out_of_domain"] is False


def test_predict_runs_on_the_shipped_example(models, capsys):
    args = ["predict", str(EXAMPLE), "--model", str(models["best"]), "--face-angle", "0", "--format", "json"]
    assert cli.main(args) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["push"] == "example_push" and row["mass_kg_lo"] < row["mass_kg"] < row["mass_kg_hi"]
    assert row["speed_mps"] == pytest.approx(0.02, rel=0.05)


def test_a_model_without_intervals_is_refused_unless_asked_and_then_prints_none(models, tmp_path, capsys):
    push = _csv(tmp_path / "push.csv", constant_velocity_recording(150, 0.02))
    args = [
        "predict",
        str(push),
        "--model",
        str(models["comparison"]),
        "--face-angle",
        "0",
        "--format",
        "csv",
    ]
    assert cli.main(args) == 2
    out, err = capsys.readouterr()
    assert out == "" and "has no conformal intervals" in err and "--no-intervals" in err
    assert cli.main([*args, "--no-intervals"]) == 0
    table = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert np.isfinite(table["mass_kg"]).all()
    assert not [c for c in table if c.endswith(("_lo", "_hi"))]


def test_card_prints_what_the_model_was_trained_on(models, capsys):
    assert cli.main(["card", str(models["best"])]) == 0
    text = capsys.readouterr().out
    assert "random_forest" in text and "90% conformal" in text and "sample_rate_hz" in text
    assert "residuals from the paper protocol's folds" in text  # its variant names no groups
    for key in DOMAIN:
        if key != "size_m":
            assert key in text
    card = json.loads(card_path(models["best"]).read_text())
    lo, hi = card["targets"]["mass"]["range"]
    assert f"mass            {lo:.4g} .. {hi:.4g} kg" in text  # the true values it trained on
    assert "real accuracy" not in text  # no real pushes measured it
    objects = card["objects"]
    n, engines = objects["n_objects"], ", ".join(objects["engines"])
    assert f"objects        {n} (cube {n}) in {engines}, on {objects['surfaces'][0]}, " in text
    # as rule transfer_model adds it: the measured real accuracy, with its extrapolated share
    real = {"tests_on": "real", "n_usable": 30, "n_files": 58, "chosen_by": "the lowest mean |APD|"}
    row = {"n_test": 30, "mean_abs_apd_pct": 16.2, "mae": 0.12, "mae_unit": "kg", "coverage_pct": 90.0}
    real["accuracy"] = {"mass": row | {"extrapolated_pct": 3.33}, "com_y": row | {"extrapolated_pct": None}}
    model = models["work"] / "measured.skops"
    model.write_bytes(models["best"].read_bytes())
    card_path(model).write_text(json.dumps(card | {"real_transfer": real}))
    assert cli.main(["card", str(model)]) == 0
    text = capsys.readouterr().out
    assert "real accuracy  on 30 usable real pushes of real (58 files)" in text
    assert "interval coverage 90.0 %, extrapolated 3.3 %" in text
    assert text.count("extrapolated") == 1  # unmeasured: not printed as 0
    assert cli.main(["card", str(models["comparison"])]) == 0
    assert "not calibrated" in capsys.readouterr().out
    assert cli.main(["card", str(models["best"]), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(card_path(models["best"]).read_text())
    assert cli.main(["card", str(models["work"] / "absent.skops")]) == 2
    assert "no model card" in capsys.readouterr().err


def test_a_malicious_pickle_given_as_the_model_is_refused_and_not_run(models, tmp_path, capsys):
    import joblib
    from test_model_file import _Marker

    marker = tmp_path / "ran"
    model = tmp_path / "old.joblib"
    joblib.dump(_Marker(marker), model)
    card_path(model).write_text(card_path(models["best"]).read_text())
    push = _csv(tmp_path / "push.csv", constant_velocity_recording(150, 0.02))
    assert cli.main(["predict", str(push), "--model", str(model), "--face-angle", "0"]) == 2
    assert "a pickle (joblib)" in capsys.readouterr().err
    assert cli.main(["check", str(push), "--model", str(model)]) == 2
    assert not marker.exists()


def test_predict_with_the_surfaces_friction_adds_the_known_surface_estimates(models, tmp_path, capsys):
    # the shipped example: a noise-free simulated push of a 2 kg cube on μ 0.4
    base = ["predict", str(EXAMPLE), "--model", str(models["best"]), "--face-angle", "0", "--format", "json"]
    surface_file = tmp_path / "surface.json"
    surface_file.write_text(json.dumps({"surface": "sim", "friction": 0.4}))
    for known in (["--friction", "0.4"], ["--surface", str(surface_file)]):
        assert cli.main([*base, *known]) == 0
        (row,) = json.loads(capsys.readouterr().out)
        assert list(row)[-len(cli.SURFACE_OUTPUTS) - 1 : -1] == list(cli.SURFACE_OUTPUTS)
        assert row["surface_friction"] == 0.4
        assert row["surface_mass_kg"] == pytest.approx(2.0, rel=0.05)
        assert row["surface_limit_mass_kg"] == pytest.approx(2.0, rel=0.05)
        # the push turns the cube: f_max also counts the friction resisting the turn
        assert abs(row["surface_limit_mass_kg"] - 2.0) < abs(row["surface_mass_kg"] - 2.0)
    assert cli.main(base) == 0
    assert "surface_mass_kg" not in json.loads(capsys.readouterr().out)[0]


def test_predict_refuses_a_bad_surface_naming_the_file(models, tmp_path, capsys):
    base = ["predict", str(EXAMPLE), "--model", str(models["best"]), "--face-angle", "0"]
    bad = tmp_path / "surface.json"
    bad.write_text('{"friction": 0}')
    assert cli.main([*base, "--surface", str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and str(bad) in err and "'friction'" in err
    assert cli.main([*base, "--friction", "40"]) == 2
    assert "--friction 40" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main([*base, "--friction", "0.4", "--surface", str(bad)])
    assert "not allowed with" in capsys.readouterr().err


def test_predict_help_states_the_known_surface_columns(capsys):
    text = _help_text(capsys, "predict")
    for column in cli.SURFACE_OUTPUTS:
        assert column in text
    assert "--surface" in text and "--friction" in text


def test_a_cards_calibration_grouping_says_how_it_was_applied_where_that_differs():
    configured = {"calibration_groups": "engine+surface"}
    assert cli._grouping(configured) == "engine+surface"  # a card from before the applied one
    assert cli._grouping(dict(configured, calibration_groups_applied="engine+surface")) == "engine+surface"
    one_engine = cli._grouping(dict(configured, calibration_groups_applied="surface"))
    assert one_engine == "engine+surface (as applied to its pushes: surface)"
    none = cli._grouping({"calibration_groups": "engine", "calibration_groups_applied": None})
    assert none == "engine (as applied to its pushes: none, the folds as given)"
