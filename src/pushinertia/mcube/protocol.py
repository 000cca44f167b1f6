"""How the M-Cube pushes were run and named: the one place for the protocol and the file names.

Source: peterkty/pnpush, ``catkin_ws/src/pnpush_planning/src/collect_push_dataset_with_acceleration.py``
(the collection script of Yu, Bauza, Fazeli and Rodriguez, "More than a Million Ways to Be
Pushed", IROS 2016) and ``catkin_ws/src/pnpush_config/src/config/probe_db.py`` (the rod).

One push, as the robot ran it: the rod is moved to the contact point (its centre one rod radius
outside the outline, along the outward normal), logging starts, the rod rests 0.5 s, then pushes
5 cm past the contact along the inward normal turned by the push angle t, and logging stops.
Constant-speed pushes use v ∈ SPEEDS_MMPS; accelerating pushes have v = -1 and accelerate at
a ∈ ACCELERATIONS_MMPS2 towards a 1 m/s top speed. Contact fractions are s ∈ linspace(0, 1, 11)
along each polygon side, and s = k/40 (k = 0..39) around an ellipse or the butterfly (one side);
t ∈ linspace(-80°, 80°, 9).

File names (``.bag``, then ``.h5`` / ``.json`` after parsing)::

    motion_surface=<surface>_shape=<shape>_a=<a>_v=<v>_i=<i>_s=<s>_t=<t>[_rep=<rep>].h5

a in mm/s² (%.0f, 0 at constant speed), v in mm/s (%.0f, -1 when accelerating), i the side
(%.3f of a whole number), s the contact fraction (%.3f), t the push angle in rad (%.3f), rep the
repeat number (%04d from 0000), present only in the repeat experiments, which lie in their own tree
``straight_push_rep/<surface>/<shape>/<reptype>/`` (reptype one of REP_TYPES).
"""

from __future__ import annotations

import math
import re
from pathlib import PurePosixPath

import numpy as np

SURFACES = ("abs", "delrin", "plywood", "pu")
SHAPES = ("rect1", "rect2", "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2", "ellip3", "hex", "butter")

ROD_RADIUS_M = 0.00475  # probe_db.py: probe5, the collection script's default probe
REST_S = 0.5  # the rod rests at the contact after logging starts
PUSH_LENGTH_M = 0.05  # dist_after_contact
TOP_SPEED_MPS = 1.0  # accelerating pushes: setSpeed(tcp=1000) mm/s
SPEEDS_MMPS = (10, 20, 50, 75, 100, 150, 200, 300, 400, 500)
ACCELERATIONS_MMPS2 = (100, 200, 500, 750, 1000, 1500, 2000, 2500)
ACCELERATING_SPEED_MMPS = -1
POLYGON_POSITIONS = tuple(np.round(np.linspace(0, 1, 11), 3))
ROUND_POSITIONS = tuple(k / 40 for k in range(40))  # ellipses and the butterfly
MAX_PUSH_ANGLE_RAD = math.radians(80)
PUSH_ANGLES_RAD = tuple(np.linspace(-MAX_PUSH_ANGLE_RAD, MAX_PUSH_ANGLE_RAD, 9))

PUSH_TREE = "straight_push"
REP_TREE = "straight_push_rep"
REP_TYPES = ("normal", "speed", "angle", "position")
# the nominal repeated push: side 0, s = 0.7, t = 0, accelerating at 1 m/s²
REP_NOMINAL = {"side": 0, "s": 0.7, "angle_rad": 0.0, "acc_mmps2": 1000, "speed_mmps": -1}

_NAME = re.compile(
    r"motion_surface=(?P<surface>[^_]+)_shape=(?P<shape>[^_]+)"
    r"_a=(?P<acc>-?\d+)_v=(?P<speed>-?\d+)"
    r"_i=(?P<side>-?\d+\.\d{3})_s=(?P<s>-?\d+\.\d{3})_t=(?P<angle>-?\d+\.\d{3})"
    r"(?:_rep=(?P<rep>\d{4}))?\.(?:h5|json)"
)
NAME_PATTERN = "motion_surface=<surface>_shape=<shape>_a=%.0f_v=%.0f_i=%.3f_s=%.3f_t=%.3f[_rep=%04d].h5|.json"


class MCubeFormatError(ValueError):
    """A malformed M-Cube file name, file or root; the message names it."""


def push_name(
    surface: str,
    shape: str,
    acc_mmps2: float,
    speed_mmps: float,
    side: int,
    s: float,
    angle_rad: float,
    rep: int | None = None,
    ext: str = "h5",
) -> str:
    """The dataset's file name of a push (rep: the repeat number, or None outside repeats)."""
    name = (
        f"motion_surface={surface}_shape={shape}_a={acc_mmps2:.0f}_v={speed_mmps:.0f}"
        f"_i={side:.3f}_s={s:.3f}_t={angle_rad:.3f}"
    )
    return name + ("" if rep is None else f"_rep={rep:04d}") + f".{ext}"


def parse_name(path) -> dict:
    """The push parameters encoded in an M-Cube file name.

    Parameters
    ----------
    path : str or Path, a zip member name or a PushFile.label ('<archive>::<member>'); only
        the base name is parsed.

    Returns
    -------
    dict with surface (str), shape (str), acc_mmps2 (float, mm/s²), speed_mmps (float, mm/s;
    -1 for an accelerating push), side (int), s (float, fraction of the side or of the outline),
    angle_rad (float, push direction from the inward normal) and rep (int or None).

    Raises
    ------
    MCubeFormatError naming the file if the name does not follow NAME_PATTERN, names an unknown
    surface or shape, or holds a fractional side, s outside [0, 1] or |t| > 80°.
    """
    name = PurePosixPath(str(path).split("::")[-1].replace("\\", "/")).name
    match = _NAME.fullmatch(name)
    if match is None:
        raise MCubeFormatError(f"{path}: not an M-Cube push file name ({NAME_PATTERN})")
    g = match.groupdict()
    side = float(g["side"])
    info = {
        "surface": g["surface"],
        "shape": g["shape"],
        "acc_mmps2": float(g["acc"]),
        "speed_mmps": float(g["speed"]),
        "side": int(side),
        "s": float(g["s"]),
        "angle_rad": float(g["angle"]),
        "rep": None if g["rep"] is None else int(g["rep"]),
    }
    problems = []
    if info["surface"] not in SURFACES:
        problems.append(f"unknown surface {info['surface']!r} (known: {', '.join(SURFACES)})")
    if info["shape"] not in SHAPES:
        problems.append(f"unknown shape {info['shape']!r} (known: {', '.join(SHAPES)})")
    if side != int(side) or side < 0:
        problems.append(f"side i={g['side']} is not a whole number >= 0")
    if not 0.0 <= info["s"] <= 1.0:
        problems.append(f"s={g['s']} is outside [0, 1]")
    if abs(info["angle_rad"]) > MAX_PUSH_ANGLE_RAD + 5e-4:
        problems.append(f"t={g['angle']} rad is outside ±80°")
    if problems:
        raise MCubeFormatError(f"{path}: " + "; ".join(problems))
    return info


def is_accelerating(info: dict) -> bool:
    """True for an accelerating push (a != 0, or the v = -1 marker) of a parse_name dict."""
    return info["acc_mmps2"] != 0 or info["speed_mmps"] == ACCELERATING_SPEED_MMPS


def rod_travel_m(info: dict, t_s: np.ndarray) -> np.ndarray:
    """Distance the rod has pushed at t_s seconds after it starts moving, m (the commanded path)."""
    t = np.clip(np.asarray(t_s, float), 0.0, None)
    if not is_accelerating(info):
        travel = info["speed_mmps"] / 1000.0 * t
    else:
        a = info["acc_mmps2"] / 1000.0
        t_top = TOP_SPEED_MPS / a
        travel = np.where(t < t_top, 0.5 * a * t * t, 0.5 * a * t_top**2 + TOP_SPEED_MPS * (t - t_top))
    return np.minimum(travel, PUSH_LENGTH_M)


def push_duration_s(info: dict) -> float:
    """Time the rod takes to push PUSH_LENGTH_M, s."""
    if not is_accelerating(info):
        return PUSH_LENGTH_M / (info["speed_mmps"] / 1000.0)
    a = info["acc_mmps2"] / 1000.0
    t_top = TOP_SPEED_MPS / a
    if 0.5 * a * t_top**2 >= PUSH_LENGTH_M:
        return math.sqrt(2 * PUSH_LENGTH_M / a)
    return t_top + (PUSH_LENGTH_M - 0.5 * a * t_top**2) / TOP_SPEED_MPS


def push_seed(name: str) -> int:
    """A push's seed from its file base name only (stable across roots, archives and runs)."""
    return int(np.random.SeedSequence(list(name.encode("utf-8"))).generate_state(1)[0])


# ----------------------------------------------------------------------------- shards

#: the ingest's groups: one per surface × shape, in this order (44)
GROUPS = tuple((surface, shape) for surface in SURFACES for shape in SHAPES)
#: push ids of group k are k * GROUP_ID_STRIDE + the file's rank in its group
GROUP_ID_STRIDE = 1_000_000


def shard_groups(shard: int, n_shards: int) -> list[int]:
    """Indices into GROUPS that ingest shard `shard` (0-based) of `n_shards` reads.

    Contiguous, near-equal blocks; with 44 shards (the default) one surface × shape each. A
    push's id and data depend on its group, never on the shard count.
    """
    if not 1 <= n_shards <= len(GROUPS):
        raise ValueError(f"the M-Cube ingest takes 1..{len(GROUPS)} shards (surface × shape); got {n_shards}")
    if not 0 <= shard < n_shards:
        raise ValueError(f"M-Cube shard {shard} is outside 0..{n_shards - 1}")
    return [int(k) for k in np.array_split(np.arange(len(GROUPS)), n_shards)[shard]]
