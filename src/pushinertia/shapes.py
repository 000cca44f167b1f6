"""Outlines of the M-Cube pushing-dataset objects in their tracked object frame, and push contacts.

The objects of Yu, Bauza, Fazeli and Rodriguez, "More than a Million Ways to Be Pushed" (IROS
2016): 13 mm thick steel plates. Their figures (mass, Izz, sizes, CoM) live in one place,
``resources/mcube_objects.csv``; this module only reads them. Pure numpy, no I/O beyond that table.

Frames and units
----------------
Everything is in the dataset's tracked object frame (x, y in metres, z up, angles in rad): the
centroid for all shapes except the right triangles, whose frame puts the right-angle vertex at
(right_angle_x_m, right_angle_y_m) = (0.045, 0.045) m.

Vertex conventions
------------------
Vertices are counter-clockwise; side i is the edge from vertex i to vertex i + 1 (mod k), and a
contact at fraction s of side i is ``v_i + s (v_{i+1} - v_i)``.

rectangle (width w along x, height h along y, centred), 4 sides::

    v0 (-w/2, -h/2)  v1 (w/2, -h/2)  v2 (w/2, h/2)  v3 (-w/2, h/2)

  side 0 is the bottom edge y = -h/2 (inward normal +y, angle π/2), side 1 the right edge
  x = w/2 (normal -x), side 2 the top (normal -y), side 3 the left (normal +x).

hexagon (regular, circumradius R, centred), 6 sides::

    v_k = R (cos θ_k, sin θ_k),  θ_k = -2π/3 + k π/3

  side 0 is the bottom flat y = -R√3/2 (inward normal +y); the sides follow counter-clockwise.

right triangle (right-angle vertex A, leg1 along -y, leg2 along -x), 3 sides::

    v0 = A  v1 = A + (-leg2, 0)  v2 = A + (0, -leg1)

  side 0 is the leg along -x from A (inward normal -y), side 1 the hypotenuse, side 2 the leg
  along y ending at A (inward normal -x). leg1 is the first published leg (125.9 mm for all
  three) and runs along -y, the second (125.9 / 151.0 / 176.5 mm) along -x: only that way round
  does the centroid fall within 0.1 mm of the published CoMs (see `centroid`).

butterfly (APPROXIMATE), 6 sides: the real plate has curved flanks; only its end width w1, waist
width w2 and height h are published, so it is modelled as the symmetric non-convex hexagon of
width w1 at the ends y = ±h/2 and w2 at the waist y = 0::

    v0 (-w1/2, -h/2)  v1 (w1/2, -h/2)  v2 (w2/2, 0)  v3 (w1/2, h/2)  v4 (-w1/2, h/2)  v5 (-w2/2, 0)

  Its area is within 1 % of the published mass at the plates' areal density, but its uniform-
  density Izz is ~14 % above the published 2.95e-3 kg·m²: use it for contact geometry, not inertia.

ellipse (axes width along x, height along y, centred), one side (0): a contact at s is at the
parametric angle φ = 2π s, i.e. ``(a cos φ, b sin φ)`` with a = width/2, b = height/2.

Face frame at a contact: x = the inward normal, y = x turned +90° about z. For these
counter-clockwise outlines y points backwards along the side (from v_{i+1} towards v_i; for
ellipses towards decreasing φ).
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

#: the objects table in the repository (resources/ next to src/)
DEFAULT_OBJECTS_CSV = Path(__file__).resolve().parents[2] / "resources" / "mcube_objects.csv"

KINDS = ("polygon", "ellipse", "butterfly")


@dataclass(frozen=True)
class ObjectSpec:
    """One row of the objects table; lengths m, mass kg, Izz kg·m² (about the CoM); NaN if unused."""

    shape: str
    kind: str
    mass_kg: float
    izz_kgm2: float
    width_m: float
    height_m: float
    circumradius_m: float
    leg1_m: float
    leg2_m: float
    butter_w1_m: float
    butter_w2_m: float
    right_angle_x_m: float
    right_angle_y_m: float
    com_x_m: float
    com_y_m: float
    thickness_m: float

    @property
    def geometry(self) -> str:
        """ "rectangle", "hexagon", "right_triangle", "butterfly" or "ellipse"."""
        if self.kind == "ellipse":
            return "ellipse"
        if self.kind == "butterfly":
            return "butterfly"
        if not math.isnan(self.circumradius_m):
            return "hexagon"
        if not (math.isnan(self.leg1_m) and math.isnan(self.leg2_m)):
            return "right_triangle"
        return "rectangle"

    @property
    def com_m(self) -> np.ndarray:
        """Published CoM in the tracked object frame, m."""
        return np.array([self.com_x_m, self.com_y_m])


# columns each geometry needs filled in the table
_NEEDS = {
    "rectangle": ("width_m", "height_m"),
    "hexagon": ("circumradius_m",),
    "right_triangle": ("leg1_m", "leg2_m", "right_angle_x_m", "right_angle_y_m"),
    "butterfly": ("butter_w1_m", "butter_w2_m", "height_m"),
    "ellipse": ("width_m", "height_m"),
}
_ALWAYS = ("mass_kg", "izz_kgm2", "com_x_m", "com_y_m", "thickness_m")


def load_objects(path: str | Path = DEFAULT_OBJECTS_CSV) -> dict[str, ObjectSpec]:
    """The objects table (resources/mcube_objects.csv) keyed by shape name.

    Raises ValueError naming the file for a missing column, an unknown kind or a missing size.
    """
    return dict(_load_objects(str(Path(path).resolve())))


@functools.lru_cache(maxsize=8)
def _load_objects(path: str) -> tuple[tuple[str, ObjectSpec], ...]:
    names = [f.name for f in fields(ObjectSpec)]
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
            n: row[n].strip() if n in ("shape", "kind") else _number(row[n], path, row["shape"], n)
            for n in names
        }
        spec = ObjectSpec(**values)
        if spec.kind not in KINDS:
            raise ValueError(f"objects table {path}: {spec.shape} has kind {spec.kind!r}; known: {KINDS}")
        empty = [n for n in _NEEDS[spec.geometry] + _ALWAYS if math.isnan(getattr(spec, n))]
        if empty:
            raise ValueError(f"objects table {path}: {spec.shape} ({spec.geometry}) lacks {empty}")
        specs.append((spec.shape, spec))
    return tuple(specs)


def _number(text: str, path: str, shape: str, column: str) -> float:
    text = (text or "").strip()
    if not text:
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"objects table {path}: {shape}.{column} = {text!r} is not a number") from None


def spec_of(shape: str | ObjectSpec, objects: dict[str, ObjectSpec] | None = None) -> ObjectSpec:
    """The ObjectSpec of `shape` (a name looked up in `objects`, default the repository table)."""
    if isinstance(shape, ObjectSpec):
        return shape
    table = load_objects() if objects is None else objects
    if shape not in table:
        raise ValueError(f"unknown M-Cube shape {shape!r}; known: {sorted(table)}")
    return table[shape]


def vertices(shape: str | ObjectSpec, objects=None) -> np.ndarray:
    """(k, 2) polygon vertices in the object frame, m, counter-clockwise (module docstring order)."""
    spec = spec_of(shape, objects)
    geometry = spec.geometry
    if geometry == "rectangle":
        w, h = spec.width_m / 2, spec.height_m / 2
        return np.array([[-w, -h], [w, -h], [w, h], [-w, h]])
    if geometry == "hexagon":
        theta = -2 * np.pi / 3 + np.arange(6) * np.pi / 3
        return spec.circumradius_m * np.column_stack([np.cos(theta), np.sin(theta)])
    if geometry == "right_triangle":
        a = np.array([spec.right_angle_x_m, spec.right_angle_y_m])
        return np.array([a, a + [-spec.leg2_m, 0.0], a + [0.0, -spec.leg1_m]])
    if geometry == "butterfly":
        w1, w2, h = spec.butter_w1_m / 2, spec.butter_w2_m / 2, spec.height_m / 2
        return np.array([[-w1, -h], [w1, -h], [w2, 0.0], [w1, h], [-w1, h], [-w2, 0.0]])
    raise ValueError(f"{spec.shape} is an ellipse: it has no vertices; use outline()")


def side_count(shape: str | ObjectSpec, objects=None) -> int:
    """Number of sides a push can name (i = 0 .. count - 1); 1 for ellipses."""
    spec = spec_of(shape, objects)
    return 1 if spec.geometry == "ellipse" else len(vertices(spec))


def outline(shape: str | ObjectSpec, n_points: int = 720, objects=None) -> np.ndarray:
    """(k, 2) outline in the object frame, m, counter-clockwise.

    Polygons: their vertices. Ellipses: `n_points` points at φ = 2π j / n_points, j = 0 .. n-1.
    """
    spec = spec_of(shape, objects)
    if spec.geometry != "ellipse":
        return vertices(spec)
    phi = 2 * np.pi * np.arange(n_points) / n_points
    return np.column_stack([spec.width_m / 2 * np.cos(phi), spec.height_m / 2 * np.sin(phi)])


def _check(spec: ObjectSpec, side, s) -> int:
    count = side_count(spec)
    if float(side) != int(side) or not 0 <= int(side) < count:
        raise ValueError(f"{spec.shape} has sides 0..{count - 1}; got side {side}")
    if not -1e-9 <= float(s) <= 1 + 1e-9:
        raise ValueError(f"contact fraction s must lie in [0, 1]; got {s} for {spec.shape}")
    return int(side)


def _edge(spec: ObjectSpec, side: int) -> tuple[np.ndarray, np.ndarray]:
    v = vertices(spec)
    return v[side], v[(side + 1) % len(v)]


def contact_point(shape: str | ObjectSpec, side: int, s: float, objects=None) -> tuple[float, float]:
    """The contact point of (side, s) on the outline, object frame, m.

    Polygons: v_i + s (v_{i+1} - v_i). Ellipses (side 0): (a cos 2πs, b sin 2πs).
    """
    spec = spec_of(shape, objects)
    side = _check(spec, side, s)
    if spec.geometry == "ellipse":
        phi = 2 * np.pi * float(s)
        return float(spec.width_m / 2 * np.cos(phi)), float(spec.height_m / 2 * np.sin(phi))
    a, b = _edge(spec, side)
    x, y = a + float(s) * (b - a)
    return float(x), float(y)


def inward_normal_angle(shape: str | ObjectSpec, side: int, s: float, objects=None) -> float:
    """Direction of the inward normal at the contact (side, s), object frame, rad in (-π, π].

    This is the store's face_angle_rad: the face frame's x axis in the tracked object frame.
    """
    spec = spec_of(shape, objects)
    side = _check(spec, side, s)
    if spec.geometry == "ellipse":
        phi = 2 * np.pi * float(s)
        a, b = spec.width_m / 2, spec.height_m / 2
        return float(np.arctan2(-a * np.sin(phi) + 0.0, -b * np.cos(phi) + 0.0))  # + 0.0: no -0.0, no -π
    start, end = _edge(spec, side)
    dx, dy = end - start
    return float(np.arctan2(dx + 0.0, -dy + 0.0))  # the edge direction turned +90°: inside a CCW outline


def lateral_offset(shape: str | ObjectSpec, side: int, s: float, objects=None) -> float:
    """Face-frame y of the contact relative to the middle of the pushed side, m.

    Polygons: (0.5 - s) × side length (the face y axis points from v_{i+1} to v_i). Ellipses:
    relative to the foot of the perpendicular from the centre onto the tangent at the contact.
    For a centred rectangle this is the simulated dataset's start_m.
    """
    spec = spec_of(shape, objects)
    side = _check(spec, side, s)
    if spec.geometry != "ellipse":
        a, b = _edge(spec, side)
        return float((0.5 - float(s)) * np.hypot(*(b - a)))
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
    if spec.geometry == "ellipse":
        return float(np.pi * spec.width_m * spec.height_m / 4)
    return polygon_area(vertices(spec))


def centroid(shape: str | ObjectSpec, objects=None) -> np.ndarray:
    """Area centroid of the outline in the object frame, m (compare with the published CoM)."""
    spec = spec_of(shape, objects)
    if spec.geometry == "ellipse":
        return np.zeros(2)
    return polygon_centroid(vertices(spec))


def characteristic_size(shape: str | ObjectSpec, objects=None) -> float:
    """Edge of the square with the outline's area, m (a simulated cube's size_m is its edge)."""
    return float(np.sqrt(area(shape, objects)))
