"""The cube grid: every combination of mass, friction coefficient and edge length; uniform
cubes, or (an insert spec) cubes with a dense insert that moves the CoM off the centroid."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd


def levels(spec: dict) -> np.ndarray:
    """Evenly spaced levels from a {min, max, n} spec (n = 1 gives min)."""
    return np.linspace(spec["min"], spec["max"], spec["n"]) if spec["n"] > 1 else np.array([spec["min"]])


def cube_izz(mass_kg, edge_m):
    """Izz of a uniform cube about the vertical axis through its centroid, kg·m²: M a² / 6."""
    return np.asarray(mass_kg) * np.asarray(edge_m) ** 2 / 6.0


def insert_inertia(mass_kg, edge_m, fraction, insert_edge_m, insert_xy, com_xy):
    """(Ixx, Iyy, Izz) about the true CoM, cube axes, of a uniform cube of mass (1 − f)M plus a
    cubic insert of mass fM and edge b centred at insert_xy (cube frame, m; mid-height): the
    parallel-axis theorem on both parts. The in-plane product Ixy is left out: the planar push
    turns the cube about z only, and z stays a principal axis."""
    mass, a, f, b = (np.asarray(v, dtype=float) for v in (mass_kg, edge_m, fraction, insert_edge_m))
    insert_xy, com_xy = np.asarray(insert_xy, dtype=float), np.asarray(com_xy, dtype=float)
    shell, core = (1.0 - f) * mass, f * mass
    lever = insert_xy - com_xy
    # a part's moment about a CoM axis: its own (m·edge²/6) + m · (squared distance to that axis)
    ixx = shell * (a**2 / 6.0 + com_xy[..., 1] ** 2) + core * (b**2 / 6.0 + lever[..., 1] ** 2)
    iyy = shell * (a**2 / 6.0 + com_xy[..., 0] ** 2) + core * (b**2 / 6.0 + lever[..., 0] ** 2)
    izz = shell * (a**2 / 6.0 + (com_xy**2).sum(axis=-1)) + core * (b**2 / 6.0 + (lever**2).sum(axis=-1))
    return ixx, iyy, izz


def check_insert(insert: dict) -> None:
    """The insert must lie inside the cube wherever the CoM is drawn; names the config keys."""
    f, b, c = insert["mass_fraction"], insert["edge_fraction"], insert["max_com_fraction"]
    if not 0 < f <= 1:
        raise ValueError(f"config key cube_grid.insert.mass_fraction: {f} must lie in (0, 1]")
    if c / f + b / 2 > 0.5 + 1e-12:
        raise ValueError(
            "config keys cube_grid.insert: an insert of edge_fraction "
            f"{b} carrying mass_fraction {f} cannot put the CoM max_com_fraction {c} of the edge "
            f"off-centre inside the cube (needs max_com_fraction / mass_fraction + edge_fraction / 2 ≤ 0.5)"
        )


def cube_grid(
    mass_kg: dict, friction: dict, edge_m: dict, insert: dict | None = None, seed: int = 0
) -> pd.DataFrame:
    """One row per cube: cube_id, mass_kg, friction (cube–table μ), edge_m, izz_kgm2 (about the
    CoM), com_x_m, com_y_m (the CoM in the cube frame, from its centroid), and the insert
    (insert_fraction of the mass, insert_edge_m, insert_x_m, insert_y_m; zeros for none).

    Without `insert` the cubes are uniform: the CoM is the centroid. With it ({mass_fraction,
    edge_fraction, max_com_fraction}), each cube's CoM is drawn uniformly in
    [−max_com_fraction, max_com_fraction]² · a, seeded by `seed` and the cube id, and a cubic
    insert of edge edge_fraction · a holding mass_fraction of the mass sits where it puts it.
    """
    rows = list(itertools.product(levels(mass_kg), levels(friction), levels(edge_m)))
    cubes = pd.DataFrame(rows, columns=["mass_kg", "friction", "edge_m"])
    cubes.insert(0, "cube_id", np.arange(len(cubes), dtype=np.int64))
    zeros = np.zeros(len(cubes))
    com, fraction, insert_edge = np.zeros((len(cubes), 2)), zeros, zeros
    if insert:
        check_insert(insert)
        unit = np.array(
            [np.random.default_rng([seed, int(i)]).uniform(-1.0, 1.0, 2) for i in cubes["cube_id"]]
        )
        com = unit.reshape(-1, 2) * insert["max_com_fraction"] * cubes["edge_m"].to_numpy()[:, None]
        fraction = np.full(len(cubes), float(insert["mass_fraction"]))
        insert_edge = insert["edge_fraction"] * cubes["edge_m"].to_numpy()
    at = com / np.where(fraction > 0, fraction, 1.0)[:, None]  # the insert's centre: f · at = CoM
    cubes["izz_kgm2"] = insert_inertia(cubes["mass_kg"], cubes["edge_m"], fraction, insert_edge, at, com)[2]
    cubes["com_x_m"], cubes["com_y_m"] = com[:, 0], com[:, 1]
    cubes["insert_fraction"], cubes["insert_edge_m"] = fraction, insert_edge
    cubes["insert_x_m"], cubes["insert_y_m"] = at[:, 0], at[:, 1]
    return cubes
