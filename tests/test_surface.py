"""A known surface (pushinertia.surface, `pushinertia calibrate`): μ calibrated from pushes of one
object of known mass gives the mass of another object pushed on that surface; surface files
that cannot be used are refused naming the file and the key."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import pandas as pd
import pytest

from pushinertia import cli, simulate, store, surface
from pushinertia.inputs import CSV_COLUMNS, read_pushes
from pushinertia.physics import G

MU = 0.3
TARGETS = Path(__file__).resolve().parents[1] / "resources" / "transfer_targets.csv"
#: the calibration object's pushes (mass kg, edge m, start m) and another object's
CALIBRATION = [(1.5, 0.1, 0.0), (1.5, 0.1, 0.01), (1.5, 0.1, -0.015)]
OTHER = [(3.0, 0.15, 0.0), (3.0, 0.15, 0.02)]


def _pushes(simulated, rows, mu=MU) -> list[dict]:
    out = []
    for mass, edge, start in rows:
        rec, info, _ = simulated(simulate.SimParams(), mass_kg=mass, friction=mu, edge_m=edge, start_m=start)
        assert info["status"] == "ok"
        out.append(rec)
    return out


def _csvs(folder: Path, recordings: list[dict], stem: str) -> list[Path]:
    folder.mkdir(exist_ok=True)
    paths = []
    for k, rec in enumerate(recordings):
        path = folder / f"{stem}{k}.csv"
        pd.DataFrame({c: rec[c] for c in CSV_COLUMNS}).to_csv(path, index=False)
        paths.append(path)
    return paths


def test_calibrated_friction_is_the_surfaces_and_gives_another_objects_mass(simulated):
    found, _ = read_pushes(_pushes(simulated, CALIBRATION), 0.0)
    calibration = surface.push_estimates(found, None)
    cal, mu = surface.calibrate(calibration["steady_force_n"], 1.5, "μ=0.3", "cube")
    assert cal.friction == pytest.approx(MU, rel=0.03)
    assert cal.n_pushes == 3 and cal.friction_iqr < 0.02
    assert mu == pytest.approx(calibration["steady_force_n"] / (1.5 * G))
    others, _ = read_pushes(_pushes(simulated, OTHER), 0.0)
    masses = surface.push_estimates(others, cal.friction)["mass_kg"]
    assert masses.to_numpy() == pytest.approx(3.0, rel=0.05)


def test_calibration_without_a_steady_force_or_a_mass_is_refused():
    with pytest.raises(ValueError, match="steady force"):
        surface.calibrate([math.nan, -0.2], 1.0)
    with pytest.raises(ValueError, match="mass"):
        surface.calibrate([1.0], 0.0)


def test_a_surface_file_round_trips(tmp_path):
    cal = surface.Surface("plywood", 0.245, 0.06, 22, "rect1", 0.8374)
    surface.write_surface(tmp_path / "s.json", cal)
    assert surface.read_surface(tmp_path / "s.json") == cal
    (tmp_path / "bare.json").write_text('{"friction": 0.3}')
    assert surface.read_surface(tmp_path / "bare.json").friction == 0.3


@pytest.mark.parametrize(
    ("text", "phrase"),
    [
        (None, "no such file"),
        ("friction: 0.3", "not a JSON surface file"),
        ("[0.3]", "not an object"),
        ('{"mu": 0.3}', "unknown key(s) ['mu']"),
        ('{"surface": "abs"}', "no key 'friction'"),
        ('{"friction": -0.1}', "key 'friction' is -0.1"),
        ('{"friction": "0.3"}', "key 'friction' is '0.3'"),
    ],
)
def test_a_bad_surface_file_is_refused_naming_the_file_and_the_key(tmp_path, text, phrase):
    path = tmp_path / "surface.json"
    if text is not None:
        path.write_text(text)
    with pytest.raises(surface.SurfaceError) as err:
        surface.read_surface(path)
    assert str(path) in str(err.value) and phrase in str(err.value)


def _store(simulated, rows_by_object: dict[str, list], mu=MU) -> store.PushStore:
    """A push store of simulated pushes per object, one surface (μ), truth from the plan."""
    from _factories import push_rows

    recordings, masses, objects, izz = [], [], [], []
    for name, rows in rows_by_object.items():
        recordings += _pushes(simulated, rows, mu)
        masses += [m for m, _, _ in rows]
        izz += [m * e * e / 6 for m, e, _ in rows]
        objects += [name] * len(rows)
    meta = push_rows(range(len(recordings)), masses)
    meta["object"], meta["izz_kgm2"], meta["surface"], meta["friction"] = objects, izz, "μ=0.30", mu
    return store.from_recordings(meta, recordings, {"dataset": "sim"})


def test_known_surface_table_scores_each_mode_per_surface_and_object(simulated):
    pushes = _store(simulated, {"small": CALIBRATION, "large": OTHER})
    table = surface.known_surface_table(surface.store_estimates(pushes), "small")
    assert list(table.columns) == surface.TABLE_COLUMNS
    got = {(r.mode, r.test_object): r for r in table.itertuples()}
    assert set(got) == {
        ("calibrated", "large"),
        ("leave_one_push_out", "small"),
        ("listed", "large"),
        ("listed", "small"),
    }
    calibrated = got[("calibrated", "large")]
    assert calibrated.friction == pytest.approx(MU, rel=0.03) and calibrated.n_calibration == 3
    assert calibrated.n == calibrated.n_mass == 2
    assert calibrated.mass_abs_apd_pct < 5
    assert got[("leave_one_push_out", "small")].mass_abs_apd_pct < 5
    assert math.isnan(got[("listed", "small")].friction)


# ----------------------------------------------------------------------------- the command


def test_calibrate_writes_the_surface_file_and_prints_each_pushs_friction(simulated, tmp_path, capsys):
    paths = _csvs(tmp_path / "cal", _pushes(simulated, CALIBRATION), "cube")
    out_file = tmp_path / "surface.json"
    args = ["calibrate", *map(str, paths), "--mass", "1.5", "--face-angle", "0", "-o", str(out_file)]
    assert cli.main([*args, "--surface", "felt", "--object", "cube", "--format", "csv"]) == 0
    out, err = capsys.readouterr()
    table = pd.read_csv(io.StringIO(out))
    assert list(table.columns) == ["source", "push", *cli.CALIBRATE_OUTPUTS]
    assert table["friction"].to_numpy() == pytest.approx(MU, rel=0.05)
    written = json.loads(out_file.read_text())
    assert written["surface"] == "felt" and written["object"] == "cube" and written["n_pushes"] == 3
    assert written["friction"] == pytest.approx(MU, rel=0.03)
    assert f"μ̂ {written['friction']:.4g}" in err and str(out_file) in err


def test_calibrate_names_what_failed_and_writes_nothing_from_nothing(simulated, tmp_path, capsys):
    good = _csvs(tmp_path / "cal", _pushes(simulated, CALIBRATION[:1]), "cube")
    missing = tmp_path / "missing.csv"
    out_file = tmp_path / "surface.json"
    base = ["--mass", "1.5", "--face-angle", "0", "-o", str(out_file)]
    assert cli.main(["calibrate", str(good[0]), str(missing), *base]) == 1
    assert f"failed: {missing}" in capsys.readouterr().err and out_file.exists()
    out_file.unlink()
    assert cli.main(["calibrate", str(missing), *base]) == 2
    assert "no surface file written" in capsys.readouterr().err and not out_file.exists()
    assert cli.main(["calibrate", str(good[0]), *base[:1], "-2", *base[2:]]) == 2
    assert "--mass -2" in capsys.readouterr().err


def test_calibrate_help_states_columns_surface_keys_and_exit_codes(capsys):
    with pytest.raises(SystemExit):
        cli.main(["calibrate", "--help"])
    text = capsys.readouterr().out
    for name in [*cli.CALIBRATE_OUTPUTS, *surface.SURFACE_KEYS, "--mass", "exit status"]:
        assert name in text
    for code, _ in cli.EXIT_CODES["calibrate"]:
        assert f"  {code}  " in text


def test_rule_known_surfaces_stage_writes_the_table_and_names_a_missing_object(simulated, tmp_path):
    from pushinertia.stages import surface as surface_stages

    path = tmp_path / "pushes.h5"
    store.write_store(path, _store(simulated, {"small": CALIBRATION, "large": OTHER}))
    surface_stages.known_surface(str(path), str(TARGETS), str(tmp_path / "known.csv"), "small")
    table = pd.read_csv(tmp_path / "known.csv")
    assert list(table.columns[: len(surface.TABLE_COLUMNS)]) == surface.TABLE_COLUMNS
    assert set(table["mode"]) == set(surface.MODES)
    # each target of resources/transfer_targets.csv's known_surface rows, judged per row
    assert set(table["mass_abs_apd_pct_target"]) == {8.0} and set(table["izz_abs_apd_pct_target"]) == {20.0}
    served = table["mass_abs_apd_pct"].notna()
    assert (table.loc[served, "mass_abs_apd_pct_met"] == (table.loc[served, "mass_abs_apd_pct"] <= 8.0)).all()
    with pytest.raises(ValueError, match="calibration_object 'rect1'"):
        surface_stages.known_surface(str(path), str(TARGETS), str(tmp_path / "known.csv"), "rect1")
