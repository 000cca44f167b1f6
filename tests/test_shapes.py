"""The M-Cube object outlines: conventions, contact geometry and agreement with published figures."""

from __future__ import annotations

import numpy as np
import pytest

from pushinertia import shapes

OBJECTS = shapes.load_objects()
ALL = sorted(OBJECTS)
POLYGONS = [name for name in ALL if OBJECTS[name].geometry != "ellipse"]
TRIANGLES = ["tri1", "tri2", "tri3"]
STEEL_KG_M3 = (7700.0, 8100.0)


def inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd ray casting: which points lie inside the polygon."""
    x, y = np.asarray(points, float).T[:, :, None]
    x0, y0 = polygon.T
    x1, y1 = np.roll(polygon, -1, axis=0).T
    crosses = ((y0 > y) != (y1 > y)) & (x < x0 + (y - y0) * (x1 - x0) / (y1 - y0 + 1e-300))
    return crosses.sum(axis=-1) % 2 == 1


def boundary_distance(point, polygon) -> float:
    p = np.asarray(point, float)
    a, b = polygon, np.roll(polygon, -1, axis=0)
    d = b - a
    u = np.clip(np.einsum("ij,ij->i", p - a, d) / np.einsum("ij,ij->i", d, d), 0, 1)
    return float(np.min(np.hypot(*(a + u[:, None] * d - p).T)))


def contacts(name):
    """(side, s) samples of a shape: every side at three fractions; ellipses at many angles."""
    fractions = np.linspace(0.0, 1.0, 17)[:-1] if OBJECTS[name].geometry == "ellipse" else [0.1, 0.5, 0.9]
    return [(side, s) for side in range(shapes.side_count(name)) for s in fractions]


def test_the_table_holds_the_eleven_dataset_objects_13_mm_thick():
    assert ALL == sorted(
        ["rect1", "rect2", "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2", "ellip3", "hex", "butter"]
    )
    assert all(spec.thickness_m == 0.013 for spec in OBJECTS.values())


@pytest.mark.parametrize("name", ALL)
def test_outlines_run_counter_clockwise(name):
    assert shapes.polygon_area(shapes.outline(name)) > 0


@pytest.mark.parametrize("name, count", [("rect1", 4), ("hex", 6), ("tri2", 3), ("butter", 6), ("ellip3", 1)])
def test_side_counts(name, count):
    assert shapes.side_count(name) == count


@pytest.mark.parametrize("name", ALL)
def test_inward_normals_point_into_the_object(name):
    poly = shapes.outline(name, n_points=2000)
    for side, s in contacts(name):
        c = np.array(shapes.contact_point(name, side, s))
        angle = shapes.inward_normal_angle(name, side, s)
        n = np.array([np.cos(angle), np.sin(angle)])
        assert inside([c + 1e-3 * n], poly)[0], (side, s)
        assert not inside([c - 1e-3 * n], poly)[0], (side, s)


@pytest.mark.parametrize("name", ALL)
def test_inward_normals_are_perpendicular_to_the_outline(name):
    for side, s in contacts(name):
        angle = shapes.inward_normal_angle(name, side, s)
        before = np.array(shapes.contact_point(name, side, max(s - 1e-6, 0.0)))
        after = np.array(shapes.contact_point(name, side, min(s + 1e-6, 1.0)))
        tangent = (after - before) / np.hypot(*(after - before))
        assert abs(tangent @ [np.cos(angle), np.sin(angle)]) < 1e-5  # one-sided at s = 0, 1


@pytest.mark.parametrize("name", POLYGONS)
def test_polygon_contact_points_lie_on_the_pushed_side(name):
    v = shapes.vertices(name)
    for side, s in contacts(name):
        c = np.array(shapes.contact_point(name, side, s))
        a, b = v[side], v[(side + 1) % len(v)]
        assert np.allclose(c, a + s * (b - a), atol=1e-15)
        assert boundary_distance(c, v) < 1e-12


@pytest.mark.parametrize("name", ["ellip1", "ellip2", "ellip3"])
def test_ellipse_contact_points_lie_on_the_ellipse_at_angle_2pi_s(name):
    spec = OBJECTS[name]
    a, b = spec.width_m / 2, spec.height_m / 2
    for _, s in contacts(name):
        x, y = shapes.contact_point(name, 0, s)
        assert (x / a) ** 2 + (y / b) ** 2 == pytest.approx(1.0, abs=1e-12)
        assert np.arctan2(y / b, x / a) % (2 * np.pi) == pytest.approx(2 * np.pi * s % (2 * np.pi), abs=1e-12)


def test_rectangle_side_0_is_the_bottom_edge_with_normal_plus_y():
    assert shapes.contact_point("rect2", 0, 0.0) == pytest.approx((-0.045, -0.05625))
    assert shapes.contact_point("rect2", 0, 0.5) == pytest.approx((0.0, -0.05625))
    assert shapes.inward_normal_angle("rect2", 0, 0.5) == pytest.approx(np.pi / 2)
    assert shapes.inward_normal_angle("rect2", 1, 0.5) == pytest.approx(np.pi)
    assert shapes.inward_normal_angle("rect2", 3, 0.5) == pytest.approx(0.0)


def test_hexagon_is_regular_centred_with_a_flat_bottom_side_0():
    v = shapes.vertices("hex")
    assert np.allclose(np.hypot(*v.T), 0.0605)
    assert np.allclose(np.hypot(*(np.roll(v, -1, axis=0) - v).T), 0.0605)
    assert np.allclose(shapes.polygon_centroid(v), 0.0, atol=1e-15)
    assert v[0, 1] == pytest.approx(v[1, 1]) and v[0, 1] < 0
    assert shapes.inward_normal_angle("hex", 0, 0.3) == pytest.approx(np.pi / 2)


def test_triangles_have_the_right_angle_at_0_045_with_legs_along_minus_x_and_minus_y():
    for name in TRIANGLES:
        spec, v = OBJECTS[name], shapes.vertices(name)
        assert v[0] == pytest.approx([0.045, 0.045])
        assert v[1] - v[0] == pytest.approx([-spec.leg2_m, 0.0])
        assert v[2] - v[0] == pytest.approx([0.0, -spec.leg1_m])
        assert shapes.inward_normal_angle(name, 0, 0.5) == pytest.approx(-np.pi / 2)
        assert shapes.inward_normal_angle(name, 2, 0.5) == pytest.approx(np.pi)


@pytest.mark.parametrize("name", TRIANGLES)
def test_triangle_centroids_match_the_published_coms_within_0_1_mm(name):
    gap = shapes.centroid(name) - OBJECTS[name].com_m
    assert np.max(np.abs(gap)) < 1e-4


def test_triangle_legs_the_other_way_round_would_miss_the_published_com_by_millimetres():
    spec = OBJECTS["tri3"]
    a = np.array([0.045, 0.045])
    swapped = np.array([a, a + [-spec.leg1_m, 0.0], a + [0.0, -spec.leg2_m]])
    assert np.max(np.abs(shapes.polygon_centroid(swapped) - spec.com_m)) > 5e-3


@pytest.mark.parametrize("name", ALL)
def test_published_masses_match_the_outline_area_at_one_steel_density(name):
    spec = OBJECTS[name]
    density = spec.mass_kg / (shapes.area(name) * spec.thickness_m)
    assert STEEL_KG_M3[0] < density < STEEL_KG_M3[1]


@pytest.mark.parametrize("name", [n for n in ALL if n != "butter"])
def test_uniform_plate_izz_matches_the_published_izz_within_1_percent(name):
    spec = OBJECTS[name]
    izz = shapes.polygon_izz(shapes.outline(name, n_points=4000), spec.mass_kg)
    assert izz == pytest.approx(spec.izz_kgm2, rel=0.01)


def test_the_butterfly_outline_is_an_approximation_with_izz_about_14_percent_high():
    spec = OBJECTS["butter"]
    ratio = shapes.polygon_izz(shapes.vertices("butter"), spec.mass_kg) / spec.izz_kgm2
    assert 1.10 < ratio < 1.20
    v = shapes.vertices("butter")
    assert np.ptp(v[:, 1]) == pytest.approx(spec.height_m)
    assert np.ptp(v[:, 0]) == pytest.approx(spec.butter_w1_m)
    assert v[2, 0] - v[5, 0] == pytest.approx(spec.butter_w2_m)  # the waist


def test_ellipse_normals_at_quarter_turns():
    assert shapes.inward_normal_angle("ellip2", 0, 0.0) == pytest.approx(np.pi)
    assert shapes.inward_normal_angle("ellip2", 0, 0.25) == pytest.approx(-np.pi / 2)
    assert shapes.inward_normal_angle("ellip2", 0, 0.5) == pytest.approx(0.0, abs=1e-12)


def test_lateral_offset_is_the_face_y_of_the_contact_from_the_side_middle():
    # rect1 side 0 (bottom, from (-w/2,-h/2) to (w/2,-h/2)); face y = -x of the object
    assert shapes.lateral_offset("rect1", 0, 0.25) == pytest.approx(0.0225)
    assert shapes.lateral_offset("rect1", 0, 0.5) == pytest.approx(0.0)
    assert shapes.lateral_offset("ellip1", 0, 0.3) == pytest.approx(0.0, abs=1e-15)  # a circle
    assert shapes.lateral_offset("ellip2", 0, 0.25) == pytest.approx(0.0, abs=1e-15)
    assert abs(shapes.lateral_offset("ellip2", 0, 0.1)) > 1e-3


def test_polygon_helpers_on_a_unit_square():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert shapes.polygon_area(square) == pytest.approx(1.0)
    assert shapes.polygon_area(square[::-1]) == pytest.approx(-1.0)
    assert shapes.polygon_centroid(square) == pytest.approx([0.5, 0.5])
    assert shapes.polygon_izz(square, 6.0) == pytest.approx(1.0)


def test_characteristic_size_is_the_edge_of_the_square_of_equal_area():
    assert shapes.characteristic_size("rect1") == pytest.approx(0.09)
    assert shapes.characteristic_size("ellip1") == pytest.approx(np.sqrt(np.pi) * 0.0525)


@pytest.mark.parametrize(
    "side, s", [(4, 0.5), (-1, 0.5), (1.5, 0.5), (0, 1.2), (0, -0.1)], ids=["4", "-1", "1.5", "s>1", "s<0"]
)
def test_bad_side_or_fraction_is_refused(side, s):
    with pytest.raises(ValueError, match="rect1"):
        shapes.contact_point("rect1", side, s)


def test_unknown_shape_is_refused_naming_it():
    with pytest.raises(ValueError, match="cube9"):
        shapes.outline("cube9")


def test_a_table_row_missing_a_size_is_refused_naming_the_file(tmp_path):
    text = shapes.DEFAULT_OBJECTS_CSV.read_text().replace(",0.1259,0.1259,", ",,0.1259,", 1)
    path = tmp_path / "objects.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"objects\.csv.*tri1.*leg1_m"):
        shapes.load_objects(path)
