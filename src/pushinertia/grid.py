"""The cube grid: every combination of mass, friction coefficient and edge length."""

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


def cube_grid(mass_kg: dict, friction: dict, edge_m: dict) -> pd.DataFrame:
    """One row per cube: cube_id, mass_kg, friction (cube–table μ), edge_m, izz_kgm2.

    Uniform density, so the CoM is at the centroid.
    """
    rows = list(itertools.product(levels(mass_kg), levels(friction), levels(edge_m)))
    cubes = pd.DataFrame(rows, columns=["mass_kg", "friction", "edge_m"])
    cubes.insert(0, "cube_id", np.arange(len(cubes), dtype=np.int64))
    cubes["izz_kgm2"] = cube_izz(cubes["mass_kg"], cubes["edge_m"])
    return cubes
