"""Sim → real object by object beside the same objects in simulation (checks.objects) and its
table in the report's summary (report.transfer.same_objects_section)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushinertia.checks import objects, transfer
from pushinertia.metrics import METHOD_PARAMETERS, apd
from pushinertia.report.transfer import same_objects_section

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
TARGETS = pd.read_csv(ROOT / "resources" / "transfer_targets.csv")
TRUTH = {"mass": 0.8374, "inertia": 0.001131, "com_x": 0.045, "com_y": 0.009}


def _pushes(obj: str, n: int, heavy: float) -> pd.DataFrame:
    """n pushes of `obj` whose mass and Izz are estimated `heavy` too high (a fraction), the
    CoM exact, each interval holding the truth."""
    frame = pd.DataFrame({"push_id": np.arange(n), "object": obj})
    for name, value in TRUTH.items():
        pred = value * (1 + heavy) if name in ("mass", "inertia") else value
        frame[f"gt_{name}"], frame[f"pred_{name}"] = value, pred
        half = abs(pred - value) * 2 + 1e-9
        frame[f"lo_{name}"], frame[f"hi_{name}"] = pred - half, pred + half
    return frame


def _label(trains_on: str, configuration: str = "best", **extra) -> dict:
    return {"trains_on": trains_on, "configuration": configuration, "noise_level": 0.05, **extra}


def _real(trains_on: str, configuration: str = "best", heavy: float = 0.2) -> tuple[pd.DataFrame, dict]:
    frame = pd.concat([_pushes("rect1", 3, heavy), _pushes("hex", 1, heavy)], ignore_index=True)
    return frame, _label(trains_on, configuration, tests_on="real")


def _table() -> pd.DataFrame:
    real = [_real("plates"), _real("cubes")]
    simulated = [
        (pd.concat([_pushes("rect1", 4, 0.1), _pushes("tri1", 5, 0.5)]), _label("plates", protocol="paper")),
        (_pushes("rect1", 6, 0.15), _label("plates", protocol="heldout_engine")),
        (_pushes("rect1", 6, 0.0), _label("plates", "model", protocol="paper")),  # no real frame
        (_pushes("cube_0.1m", 8, 0.0), _label("cubes", protocol="paper")),
    ]
    frames, labels = zip(*real, strict=True)
    sims, sim_labels = zip(*simulated, strict=True)
    return objects.same_objects(list(frames), list(labels), list(sims), list(sim_labels))


def test_each_real_object_stands_beside_the_same_object_in_its_training_sets_protocols():
    table = _table()
    assert list(table.columns) == objects.COLUMNS
    plates = table[table["trains_on"] == "plates"]
    where = set(zip(plates["object"], plates["pushed"], plates["protocol"], strict=True))
    assert where == {
        ("rect1", "real", "recorded"),
        ("hex", "real", "recorded"),
        ("rect1", "simulated", "paper"),
        ("rect1", "simulated", "heldout_engine"),
    }  # tri1 is no real object; the model's frame matches no real one
    assert set(plates["parameter"]) == set(METHOD_PARAMETERS)  # the frames hold no μ
    with_mu = _pushes("rect1", 2, 0.0).assign(gt_friction=0.26, pred_friction=0.22)
    frame, label = _real("plates")
    mu = objects.same_objects(
        [frame.assign(gt_friction=0.26, pred_friction=0.26)],
        [label],
        [with_mu],
        [_label("plates", protocol="paper")],
    )
    mu = mu[mu["parameter"] == "friction"].set_index("pushed")
    assert mu.at["simulated", "bias_apd_pct"] == pytest.approx(float(apd(0.26, 0.22)))
    assert mu.loc["real", "bias_apd_pct"].tolist() == [0.0, 0.0]  # rect1 and hex
    mass = plates[plates["parameter"] == "mass"].set_index(["object", "protocol"])
    assert mass.at[("rect1", "recorded"), "n_test"] == 3 and mass.at[("hex", "recorded"), "n_test"] == 1
    assert mass.at[("rect1", "paper"), "n_test"] == 4 and mass.at[("rect1", "heldout_engine"), "n_test"] == 6
    for protocol, heavy in (("recorded", 0.2), ("paper", 0.1), ("heldout_engine", 0.15)):
        expected = float(apd(TRUTH["mass"], TRUTH["mass"] * (1 + heavy)))
        assert mass.at[("rect1", protocol), "bias_apd_pct"] == pytest.approx(expected)
        assert mass.at[("rect1", protocol), "mean_abs_apd_pct"] == pytest.approx(abs(expected))
        assert mass.at[("rect1", protocol), "coverage_pct"] == pytest.approx(100.0)


def test_a_training_set_without_the_real_objects_gives_its_real_rows_only():
    cubes = _table().query("trains_on == 'cubes'")
    assert len(cubes) and set(cubes["pushed"]) == {"real"}
    assert set(cubes["object"]) == {"rect1", "hex"}


def test_labels_match_whatever_type_the_noise_level_comes_as():
    frame, label = _real("plates")
    sim_label = _label("plates", protocol="paper") | {"noise_level": "0.05"}
    table = objects.same_objects([frame], [label], [_pushes("hex", 2, 0.0)], [sim_label])
    assert set(table.loc[table["pushed"] == "simulated", "object"]) == {"hex"}


def test_no_real_frame_gives_an_empty_table_with_its_columns():
    table = objects.same_objects([], [], [_pushes("rect1", 2, 0.0)], [_label("plates", protocol="paper")])
    assert len(table) == 0 and list(table.columns) == objects.COLUMNS


def _check(table_labels) -> pd.DataFrame:
    frames, labels = zip(*table_labels, strict=True)
    return transfer.sim_to_real(list(frames), list(labels), {"real": (58, 41, 0)}, TARGETS, 0.9)


def test_the_report_shows_the_default_predict_models_objects_beside_their_simulation():
    table = _table()
    # the plates' best configuration transfers best (its real mass 20 % heavy, the cubes' 60 %)
    check = _check([_real("plates"), _real("cubes", heavy=0.6)])
    html = same_objects_section(table, check, {"best": "best configuration"}, set())
    assert "best configuration trained on plates" in html
    assert "simulated, paper" in html and "simulated, heldout_engine" in html
    rect1 = float(apd(TRUTH["mass"], TRUTH["mass"] * 1.2))
    assert f"{abs(rect1):.1f} ({rect1:+.1f})" in html
    assert html.index("rect1") < html.index("hex")  # the most-pushed real object first


def test_the_report_leaves_the_table_out_where_the_pick_was_never_simulated_on_those_objects():
    table = _table()
    check = _check([_real("plates", heavy=0.6), _real("cubes")])  # the cubes' model picked
    assert same_objects_section(table, check, {}, set()) == ""
    assert same_objects_section(None, check, {}, set()) == ""
