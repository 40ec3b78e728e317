"""glb export: a viewer can load it, with ground and every part, upright (y up)."""

import trimesh

from worlds import build_scene, export_glb


def test_export_glb_round_trip(tiny, tmp_path):
    p = export_glb(tiny, "WI", tmp_path / "w.glb")
    scene = trimesh.load(p)
    parts = build_scene(tiny, "WI").parts
    names = set(scene.geometry)
    assert {q.name for q in parts} <= names
    assert any(n.startswith("ground/") for n in names)
    lo, hi = scene.bounds
    # z-up world rotated to glTF's y-up: heights on +y, world x on +x, world y on -z.
    assert hi[1] > 3 and lo[1] >= -1e-6
    assert abs(hi[0] - tiny.config.size_x) < 1 and abs(lo[2] + tiny.config.size_y) < 1


def test_glb_extras_route_and_camera(tiny, tmp_path):
    import json
    import struct

    import numpy as np

    from common.trainids import TRAIN_ID_NAMES
    from worlds import session_track

    data = export_glb(tiny, "WI", tmp_path / "w.glb").read_bytes()
    (n,) = struct.unpack_from("<I", data, 12)  # parsed by hand, as any glTF reader does
    gltf = json.loads(data[20 : 20 + n])
    nodes = {node["name"]: node for node in gltf["nodes"]}
    for part in build_scene(tiny, "WI").parts:
        ex = nodes[part.name]["extras"]
        name = TRAIN_ID_NAMES[part.train_id] if part.train_id < 19 else "void"
        assert ex == {"train_id": part.train_id, "class_name": name}
    ground = [nd["extras"]["class_name"] for name, nd in nodes.items() if name.startswith("ground/")]
    assert "road" in ground
    pts = np.array(nodes["route"]["extras"]["points"])
    track = session_track(tiny, "WI", step=1.0)
    assert pts.shape == (len(track.along_m), 3)
    # y-up: world (x, y, z) is glTF (x, z, -y).
    assert np.allclose(pts[:, 0], track.xy[:, 0], atol=1e-3) and np.allclose(pts[:, 2], -track.xy[:, 1], atol=1e-3)
    cam = gltf["cameras"][nodes["camera"]["camera"]]
    assert cam["type"] == "perspective" and abs(cam["perspective"]["aspectRatio"] - 616 / 808) < 1e-9
    mat = np.array(nodes["camera"]["matrix"]).reshape(4, 4).T
    assert np.allclose(mat[:3, 3], pts[0], atol=1e-3) and np.allclose(mat[:3, :3] @ mat[:3, :3].T, np.eye(3))
    fwd = pts[1] - pts[0]
    assert float(-mat[:3, 2] @ fwd) > 0.9 * np.linalg.norm(fwd)  # looks along the route
    scene = trimesh.load(tmp_path / "w.glb")  # trimesh still reads it
    assert {p.name for p in build_scene(tiny, "WI").parts} <= set(scene.geometry)
