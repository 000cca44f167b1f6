"""Golden recordings of the engines: short pushes whose every sample is hashed, so a refactor of
the engines can be checked bit for bit against the code that wrote tests/data/engine_golden.json.

Regenerate (only when a change of the recordings is intended, and say so in the commit):
    python tests/_engine_golden.py
"""

from __future__ import annotations

import hashlib
import json
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

GOLDEN = Path(__file__).parent / "data" / "engine_golden.json"

#: cube pushes: (engine, plan row), short so the check is cheap
CUBE_PUSHES = {
    "uniform_straight": {"edge_m": 0.1, "mass_kg": 1.0, "friction": 0.4, "start_m": 0.0, "end_m": 0.0},
    "uniform_angled": {"edge_m": 0.12, "mass_kg": 2.0, "friction": 0.3, "start_m": 0.02, "end_m": 0.012},
    "insert_off_centre": {
        "edge_m": 0.1,
        "mass_kg": 1.5,
        "friction": 0.4,
        "start_m": 0.015,
        "end_m": 0.015,
        "com_x_m": 0.01,
        "com_y_m": -0.008,
        "insert_fraction": 0.4,
        "insert_edge_m": 0.04,
        "insert_x_m": 0.025,
        "insert_y_m": -0.02,
    },
}
PUSH_LENGTH = {"length_m": 0.03, "speed_mps": 0.05}

#: stand-in plate pushes (rows of standin.synth_plan): a hull plate and the butterfly's strips
PLATE_PUSHES = {
    "rect1": {"shape": "rect1", "surface": "plywood", "friction": 0.26, "side": 0, "s": 0.5},
    "butter": {"shape": "butter", "surface": "abs", "friction": 0.2, "side": 0, "s": 0.3},
}
PLATE_PROTOCOL = {"angle_rad": 0.0, "speed_mmps": 300, "acc_mmps2": 0, "x0_m": 0.3, "y0_m": 0.01}
PLATE_POSE = {"yaw0_rad": 0.4, "rep": None, "reptype": "", "defect": "none"}


def digest(values) -> str:
    return hashlib.sha256(np.ascontiguousarray(values, dtype=np.float64).tobytes()).hexdigest()


def cube_digests(engine: str) -> dict:
    from pushinertia import simulate

    out = {}
    with simulate.open_world(simulate.SimParams(engine=engine)) as world:
        for name, row in CUBE_PUSHES.items():
            recording, info = simulate.simulate_push(world, pd.Series(row | PUSH_LENGTH))
            out[name] = {k: digest(v) for k, v in recording.items()} | {
                k: repr(v) if isinstance(v, str) else digest([v]) for k, v in info.items()
            }
            out[name]["n"] = len(recording["t_s"])
    return out


def plate_records(engine: str = "pybullet") -> dict[str, np.ndarray]:
    """The stand-in's rows [t, rod x, y, yaw, object x, y, yaw, fx, fy, τz] of each plate push."""
    from pushinertia.mcube import geometry, standin

    objects = geometry.load_objects()
    records = {}
    for name, row in PLATE_PUSHES.items():
        push = pd.Series(row | PLATE_PROTOCOL | PLATE_POSE)
        # the hull's support, as the golden rows were recorded (SynthParams.support)
        params = standin.SynthParams(engine=engine, support="hull")
        records[name] = standin.simulate_plate_push(push, objects[push["shape"]], params)
    return records


def plate_digests() -> dict:
    return {name: {"n": len(rows), "rows": digest(rows)} for name, rows in plate_records().items()}


def synthesize_digests() -> dict:
    """Every file of a 3-push stand-in, by its path under the root."""
    from pushinertia.mcube import standin

    with tempfile.TemporaryDirectory() as root:
        standin.synthesize(root, 3, seed=5)
        return {
            str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(Path(root).rglob("*"))
            if p.is_file()
        }


def all_digests() -> dict:
    return {
        "cube_pybullet": cube_digests("pybullet"),
        "cube_mujoco": cube_digests("mujoco"),
        "plates_pybullet": plate_digests(),
        "synthesize": synthesize_digests(),
    }


if __name__ == "__main__":
    GOLDEN.write_text(json.dumps(all_digests(), indent=1, sort_keys=True) + "\n")
