"""Outlines of the M-Cube plates in their tracked object frame, and where a named push touches them.

Source: peterkty/pnpush, ``catkin_ws/src/pnpush_config/src/config/shape_db.py`` (outlines, mass,
Izz, CoM) and ``collect_push_dataset_with_acceleration.py`` (how (side, s) becomes a contact
point and a normal). Figures live in the package data ``pushinertia/data/mcube_objects.csv`` and
``pushinertia/data/mcube_butter_outline.csv``; this module states the conventions and reads them.

Frames and units: the tracked object frame (the Vicon frame of the plate), x, y in m, angles in
rad, z up. Outlines run counter-clockwise; side i is the edge from vertex i to vertex i + 1.

- rectangle (x extent 2a, y extent 2b): vertices (a, b), (-a, b), (-a, -b), (a, -b); side 0 is
  the edge y = +b (inward normal -y).
- triangle (legs leg_y along -y and leg_x along -x from the right angle at (d, d), d = 0.045 m):
  vertices (d, d), (d - leg_x, d), (d, d - leg_y); side 0 is the leg y = d.
- hexagon (circumradius R): v_i = R (cos iπ/3, sin iπ/3); side 0 runs from (R, 0) to 60°.
- ellipse (semi-axes a along x, b along y): one side; the contact of s is (a cos 2πs, b sin 2πs)
  with outward normal ∝ (cos 2πs / a, sin 2πs / b).
- butterfly: a dense polygon (636 points), one side; s maps to a point along it as the authors'
  ``polyapprox`` does (see `_along_outline`).

A polygon contact (i, s) is v_i (1 - s) + v_{i+1} s with the outward normal (e_y, -e_x) / |e| of
the edge e = v_{i+1} - v_i. The push direction is the inward normal turned by the push angle t.

Face frame at a contact (the store's face_angle_rad is its x axis in the object frame): x = the
inward normal, y = x turned +90° about z. Along a counter-clockwise outline y points backwards,
from v_{i+1} towards v_i.
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

#: the package's data folder (src/pushinertia/data), installed with the package (package data)
DATA = Path(__file__).resolve().parents[1] / "data"
#: the objects table shipped with the package
DEFAULT_OBJECTS_CSV = DATA / "mcube_objects.csv"

KINDS = ("rectangle", "triangle", "hexagon", "ellipse", "butterfly")
# columns each kind needs filled in the table
_NEEDS = {
    "rectangle": ("x_extent_m", "y_extent_m"),
    "triangle": ("leg_y_m", "leg_x_m", "corner_m"),
    "hexagon": ("circumradius_m",),
    "ellipse": ("x_extent_m", "y_extent_m"),
    "butterfly": ("outline_csv",),
}
_ALWAYS = ("mass_kg", "izz_kgm2", "com_x_m", "com_y_m", "thickness_m")
_TEXT = ("shape", "kind", "outline_csv")


@dataclass(frozen=True)
class ObjectSpec:
    """One row of the objects table; lengths m, mass kg, Izz kg·m² (about the CoM); NaN if unused.

    outline_m holds the butterfly's outline (k, 2), read from outline_csv; None for the others.
    """

    shape: str
    kind: str
    mass_kg: float
    izz_kgm2: float
    com_x_m: float
    com_y_m: float
    thickness_m: float
    x_extent_m: float
    y_extent_m: float
    leg_y_m: float
    leg_x_m: float
    corner_m: float
    circumradius_m: float
    outline_csv: str
    outline_m: tuple | None = None

    @property
    def com_m(self) -> np.ndarray:
        """Published CoM in the tracked object frame, m."""
        return np.array([self.com_x_m, self.com_y_m])

    @property
    def round(self) -> bool:
        """True for the one-sided shapes whose s runs around the whole outline."""
        return self.kind in ("ellipse", "butterfly")


def load_objects(path: str | Path = DEFAULT_OBJECTS_CSV) -> dict[str, ObjectSpec]:
    """The objects table keyed by shape name.

    Raises ValueError naming the file for a missing column, an unknown kind or a missing size.
    """
    return dict(_load_objects(str(Path(path).resolve())))


@functools.lru_cache(maxsize=8)
def _load_objects(path: str) -> tuple[tuple[str, ObjectSpec], ...]:
    names = [f.name for f in fields(ObjectSpec) if f.name != "outline_m"]
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(line for line in handle if not line.startswith("#")))
    if not rows:
        raise ValueError(f"objects table {path} has no rows")
    missing = [n for n in names if n not in rows[0]]
    if missing:
        raise ValueError(f"objects table {path} lacks column(s) {missing}")
    specs = []
    for row in rows:
        values = {
            n: (row[n] or "").strip() if n in _TEXT else _number(row[n], path, row["shape"], n) for n in names
        }
        if values["kind"] not in KINDS:
            raise ValueError(
                f"objects table {path}: {values['shape']} has kind {values['kind']!r}; known: {KINDS}"
            )
        empty = [n for n in _NEEDS[values["kind"]] + _ALWAYS if values[n] == "" or _isnan(values[n])]
        if empty:
            raise ValueError(f"objects table {path}: {values['shape']} ({values['kind']}) lacks {empty}")
        if values["kind"] == "butterfly":
            values["outline_m"] = _read_outline(Path(path).parent / values["outline_csv"], path)
        specs.append((values["shape"], ObjectSpec(**values)))
    return tuple(specs)


def _isnan(value) -> bool:
    return isinstance(value, float) and math.isnan(value)


def _number(text: str, path: str, shape: str, column: str) -> float:
    text = (text or "").strip()
    if not text:
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"objects table {path}: {shape}.{column} = {text!r} is not a number") from None


def _read_outline(path: Path, table: str) -> tuple:
    """(k, 2) points of an outline CSV (x_m, y_m; '#' comment lines), as a tuple of pairs."""
    try:
        with open(path, encoding="utf-8") as handle:
            rows = list(csv.DictReader(line for line in handle if not line.startswith("#")))
        points = [(float(row["x_m"]), float(row["y_m"])) for row in rows]
    except (OSError, KeyError, TypeError, ValueError) as err:
        raise ValueError(f"outline {path} (objects table {table}) is missing or unreadable: {err}") from err
    if len(points) < 3:
        raise ValueError(f"outline {path} (objects table {table}) has fewer than 3 points")
    return tuple(points)


def spec_of(shape: str | ObjectSpec, objects: dict[str, ObjectSpec] | None = None) -> ObjectSpec:
    """The ObjectSpec of `shape` (a name looked up in `objects`, default the package's table)."""
    if isinstance(shape, ObjectSpec):
        return shape
    table = load_objects() if objects is None else objects
    if shape not in table:
        raise ValueError(f"unknown M-Cube shape {shape!r}; known: {sorted(table)}")
    return table[shape]


def vertices(shape: str | ObjectSpec, objects=None) -> np.ndarray:
    """(k, 2) polygon vertices in the object frame, m, counter-clockwise (module docstring)."""
    spec = spec_of(shape, objects)
    if spec.kind == "rectangle":
        a, b = spec.x_extent_m / 2, spec.y_extent_m / 2
        return np.array([[a, b], [-a, b], [-a, -b], [a, -b]])
    if spec.kind == "triangle":
        d = spec.corner_m
        return np.array([[d, d], [d - spec.leg_x_m, d], [d, d - spec.leg_y_m]])
    if spec.kind == "hexagon":
        theta = np.arange(6) * np.pi / 3
        return spec.circumradius_m * np.column_stack([np.cos(theta), np.sin(theta)])
    if spec.kind == "butterfly":
        return np.array(spec.outline_m)
    raise ValueError(f"{spec.shape} is an ellipse: it has no vertices; use outline()")


def side_count(shape: str | ObjectSpec, objects=None) -> int:
    """Number of sides a push can name (i = 0 .. count - 1); 1 for the ellipses and the butterfly."""
    spec = spec_of(shape, objects)
    return 1 if spec.round else len(vertices(spec))


def outline(shape: str | ObjectSpec, n_points: int = 720, objects=None) -> np.ndarray:
    """(k, 2) outline in the object frame, m, counter-clockwise.

    Polygons: their vertices. Ellipses: `n_points` points at φ = 2π j / n_points, j = 0 .. n-1.
    """
    spec = spec_of(shape, objects)
    if spec.kind != "ellipse":
        return vertices(spec)
    phi = 2 * np.pi * np.arange(n_points) / n_points
    return np.column_stack([spec.x_extent_m / 2 * np.cos(phi), spec.y_extent_m / 2 * np.sin(phi)])


def _check(spec: ObjectSpec, side, s) -> int:
    count = side_count(spec)
    if float(side) != int(side) or not 0 <= int(side) < count:
        raise ValueError(f"{spec.shape} has sides 0..{count - 1}; got side {side}")
    if not -1e-9 <= float(s) <= 1 + 1e-9:
        raise ValueError(f"contact fraction s must lie in [0, 1]; got {s} for {spec.shape}")
    return int(side)


def _along_outline(points: np.ndarray, s: float) -> tuple[np.ndarray, np.ndarray]:
    """The authors' ``polyapprox``: (point, outward unit normal) at fraction s of the perimeter.

    It finds the first segment whose cumulative end length exceeds s × perimeter and places the
    point at (target − that end length) / segment length along it, a fraction in [−1, 0): on the
    segment's line up to one segment (< 1 mm here) before its start. Reproduced as recorded, since
    it is where the robot put the rod.
    """
    nxt = np.roll(points, -1, axis=0)
    lengths = np.hypot(*(nxt - points).T)
    ends = np.cumsum(lengths)
    target = float(s) * ends[-1]
    ind = int(np.argmax(ends > target)) if target < ends[-1] else 0
    t = (target - ends[ind]) / lengths[ind]
    point = points[ind] * (1 - t) + nxt[ind] * t
    tangent = nxt[ind] - points[ind]
    return point, np.array([tangent[1], -tangent[0]]) / lengths[ind]


def contact_and_normal(shape: str | ObjectSpec, side: int, s: float, objects=None):
    """(contact point, outward unit normal) of the push (side, s), object frame, m."""
    spec = spec_of(shape, objects)
    side = _check(spec, side, s)
    if spec.kind == "ellipse":
        phi = 2 * np.pi * float(s)
        a, b = spec.x_extent_m / 2, spec.y_extent_m / 2
        normal = np.array([np.cos(phi) / a, np.sin(phi) / b])
        return np.array([a * np.cos(phi), b * np.sin(phi)]), normal / np.hypot(*normal)
    v = vertices(spec)
    if spec.kind == "butterfly":
        return _along_outline(v, s)
    start, end = v[side], v[(side + 1) % len(v)]
    tangent = end - start
    normal = np.array([tangent[1], -tangent[0]]) / np.hypot(*tangent)
    return start * (1 - float(s)) + end * float(s), normal


def contact_point(shape: str | ObjectSpec, side: int, s: float, objects=None) -> tuple[float, float]:
    """The contact point of (side, s) on the outline, object frame, m."""
    point, _ = contact_and_normal(shape, side, s, objects)
    return float(point[0]), float(point[1])


def inward_normal_angle(shape: str | ObjectSpec, side: int, s: float, objects=None) -> float:
    """Direction of the inward normal at the contact (side, s), object frame, rad in (-π, π].

    This is the store's face_angle_rad: the face frame's x axis in the tracked object frame.
    """
    _, normal = contact_and_normal(shape, side, s, objects)
    return float(np.arctan2(-normal[1] + 0.0, -normal[0] + 0.0))  # + 0.0: no -0.0, so no -π


def lateral_offset(shape: str | ObjectSpec, side: int, s: float, objects=None) -> float:
    """Face-frame y of the contact relative to the middle of the pushed side, m.

    Polygons: (0.5 - s) × side length. Ellipses and the butterfly: relative to the foot of the
    perpendicular from the frame origin onto the tangent at the contact. This is the store's
    start_m (for a cube, the start point's lateral offset).
    """
    spec = spec_of(shape, objects)
    side = _check(spec, side, s)
    if not spec.round:
        v = vertices(spec)
        return float((0.5 - float(s)) * np.hypot(*(v[(side + 1) % len(v)] - v[side])))
    angle = inward_normal_angle(spec, side, s)
    x, y = contact_point(spec, side, s)
    return float(-np.sin(angle) * x + np.cos(angle) * y)


def polygon_area(v: np.ndarray) -> float:
    """Signed area of a polygon (positive if counter-clockwise), m²."""
    x, y = np.asarray(v, float).T
    return float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) / 2)


def polygon_centroid(v: np.ndarray) -> np.ndarray:
    """Area centroid of a simple polygon, m."""
    x, y = np.asarray(v, float).T
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    area = cross.sum() / 2
    return np.array([np.sum((x + x1) * cross), np.sum((y + y1) * cross)]) / (6 * area)


def polygon_izz(v: np.ndarray, mass_kg: float) -> float:
    """z-inertia of a uniform lamina of `mass_kg` with outline v about its centroid, kg·m²."""
    x, y = np.asarray(v, float).T
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    area = cross.sum() / 2
    about_origin = np.sum((x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1) * cross) / 12
    c = polygon_centroid(v)
    return float(mass_kg * (about_origin / area - c @ c))


def area(shape: str | ObjectSpec, objects=None) -> float:
    """Plan area of the outline, m² (ellipses exactly π a b)."""
    spec = spec_of(shape, objects)
    if spec.kind == "ellipse":
        return float(np.pi * spec.x_extent_m * spec.y_extent_m / 4)
    return polygon_area(vertices(spec))


def centroid(shape: str | ObjectSpec, objects=None) -> np.ndarray:
    """Area centroid of the outline in the object frame, m (compare with the published CoM)."""
    spec = spec_of(shape, objects)
    if spec.kind == "ellipse":
        return np.zeros(2)
    return polygon_centroid(vertices(spec))


def uniform_izz(shape: str | ObjectSpec, objects=None) -> float:
    """Izz of a uniform plate with the outline and the published mass, about its centroid, kg·m²."""
    spec = spec_of(shape, objects)
    if spec.kind == "ellipse":
        a, b = spec.x_extent_m / 2, spec.y_extent_m / 2
        return float(spec.mass_kg * (a * a + b * b) / 4)
    return polygon_izz(vertices(spec), spec.mass_kg)


def characteristic_size(shape: str | ObjectSpec, objects=None) -> float:
    """Edge of the square with the outline's area, m (a simulated cube's size_m is its edge)."""
    return float(np.sqrt(area(shape, objects)))
