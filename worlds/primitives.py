"""Unit mesh primitives as (vertices, faces) numpy arrays, and transforms to place them.

The primitives come from :mod:`trimesh.creation` once and are then copied and
transformed with numpy, which is far faster than building trimesh objects per
instance.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import trimesh

__all__ = ["Mesh", "unit", "place", "mound", "segment_cylinder", "prism", "gable", "merge", "drop_ground_faces", "slab"]

#: (vertices (V, 3) float64, faces (F, 3) int64)
Mesh = tuple[np.ndarray, np.ndarray]


@cache
def _unit(kind: str) -> Mesh:
    if kind == "box":  # unit cube on the ground: x, y in [-0.5, 0.5], z in [0, 1]
        m = trimesh.creation.box(extents=(1, 1, 1))
        v = m.vertices + (0, 0, 0.5)
    elif kind == "cylinder":  # radius 1, z in [0, 1]
        m = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=8)
        v = m.vertices + (0, 0, 0.5)
    elif kind == "cylinder6":
        m = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=6)
        v = m.vertices + (0, 0, 0.5)
    elif kind == "octagon":  # flat plate in the y-z plane, radius 1, x in [-0.5, 0.5]
        m = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=8)
        v = m.vertices[:, [2, 0, 1]]
        return np.ascontiguousarray(v), np.ascontiguousarray(m.faces, dtype=np.int64)
    elif kind == "cone":  # radius 1 at z = 0, apex at z = 1
        m = trimesh.creation.cone(radius=1.0, height=1.0, sections=10)
        v = m.vertices
    elif kind == "sphere":
        m = trimesh.creation.icosphere(subdivisions=1, radius=1.0)
        v = m.vertices
    elif kind == "box_open_top":  # "box" without its top face (walls under a roof that covers it)
        v, f = _unit("box")
        t = v[f]
        up = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])[:, 2] > 0.5
        return v, np.ascontiguousarray(f[~up])
    elif kind == "ico":  # icosahedron, circumradius 1 (20 faces): a coarse "blob"
        m = trimesh.creation.icosahedron()
        v = m.vertices
    elif kind == "octa":  # octahedron, circumradius 1 (8 faces): a coarser "blob"
        return _octahedron()
    elif kind in ("cone6", "cone4"):  # coarse "cone"s: 6 or 4 sections
        m = trimesh.creation.cone(radius=1.0, height=1.0, sections=int(kind[4:]))
        v = m.vertices
    elif kind == "cylinder4":  # square prism with both caps: a coarse "cylinder6"
        return _prism(4, bottom=True, top=True)
    elif kind == "tube4":  # square tube without caps: a coarse "tube6"
        return _prism(4, bottom=False, top=False)
    elif kind == "blob":  # low-poly sphere (octahedron subdivided once): 32 faces instead of 80
        return _octasphere()
    elif kind == "tube6":  # "cylinder6" without its end caps (for ends that no camera can see)
        return _prism(6, bottom=False, top=False)
    elif kind == "stick4":  # square prism, top cap only (a branch whose foot is inside the trunk)
        return _prism(4, bottom=False, top=True)
    else:  # pragma: no cover
        raise KeyError(kind)
    return np.ascontiguousarray(v, dtype=np.float64), np.ascontiguousarray(m.faces, dtype=np.int64)


def _prism(sections: int, bottom: bool, top: bool) -> Mesh:
    """Radius-1 prism with ``sections`` sides, z in [0, 1], faces counter-clockwise from outside."""
    a = np.arange(sections) * 2 * np.pi / sections
    ring = np.column_stack([np.cos(a), np.sin(a)])
    v = np.vstack([np.column_stack([ring, np.zeros(sections)]), np.column_stack([ring, np.ones(sections)])])
    i = np.arange(sections)
    j = (i + 1) % sections
    faces = [np.column_stack([i, j, sections + j]), np.column_stack([i, sections + j, sections + i])]
    fan = np.arange(1, sections - 1)
    if bottom:
        faces.append(np.column_stack([np.zeros_like(fan), fan + 1, fan]))
    if top:
        faces.append(np.column_stack([np.full_like(fan, sections), sections + fan, sections + fan + 1]))
    return v.astype(np.float64), np.vstack(faces).astype(np.int64)


def _octahedron() -> Mesh:
    """Unit octahedron (6 V, 8 F), faces counter-clockwise from outside."""
    ax = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
    ring = ((0, 2), (2, 1), (1, 3), (3, 0))
    faces = [(a, b, 4) for a, b in ring] + [(b, a, 5) for a, b in ring]
    return ax, np.array(faces, dtype=np.int64)


def _octasphere() -> Mesh:
    """Unit octahedron with every face split in four, vertices pushed onto the sphere (18 V, 32 F)."""
    ax = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
    tris = [(x, y, z) for z in (4, 5) for x, y in ((0, 2), (2, 1), (1, 3), (3, 0))]
    tris = [(a, b, c) if z == 4 else (b, a, c) for (a, b, c), z in zip(tris, [4] * 4 + [5] * 4, strict=True)]
    verts = [*ax]
    mid: dict[tuple[int, int], int] = {}

    def m(a: int, b: int) -> int:
        key = (min(a, b), max(a, b))
        if key not in mid:
            mid[key] = len(verts)
            p = verts[a] + verts[b]
            verts.append(p / np.linalg.norm(p))
        return mid[key]

    faces = []
    for a, b, c in tris:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        faces += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return np.array(verts, dtype=np.float64), np.array(faces, dtype=np.int64)


def unit(kind: str) -> Mesh:
    """A cached unit primitive.

    Kinds: "box", "box_open_top", "cylinder" (8 sides), "cylinder6", "octagon", "cone", "sphere"
    (icosphere, 80 faces), "blob" (low-poly sphere, 32 faces), "tube6" (6-sided
    tube without end caps) and "stick4" (square prism, top cap only); the coarse
    stand-ins of :mod:`worlds.lod`: "ico", "octa" (for "blob"), "cone6", "cone4",
    "cylinder4" and "tube4". All but the open "box_open_top", "tube6", "tube4" and
    "stick4" are closed; all triangles face outwards.
    """
    return _unit(kind)


def _rot(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def place(kind: str, scale, yaw: float, at) -> Mesh:
    """Primitive ``kind`` scaled per axis, rotated by ``yaw`` about z, translated to ``at``."""
    v, f = unit(kind)
    return (v * np.asarray(scale, dtype=np.float64)) @ _rot(yaw).T + np.asarray(at, dtype=np.float64), f


def mound(rx: float, ry: float, h: float, yaw: float, at) -> Mesh:
    """A heap on the ground: the upper half of an ellipsoid, flat bottom at z = at[2]."""
    v, f = unit("sphere")
    v = v * (rx, ry, h)
    v[:, 2] = np.maximum(v[:, 2], 0.0)
    return v @ _rot(yaw).T + np.asarray(at, dtype=np.float64), f


def segment_cylinder(a, b, radius: float, kind: str = "cylinder6") -> Mesh:
    """A cylinder of ``radius`` from 3-D point ``a`` to ``b``."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    d = b - a
    length = float(np.linalg.norm(d))
    z = d / length
    # x = ref cross z, y = z cross x, written out (np.cross is slow for single vectors).
    if abs(z[0]) < 0.9:  # ref = (1, 0, 0)
        x = np.array([0.0, -z[2], z[1]])
    else:  # ref = (0, 1, 0)
        x = np.array([z[2], 0.0, -z[0]])
    x /= np.sqrt(x @ x)
    y = np.array([z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]])
    v, f = unit(kind)
    local = v * (radius, radius, length)
    return local @ np.stack([x, y, z]) + a, f


def prism(profile: np.ndarray, a, b) -> Mesh:
    """Extrude a closed 2-D cross-section (P, 2) (lateral, z) along the ground segment a -> b.

    The profile's lateral axis is to the left of a -> b.
    """
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    t = (b - a) / np.linalg.norm(b - a)
    n = np.array([-t[1], t[0]])
    p = len(profile)
    ring = [np.column_stack([q[0] + n[0] * profile[:, 0], q[1] + n[1] * profile[:, 0], profile[:, 1]]) for q in (a, b)]
    v = np.vstack(ring)
    faces = []
    for i in range(p):
        j = (i + 1) % p
        faces += [(i, j, p + j), (i, p + j, p + i)]
    for k in range(1, p - 1):  # end caps (convex profiles)
        faces += [(0, k + 1, k), (p, p + k, p + k + 1)]
    return v, np.array(faces, dtype=np.int64)


def gable(cx: float, cy: float, ha: float, hb: float, yaw: float, z0: float, rise: float) -> Mesh:
    """A gabled roof over a rectangle, ridge along its length (the ``ha`` axis).

    Open underneath: it sits exactly on the walls' footprint, which hides its
    bottom from every viewpoint (6 faces: two slopes of two, two gable ends).
    """
    loc = np.array([[-ha, -hb, 0], [ha, -hb, 0], [ha, hb, 0], [-ha, hb, 0], [-ha, 0, rise], [ha, 0, rise]], dtype=float)
    f = np.array([[0, 1, 5], [0, 5, 4], [2, 3, 4], [2, 4, 5], [0, 4, 3], [1, 2, 5]])
    return loc @ _rot(yaw).T + (cx, cy, z0), f


def slab(cx: float, cy: float, ha: float, hb: float, overhang: float, yaw: float, z0: float, h: float) -> Mesh:
    """A flat roof slab of thickness ``h`` on walls of half extents (ha, hb), overhanging by ``overhang``.

    Its underside is only the overhang ring: the part over the walls lies on
    their (open) top and is hidden from every viewpoint outside, yet
    TinyRenderer would rasterize it behind the walls in every frame that shows
    the building. 18 faces: top 2, sides 8, ring 8.
    """
    oa, ob = ha + overhang, hb + overhang
    sq = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)
    outer, inner = sq * (oa, ob), sq * (ha, hb)
    v = np.vstack(
        [
            np.column_stack([outer, np.zeros(4)]),
            np.column_stack([outer, np.full(4, h)]),
            np.column_stack([inner, np.zeros(4)]),
        ]
    )
    i = np.arange(4)
    j = (i + 1) % 4
    f = np.vstack(
        [
            [[4, 5, 6], [4, 6, 7]],  # top (up)
            np.column_stack([i, j, 4 + j]),
            np.column_stack([i, 4 + j, 4 + i]),  # sides (out)
            np.column_stack([i, 8 + j, j]),
            np.column_stack([i, 8 + i, 8 + j]),  # ring (down)
        ]
    ).astype(np.int64)
    return v @ _rot(yaw).T + (cx, cy, z0), f


def drop_ground_faces(v: np.ndarray, f: np.ndarray, tol: float = 1e-4) -> np.ndarray:
    """Faces of (v (V, 3), f (F, 3)) minus those lying on the ground plane z = 0 and facing down.

    Such faces (box bottoms, the flat base of a mound) can be seen from no
    viewpoint above the ground. Returns the kept faces, (F', 3), same dtype.
    """
    t = v[f]
    flat = np.all(np.abs(t[:, :, 2]) <= tol, axis=1)
    nz = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])[:, 2]
    return f[~(flat & (nz < 0))]


def merge(meshes: list[Mesh]) -> Mesh:
    """Concatenate meshes into one (vertices float32, faces int32)."""
    if not meshes:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.int32)
    offs = np.cumsum([0] + [len(v) for v, _ in meshes[:-1]])
    v = np.vstack([m[0] for m in meshes]).astype(np.float32)
    f = np.vstack([m[1] + o for m, o in zip(meshes, offs, strict=True)]).astype(np.int32)
    return v, f
