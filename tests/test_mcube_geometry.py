"""The M-Cube plates: the authors' outlines and side numbering, contact geometry, published figures."""

from __future__ import annotations

import numpy as np
import pytest

from pushinertia.mcube import geometry as geo
from pushinertia.mcube import protocol

OBJECTS = geo.load_objects()
ALL = sorted(OBJECTS)
POLYGONS = [name for name in ALL if OBJECTS[name].kind != "ellipse"]
TRIANGLES = ["tri1", "tri2", "tri3"]
STEEL_KG_M3 = (7700.0, 8100.0)


def inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd ray casting: which points lie inside the polygon."""
    x, y = np.asarray(points, float).T[:, :, None]
    x0, y0 = polygon.T
    x1, y1 = np.roll(polygon, -1, axis=0).T
    crosses = ((y0 > y) != (y1 > y)) & (x < x0 + (y - y0) * (x1 - x0) / (y1 - y0 + 1e-300))
    return crosses.sum(axis=-1) % 2 == 1


def cross(a, b) -> float:
    """z of the cross product of two plane vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def contacts(name):
    """(side, s) samples on the dataset's grids: every side at its 11 fractions; k/40 around."""
    spec = OBJECTS[name]
    fractions = protocol.ROUND_POSITIONS if spec.round else protocol.POLYGON_POSITIONS
    return [(side, s) for side in range(geo.side_count(name)) for s in fractions]


def test_the_table_holds_the_eleven_dataset_objects_13_mm_thick():
    assert ALL == sorted(protocol.SHAPES)
    assert all(spec.thickness_m == 0.013 for spec in OBJECTS.values())


@pytest.mark.parametrize("name", ALL)
def test_outlines_run_counter_clockwise(name):
    assert geo.polygon_area(geo.outline(name)) > 0


@pytest.mark.parametrize("name, count", [("rect1", 4), ("hex", 6), ("tri2", 3), ("butter", 1), ("ellip3", 1)])
def test_side_counts_follow_the_authors_outlines(name, count):
    assert geo.side_count(name) == count


@pytest.mark.parametrize("name", ALL)
def test_inward_normals_point_into_the_object(name):
    poly = geo.outline(name, n_points=4000)
    for side, s in contacts(name):
        if not OBJECTS[name].round and s in (0.0, 1.0):
            continue  # a corner: the normal runs along the next side
        c = np.array(geo.contact_point(name, side, s))
        angle = geo.inward_normal_angle(name, side, s)
        n = np.array([np.cos(angle), np.sin(angle)])
        assert inside([c + 2e-3 * n], poly)[0], (side, s)
        assert not inside([c - 2e-3 * n], poly)[0], (side, s)


@pytest.mark.parametrize("name", [n for n in ALL if n != "butter"])
def test_inward_normals_are_perpendicular_to_the_outline(name):
    for side, s in contacts(name):
        angle = geo.inward_normal_angle(name, side, s)
        before = np.array(geo.contact_point(name, side, max(s - 1e-6, 0.0)))
        after = np.array(geo.contact_point(name, side, min(s + 1e-6, 1.0)))
        tangent = (after - before) / np.hypot(*(after - before))
        assert abs(tangent @ [np.cos(angle), np.sin(angle)]) < 1e-5


@pytest.mark.parametrize("name", [n for n in POLYGONS if n != "butter"])
def test_polygon_contact_is_v_i_times_1_minus_s_plus_v_next_times_s(name):
    v = geo.vertices(name)
    for side, s in contacts(name):
        c = np.array(geo.contact_point(name, side, s))
        assert np.allclose(c, v[side] * (1 - s) + v[(side + 1) % len(v)] * s, atol=1e-15)


@pytest.mark.parametrize("name", ["ellip1", "ellip2", "ellip3"])
def test_ellipse_contact_and_normal_follow_the_authors_formula(name):
    spec = OBJECTS[name]
    a, b = spec.x_extent_m / 2, spec.y_extent_m / 2
    for _, s in contacts(name):
        point, normal = geo.contact_and_normal(name, 0, s)
        phi = 2 * np.pi * s
        assert point == pytest.approx([a * np.cos(phi), b * np.sin(phi)], abs=1e-15)
        expected = np.array([np.cos(phi) / a, np.sin(phi) / b])
        assert normal == pytest.approx(expected / np.hypot(*expected), abs=1e-12)


def test_rectangles_are_make_shape_poly_rect_long_along_x_side_0_the_edge_y_plus_b():
    assert geo.vertices("rect3") == pytest.approx(
        np.array([[0.067505, 0.04497], [-0.067505, 0.04497], [-0.067505, -0.04497], [0.067505, -0.04497]])
    )
    assert geo.vertices("rect2")[0] == pytest.approx([0.08991 / 2, 0.11258 / 2])
    assert geo.contact_point("rect1", 0, 0.0) == pytest.approx((0.045, 0.045))
    assert geo.contact_point("rect1", 0, 1.0) == pytest.approx((-0.045, 0.045))
    assert geo.inward_normal_angle("rect1", 0, 0.5) == pytest.approx(-np.pi / 2)
    assert geo.inward_normal_angle("rect1", 1, 0.5) == pytest.approx(0.0)  # the edge x = -a


def test_hexagon_vertex_i_lies_at_angle_i_pi_over_3():
    v = geo.vertices("hex")
    assert v == pytest.approx(
        0.0605 * np.column_stack([np.cos(np.arange(6) * np.pi / 3), np.sin(np.arange(6) * np.pi / 3)])
    )
    # side 0 runs from 0° to 60°: its inward normal points to 210°
    assert geo.inward_normal_angle("hex", 0, 0.5) == pytest.approx(np.radians(210) - 2 * np.pi)


def test_triangles_are_d_d_then_d_minus_b_d_then_d_d_minus_a():
    assert geo.vertices("tri2") == pytest.approx(
        np.array([[0.045, 0.045], [0.045 - 0.151, 0.045], [0.045, 0.045 - 0.12587]])
    )
    assert geo.inward_normal_angle("tri2", 0, 0.5) == pytest.approx(-np.pi / 2)  # the leg y = d
    assert geo.inward_normal_angle("tri2", 2, 0.5) == pytest.approx(np.pi)  # the leg x = d


@pytest.mark.parametrize("name", TRIANGLES)
def test_triangle_centroids_match_the_published_coms_within_0_1_mm(name):
    assert np.hypot(*(geo.centroid(name) - OBJECTS[name].com_m)) < 1e-4


@pytest.mark.parametrize("name", ALL)
def test_published_masses_match_the_outline_area_at_one_steel_density(name):
    spec = OBJECTS[name]
    density = spec.mass_kg / (geo.area(name) * spec.thickness_m)
    assert STEEL_KG_M3[0] < density < STEEL_KG_M3[1]


@pytest.mark.parametrize("name", ALL)
def test_uniform_plate_izz_matches_the_published_izz_within_half_a_percent(name):
    assert geo.uniform_izz(name) == pytest.approx(OBJECTS[name].izz_kgm2, rel=5e-3)


def test_the_butterfly_is_the_processed_dense_outline_of_shape_db():
    v = geo.vertices("butter")
    assert len(v) == 636
    assert v[0] == pytest.approx([-0.02745933, 0.0])  # the waist, where processButtShape starts
    assert v[:318] == pytest.approx(-v[318:])  # the second half is the first's point reflection
    assert (v[:, 0].max() - v[:, 0].min(), v[:, 1].max() - v[:, 1].min()) == pytest.approx(
        (0.0955, 0.156), abs=5e-4
    )
    assert geo.centroid("butter") == pytest.approx([0.0, 0.0], abs=1e-12)


def test_the_butterfly_contact_follows_polyapprox_up_to_one_segment_before_its_start():
    v = geo.vertices("butter")
    nxt = np.roll(v, -1, axis=0)
    ends = np.cumsum(np.hypot(*(nxt - v).T))
    for s in (0.0, 0.1, 0.37, 0.5, 0.975):
        point, normal = geo.contact_and_normal("butter", 0, s)
        ind = int(np.argmax(ends > s * ends[-1]))
        edge = nxt[ind] - v[ind]
        t = (point - v[ind]) @ edge / (edge @ edge)
        assert -1 - 1e-9 <= t < 0  # polyapprox's fraction, as recorded
        assert abs(cross(edge, point - v[ind])) < 1e-12  # on the segment's line
        assert normal @ edge == pytest.approx(0.0, abs=1e-12) and cross(edge, normal) < 0  # outward


def test_lateral_offset_is_the_face_y_of_the_contact_from_the_side_middle():
    assert geo.lateral_offset("rect1", 0, 0.5) == pytest.approx(0.0)
    assert geo.lateral_offset("rect1", 0, 0.25) == pytest.approx(0.25 * 0.09)
    assert geo.lateral_offset("ellip1", 0, 0.3) == pytest.approx(0.0, abs=1e-15)  # circle: through the centre


def test_polygon_helpers_on_a_unit_square():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert geo.polygon_area(square) == 1.0 and geo.polygon_area(square[::-1]) == -1.0
    assert geo.polygon_centroid(square) == pytest.approx([0.5, 0.5])
    assert geo.polygon_izz(square, 6.0) == pytest.approx(1.0)


def test_characteristic_size_is_the_edge_of_the_square_of_equal_area():
    assert geo.characteristic_size("rect1") == pytest.approx(0.09)
    assert geo.characteristic_size("ellip1") == pytest.approx(np.sqrt(np.pi) * 0.0525)


@pytest.mark.parametrize(
    "side, s", [(4, 0.5), (-1, 0.5), (1.5, 0.5), (0, 1.2), (0, -0.1)], ids=["4", "-1", "1.5", "s>1", "s<0"]
)
def test_bad_side_or_fraction_is_refused(side, s):
    with pytest.raises(ValueError, match="rect1"):
        geo.contact_point("rect1", side, s)


def test_unknown_shape_is_refused_naming_it():
    with pytest.raises(ValueError, match="cube9"):
        geo.outline("cube9")


def test_a_table_row_missing_a_size_is_refused_naming_the_file(tmp_path):
    text = geo.DEFAULT_OBJECTS_CSV.read_text().replace(",0.12587,0.12590,", ",,0.12590,", 1)
    path = tmp_path / "objects.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"objects\.csv.*tri1.*leg_y_m"):
        geo.load_objects(path)


def test_a_missing_outline_file_is_refused_naming_it(tmp_path):
    path = tmp_path / "objects.csv"
    path.write_text(geo.DEFAULT_OBJECTS_CSV.read_text())
    with pytest.raises(ValueError, match="mcube_butter_outline.csv"):
        geo.load_objects(path)
