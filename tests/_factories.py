"""Small synthetic push stores and metadata frames for the unit tests (no simulation needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from pushinertia import store

FACE_ANGLE_RAD = 0.0
#: the default config's feature settings (features.FeatureSettings), for stages that take them
FEATURE_SETTINGS = {
    "windows": 3,
    "statistics": ["mean", "std", "rms"],
    "savgol_window_s": 0.1,
    "savgol_polyorder": 2,
    "start_windows": 4,
    "start_s": 0.4,
    "impulse_s": 0.05,
}


def tiny_variant(n_estimators: int) -> dict:
    """A small calibrated random-forest variant on the physics features (a rule's params)."""
    return {
        "learner": "random_forest",
        "params": {"n_estimators": n_estimators},
        "feature_set": "physics",
        "log_targets": True,
        "friction_output": True,
        "calibration_folds": None,
    }


def push_rows(
    push_ids,
    masses=None,
    statuses=None,
    dataset: str = "sim",
) -> pd.DataFrame:
    """A metadata frame in the store schema (without offset / n_samples), one row per id.

    Every kind of column is filled with a value that depends on the push id, so a wrong row
    order or a column mix-up shows. Strings include the non-ASCII 'μ' of the real surfaces.
    """
    ids = np.asarray(list(push_ids), dtype=np.int64)
    n = len(ids)
    masses = np.full(n, 1.0) if masses is None else np.asarray(masses, dtype=float)
    statuses = ["ok"] * n if statuses is None else list(statuses)
    edge = 0.1 + 0.05 * (ids % 3)
    return pd.DataFrame(
        {
            "push_id": ids,
            "dataset": [dataset] * n,
            "engine": [("pybullet", "mujoco")[int(i) % 2] for i in ids],
            "object": [f"cube{int(i) // 100:03d}" for i in ids],
            "shape": ["cube"] * n,
            "surface": [f"μ={0.2 + 0.08 * (int(i) % 6):.2f}" for i in ids],
            "friction": 0.2 + 0.08 * (ids % 6),
            "mass_kg": masses,
            "izz_kgm2": masses * edge**2 / 6.0,
            "rx_m": edge / 2.0 + 1e-4 * ids,
            "ry_m": -0.01 + 1e-5 * ids,
            "size_m": edge,
            "speed_mps": 0.01 * (1 + ids % 4),
            "acc_mps2": 0.0,
            "start_m": 0.0025 * (ids % 5 - 2),
            "end_m": 0.0025 * (ids % 5 - 2) * -1.0,
            "push_angle_rad": 0.001 * ids,
            "face_angle_rad": np.full(n, FACE_ANGLE_RAD),
            "t0_s": 0.01 * ids,
            "seed": (ids * 7919 + 12345).astype(np.int64),
            "status": statuses,
        }
    )


def constant_velocity_recording(n: int, speed_mps: float, phase: float = 0.0) -> dict[str, np.ndarray]:
    """A push at constant tip and object velocity along world x, with a slowly varying wrench.

    Sampled at 100 Hz, t from 0. `phase` makes pushes differ from each other.
    """
    t = np.arange(n) * 0.01
    yaw = 0.02 * np.sin(t + phase)
    return {
        "t_s": t,
        "tip_x_m": -0.08 + speed_mps * t,
        "tip_y_m": np.full(n, 0.001 * phase),
        "tip_yaw_rad": np.zeros(n),
        "object_x_m": speed_mps * t,
        "object_y_m": 0.0005 * t,
        "object_yaw_rad": yaw,
        "fx_n": 2.0 + 0.3 * np.sin(3 * t + phase),
        "fy_n": 0.1 + 0.05 * np.cos(2 * t + phase),
        "mz_nm": 0.01 + 0.002 * t,
    }


def make_store(push_ids, masses=None, statuses=None, lengths=None, attrs=None) -> store.PushStore:
    """A PushStore of constant-velocity pushes; non-ok pushes may have any length (even 0)."""
    pushes = push_rows(push_ids, masses, statuses)
    lengths = [40 + 3 * (int(i) % 5) for i in pushes["push_id"]] if lengths is None else list(lengths)
    recordings = [
        constant_velocity_recording(n, float(speed), phase=float(i))
        for n, speed, i in zip(lengths, pushes["speed_mps"], pushes["push_id"], strict=True)
    ]
    return store.from_recordings(pushes, recordings, attrs or {"dataset": "sim"})


def coverage_checks() -> pd.DataFrame:
    """Three coverage-target rows of the accuracy_targets check: two misses and a hit."""
    # 94.7 % over 113 pushes is inside what chance gives around 90 % (84.1-95.6); 87.2 % over
    # 35,994 pushes is far outside it (89.7-90.3): only the second is the intervals' own miss
    return pd.DataFrame(
        {
            "dataset": ["mcube", "sim", "sim"],
            "protocol": ["paper", "heldout_friction", "heldout_friction"],
            "noise_level": 0.05,
            "parameter": ["inertia", "friction", "mass"],
            "metric": "coverage_pct",
            "target_min": 88.0,
            "target": 92.0,
            "measured": [94.7, 87.2, 90.0],
            "met": [False, False, True],
            "n_test": [113.0, 35994.0, 35994.0],
        }
    )


def train_model(
    features_h5,
    store_h5,
    folds_csv,
    work: Path,
    name: str,
    variant: dict,
    noise: float,
    label: str,
    copies_h5=None,
) -> Path:
    """Rule train's stage (stages.model.train) on one store's features and folds, as the rule
    calls it (one thread, seed 7, 90 % intervals); returns the model file in `work`."""
    from pushinertia.card import card_path
    from pushinertia.model_file import MODEL_SUFFIX
    from pushinertia.stages import model as model_stages

    model = Path(work) / f"{name}{MODEL_SUFFIX}"
    model_stages.train(
        str(features_h5),
        str(store_h5),
        str(folds_csv),
        str(model),
        str(card_path(model)),
        str(Path(work) / f"{name}_cv.csv"),
        str(Path(work) / f"{name}_paper.csv"),
        str(Path(work) / f"{name}_paper_fits.csv"),
        variant,
        FEATURE_SETTINGS,
        1,
        7,
        0.9,
        noise,
        label,
        copies_h5=str(copies_h5) if copies_h5 else None,
    )
    return model
