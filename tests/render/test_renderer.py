"""Renderer on hand-made scenes: exact geometry, ground ray cast vs rasterized ground."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
from render_scenes import box_part, ground_map, make_scene

from render.camera import CameraPose, CameraSpec
from render.renderer import SceneRenderer
from worlds.scene import GroundMap, MeshPart, Scene

CAM = CameraSpec(64, 80, 40.0)
POSES = [
    CameraPose(0.0, 0.0, 1.5, 0.0),
    CameraPose(-3.0, 1.0, 1.4, 0.4, -0.05),
    CameraPose(2.0, -1.0, 1.6, 2.5, 0.03),
    CameraPose(8.0, 4.0, 1.5, -1.2),
]


@pytest.fixture(scope="module")
def renderer(scene):
    with SceneRenderer(scene, CAM) as r:
        yield r


def test_projection_is_pinhole_with_half_pixel_shift():
    ours = np.array(CAM.projection_matrix())
    fov = 2 * math.degrees(math.atan(CAM.height / 2 / CAM.focal_px))
    ref = np.array(pb.computeProjectionMatrixFOV(fov, CAM.width / CAM.height, CAM.near, CAM.far))
    keep = np.ones(16, bool)
    keep[[8, 9]] = False  # column 2, rows 0 and 1: the principal-point terms
    np.testing.assert_allclose(ours[keep], ref[keep], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ours[[8, 9]], [1 / CAM.width, 1 / CAM.height])


@pytest.mark.parametrize("pose", POSES)
def test_view_matrix_matches_pybullet(pose):
    fwd, _, down = pose.axes()
    eye = np.array([pose.x, pose.y, pose.height])
    ref = pb.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), (-down).tolist())
    np.testing.assert_allclose(pose.view_matrix(), ref, atol=2e-5)  # pybullet: float32


def test_facing_building_sees_building(renderer):
    f = renderer.render(CameraPose(0.0, 0.0, 1.5, 0.0))
    # The building spans y -3..3 at x 10: |y| < 3 at 10 m is |col - 32| < 12 px.
    assert (f.train_id[30:45, 25:40] == 2).all()
    assert f.train_id[0, 0] == 10 and f.train_id[-1, 32] == 0  # sky above, road below


def test_facing_sky_sees_only_sky(renderer):
    f = renderer.render(CameraPose(0.0, 0.0, 1.5, math.pi, math.radians(60)))
    assert (f.train_id == 10).all()
    assert (f.rgb == np.array([120, 160, 220], np.uint8)).all()
    assert (f.depth == 0).all()


@pytest.mark.parametrize("pose", POSES)
def test_labels_are_valid_train_ids(renderer, pose):
    ids = np.unique(renderer.render(pose).train_id)
    assert set(ids.tolist()) <= set(range(19))


def test_wall_depth_is_metric(renderer):
    f = renderer.render(CameraPose(0.0, 0.0, 1.5, 0.0))
    wall = f.depth[30:45, 25:40]
    np.testing.assert_allclose(wall, 10.0, atol=0.02)


def test_culling_changes_nothing(scene):
    poses = POSES + [CameraPose(0, 0, 1.5, h) for h in np.linspace(0, 2 * np.pi, 9)]
    with SceneRenderer(scene, CAM, cull=True) as a, SceneRenderer(scene, CAM, cull=False) as b:
        for p in poses:
            fa, fb = a.render(p), b.render(p)
            assert np.array_equal(fa.packed, fb.packed) and np.array_equal(fa.depth, fb.depth)


def _grid_part(name, tid, x0, x1, y0, y1, rgba, cell=1.0):
    xs, ys = np.arange(x0, x1 + 1e-9, cell), np.arange(y0, y1 + 1e-9, cell)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    v = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], 1).astype(np.float32)
    ny = len(ys)
    faces = []
    for i in range(len(xs) - 1):
        for j in range(ny - 1):
            a, b, c, d = i * ny + j, (i + 1) * ny + j, (i + 1) * ny + j + 1, i * ny + j + 1
            faces += [[a, b, c], [a, c, d]]
    return MeshPart(name, tid, v, np.array(faces, np.int32), np.asarray(rgba, np.float32))


def test_ground_ray_cast_matches_rasterized_ground():
    """Reference: the same road drawn by pybullet as a fine grid mesh on z = 0."""
    light = np.array([0.0, 0.0, 1.0])
    sky = np.array([120, 160, 220], np.uint8)
    plain = GroundMap(
        np.array([-20.0, -20.0]), 0.5, np.full((80, 80), 9, np.uint8), np.full((80, 80, 3), (90, 120, 60), np.uint8)
    )
    road = _grid_part("road", 0, -20, 20, -2, 2, (100 / 255, 100 / 255, 100 / 255, 1), cell=0.5)
    ref_scene = Scene((road,), plain, sky, light)
    ours = Scene((), ground_map(), sky, light)
    poses = [CameraPose(-5.0, 0.3, 1.5, 0.1), CameraPose(3.0, -1.0, 1.5, -0.3, -0.1), CameraPose(0.0, 0.0, 1.5, 1.0)]
    with SceneRenderer(ref_scene, CAM) as rr, SceneRenderer(ours, CAM) as ro:
        for p in poses:
            fr, fo = rr.render(p), ro.render(p)
            agree = (fr.train_id == fo.train_id).mean()
            assert agree >= 0.995, agree
            both = (fr.train_id == 0) & (fo.train_id == 0)
            assert both.sum() > 100
            diff = np.abs(fr.rgb[both].astype(int) - fo.rgb[both].astype(int))
            assert diff.max() <= 2
            # z-buffer depth of the rasterized road vs the analytic ground depth
            np.testing.assert_allclose(fr.depth[both], fo.depth[both], rtol=2e-3)


def test_ground_hides_geometry_below_it():
    below = box_part("car-below", 13, (4, -1, -3), (6, 1, -0.2), (1, 0, 0, 1))
    base = make_scene()
    scene = Scene(base.parts + (below,), base.ground, base.sky_rgb, base.light_dir)
    with SceneRenderer(scene, CAM) as r:
        for p in POSES:
            assert not (r.render(p).train_id == 13).any()


def test_texture_and_season_change_rgb_not_labels():
    p = CameraPose(0.0, 2.0, 1.5, 0.3)
    with SceneRenderer(make_scene("summer"), CAM) as a, SceneRenderer(make_scene("autumn"), CAM) as b:
        fa, fb = a.render(p), b.render(p)
    assert np.array_equal(fa.train_id, fb.train_id)
    tree = fa.train_id == 8
    assert tree.sum() > 50
    assert np.abs(fa.rgb[tree].astype(int) - fb.rgb[tree].astype(int)).mean() > 20
    building = fa.train_id == 2
    assert len(np.unique(fa.rgb[building], axis=0)) > 1  # the stripe texture shows


def test_temporary_files_are_gone_once_loaded():
    """A renderer that is never closed (a pool worker ends by os._exit) leaves no folder behind; textures still show."""
    r = SceneRenderer(make_scene("summer"), CAM)
    try:
        assert not Path(r._tmp.name).exists()
        f = r.render(CameraPose(0.0, 2.0, 1.5, 0.3))
        assert len(np.unique(f.rgb[f.train_id == 2], axis=0)) > 1  # the stripe texture, read before the folder went
    finally:
        r.close()
    r.close()  # idempotent
