"""The cube grid, the push profiles and the push plan with its shards (paper-scale config)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from pushinertia import grid, profiles

CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"


@pytest.fixture(scope="module")
def config():
    with open(CONFIG) as fh:
        return yaml.safe_load(fh)


@pytest.fixture(scope="module")
def cubes(config):
    return grid.cube_grid(**config["cube_grid"])


@pytest.fixture(scope="module")
def table(config):
    p = config["push_profiles"]
    return profiles.push_profiles(p["start_fraction"], p["end_fraction"], p["speed_mps"], p["length_m"])


@pytest.fixture(scope="module")
def plan(cubes, table):
    return profiles.push_plan(cubes, table)


def test_default_grid_has_360_cubes_and_100_profiles(cubes, table):
    assert len(cubes) == 360
    assert cubes["cube_id"].tolist() == list(range(360))
    assert len(table) == 100
    assert table["profile_id"].tolist() == list(range(100))
    assert len(cubes[["mass_kg", "friction", "edge_m"]].drop_duplicates()) == 360
    assert len(table[["start_fraction", "end_fraction", "speed_mps"]].drop_duplicates()) == 100


def test_default_plan_has_36000_unique_push_ids(plan):
    assert len(plan) == 36_000
    assert plan["push_id"].is_unique
    assert plan["push_id"].tolist() == list(range(36_000))
    np.testing.assert_array_equal(plan["push_id"], plan["cube_id"] * 100 + plan["profile_id"])


def test_grid_levels_are_evenly_spaced(cubes):
    for column, lo, hi, n in [
        ("mass_kg", 0.5, 5.0, 20),
        ("friction", 0.2, 0.6, 6),
        ("edge_m", 0.1, 0.2, 3),
    ]:
        values = np.sort(cubes[column].unique())
        assert len(values) == n, column
        np.testing.assert_allclose(values, np.linspace(lo, hi, n), rtol=0, atol=1e-12, err_msg=column)
        steps = np.diff(values)
        np.testing.assert_allclose(steps, (hi - lo) / (n - 1), rtol=1e-9, err_msg=column)
        # Every level appears equally often.
        assert cubes[column].value_counts().nunique() == 1, column


def test_single_level_spec_gives_its_minimum():
    np.testing.assert_array_equal(grid.levels({"min": 0.4, "max": 0.9, "n": 1}), [0.4])


def test_izz_is_m_a_squared_over_six(cubes):
    np.testing.assert_allclose(cubes["izz_kgm2"], cubes["mass_kg"] * cubes["edge_m"] ** 2 / 6.0, rtol=1e-12)
    # A hand-computed point: 3 kg, 0.2 m -> 0.02 kg·m².
    assert grid.cube_izz(3.0, 0.2) == pytest.approx(0.02, rel=1e-12)


def test_push_length_is_length_m_for_every_angle(plan):
    length = plan["length_m"].to_numpy()
    lateral = (plan["end_m"] - plan["start_m"]).to_numpy()
    angle = plan["push_angle_rad"].to_numpy()
    along = length * np.cos(angle)
    np.testing.assert_allclose(length * np.sin(angle), lateral, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.hypot(along, lateral), 0.15, rtol=1e-12)
    assert (along > 0).all()
    assert len(np.unique(np.round(angle, 9))) > 1  # the check covers more than one angle


def test_start_and_end_are_fractions_of_the_half_edge(plan):
    np.testing.assert_allclose(plan["start_m"], plan["start_fraction"] * plan["edge_m"] / 2, rtol=1e-12)
    np.testing.assert_allclose(plan["end_m"], plan["end_fraction"] * plan["edge_m"] / 2, rtol=1e-12)


@pytest.mark.parametrize("n_shards", [1, 7, 24])
def test_shards_partition_the_plan(plan, n_shards):
    parts = [profiles.shard_pushes(plan, shard, n_shards) for shard in range(n_shards)]
    ids = np.concatenate([p["push_id"].to_numpy() for p in parts])
    assert len(ids) == len(plan)
    np.testing.assert_array_equal(np.sort(ids), plan["push_id"].to_numpy())
    sizes = [len(p) for p in parts]
    assert max(sizes) - min(sizes) <= 1
    # Row content is independent of the shard count.
    together = pd.concat(parts, ignore_index=True).sort_values("push_id").reset_index(drop=True)
    pd.testing.assert_frame_equal(together, plan)


def test_default_shards_hold_whole_cubes(plan):
    for shard in range(24):
        part = profiles.shard_pushes(plan, shard, 24)
        counts = part["cube_id"].value_counts()
        assert (counts == 100).all(), shard


def test_a_pushs_row_does_not_depend_on_shard_count(plan):
    push_id = 12_345
    rows = []
    for n_shards in (1, 7, 24):
        for shard in range(n_shards):
            part = profiles.shard_pushes(plan, shard, n_shards)
            if push_id in set(part["push_id"]):
                rows.append(part.loc[part["push_id"] == push_id].reset_index(drop=True))
    assert len(rows) == 3
    for row in rows[1:]:
        pd.testing.assert_frame_equal(row, rows[0])


@pytest.mark.parametrize("shard", [-1, 7, 8])
def test_out_of_range_shard_raises(plan, shard):
    with pytest.raises(ValueError, match=f"shard {shard} is outside 0..6"):
        profiles.shard_pushes(plan, shard, 7)


@pytest.mark.parametrize("length_m", [0.1, 0.05])
def test_lateral_travel_not_shorter_than_length_raises(cubes, length_m):
    # Start at -a/2, end at +a/2: lateral travel = a, up to 0.2 m for the largest cube.
    table = profiles.push_profiles([-1.0], [1.0], [0.02], length_m)
    with pytest.raises(ValueError, match="length_m must exceed the lateral travel"):
        profiles.push_plan(cubes, table)


def test_lateral_travel_just_below_length_is_accepted(cubes):
    table = profiles.push_profiles([-1.0], [1.0], [0.02], 0.2 + 1e-9)
    plan = profiles.push_plan(cubes, table)
    assert len(plan) == 360
    assert np.isfinite(plan["push_angle_rad"]).all()


def test_lateral_travel_equal_to_length_raises():
    one = grid.cube_grid(
        {"min": 1.0, "max": 1.0, "n": 1},
        {"min": 0.4, "max": 0.4, "n": 1},
        {"min": 0.1, "max": 0.1, "n": 1},
    )
    table = profiles.push_profiles([-1.0], [1.0], [0.02], 0.1)  # lateral travel exactly 0.1 m
    with pytest.raises(ValueError, match="length_m must exceed"):
        profiles.push_plan(one, table)


# ---------------------------------------------------------------------------------------------
# cubes with a dense insert

INSERT = {"mass_fraction": 0.8, "edge_fraction": 0.25, "max_com_fraction": 0.25}
SMALL = ({"min": 0.5, "max": 5.0, "n": 4}, {"min": 0.2, "max": 0.6, "n": 2}, {"min": 0.1, "max": 0.2, "n": 3})


def _voxel_izz(mass, a, f, b, at, com, n=60):
    """Izz about com of the box (mass (1 − f)M) plus the insert (fM), summed over n² columns each."""
    total = 0.0
    for part_mass, edge, centre in ((1 - f) * mass, a, (0.0, 0.0)), (f * mass, b, at):
        cells = (np.arange(n) + 0.5) / n * edge - edge / 2
        x, y = np.meshgrid(cells + centre[0], cells + centre[1])
        # a column's own z-extent adds nothing to Izz; its width adds (edge/n)²/6 per column
        total += (
            part_mass / n**2 * (((x - com[0]) ** 2 + (y - com[1]) ** 2).sum() + n**2 * (edge / n) ** 2 / 6)
        )
    return total


def test_insert_cubes_have_their_com_within_the_drawn_range_and_the_insert_inside():
    cubes = grid.cube_grid(*SMALL, insert=INSERT, seed=3)
    a = cubes["edge_m"]
    assert (cubes[["com_x_m", "com_y_m"]].abs().max(axis=1) <= 0.25 * a + 1e-12).all()
    # the CoM is the mass-weighted mean of the parts, and the insert lies inside the cube
    np.testing.assert_allclose(cubes["com_x_m"], 0.8 * cubes["insert_x_m"])
    np.testing.assert_allclose(cubes["com_y_m"], 0.8 * cubes["insert_y_m"])
    reach = cubes[["insert_x_m", "insert_y_m"]].abs().max(axis=1) + cubes["insert_edge_m"] / 2
    assert (reach <= a / 2 + 1e-12).all()
    # the draws spread over the range, and depend on the seed and the cube only
    assert cubes["com_x_m"].abs().max() > 0.2 * 0.25 * a.max()
    again = grid.cube_grid(*SMALL, insert=INSERT, seed=3)
    pd.testing.assert_frame_equal(cubes, again)
    assert not grid.cube_grid(*SMALL, insert=INSERT, seed=4)["com_x_m"].equals(cubes["com_x_m"])


def test_insert_cube_izz_is_that_of_its_mass_distribution():
    cubes = grid.cube_grid(*SMALL, insert=INSERT, seed=3)
    for row in cubes.iloc[::5].itertuples():
        at, com = (row.insert_x_m, row.insert_y_m), (row.com_x_m, row.com_y_m)
        expected = _voxel_izz(row.mass_kg, row.edge_m, row.insert_fraction, row.insert_edge_m, at, com)
        assert row.izz_kgm2 == pytest.approx(expected, rel=1e-3)


def test_uniform_cubes_have_their_com_at_the_centroid_and_no_insert():
    cubes = grid.cube_grid(*SMALL)
    assert (cubes[["com_x_m", "com_y_m", "insert_fraction", "insert_edge_m"]] == 0).all().all()
    np.testing.assert_allclose(cubes["izz_kgm2"], grid.cube_izz(cubes["mass_kg"], cubes["edge_m"]))


@pytest.mark.parametrize(
    ("insert", "key"),
    [
        (INSERT | {"mass_fraction": 0.0}, "cube_grid.insert.mass_fraction"),
        (INSERT | {"max_com_fraction": 0.45}, "max_com_fraction"),
        (INSERT | {"edge_fraction": 0.6}, "edge_fraction"),
    ],
)
def test_an_insert_that_cannot_fit_is_refused_naming_the_keys(insert, key):
    with pytest.raises(ValueError, match=key):
        grid.cube_grid(*SMALL, insert=insert)
