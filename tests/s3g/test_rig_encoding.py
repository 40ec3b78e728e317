"""The rig-aware node encoding (brs-rig) and the intrinsics reader: hand-computed cases."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from s3g.encodings import ENCODINGS, REFERENCE_CAMERA, encode_graph, rig_aware_graph
from s3g.errors import DatasetError
from s3g.graph import build_scene_graph
from s3g.intrinsics import CameraIntrinsics, intrinsics_path, read_intrinsics

SKY, BUILDING = 10, 2  # trainIds; categories 0 and 2


def _scene(h: int, w: int, rows: slice, cols: slice) -> np.ndarray:
    img = np.full((h, w), SKY, np.uint8)
    img[rows, cols] = BUILDING
    return img


def _building(graph):
    (i,) = np.flatnonzero(graph.category == 2)
    return i


# Rig A: 80x60, f = 40 (90 deg hFoV). Rig B: 240x100, f = 60 (127 deg hFoV): another size, focal and aspect.
CAM_A = CameraIntrinsics(width=80, height=60, fx=40.0, fy=40.0, cx=39.5, cy=29.5)
CAM_B = CameraIntrinsics(width=240, height=100, fx=60.0, fy=60.0, cx=119.5, cy=49.5)
# The same building: rays u in [-0.75, -0.25) (centroid u = -0.5), v in [-0.25, 0.25) (centroid 0),
# tangent-plane area 0.5 x 0.5 = 0.25 f^2. In A: cols 10..29, rows 20..39 (400 px);
# in B: cols 75..104, rows 35..64 (900 px).
IMG_A = _scene(60, 80, slice(20, 40), slice(10, 30))
IMG_B = _scene(100, 240, slice(35, 65), slice(75, 105))


def test_same_region_two_rigs_same_rig_code_hand_computed():
    ga, gb = build_scene_graph(IMG_A, merge=False), build_scene_graph(IMG_B, merge=False)
    ia, ib = _building(ga), _building(gb)
    assert ga.area[ia] == 400 and gb.area[ib] == 900
    assert tuple(ga.centroid[ia]) == (19.5, 29.5) and tuple(gb.centroid[ib]) == (89.5, 49.5)
    # BRS: A: col floor(3*19.5/80) = 0, row 1, area 400 < t(50000) = 482.2 -> long: 2*27 + 3*3 + 2 = 65.
    #      B: col floor(3*89.5/240) = 1, row 1, area 900 < t(50000) = 2411 -> long: 2*27 + 4*3 + 2 = 68.
    assert (ga.code[ia], gb.code[ib]) == (65, 68)
    # brs-rig: tan(az) = -0.5 >= -616/(6*199.7) = -0.514 -> col 1; tan(el) = 0 -> row 1;
    # area / f^2 = 0.25 < 50000 / 199.7^2 = 1.254 -> long (2): 2*27 + 4*3 + 2 = 68 through both rigs.
    ra, rb = rig_aware_graph(ga, CAM_A), rig_aware_graph(gb, CAM_B)
    assert (ra.code[ia], rb.code[ib]) == (68, 68)
    assert (ra.bearing[ia], ra.range[ia]) == (4, 2)
    # the rig-aware graph is a copy: BRS graph untouched, edges and categories kept
    assert ga.code[ia] == 65
    assert np.array_equal(ra.edge_index, ga.edge_index) and np.array_equal(ra.edge_attr, ga.edge_attr)
    assert np.array_equal(ra.category, ga.category) and np.array_equal(ra.code // 27, ra.category)


def test_rig_code_range_is_solid_angle_not_pixels():
    # A region of 0.5 x 0.3 f^2 in tangent units = 0.15 f^2 is long in both; 60 x 40 px at f = 40
    # (1.5 f^2) is medium through A, while BRS calls it short (2400 px > t(150000) = 1446.6 at 80x60).
    g = build_scene_graph(_scene(60, 80, slice(10, 50), slice(10, 70)), merge=False)
    i = _building(g)
    assert g.area[i] == 2400 and g.range[i] == 0
    r = rig_aware_graph(g, CAM_A)
    assert r.range[i] == 1  # 2400 / 1600 = 1.5 f^2: between 1.254 and 3.761


def test_reference_camera_agrees_with_brs_at_any_scale():
    """On NCLT Cam5 (the reference) the bins are the image thirds: codes agree away from the edges."""
    rng = np.random.default_rng(0)
    for scale in (1.0, 0.5):
        w, h = round(616 * scale), round(808 * scale)
        cam = CameraIntrinsics(w, h, 199.7 * scale, 199.7 * scale, w / 2 - 0.5, h / 2 - 0.5)
        img = np.full((h, w), SKY, np.uint8)
        cell_w, cell_h = w // 3, h // 3
        for r in range(3):
            for c in range(3):  # one block per grid cell, well inside it
                y0, x0 = r * cell_h + cell_h // 4, c * cell_w + cell_w // 4
                img[y0 : y0 + cell_h // 2, x0 : x0 + cell_w // 2] = rng.choice([2, 8, 0])
        g = build_scene_graph(img, merge=False)
        r = rig_aware_graph(g, cam)
        blocks = g.category != 0
        assert blocks.sum() == 9
        assert np.array_equal(r.code[blocks], g.code[blocks])
    assert REFERENCE_CAMERA.width * REFERENCE_CAMERA.height == 616 * 808


def test_pitch_lifts_elevation():
    # a node on the principal row: level camera -> row 1; pitched 40 deg up (> atan(808/1198.2) = 34 deg) -> row 0
    g = build_scene_graph(_scene(60, 80, slice(25, 35), slice(35, 45)), merge=False)
    i = _building(g)
    level = rig_aware_graph(g, CAM_A)
    up = rig_aware_graph(g, CameraIntrinsics(80, 60, 40.0, 40.0, 39.5, 29.5, pitch=math.radians(40)))
    down = rig_aware_graph(g, CameraIntrinsics(80, 60, 40.0, 40.0, 39.5, 29.5, pitch=math.radians(-40)))
    assert (level.bearing[i], up.bearing[i], down.bearing[i]) == (4, 1, 7)


def test_encode_graph_modes_and_errors():
    g = build_scene_graph(IMG_A, merge=False)
    assert ENCODINGS == ("brs", "brs-rig")
    assert encode_graph(g, "brs") is g
    assert np.array_equal(encode_graph(g, "brs-rig", CAM_A).code, rig_aware_graph(g, CAM_A).code)
    with pytest.raises(ValueError, match="needs the camera"):
        encode_graph(g, "brs-rig")
    with pytest.raises(ValueError, match="unknown encoding 'xyz'"):
        encode_graph(g, "xyz", CAM_A)
    with pytest.raises(ValueError, match="camera is 240x100 but the graph's image is 80x60"):
        rig_aware_graph(g, CAM_B)


def _write(path, doc):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))


def test_read_intrinsics_lb3_and_rig(tmp_path):
    k = [[199.7, 0, 307.5], [0, 199.7, 403.5], [0, 0, 1]]
    _write(tmp_path / "camera" / "Cam5.json", {"width": 616, "height": 808, "K": k})
    cam = read_intrinsics(tmp_path)
    assert cam == CameraIntrinsics(616, 808, 199.7, 199.7, 307.5, 403.5, 0.0) == REFERENCE_CAMERA
    k2 = [[320.0, 0, 319.5], [0, 320.0, 239.5], [0, 0, 1]]
    mount = {"height_m": 0.4, "pitch_deg": 8.0, "yaw_offset_deg": 0.0}
    _write(tmp_path / "camera" / "ground-robot" / "Cam0.json", {"width": 640, "height": 480, "K": k2, "mount": mount})
    g = read_intrinsics(tmp_path, "ground-robot", 0)
    assert (g.width, g.height, g.fx, g.cx, g.cy) == (640, 480, 320.0, 319.5, 239.5)
    assert g.pitch == pytest.approx(math.radians(8.0)) and g.hfov_deg == pytest.approx(90.0)
    assert intrinsics_path(tmp_path, "nclt-ladybug", "Cam1") == tmp_path / "camera" / "Cam1.json"


def test_read_intrinsics_errors_name_the_file(tmp_path):
    with pytest.raises(DatasetError, match=r"camera/legged/Cam0\.json: camera intrinsics not found"):
        read_intrinsics(tmp_path, "legged", "Cam0")
    _write(tmp_path / "camera" / "Cam5.json", {"width": 616, "height": 808, "K": [[1, 0], [0, 1]]})
    with pytest.raises(DatasetError, match="Cam5.json: K: expected a 3x3 matrix"):
        read_intrinsics(tmp_path)
    _write(tmp_path / "camera" / "Cam5.json", {"height": 808, "K": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})
    with pytest.raises(DatasetError, match="Cam5.json: missing field 'width'"):
        read_intrinsics(tmp_path)
    _write(tmp_path / "camera" / "Cam5.json", {"width": 6, "height": 8, "K": [[0, 0, 0], [0, 1, 0], [0, 0, 1]]})
    with pytest.raises(DatasetError, match="Cam5.json: bad camera intrinsics .*focal lengths must be > 0"):
        read_intrinsics(tmp_path)
    (tmp_path / "camera" / "Cam5.json").write_text("{not json")
    with pytest.raises(DatasetError, match="Cam5.json: unreadable"):
        read_intrinsics(tmp_path)
