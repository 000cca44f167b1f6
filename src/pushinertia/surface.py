"""A surface of known friction: calibrated from pushes of one object of known mass, kept in a file.

The steady push force is μ M g (physics.py), so pushes of an object of known mass M on a surface
give that surface's μ̂ = F_steady / (M g), push by push; the surface's μ̂ is their median, with the
spread (interquartile range) and the count beside it. A surface file is a small JSON object:

    {"surface": "plywood", "friction": 0.245, "friction_iqr": 0.06, "n_pushes": 22,
     "object": "rect1", "mass_kg": 0.8374}

Only `friction` is needed to use one; the rest says where it came from.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .metrics import apd
from .physics import ESTIMATE_COLUMNS, G, PhysicsSettings, estimate, friction_of
from .store import PushStore

#: the keys of a surface file, each with what it holds
SURFACE_KEYS = {
    "surface": "the surface's name",
    "friction": "μ̂, the median of F_steady / (M g) over the calibration pushes (dimensionless)",
    "friction_iqr": "the interquartile range of those μ̂",
    "n_pushes": "calibration pushes that gave a steady force (the count behind the median)",
    "object": "the calibration object's name",
    "mass_kg": "its known mass, kg",
}


class SurfaceError(ValueError):
    """A surface file that cannot be used; the message names the file and the key."""


@dataclass(frozen=True)
class Surface:
    """A surface's calibrated friction (SURFACE_KEYS)."""

    surface: str
    friction: float
    friction_iqr: float
    n_pushes: int
    object: str
    mass_kg: float


def push_estimates(pushes, friction: float | None, settings: PhysicsSettings | None = None) -> pd.DataFrame:
    """The physics estimates (physics.ESTIMATE_COLUMNS) of inputs.Push objects, one row each,
    with source and push first."""
    settings = settings or PhysicsSettings()
    rows = [
        {"source": p.source, "push": p.name}
        | asdict(estimate(p.recording, p.face_angle_rad, friction, settings))
        for p in pushes
    ]
    return pd.DataFrame(rows, columns=["source", "push", *ESTIMATE_COLUMNS])


def calibrate(
    steady_force_n, mass_kg: float, surface: str = "surface", object_name: str = "object"
) -> tuple[Surface, np.ndarray]:
    """The surface of pushes of one object of known mass (kg): μ̂ per push and their median.

    steady_force_n : (n,) F_steady of each push, N (NaN where a push has none; left out).

    Returns (Surface, the per-push μ̂). Raises ValueError if the mass is no positive number or no
    push has a steady force.
    """
    if not (math.isfinite(mass_kg) and mass_kg > 0):
        raise ValueError(f"the calibration object's mass must be a positive number of kg; got {mass_kg}")
    mu = friction_of(np.asarray(steady_force_n, dtype=float), mass_kg)
    usable = mu[np.isfinite(mu) & (mu > 0)]
    if not len(usable):
        raise ValueError(
            f"none of the {len(mu)} calibration push(es) has a steady force: the object never moves "
            "at half the pusher's speed in the push's last half (physics.min_speed_fraction)"
        )
    q25, q75 = np.percentile(usable, [25, 75])
    found = Surface(
        surface=surface,
        friction=float(np.median(usable)),
        friction_iqr=float(q75 - q25),
        n_pushes=len(usable),
        object=object_name,
        mass_kg=float(mass_kg),
    )
    return found, mu


def write_surface(path: str | Path, surface: Surface) -> None:
    """Write a surface file (JSON, SURFACE_KEYS)."""
    Path(path).write_text(json.dumps(asdict(surface), indent=2, ensure_ascii=False) + "\n", encoding="utf-8")


def read_surface(path: str | Path) -> Surface:
    """The surface in a surface file; SurfaceError naming the file and the key if it cannot be used.

    Only `friction` must be present (a positive number); the other keys default to unknown.
    """
    path = Path(path)
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SurfaceError(
            f"surface file {path}: no such file (write one with `pushinertia calibrate`)"
        ) from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise SurfaceError(f"surface file {path}: not a JSON surface file ({err})") from None
    if not isinstance(raw, dict):
        raise SurfaceError(
            f"surface file {path}: holds a {type(raw).__name__}, not an object of {list(SURFACE_KEYS)}"
        )
    unknown = sorted(set(raw) - set(SURFACE_KEYS))
    if unknown:
        raise SurfaceError(f"surface file {path}: unknown key(s) {unknown}; known: {list(SURFACE_KEYS)}")
    if "friction" not in raw:
        raise SurfaceError(f"surface file {path}: no key 'friction' (the surface's μ)")
    mu = raw["friction"]
    if isinstance(mu, bool) or not isinstance(mu, int | float) or not (math.isfinite(mu) and 0 < mu < 5):
        raise SurfaceError(
            f"surface file {path}: key 'friction' is {mu!r}, not a friction coefficient in (0, 5)"
        )
    return Surface(
        surface=str(raw.get("surface", path.stem)),
        friction=float(mu),
        friction_iqr=float(raw.get("friction_iqr", math.nan)),
        n_pushes=int(raw.get("n_pushes", 0)),
        object=str(raw.get("object", "")),
        mass_kg=float(raw.get("mass_kg", math.nan)),
    )


# ----------------------------------------------------------------------------- measured on a store

#: the columns of known_surface_table
TABLE_COLUMNS = [
    "surface",
    "mode",
    "calibration_object",
    "friction",
    "friction_iqr",
    "n_calibration",
    "test_object",
    "n",
    "n_mass",
    "mass_abs_apd_pct",
    "n_limit_surface",
    "limit_surface_mass_abs_apd_pct",
    "izz_abs_apd_pct",
    "uniform_izz_abs_apd_pct",
    "n_momentum",
    "momentum_mass_abs_apd_pct",
]
#: the table's modes: μ calibrated on the calibration object and tested on the others; each
#: calibration push predicted from μ calibrated on the others; μ as the surfaces table lists it
MODES = ("calibrated", "leave_one_push_out", "listed")


def _friction_or_nan(steady_force_n: np.ndarray, mass_kg: float) -> float:
    try:
        return calibrate(steady_force_n, mass_kg)[0].friction
    except ValueError:
        return math.nan


def _mean_abs_apd(truth: np.ndarray, pred: np.ndarray) -> tuple[int, float]:
    served = np.isfinite(pred)
    if not served.any():
        return 0, math.nan
    return int(served.sum()), float(np.mean(np.abs(apd(truth[served], pred[served]))))


def _scores(est: pd.DataFrame, friction: np.ndarray) -> dict:
    """n, and mean |APD| of each estimate of pushes `est` (estimates without μ) at μ `friction`."""
    mass = est["steady_force_n"].to_numpy(float) / (friction * G)
    ls_mass = est["limit_surface_force_n"].to_numpy(float) / (friction * G)
    izz = ls_mass * (est["limit_surface_c_m"].to_numpy(float) / est["gyration_factor"].to_numpy(float)) ** 2
    n_mass, mass_apd = _mean_abs_apd(est["mass_kg_true"].to_numpy(float), mass)
    n_ls, ls_apd = _mean_abs_apd(est["mass_kg_true"].to_numpy(float), ls_mass)
    _, izz_apd = _mean_abs_apd(est["izz_kgm2_true"].to_numpy(float), izz)
    # the exact uniform limit surface (physics.uniform_limit_surface): its own f_max and ρ
    uniform_mass = est["uniform_force_n"].to_numpy(float) / (friction * G)
    uniform = uniform_mass * est["uniform_gyration_radius_m"].to_numpy(float) ** 2
    _, uniform_apd = _mean_abs_apd(est["izz_kgm2_true"].to_numpy(float), uniform)
    momentum = est["momentum_mass_kg"].to_numpy(float)
    n_momentum, momentum_apd = _mean_abs_apd(est["mass_kg_true"].to_numpy(float), momentum)
    return {
        "n": len(est),
        "n_mass": n_mass,
        "mass_abs_apd_pct": mass_apd,
        "n_limit_surface": n_ls,
        "limit_surface_mass_abs_apd_pct": ls_apd,
        "izz_abs_apd_pct": izz_apd,
        "uniform_izz_abs_apd_pct": uniform_apd,
        "n_momentum": n_momentum,
        "momentum_mass_abs_apd_pct": momentum_apd,
    }


def store_estimates(store: PushStore, settings: PhysicsSettings | None = None) -> pd.DataFrame:
    """The physics estimates without μ of every usable push of a store, with its surface, object,
    listed friction, true mass and Izz (suffix _true: for scoring only) and the gyration factor."""
    settings = settings or PhysicsSettings()
    pushes = store.pushes
    usable = np.flatnonzero(pushes["status"].to_numpy() == "ok")
    rows = []
    for row, recording in zip(usable, store.recordings(usable), strict=True):
        meta = pushes.iloc[row]
        found = asdict(estimate(recording, float(meta["face_angle_rad"]), None, settings))
        rows.append(
            {
                "push_id": int(meta["push_id"]),
                "surface": str(meta["surface"]),
                "object": str(meta["object"]),
                "listed_friction": float(meta["friction"]),
                "mass_kg_true": float(meta["mass_kg"]),
                "izz_kgm2_true": float(meta["izz_kgm2"]),
                "gyration_factor": settings.gyration_factor,
            }
            | found
        )
    return pd.DataFrame(rows)


def known_surface_table(estimates: pd.DataFrame, calibration_object: str) -> pd.DataFrame:
    """Known-surface accuracy of a store's pushes (store_estimates): per surface, μ̂ calibrated on
    `calibration_object`'s pushes and tested on the other objects' (mode calibrated), on each
    calibration push from the others (leave_one_push_out), and μ as listed (listed; the
    calibration columns empty). Mean |APD| (metrics.apd) over the pushes an estimator serves;
    n_mass, n_limit_surface count them (Izz is served where the limit surface is). The momentum
    mass (J / Δu, no μ) is scored alike in every mode. TABLE_COLUMNS.
    """
    rows = []
    for surface, on in estimates.groupby("surface", sort=True):
        own = on[on["object"] == calibration_object]
        calibrated = None
        if len(own):
            try:
                calibrated, _ = calibrate(own["steady_force_n"], float(own["mass_kg_true"].iloc[0]))
            except ValueError:
                calibrated = None
        base = {"surface": surface, "calibration_object": calibration_object}
        if calibrated is not None:
            cal = base | {
                "friction": calibrated.friction,
                "friction_iqr": calibrated.friction_iqr,
                "n_calibration": calibrated.n_pushes,
            }
            for test_object, tested in on[on["object"] != calibration_object].groupby("object", sort=True):
                rows.append(
                    cal
                    | {"mode": "calibrated", "test_object": test_object}
                    | _scores(tested, np.full(len(tested), calibrated.friction))
                )
            # each push from the μ̂ of the others (NaN where the others give none)
            force, mass = own["steady_force_n"].to_numpy(float), float(own["mass_kg_true"].iloc[0])
            others = [_friction_or_nan(np.delete(force, k), mass) for k in range(len(own))]
            rows.append(
                cal
                | {"mode": "leave_one_push_out", "test_object": calibration_object}
                | _scores(own, np.asarray(others, float))
            )
        for test_object, tested in on.groupby("object", sort=True):
            rows.append(
                base
                | {"mode": "listed", "calibration_object": "", "test_object": test_object}
                | _scores(tested, tested["listed_friction"].to_numpy(float))
            )
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)
