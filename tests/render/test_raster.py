"""The numba rasterizer (render.raster) against TinyRenderer on small hand-made scenes.

``SceneRenderer(..., lod=True).render`` draws with the rasterizer; ``lod=False`` with TinyRenderer.
None of these parts has coarser levels, so both draw the same meshes.
"""

from __future__ import annotations

import numpy as np
import pytest
from render_scenes import box_part, ground_map, make_scene

from render import CameraSpec, SceneRenderer
from render.camera import CameraPose
from render.mesh_table import build_mesh_table
from render.meshes import shape_arrays
from worlds.scene import Lighting, MeshPart, Scene

CAM = CameraSpec(64, 80, 40.0)
SKY = np.array([70, 130, 180], np.uint8)
LIGHT = np.array([-1.0, 0.2, 0.5]) / np.linalg.norm([-1.0, 0.2, 0.5])


def _scene(*parts, lighting: Lighting | None = None) -> Scene:
    extra = {} if lighting is None else {"lighting": lighting}
    return Scene(tuple(parts), ground_map(), SKY, LIGHT, **extra)


def _both(scene, poses, camera=CAM):
    """(TinyRenderer frame, rasterizer frame) per pose."""
    with SceneRenderer(scene, camera, lod=False) as tiny, SceneRenderer(scene, camera, lod=True) as ours:
        return [(tiny.render(p), ours.render(p)) for p in poses]


def _agree(a, b) -> float:
    return float((a.train_id == b.train_id).mean())


def _quad(x: float, tid: int, rgba, texture=None) -> MeshPart:
    """A 2 m x 2 m quad in the plane x = ``x``, |y| <= 1, z in 0.5..2.5, facing -x."""
    v = np.array([[x, 1, 0.5], [x, -1, 0.5], [x, -1, 2.5], [x, 1, 2.5]], np.float32)
    return MeshPart("quad", tid, v, np.array([[0, 1, 2], [0, 2, 3]], np.int32), np.asarray(rgba, np.float32), texture)


def test_box_in_front_of_a_box_occludes_it():
    near = box_part("near", 5, (6, -0.5, 1.0), (7, 0.5, 2.0), (0.5, 0.5, 0.5, 1))
    far = box_part("far", 2, (12, -3, 0), (13, 3, 4), (0.7, 0.6, 0.5, 1))
    poses = [CameraPose(0.0, 0.0, 1.5, h) for h in (0.0, 0.05, -0.1)]
    for order in ((near, far), (far, near)):
        for tiny, ours in _both(_scene(*order), poses):
            assert _agree(tiny, ours) >= 0.995
            assert np.array_equal(tiny.rgb[tiny.train_id == ours.train_id], ours.rgb[tiny.train_id == ours.train_id])
        tiny, ours = _both(_scene(*order), poses[:1])[0]
        # The centre pixel's ray meets the near box's face x = 6 at z = 1.5 - 6 * 0.0125 = 1.425:
        # in front of the far box, z-depth 6 m; column 40 (slope 0.2125) passes beside it and meets
        # the far box at y = -2.55.
        assert ours.train_id[40, 32] == 5 and ours.train_id[40, 40] == 2
        assert ours.depth[40, 32] == pytest.approx(6.0, abs=1e-4)
        assert ours.depth[40, 40] == pytest.approx(12.0, abs=1e-3)
        np.testing.assert_allclose(ours.depth, tiny.depth, rtol=1e-4, atol=1e-4)


def test_triangle_crossing_the_near_plane_draws_its_part_in_front():
    # One quad along a 35 m wall at y = -1, facing +y; its corners at x = -5 lie behind the camera.
    v = np.array([[-5, -1, 0], [30, -1, 0], [30, -1, 3], [-5, -1, 3]], np.float32)
    wall = MeshPart("wall", 2, v, np.array([[0, 2, 1], [0, 3, 2]], np.int32), np.array([0.7, 0.6, 0.5, 1], np.float32))
    pose = CameraPose(0.0, 0.0, 1.5, -0.3)
    tiny, ours = _both(_scene(wall), [pose, CameraPose(2.0, 0.0, 1.5, -0.6)])[0]
    assert _agree(tiny, ours) >= 0.995
    # Column 63's ray: forward + 0.7875 right = (0.7223, -1.0475, 0) per metre of depth: the wall
    # (y = -1) at z-depth 1 / 1.0475, x = 0.69, height 1.49.
    forward, right, _ = pose.axes()
    ray = forward + (63.5 - 32) / 40.0 * right
    assert tiny.train_id[40, 63] == 2 and ours.train_id[40, 63] == 2
    assert ours.depth[40, 63] == pytest.approx(1.0 / -ray[1], rel=1e-4)


def test_face_nearer_than_the_near_plane_is_dropped_like_tinyrenderer():
    box = box_part("box", 5, (10, -0.5, 1.0), (10.5, 0.5, 2.0), (0.5, 0.5, 0.5, 1))
    far = box_part("far", 2, (20, -10, 0), (21, 10, 20), (0.7, 0.6, 0.5, 1))
    # 3 cm from the box's front face (near = 5 cm): it is dropped, its far side is a back face,
    # so the far box shows through; 10 cm away the box fills the view.
    (t1, o1), (t2, o2) = _both(_scene(box, far), [CameraPose(9.97, 0, 1.5, 0.0), CameraPose(9.9, 0, 1.5, 0.0)])
    assert not (t1.train_id == 5).any() and not (o1.train_id == 5).any() and o1.train_id[40, 32] == 2
    assert (t2.train_id == 5).all() and (o2.train_id == 5).all()
    assert np.array_equal(t1.packed, o1.packed) and np.array_equal(t2.packed, o2.packed)


def test_textured_quad_colours_match_tinyrenderer():
    tex = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255]], [[255, 255, 0], [0, 255, 255], [255, 0, 255]]], np.uint8)
    quad = _quad(10.0, 5, (0.9, 0.7, 0.5, 1), tex)
    tiny, ours = _both(_scene(quad), [CameraPose(7.0, 0.0, 1.5, 0.0)])[0]
    drawn = tiny.train_id == 5
    assert drawn.sum() > 600 and np.array_equal(drawn, ours.train_id == 5)
    assert np.array_equal(tiny.rgb, ours.rgb)
    # Centre pixel: the quad at y = -0.0375, z = 1.4625 -> tiles (u, v) = (y, z) / 2 wrapped =
    # (0.98125, 0.73125) -> column 2, row 1 from the bottom = texel [0, 2], blue; the blue channel
    # int(255 * 0.5) = 127, lit by n.l = 1 / sqrt(1.29): int(127 * (0.6 + 0.4 * 0.8805)) = 120.
    assert ours.rgb[40, 32].tolist() == [0, 0, 120]


def test_back_faces_are_not_drawn_like_tinyrenderer():
    quad = _quad(10.0, 5, (0.9, 0.7, 0.5, 1))
    front, back = _both(_scene(quad), [CameraPose(7.0, 0.0, 1.5, 0.0), CameraPose(13.0, 0.0, 1.5, np.pi)])
    assert (front[0].train_id == 5).sum() > 600 and np.array_equal(front[0].packed, front[1].packed)
    assert not (back[0].train_id == 5).any() and not (back[1].train_id == 5).any()
    assert np.array_equal(back[0].packed, back[1].packed)


def test_scene_with_tone_curve_matches_tinyrenderer():
    lit = Lighting(ambient=0.5, diffuse=0.5, exposure=1.2, white_balance=(1.0, 0.9, 1.1), gamma=0.9)
    base = make_scene()
    scene = Scene(base.parts, base.ground, base.sky_rgb, base.light_dir, lighting=lit)
    poses = [CameraPose(0, 0, 1.5, 0.0), CameraPose(2, 1, 1.5, 0.4), CameraPose(4, -1, 1.5, 0.1, 0.05)]
    for tiny, ours in _both(scene, poses):
        assert _agree(tiny, ours) >= 0.995
        same = tiny.train_id == ours.train_id
        assert np.abs(tiny.rgb[same].astype(int) - ours.rgb[same].astype(int)).mean() < 0.05


@pytest.mark.parametrize("size", [(64, 80, 40.0), (160, 200, 100.0)])
def test_small_campus_agrees_with_tinyrenderer(size):
    cam = CameraSpec(*size)
    poses = [CameraPose(x, y, 1.5, h, p) for x, y, h, p in ((0, 0, 0.0, 0), (2, 1, 0.4, 0), (4, -1, 0.1, 0.1))]
    poses += [CameraPose(6, 3.0, 1.5, 1.3), CameraPose(4.9, -3.0, 1.5, 0.0), CameraPose(9.0, 0, 1.5, 0.0, 0.1)]
    for tiny, ours in _both(make_scene(), poses, cam):
        assert _agree(tiny, ours) >= 0.995
        np.testing.assert_allclose(ours.depth, tiny.depth, rtol=1e-4, atol=1e-4)


def test_rasterized_frames_are_deterministic():
    scene, pose = make_scene(), CameraPose(2.0, 1.0, 1.5, 0.4)
    with SceneRenderer(scene, CAM, lod=True) as a, SceneRenderer(scene, CAM, lod=True) as b:
        fa = a.render(pose)
        a.render(CameraPose(0.0, 0.0, 1.5, 1.0))
        assert fa.packed.tobytes() == a.render(pose).packed.tobytes() == b.render(pose).packed.tobytes()
        assert fa.depth.tobytes() == b.render(pose).depth.tobytes()
        assert a.render(pose, want_depth=False).depth.shape == (0, 0)


def test_mesh_table_packs_bodies_and_shares_textures():
    tex = np.zeros((2, 3, 3), np.uint8)
    parts = [_quad(10.0, 5, (1, 1, 1, 1), tex), _quad(12.0, 6, (0.5, 1, 1, 1)), _quad(14.0, 7, (1, 1, 1, 1), tex)]
    table = build_mesh_table([(shape_arrays(p), p) for p in parts], np.array([0.0, 0.0, 2.0]))
    assert table.start.tolist() == [0, 2, 4, 6] and table.train_id.tolist() == [5, 6, 7]
    assert table.tex_size.tolist() == [[3, 2], [0, 0], [3, 2]] and table.tex_offset.tolist() == [0, 0, 0]
    assert len(table.atlas) == 6  # one copy of the shared texture
    np.testing.assert_allclose(table.normals, [[-1.0, 0.0, 0.0]] * 6)
    assert table.light.tolist() == [0.0, 0.0, 1.0]  # normalized


@pytest.mark.parametrize("x0", [0.0, 1e-7, -1e-7])
def test_corner_on_the_eye_plane_does_not_break_the_frame(x0):
    """A corner at the eye's depth (clip w = 0, as on campus SP frame 361) has no screen position:
    the rasterizer must not divide by zero; the rest of the wall, and the frame, still draw."""
    v = np.array([[x0, -1, 0], [30, -1, 0], [30, -1, 3], [x0, -1, 3]], np.float32)
    wall = MeshPart("wall", 2, v, np.array([[0, 2, 1], [0, 3, 2]], np.int32), np.array([0.7, 0.6, 0.5, 1], np.float32))
    box = box_part("box", 5, (6, -0.5, 1.0), (7, 0.5, 2.0), (0.5, 0.5, 0.5, 1))
    tiny, ours = _both(_scene(wall, box), [CameraPose(0.0, 0.0, 1.5, 0.0)])[0]
    assert ours.train_id[40, 32] == 5  # the box straight ahead
    if x0 <= 0:  # TinyRenderer drops or cuts the triangle too; a corner 1e-7 m in front is float32 noise to it
        assert _agree(tiny, ours) >= 0.995
