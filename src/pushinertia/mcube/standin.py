"""A stand-in for the M-Cube dataset, run with the dataset's protocol and written in its format.

This machine has no copy of the real dataset, so `synthesize` simulates its protocol in a physics
engine (pybullet by default, or MuJoCo: SynthParams.engine; each push is an engines.PushPlan of
a Plate, pushed through the engines' world interface) and writes what the authors' tools wrote,
with the authors' conventions (protocol, geometry and streams state them; nothing here restates
one):

- the 11 plates (outlines of `geometry`, published mass, Izz and CoM) on the 4 surfaces; the rod
  (4.75 mm) starts at the face, touching, and rests with logging on; then the robot's ramp to
  one of the dataset's 10 speeds (or the commanded acceleration at one of its 8 rates), 5 cm,
  the ramp down and a final rest; sides, positions and angles on the dataset's grids; repeats of
  the nominal push with ``_rep=%04d`` names in the ``straight_push_rep`` tree;
- three unsynchronised streams with Unix timestamps, each on its own clock, with sensor noise
  and an F/T offset; yaw wrapped as a tracker reports it, rows out of time order, tracker flips
  (±π/2, π) in a few % of the files and, rarer, a jump no repair can undo; ft_wrench as the
  object's wrench on the rod;
- ``<root>/<surface>/<shape>/<shape>_h5.zip`` archives (the pu surface's with an inner folder).

The rest, the ramps, the final rest, each stream's sample intervals, start and end, the noise
and the F/T offset are drawn as the real recordings show them (`recorded`: the figures
bench/real_protocol.py measured in resources/mcube_real_sample).

Because it follows the authors' conventions, not the reader's, reading it back is a test of the
reader: a reader convention flipped makes the ingest's self-check fail (tests/test_mcube.py).
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import io
import logging
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

from ..engines import ENGINES, Plate, Pusher, PushPlan, SimParams, World, open_world
from ..physics import inside_polygon
from ..signals import rotate
from . import geometry as geo
from . import protocol as proto
from .ingest import ENGINES_CSV, load_surfaces
from .recorded import DEFAULT_PROTOCOL_CSV, RecordedProtocol, load_protocol

log = logging.getLogger(__name__)

ROD_FRICTION = 0.25  # rod–plate friction of the stand-in
#: the rod–plate friction a randomised stand-in draws from (uniform): the steel rod on plywood,
#: ABS, delrin or pu plates is not recorded; dry steel on polymers and wood lies in about 0.15–0.35
ROD_FRICTION_RANGE = (0.15, 0.35)
ROD_LENGTH_M = 0.02  # the rod's simulated length, centred on the plate's mid-plane
#: how a stand-in plate rests on the table (SynthParams.support): on its outline's hull, which
#: both engines carry on a few rim vertices, or on feet over its footprint (bench/plate_support.py)
SUPPORTS = ("hull", "footprint")
DRAWN = "drawn"  # SynthParams.support: each push's support drawn evenly from SUPPORTS
FEET_PER_SIDE = 5  # footprint feet: the centres of a 5 × 5 grid over the outline's box, inside it
#: the spread a randomised stand-in draws its feet's from (uniform, footprint_feet): from the
#: uniform footprint's to the outer feet 0.98 of the way to the box's edges (a foot's radius in)
SUPPORT_SPREAD_RANGE = (1.0, 0.98 * FEET_PER_SIDE / (FEET_PER_SIDE - 1))
EPOCH_START_S = 1.47e9  # mid-2016, when the dataset was recorded
#: what synth_plan draws per push from the recorded protocol (plan column -> its quantity)
PLAN_FIGURES = {
    "rest_s": "rest_s",
    "ramp_s": "time_to_speed_s",
    "stop_s": "deceleration_s",
    "final_rest_s": "final_rest_s",
}


@dataclass(frozen=True)
class SynthParams:
    """Settings of the stand-in: the engine (engines.ENGINES), 500 Hz physics (finer than the
    ~250 Hz streams), the recorded protocol it draws from (protocol_csv: recorded's data file),
    and the shares of accelerating pushes, repeats, tracker flips and irreparable jumps.

    The rod starts approach_gap_m off the face: 0, touching, as the recordings start. Bullet pads
    convex meshes with a ~1 mm collision margin: collision_margin_m shrinks it on both, and in
    Bullet the rod starts at that shell (inside it, it would kick the plate). duplicate_fraction: rows
    repeated with their timestamp (none in the real sample, so none by default). ft_offsets: the
    F/T reads the drawn offset (off only for tests of something else). tool_mass_kg: the F/T
    reads the inertial force of that much tool below it, as the rig's does (mcube.tool: the
    reader removes it with the same config value, mcube.tool_mass_kg); 0, none.

    support: how the plates rest on the table (SUPPORTS, or DRAWN for either, push by push):
    "hull", the outline's hull, which both engines carry on a few rim vertices, or "footprint",
    feet over the footprint that share the weight as a flat plate on a flat table does. The real
    rect1 pushes lie between (docs/engines.md, "How a plate rests on the table"); the hull is the
    default because training on it transfers best to them (the footprint and DRAWN measured
    worse on every real figure but CoM x there, better across engines).

    randomise: domain randomisation, for a training set that no one engine's contact model
    shapes: each push is simulated in an engine drawn from ENGINES (evenly), with a rod–plate
    friction drawn from ROD_FRICTION_RANGE and, on feet, their spread (footprint_feet) from
    SUPPORT_SPREAD_RANGE (`engine` is then unused). The plate–table μ is always
    drawn within the surface's listed range, and the sensors' rates, noise and offsets from the
    recorded protocol; neither engine here exposes its contact softness per push, so it is not drawn.
    """

    engine: str = "pybullet"

    timestep_s: float = 0.002
    solver_iterations: int = 20
    tip_mass_kg: float = 1.0
    max_force_n: float = 200.0
    approach_gap_m: float = 0.0
    collision_margin_m: float = 0.0001
    settle_s: float = 0.3
    protocol_csv: str = str(DEFAULT_PROTOCOL_CSV)
    duplicate_fraction: float = 0.0
    ft_offsets: bool = True
    accelerating_fraction: float = 0.05
    repeat_fraction: float = 0.03
    flip_fraction: float = 0.04
    jump_fraction: float = 0.005
    randomise: bool = False
    tool_mass_kg: float = 0.0
    support: str = "hull"

    def __post_init__(self):
        if self.engine not in ENGINES:
            raise ValueError(f"stand-in engine {self.engine!r} is not one of {list(ENGINES)}")
        if self.support not in (*SUPPORTS, DRAWN):
            raise ValueError(f"stand-in support {self.support!r} is not one of {[*SUPPORTS, DRAWN]}")

    @property
    def recorded(self) -> RecordedProtocol:
        return _recorded(self.protocol_csv)


@functools.lru_cache(maxsize=4)
def _recorded(path: str) -> RecordedProtocol:
    return load_protocol(path)


def synth_plan(n_pushes: int, seed: int, objects: dict, surfaces: dict, params: SynthParams) -> pd.DataFrame:
    """The pushes to synthesise, one row each: where the file goes, its name and its protocol.

    Push k's draw depends on (seed, k) only. Its surface × shape cycles through protocol.GROUPS;
    side, s, t and the speed or acceleration come from the dataset's grids. A drawn parameter set
    that already exists is drawn again, as the dataset holds each once; repeats are the nominal
    push (protocol.REP_NOMINAL), numbered from 0000 per surface × shape. The rod's rest, ramps
    and final rest (PLAN_FIGURES, s) are drawn from the recorded protocol. The engine and the
    rod's friction are params' (drawn per push if params.randomise, from their own stream, so the
    rest of a push's draw is the same either way).
    """
    recorded = params.recorded
    rows, seen = [], set()
    reps: dict[tuple, int] = {}
    for k in range(n_pushes):
        surface, shape = proto.GROUPS[k % len(proto.GROUPS)]
        spec = objects[shape]
        rng = np.random.default_rng([seed, k, 0])
        lo, hi = surfaces[surface]
        row = {"surface": surface, "shape": shape, "friction": float(rng.uniform(lo, hi))}
        if rng.uniform() < params.repeat_fraction:
            rep = reps.get((surface, shape), 0)
            reps[(surface, shape)] = rep + 1
            row |= proto.REP_NOMINAL | {"rep": rep, "reptype": "normal"}
        else:
            for _ in range(1000):
                protocol = _draw(rng, spec, params)
                key = (surface, shape) + tuple(protocol.values())
                if key not in seen:
                    break
            else:
                raise ValueError(f"{n_pushes} stand-in pushes exhaust the protocol grid of {surface}/{shape}")
            seen.add(key)
            row |= protocol | {"rep": None, "reptype": ""}
        row |= {
            "x0_m": float(rng.uniform(0.25, 0.35)),
            "y0_m": float(rng.uniform(-0.05, 0.05)),
            "yaw0_rad": float(rng.uniform(-np.pi, np.pi)),
            "defect": str(rng.choice(["none", "flip", "jump"], p=_defect_odds(params))),
        }
        row |= {column: float(recorded.draw(q, rng)) for column, q in PLAN_FIGURES.items()}
        row |= _contact_draw(np.random.default_rng([seed, k, 2]), params)
        row |= _support_draw(np.random.default_rng([seed, k, 3]), params)
        rows.append(row)
    plan = pd.DataFrame(rows)
    plan["name"] = [
        proto.push_name(r.surface, r.shape, r.acc_mmps2, r.speed_mmps, r.side, r.s, r.angle_rad, _rep(r.rep))
        for r in plan.itertuples()
    ]
    return plan


def _rep(value):
    return None if value is None or pd.isna(value) else int(value)


def _contact_draw(rng: np.random.Generator, params: SynthParams) -> dict:
    """The push's engine and rod–plate friction: drawn if params.randomise, else params' own."""
    if not params.randomise:
        return {"engine": params.engine, "rod_friction": ROD_FRICTION}
    return {
        "engine": str(rng.choice(sorted(ENGINES))),
        "rod_friction": float(rng.uniform(*ROD_FRICTION_RANGE)),
    }


def _support_draw(rng: np.random.Generator, params: SynthParams) -> dict:
    """The push's support (params', or drawn if DRAWN) and its feet's spread (drawn if
    params.randomise, else the uniform footprint's 1), from a stream of their own."""
    support = str(rng.choice(SUPPORTS)) if params.support == DRAWN else params.support
    spread = float(rng.uniform(*SUPPORT_SPREAD_RANGE)) if params.randomise else 1.0
    return {"support": support, "support_spread": spread}


def _value(push, column: str, default):
    """A plan column of `push` (a plan row, or a push written by hand that may lack it)."""
    get = getattr(push, "get", None)
    value = get(column) if get else getattr(push, column, None)
    return default if value is None or (isinstance(value, float) and np.isnan(value)) else value


def _defect_odds(params: SynthParams) -> list[float]:
    return [1 - params.flip_fraction - params.jump_fraction, params.flip_fraction, params.jump_fraction]


def _draw(rng: np.random.Generator, spec: geo.ObjectSpec, params: SynthParams) -> dict:
    positions = proto.ROUND_POSITIONS if spec.round else proto.POLYGON_POSITIONS
    accelerating = rng.uniform() < params.accelerating_fraction
    return {
        "side": int(rng.integers(geo.side_count(spec))),
        "s": float(rng.choice(positions)),
        "angle_rad": float(rng.choice(proto.PUSH_ANGLES_RAD)),
        "acc_mmps2": int(rng.choice(proto.ACCELERATIONS_MMPS2)) if accelerating else 0,
        "speed_mmps": proto.ACCELERATING_SPEED_MMPS if accelerating else int(rng.choice(proto.SPEEDS_MMPS)),
    }


# ----------------------------------------------------------------------------- the plate push, in an engine


def _clip(points: np.ndarray, y_min: float, y_max: float) -> np.ndarray:
    """A polygon clipped to the strip y_min <= y <= y_max (Sutherland–Hodgman, two edges)."""
    for sign, bound in ((1.0, y_min), (-1.0, -y_max)):
        out = []
        for a, b in zip(points, np.roll(points, -1, axis=0), strict=True):
            da, db = sign * a[1] - bound, sign * b[1] - bound
            if da >= 0:
                out.append(a)
            if da * db < 0:
                out.append(a + (b - a) * da / (da - db))
        points = np.array(out)
        if not len(points):
            break
    return points


def convex_strips(outline: np.ndarray, n_strips: int = 16) -> list[np.ndarray]:
    """A non-convex outline as the convex hulls of n_strips horizontal strips (the engines
    collide convex pieces only); each strip's hull is as (k, 2) counter-clockwise points."""
    from scipy.spatial import ConvexHull

    edges = np.linspace(outline[:, 1].min(), outline[:, 1].max(), n_strips + 1)
    pieces = []
    for y0, y1 in zip(edges[:-1], edges[1:], strict=True):
        part = _clip(outline, y0, y1)
        if len(part) >= 3:
            pieces.append(part[ConvexHull(part).vertices])
    return pieces


def footprint_feet(
    outline: np.ndarray, spread: float = 1.0, per_side: int = FEET_PER_SIDE
) -> tuple[tuple[float, float], ...]:
    """Where a plate of this outline (k, 2) rests: the centres of a per_side × per_side grid over
    its bounding box that lie inside it, so the feet share its weight over the whole footprint
    (a uniform support), moved `spread` times as far from the box's centre: up to
    per_side / (per_side − 1), which puts the outer feet on the box's edges (a plate resting more
    on its rim, as a slightly warped one does; SUPPORT_SPREAD_RANGE). A moved foot that leaves
    the outline stays put."""
    lo, hi = outline.min(axis=0), outline.max(axis=0)
    axes = [lo[i] + (np.arange(per_side) + 0.5) / per_side * (hi[i] - lo[i]) for i in range(2)]
    grid = np.stack([g.ravel() for g in np.meshgrid(*axes)], axis=1)
    grid = grid[inside_polygon(grid, outline)]
    centre = (lo + hi) / 2
    moved = centre + spread * (grid - centre)
    keep = inside_polygon(moved, outline)
    feet = np.where(keep[:, None], moved, grid)
    return tuple((float(x), float(y)) for x, y in feet)


def plate_outline(spec: geo.ObjectSpec) -> np.ndarray:
    """The plate's outline (k, 2), m, tracked frame: the butterfly's vertices, else 96 points."""
    return geo.vertices(spec) if spec.kind == "butterfly" else geo.outline(spec, n_points=96)


def plate(
    spec: geo.ObjectSpec, friction: float, position, yaw: float, params: SynthParams, spread: float = 1.0
) -> Plate:
    """The object as an engine-neutral plate: the published mass, Izz and CoM, its tracked frame
    at position (m) with yaw (rad); the hull of its outline, the non-convex butterfly as convex
    strips; resting on footprint_feet with that spread, or on the hull (params.support)."""
    outline = plate_outline(spec)
    return Plate(
        name=spec.shape,
        pieces=tuple(convex_strips(outline)) if spec.kind == "butterfly" else (outline,),
        thickness_m=spec.thickness_m,
        mass_kg=spec.mass_kg,
        izz_kgm2=spec.izz_kgm2,
        com_xy=(spec.com_x_m, spec.com_y_m),
        friction=friction,
        xy=(position[0], position[1]),
        yaw_rad=yaw,
        collision_margin_m=params.collision_margin_m,
        support_xy=footprint_feet(outline, spread) if params.support == "footprint" else (),
    )


def world_params(params: SynthParams) -> SimParams:
    """The engines' settings of the stand-in: its physics step in either engine, one sample a step."""
    return SimParams(
        engine=params.engine,
        timestep_s=params.timestep_s,
        mujoco_timestep_s=params.timestep_s,
        solver_iterations=params.solver_iterations,
        sample_rate_hz=1.0 / params.timestep_s,
        pusher_max_force_n=params.max_force_n,
        gravity_mps2=9.81,
        table_half_extent_m=1.0,
    )


def push_figures(push, params: SynthParams) -> dict[str, float]:
    """The push's rest, ramps and final rest (PLAN_FIGURES, s): its plan row's, or the recorded
    medians for a row that has none (a push written by hand)."""
    recorded, get = params.recorded, getattr(push, "get", None)
    out = {}
    for column, quantity in PLAN_FIGURES.items():
        value = get(column) if get else getattr(push, column, None)
        out[column] = recorded.median(quantity) if value is None or pd.isna(value) else float(value)
    return out


def ramped_travel_m(speed_mps: float, t_s: np.ndarray, ramp_s: float, stop_s: float) -> np.ndarray:
    """Distance the rod has pushed at t_s after it starts moving, m, as the robot moves it: a
    uniform acceleration to speed_mps over ramp_s, the speed, and a uniform deceleration over
    stop_s that ends PUSH_LENGTH_M from the start."""
    v, length = speed_mps, proto.PUSH_LENGTH_M
    if v * (ramp_s + stop_s) / 2 > length:
        raise ValueError(f"a {ramp_s + stop_s:.3f} s ramp at {v} m/s is longer than the push ({length} m)")
    t = np.clip(np.asarray(t_s, float), 0.0, None)
    braking = (length - v * stop_s / 2) / v + ramp_s / 2  # when the deceleration starts
    end = braking + stop_s
    return np.select(
        [t < ramp_s, t < braking, t < end],
        [0.5 * v / ramp_s * t * t, v * (t - ramp_s / 2), length - 0.5 * v / stop_s * (end - t) ** 2],
        length,
    )


def rod_path(push, figures: dict[str, float], t_s: np.ndarray) -> tuple[np.ndarray, float]:
    """(travel m at t_s after the rod starts, the push's duration s): the measured ramps at a
    constant speed, the commanded acceleration (protocol.rod_travel_m) of an accelerating push."""
    info = {"acc_mmps2": push.acc_mmps2, "speed_mmps": push.speed_mmps}
    if proto.is_accelerating(info):
        return proto.rod_travel_m(info, t_s), proto.push_duration_s(info)
    v = push.speed_mmps / 1000.0
    ramp, stop = figures["ramp_s"], figures["stop_s"]
    duration = (proto.PUSH_LENGTH_M - v * stop / 2) / v + ramp / 2 + stop
    return ramped_travel_m(v, t_s, ramp, stop), duration


def plate_plan(push, spec: geo.ObjectSpec, params: SynthParams) -> PushPlan:
    """One stand-in push as an engine-neutral plan, at the physics rate.

    The rod (protocol.ROD_RADIUS_M) starts approach_gap_m off the contact at side, s, outside
    the plate (0: touching; in Bullet, its collision shell), at half its thickness; the plate
    rests settle_s before logging; from the start of logging the rod rests rest_s, pushes
    (push_figures' ramps at the push's speed, or its acceleration) at angle_rad from the inward
    normal, then rests final_rest_s.
    """
    p = dataclasses.replace(
        params, engine=_value(push, "engine", params.engine), support=_value(push, "support", params.support)
    )
    figures = push_figures(push, p)
    contact, normal_out = geo.contact_and_normal(spec, push.side, push.s)
    # touching as the engine sees it: Bullet collides at the plate's collision shell
    shell = p.collision_margin_m if p.engine == "pybullet" else 0.0
    rod_obj = contact + (proto.ROD_RADIUS_M + shell + p.approach_gap_m) * normal_out
    start = np.array([push.x0_m, push.y0_m]) + np.array(rotate(rod_obj[0], rod_obj[1], push.yaw0_rad))
    inward = np.array(rotate(-normal_out[0], -normal_out[1], push.yaw0_rad + push.angle_rad))
    _, push_s = rod_path(push, figures, np.zeros(0))
    duration = figures["rest_s"] + push_s + figures["final_rest_s"]
    n_steps = int(np.ceil(duration / p.timestep_s))
    travel, _ = rod_path(push, figures, np.arange(1, n_steps + 1) * p.timestep_s - figures["rest_s"])
    rod = Pusher(
        "cylinder",
        proto.ROD_RADIUS_M,
        float(_value(push, "rod_friction", ROD_FRICTION)),
        p.max_force_n,
        mass_kg=p.tip_mass_kg,
        length_m=ROD_LENGTH_M,
        collision_margin_m=p.collision_margin_m,
    )
    return PushPlan(
        body=plate(
            spec,
            push.friction,
            (push.x0_m, push.y0_m),
            push.yaw0_rad,
            p,
            float(_value(push, "support_spread", 1.0)),
        ),
        pusher=rod,
        start_xyz=(start[0], start[1], spec.thickness_m / 2),
        direction_xy=inward,
        travel_m=travel,
        step_s=p.timestep_s,
        settle_s=p.settle_s,
    )


def plate_push(world: World, push, spec: geo.ObjectSpec, params: SynthParams) -> np.ndarray:
    """One push in the world's engine at the physics rate, from the start of logging to its end.

    Returns rows [t, rod x, y, yaw, object x, y, yaw, fx, fy, τz]: t from the start of logging
    (s), the tracked frame's pose, and the rod's wrench **on the plate** (robot frame). The rod's
    yaw is 0: the dataset's tip pose has none.
    """
    rows = np.array(world.push(plate_plan(push, spec, params)).rows)
    rows[:, 3] = 0.0
    return rows


def simulate_plate_push(push, spec: geo.ObjectSpec, params: SynthParams) -> np.ndarray:
    """plate_push in a world of its own (the push's engine, else params.engine)."""
    params = dataclasses.replace(params, engine=_value(push, "engine", params.engine))
    with open_world(world_params(params)) as world:
        return plate_push(world, push, spec, params)


# ----------------------------------------------------------------------------- as the sensors wrote it


#: each raw array's record columns and the recorded protocol's name of its stream
STREAMS = {
    "tip_pose": ([1, 2, 3], "tip"),
    "object_pose": ([4, 5, 6], "object"),
    "ft_wrench": ([7, 8, 9], "ft"),
}


def to_streams(
    record: np.ndarray, t0_s: float, params: SynthParams, rng: np.random.Generator, defect: str, rest_s: float
) -> dict:
    """The three raw arrays of a push file, as the authors' tools wrote them.

    Each stream on its own clock, drawn from the recorded protocol: object_pose from the start
    of logging, tip_pose and ft_wrench from a start that leaves them the drawn share of the rest
    (rest_s, s: the rod's onset), each ending its own drawn time before the end, at the drawn
    sample intervals; rows of object_pose out of time order; the tracker's and the F/T's noise
    and the F/T's offset (in-plane, any direction, and τz) as drawn; yaw wrapped; the wrench
    turned into ft_wrench (the object's on the rod: protocol of `streams`), with the tool's inertia
    (params.tool_mass_kg) added to it; a tracker flip or an
    irreparable yaw jump where `defect` says so.
    """
    recorded = params.recorded
    t = record[:, 0]
    record = record.copy()
    record[:, 6] = np.unwrap(record[:, 6])  # interpolate yaw across ±π, then wrap it as a tracker does
    if params.tool_mass_kg:  # the F/T reads the contact plus the tool's m · a_rod (mcube.tool)
        a_rod = np.gradient(np.gradient(record[:, 1:3], t, axis=0), t, axis=0)
        record[:, 7:9] += params.tool_mass_kg * a_rod
    tracker_m, tracker_rad = (recorded.draw(q, rng) for q in ("tracker_xy_std_m", "tracker_yaw_std_rad"))
    force_n, torque_nm = (recorded.draw(q, rng) for q in ("force_std_n", "torque_std_nm"))
    noise = {
        "tip_pose": (0.0, 0.0, 0.0),  # the robot's own state
        "object_pose": (tracker_m, tracker_m, tracker_rad),
        "ft_wrench": (force_n, force_n, torque_nm),
    }
    size, direction = recorded.draw("offset_inplane_n", rng), rng.uniform(-np.pi, np.pi)
    offset = np.array(
        [size * np.cos(direction), size * np.sin(direction), recorded.draw("offset_tz_nm", rng)]
    )
    offset *= params.ft_offsets
    u = rng.uniform()  # tip_pose and ft_wrench start together, as the recordings' do
    streams = {}
    for key, (columns, stream) in STREAMS.items():
        begin = 0.0 if stream == "object" else rest_s - min(recorded.at(f"{stream}_rest_s", u), rest_s)
        stop = t[-1] - recorded.draw(f"{stream}_end_s", rng)
        mean = recorded.mean_interval_s(stream)
        n_draw = int((stop - begin) / mean * 1.2) + 16
        times = begin + np.concatenate([[0.0], np.cumsum(recorded.draw(f"{stream}_interval_s", rng, n_draw))])
        times = times[times <= stop]
        values = np.column_stack([np.interp(times, t, record[:, c]) for c in columns])
        values += rng.normal(0, 1, values.shape) * noise[key]
        if key == "ft_wrench":
            values = -(values + offset)  # the object's wrench on the rod (streams.FT_TO_STORE_SIGN)
        if key == "object_pose":
            values[:, 2] = _tracker_defect(values[:, 2], rng, defect)
            values[:, 2] = np.angle(np.exp(1j * values[:, 2]))
        rows = np.column_stack([t0_s + times, values])
        if key == "object_pose":
            rows = _out_of_order(rows, float(recorded.draw("object_out_of_order", rng)), rng)
        n = len(rows)
        dupes = np.sort(rng.choice(n, size=int(params.duplicate_fraction * n), replace=False))
        streams[key] = np.insert(rows, dupes, rows[dupes], axis=0)
    return streams


def _out_of_order(rows: np.ndarray, share: float, rng: np.random.Generator) -> np.ndarray:
    """rows with `share` of them swapped with the next one, as the tracker's rows arrive."""
    rows = rows.copy()
    for k in rng.choice(max(len(rows) - 1, 1), size=int(share * len(rows)), replace=False):
        rows[[k, k + 1]] = rows[[k + 1, k]]
    return rows


def _tracker_defect(yaw: np.ndarray, rng: np.random.Generator, defect: str) -> np.ndarray:
    """A run of flipped samples (±π/2 or π, as a tracker confusing symmetric poses), or a 1 rad
    jump for the rest of the file (no flip, no repair)."""
    yaw = yaw.copy()
    n = len(yaw)
    if defect == "flip":
        begin = int(rng.integers(n // 4, max(n // 4 + 1, 3 * n // 4)))
        yaw[begin : begin + int(rng.integers(2, 12))] += float(rng.choice([np.pi / 2, -np.pi / 2, np.pi]))
    elif defect == "jump":
        yaw[int(rng.integers(n // 4, max(n // 4 + 1, 3 * n // 4))) :] += 1.0
    return yaw


def h5_bytes(streams: dict) -> bytes:
    """One push in the dataset's .h5 layout: datasets tip_pose, object_pose, ft_wrench of (n, 4).

    h5py outside store.py: this writes the dataset's foreign raw format, not the push store.
    """
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as h5:
        for key, values in streams.items():
            h5.create_dataset(key, data=np.asarray(values, dtype=np.float64))
    return buffer.getvalue()


def archive_member(surface: str, shape: str, name: str) -> str:
    """A file's path inside ``<shape>_h5.zip``: flat, or in an inner folder on the pu surface."""
    return f"{shape}_h5/{name}" if surface == "pu" else name


#: every member's time stamp: zip stores the write time, so without one fixed date the same
#: stand-in would differ byte for byte from run to run (and DVC would see new data)
MEMBER_DATE = (1980, 1, 1, 0, 0, 0)


def write_archive(path: Path, members: dict[str, bytes]) -> None:
    """``<shape>_h5.zip`` holding `members` (member name -> bytes), written under a temporary name."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for member, data in members.items():
            zf.writestr(zipfile.ZipInfo(member, date_time=MEMBER_DATE), data)
    tmp.replace(path)


def write_file(path: Path, data: bytes) -> None:
    """One loose push file, written under a temporary name."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    tmp.write_bytes(data)
    tmp.replace(path)


def synthesize(
    root: str | Path,
    n_pushes: int,
    seed: int,
    objects_csv: str | Path = geo.DEFAULT_OBJECTS_CSV,
    surfaces_csv: str | Path | None = None,
    params: SynthParams | None = None,
) -> pd.DataFrame:
    """Write `n_pushes` stand-in pushes under `root`; returns the plan (one row per file).

    Each push's streams are seeded by its own plan row, so the data do not depend on the others.
    """
    params = params or SynthParams()
    objects = geo.load_objects(objects_csv)
    surfaces = load_surfaces(surfaces_csv) if surfaces_csv else load_surfaces()
    plan = synth_plan(n_pushes, seed, objects, surfaces, params)
    root = Path(root)
    began = time.perf_counter()
    with contextlib.ExitStack() as stack:
        worlds = {
            engine: stack.enter_context(open_world(world_params(dataclasses.replace(params, engine=engine))))
            for engine in sorted(plan["engine"].unique())
        }
        for (surface, shape), group in plan.groupby(["surface", "shape"], sort=True):
            _write_group(worlds, root, surface, shape, group, objects[shape], params, seed)
    write_file(root / ENGINES_CSV, plan[["name", "engine"]].to_csv(index=False).encode())
    rate = len(plan) / max(time.perf_counter() - began, 1e-9)
    log.info("synthesised %d pushes, %.1f pushes/s", len(plan), rate)
    return plan


def _write_group(
    worlds: dict[str, World], root: Path, surface, shape, group: pd.DataFrame, spec, params, seed
):
    members = {}
    for k, push in zip(group.index, group.itertuples(), strict=True):
        record = plate_push(worlds[push.engine], push, spec, params)
        rng = np.random.default_rng([seed, int(k), 1])
        rest = push_figures(push, params)["rest_s"]
        data = h5_bytes(to_streams(record, EPOCH_START_S + 60.0 * int(k), params, rng, push.defect, rest))
        if push.reptype:
            write_file(root / proto.REP_TREE / surface / shape / push.reptype / push.name, data)
        else:
            members[archive_member(surface, shape, push.name)] = data
    if members:
        write_archive(root / surface / shape / f"{shape}_h5.zip", members)
    log.info("%s/%s: %d pushes written", surface, shape, len(group))
