"""Export a session's whole scene, ground included, as binary glTF (.glb).

Besides the meshes the file carries, in glTF ``extras``: on every mesh node its
``train_id`` and ``class_name`` (Cityscapes; 255 is "void"); a node ``route`` whose extras hold
the session's route as ``points`` ((N, 3) metres in the glb's y-up frame); and a
perspective camera node ``camera`` at the route's first pose looking along it.
"""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
import trimesh

from common.files import atomic_write_bytes
from common.trainids import TRAIN_ID_NAMES
from worlds.appearance import ground_palette
from worlds.ground import ground_layers, ground_raster
from worlds.scene_build import build_scene
from worlds.track import session_track

__all__ = ["export_glb", "ground_mesh", "read_glb_json", "DEFAULT_YFOV"]

#: Vertical field of view of the default camera, radians: NCLT Cam5 (808 px high, f = 199.7 px).
DEFAULT_YFOV = 2 * math.atan(404 / 199.7)
_TO_Y_UP = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])  # (x, y, z) z-up -> (x, z, -y) y-up


def ground_mesh(world, spec, z: float = 0.0) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """The ground raster as flat quads, one mesh per ground material.

    Each raster row's runs of equal material become one quad, which keeps the
    triangle count proportional to the number of material boundaries.

    Returns:
        [(name, vertices (V, 3) float64, faces (F, 3) int64, rgba (4,) uint8)].
    """
    _, mat = ground_layers(world)
    raster = ground_raster(world)
    pal = ground_palette(spec)
    res = raster.res
    out = []
    h, w = mat.shape
    # Run starts/ends per row.
    change = np.ones((h, w + 1), dtype=bool)
    change[:, 1:w] = mat[:, 1:] != mat[:, :-1]
    for m in np.unique(mat):
        quads = []
        for r in range(h):
            edges = np.flatnonzero(change[r])
            starts, ends = edges[:-1], edges[1:]
            sel = mat[r, starts] == m
            for c0, c1 in zip(starts[sel], ends[sel], strict=True):
                quads.append((r, c0, c1))
        if not quads:
            continue
        q = np.array(quads, dtype=np.float64)
        x0 = raster.x0 + q[:, 0] * res
        x1 = x0 + res
        y0 = raster.y0 + q[:, 1] * res
        y1 = raster.y0 + q[:, 2] * res
        v = np.stack([np.stack([x0, y0], 1), np.stack([x1, y0], 1), np.stack([x1, y1], 1), np.stack([x0, y1], 1)], 1)
        v = np.concatenate([v.reshape(-1, 2), np.full((len(q) * 4, 1), z)], axis=1)
        base = np.arange(len(q))[:, None] * 4
        f = np.concatenate([base + [0, 1, 2], base + [0, 2, 3]], axis=0)
        out.append((f"ground/{int(m)}", v, f, np.append(pal[int(m)], 255).astype(np.uint8)))
    return out


def _class_name(train_id: int) -> str:
    return TRAIN_ID_NAMES[train_id] if train_id < len(TRAIN_ID_NAMES) else "void"


def read_glb_json(data: bytes) -> dict:
    """The JSON chunk of a binary glTF."""
    if len(data) < 20 or data[:4] != b"glTF":
        raise ValueError("not a binary glTF (magic 'glTF' missing)")
    (n,) = struct.unpack_from("<I", data, 12)
    return json.loads(data[20 : 20 + n])


def _with_extras(data: bytes, node_extras: dict[str, dict], route: np.ndarray, aspect: float, yfov: float) -> bytes:
    """Rewrite the JSON chunk of ``data``: node extras, the route node and a camera node."""
    gltf = read_glb_json(data)
    (n,) = struct.unpack_from("<I", data, 12)
    rest = data[20 + n :]  # the BIN chunk, untouched
    nodes = gltf.setdefault("nodes", [])
    for node in nodes:
        if node.get("name") in node_extras:
            node["extras"] = node_extras[node["name"]]
    pts = route @ _TO_Y_UP.T
    gltf.setdefault("cameras", []).append(
        {"type": "perspective", "perspective": {"aspectRatio": aspect, "yfov": yfov, "znear": 0.05, "zfar": 250.0}}
    )
    fwd = route[min(1, len(route) - 1)] - route[0]
    fwd = fwd / (np.linalg.norm(fwd) or 1.0)
    right = np.cross(fwd, [0.0, 0.0, 1.0])
    right = right / (np.linalg.norm(right) or 1.0)
    rot = _TO_Y_UP @ np.stack([right, np.cross(right, fwd), -fwd], axis=1)  # camera looks down its -z
    mat = np.eye(4)
    mat[:3, :3], mat[:3, 3] = rot, pts[0]
    nodes.append({"name": "camera", "camera": len(gltf["cameras"]) - 1, "matrix": mat.T.ravel().tolist()})
    nodes.append({"name": "route", "extras": {"kind": "polyline", "points": np.round(pts, 4).tolist()}})
    scene = gltf["scenes"][gltf.get("scene", 0)]
    scene.setdefault("nodes", []).extend([len(nodes) - 2, len(nodes) - 1])
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def export_glb(
    world, session_name: str, path: str | Path, *, aspect: float = 616 / 808, yfov: float = DEFAULT_YFOV
) -> Path:
    """Write session ``session_name`` of ``world`` (meshes and ground) to ``path`` as .glb, atomically.

    glTF is y-up; the world's z-up frame is rotated so that any viewer shows it upright.
    Node extras, the route and the camera (``aspect`` width/height, ``yfov`` radians)
    are described in the module docstring.
    """
    spec = world.session(session_name)
    scene = build_scene(world, session_name)
    tm = trimesh.Scene()
    to_y_up = trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])

    extras: dict[str, dict] = {}
    train_ids, materials = ground_layers(world)

    def add(name: str, v: np.ndarray, f: np.ndarray, rgba: np.ndarray, train_id: int) -> None:
        extras[name] = {"train_id": int(train_id), "class_name": _class_name(train_id)}
        mesh = trimesh.Trimesh(vertices=v, faces=f, process=False)
        mat = trimesh.visual.material.PBRMaterial(
            name=name, baseColorFactor=rgba, metallicFactor=0.0, roughnessFactor=0.9
        )
        mesh.visual = trimesh.visual.TextureVisuals(material=mat)
        mesh.apply_transform(to_y_up)
        tm.add_geometry(mesh, geom_name=name, node_name=name)

    for name, v, f, rgba in ground_mesh(world, spec):
        ids = train_ids[materials == int(name.split("/")[1])]  # a material's most common trainId
        add(name, v, f, rgba, int(np.bincount(ids).argmax()))
    for p in scene.parts:
        add(p.name, p.vertices.astype(np.float64), p.faces, np.round(p.rgba * 255).astype(np.uint8), p.train_id)
    track = session_track(world, session_name, step=1.0)
    route = np.column_stack([np.asarray(track.xy, dtype=np.float64), np.asarray(track.height, dtype=np.float64)])
    data = _with_extras(trimesh.exchange.gltf.export_glb(tm), extras, route, aspect, yfov)
    path = Path(path)
    atomic_write_bytes(path, data)
    return path
