"""Building solids (worlds.extrude): hand-computed L-shape and courtyard, closed, no overlapping faces."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from worlds.extrude import building_solid
from worlds.objects import building_pieces
from worlds.primitives import place

# [0, 2] x [0, 1] and [0, 1] x [1, 2]: an L of three unit cells, abutting.
L_ABUT = [(1.0, 0.5, 1.0, 0.5, 0.0), (0.5, 1.5, 0.5, 0.5, 0.0)]
# The same L from overlapping rectangles: [0, 2] x [0, 1] and [0, 1] x [0, 2].
L_OVERLAP = [(1.0, 0.5, 1.0, 0.5, 0.0), (0.5, 1.0, 0.5, 1.0, 0.0)]
# [0, 3]^2 minus the courtyard [1, 2]^2: front, back, left and right wings (8 unit cells).
COURTYARD = [(1.5, 0.5, 1.5, 0.5, 0.0), (1.5, 2.5, 1.5, 0.5, 0.0), (0.5, 1.5, 0.5, 0.5, 0.0), (2.5, 1.5, 0.5, 0.5, 0.0)]


def _joined(walls, roof) -> trimesh.Trimesh:
    v = np.vstack([walls[0], roof[0]])
    f = np.vstack([walls[1], roof[1] + len(walls[0])])
    m = trimesh.Trimesh(v, f, process=False)
    m.merge_vertices(digits_vertex=6)
    return m


def _normals_areas(v, f):
    t = v[f]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    a = np.linalg.norm(n, axis=1)
    return n / a[:, None], a / 2


def _clip(poly: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman: the part of convex ``poly`` (P, 2) left of the line a -> b."""
    out = []
    for i in range(len(poly)):
        p, q = poly[i], poly[(i + 1) % len(poly)]
        sp = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        sq = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        if sp >= 0:
            out.append(p)
        if (sp >= 0) != (sq >= 0):
            out.append(p + (q - p) * (sp / (sp - sq)))
    return np.array(out).reshape(-1, 2)


def _cross2(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _area(poly: np.ndarray) -> float:
    if len(poly) < 3:
        return 0.0
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def overlapping_pairs(v: np.ndarray, f: np.ndarray, tol: float = 1e-7) -> list[tuple[int, int]]:
    """Pairs of coplanar triangles whose interiors overlap (shared edges or corners do not count)."""
    n, _ = _normals_areas(v, f)
    d = np.einsum("ij,ij->i", n, v[f[:, 0]])
    pairs = []
    for i in range(len(f)):
        for j in range(i + 1, len(f)):
            s = float(n[i] @ n[j])
            if abs(abs(s) - 1) > 1e-6 or abs(d[i] - np.sign(s) * d[j]) > 1e-6:
                continue
            axes = np.delete(np.arange(3), np.argmax(np.abs(n[i])))  # project on the dominant plane
            ti, tj = v[f[i]][:, axes], v[f[j]][:, axes]
            if _area(ti) < tol or _area(tj) < tol:
                continue
            # Counter-clockwise both, then clip tj by ti's edges.
            ti = ti if _cross2(ti[1] - ti[0], ti[2] - ti[0]) > 0 else ti[::-1]
            tj = tj if _cross2(tj[1] - tj[0], tj[2] - tj[0]) > 0 else tj[::-1]
            poly = tj
            for k in range(3):
                poly = _clip(poly, ti[k], ti[(k + 1) % 3])
                if len(poly) == 0:
                    break
            if _area(poly) > tol:
                pairs.append((i, j))
    return pairs


def _top_area(roof) -> float:
    n, a = _normals_areas(*roof)
    return float(a[n[:, 2] > 0.999].sum())


def test_overlap_check_flags_the_old_overlapping_boxes():
    # Two boxes of one L-shape sharing part of a wall plane: what the old building pieces drew.
    a = place("box", (2.0, 1.0, 3.0), 0.0, (1.0, 0.5, 0.0))
    b = place("box", (1.0, 2.0, 3.0), 0.0, (0.5, 1.0, 0.0))
    v = np.vstack([a[0], b[0]])
    f = np.vstack([a[1], b[1] + len(a[0])])
    assert overlapping_pairs(v, f)


@pytest.mark.parametrize("rects", [L_ABUT, L_OVERLAP], ids=["abutting", "overlapping"])
def test_l_shape_hand_computed(rects):
    walls, roof = building_solid(rects, 3.0, "flat", 0.4, overhang=0.0)
    # 3 cells: walls = bottom 3 quads + 8 unit edges of outline; slab = top 3 quads + 8 edges; 2 tris each.
    assert len(walls[1]) == 2 * (3 + 8) and len(roof[1]) == 2 * (3 + 8)
    assert _top_area(roof) == pytest.approx(3.0)
    m = _joined(walls, roof)
    assert m.is_watertight and m.is_winding_consistent
    assert m.volume == pytest.approx(3.0 * 3.4)
    assert not overlapping_pairs(m.vertices, m.faces)


def test_courtyard_hand_computed():
    walls, roof = building_solid(COURTYARD, 5.0, "flat", 0.5, overhang=0.0)
    # 8 cells; outline = 12 outer + 4 inner unit edges.
    assert len(walls[1]) == 2 * (8 + 16) and len(roof[1]) == 2 * (8 + 16)
    assert _top_area(roof) == pytest.approx(8.0)
    m = _joined(walls, roof)
    assert m.is_watertight and m.volume == pytest.approx(8.0 * 5.5)
    assert m.euler_number == 0  # a torus: the courtyard is a hole through the solid
    assert not overlapping_pairs(m.vertices, m.faces)


def test_overhang_roof_area_is_the_grown_union():
    walls, roof = building_solid(L_ABUT, 3.0, "flat", 0.4, overhang=0.15)
    # [-.15, 2.15] x [-.15, 1.15] + [-.15, 1.15] x [.85, 2.15] - their overlap 1.3 x 0.3.
    grown = 2.3 * 1.3 + 1.3 * 1.3 - 1.3 * 0.3
    assert _top_area(roof) == pytest.approx(grown)
    n, a = _normals_areas(*roof)
    assert float(a[n[:, 2] < -0.999].sum()) == pytest.approx(grown - 3.0)  # the ring under the overhang
    m = _joined(walls, roof)
    assert m.is_watertight and m.volume == pytest.approx(3.0 * 3.0 + grown * 0.4)
    assert not overlapping_pairs(m.vertices, m.faces)


def test_gabled_single_rectangle_is_closed():
    walls, roof = building_solid([(4.0, -2.0, 3.0, 2.0, 0.7)], 6.0, "gabled", 1.5)
    m = _joined(walls, roof)
    assert m.is_watertight and m.is_winding_consistent
    assert m.volume == pytest.approx(6 * 4 * 6.0 + 0.5 * 4 * 1.5 * 6)
    assert not overlapping_pairs(m.vertices, m.faces)


def test_rotated_footprint_keeps_its_shape():
    yaw = 0.4
    c, s = np.cos(yaw), np.sin(yaw)
    rects = [(c * x - s * y, s * x + c * y, hu, hv, yaw) for x, y, hu, hv, _ in L_OVERLAP]
    m = _joined(*building_solid(rects, 3.0, "flat", 0.4, overhang=0.0))
    assert m.is_watertight and m.volume == pytest.approx(3.0 * 3.4)


def test_rectangles_of_different_yaws_are_refused():
    with pytest.raises(ValueError, match="share one yaw"):
        building_solid([(0, 0, 1, 1, 0.0), (1, 0, 1, 1, 0.3)], 3.0, "flat", 0.4)
    with pytest.raises(ValueError, match="roof"):
        building_solid([(0, 0, 1, 1, 0.0)], 3.0, "dome", 0.4)


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(-6, 6), st.floats(-6, 6), st.floats(0.5, 4), st.floats(0.5, 4)
        ),  # rectangles, possibly disjoint
        min_size=1,
        max_size=4,
    ),
    st.floats(-3.0, 3.0),
)
def test_any_union_has_roof_area_of_the_union(boxes, yaw):
    rects = [(x, y, hu, hv, yaw) for x, y, hu, hv in boxes]
    walls, roof = building_solid(rects, 4.0, "flat", 0.3, overhang=0.0)
    # Independent union area: a fine point sample in the building frame.
    c, s = np.cos(yaw), np.sin(yaw)
    g = np.linspace(-11, 11, 441) + 0.025
    gu, gv = np.meshgrid(g, g, indexing="ij")
    inside = np.zeros_like(gu, bool)
    for x, y, hu, hv, _ in rects:
        u, v = c * x + s * y, -s * x + c * y
        inside |= (np.abs(gu - u) < hu) & (np.abs(gv - v) < hv)
    sampled = inside.sum() * (g[1] - g[0]) ** 2
    assert _top_area(roof) == pytest.approx(sampled, rel=0.08, abs=0.5)
    n, a = _normals_areas(*walls)
    assert float(a[n[:, 2] < -0.999].sum()) == pytest.approx(_top_area(roof))  # bottom = roof over no overhang
    m = _joined(walls, roof)
    assert m.is_watertight and m.volume == pytest.approx(_top_area(roof) * 4.3)


def test_campus_buildings_are_closed_solids(campus):
    for b in campus.layout.buildings[:40]:
        (_, _, walls), (_, _, roof) = building_pieces(b)
        m = _joined(walls, roof)
        assert m.is_watertight and m.is_winding_consistent and m.volume > 0, b
