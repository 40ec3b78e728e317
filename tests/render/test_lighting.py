"""Scene lighting in the renderer: its ambient/diffuse, the tone curve, the sky panorama; labels untouched."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from render_scenes import ground_map, make_scene
from test_renderer import CAM, POSES, _grid_part

from render.camera import CameraPose
from render.ground import shade
from render.renderer import RenderError, SceneRenderer
from worlds.scene import GroundMap, Lighting, Scene

SKY = np.array([120, 160, 220], np.uint8)


@pytest.mark.parametrize(
    "lighting",
    [
        Lighting(ambient=0.75, diffuse=0.2),
        Lighting(ambient=0.5, diffuse=0.5, exposure=1.3, white_balance=(1.1, 1, 0.9)),
    ],
)
def test_ground_cast_uses_the_scene_lighting_like_tinyrenderer(lighting):
    """The ray-cast ground and a rasterized road mesh agree under non-default lighting and tone."""
    light = np.array([0.3, -0.2, 0.9])
    light = light / np.linalg.norm(light)
    plain = GroundMap(
        np.array([-20.0, -20.0]), 0.5, np.full((80, 80), 9, np.uint8), np.full((80, 80, 3), (90, 120, 60), np.uint8)
    )
    road = _grid_part("road", 0, -20, 20, -2, 2, (100 / 255, 100 / 255, 100 / 255, 1), cell=0.5)
    ref = Scene((road,), plain, SKY, light, lighting)
    ours = Scene((), ground_map(), SKY, light, lighting)
    with SceneRenderer(ref, CAM) as rr, SceneRenderer(ours, CAM) as ro:
        for p in [CameraPose(-5.0, 0.3, 1.5, 0.1), CameraPose(3.0, -1.0, 1.5, -0.3, -0.1)]:
            fr, fo = rr.render(p), ro.render(p)
            both = (fr.train_id == 0) & (fo.train_id == 0)
            assert both.sum() > 100
            assert np.abs(fr.rgb[both].astype(int) - fo.rgb[both].astype(int)).max() <= 3
    # Hand-computed road colour: shade, then the tone curve.
    k = shade(np.array([100, 100, 100], np.uint8), float(light[2]), lighting.ambient, lighting.diffuse)
    expect = lighting.tone_lut()[k, np.arange(3)]
    np.testing.assert_array_equal(fo.rgb[both][0], expect)


def test_tone_curve_changes_rgb_not_labels(scene):
    bright = dataclasses.replace(scene, lighting=Lighting(exposure=1.5, white_balance=(1.2, 1.0, 0.8)))
    with SceneRenderer(scene, CAM) as a, SceneRenderer(bright, CAM) as b:
        for p in POSES:
            fa, fb = a.render(p), b.render(p)
            assert np.array_equal(fa.train_id, fb.train_id) and np.array_equal(fa.depth, fb.depth)
            lut = bright.lighting.tone_lut()
            np.testing.assert_array_equal(fb.rgb, lut[fa.rgb, np.arange(3)])  # pointwise on every pixel
        up = b.render(CameraPose(0.0, 0.0, 1.5, math.pi, math.radians(60)))
    # Sky (120, 160, 220) * 1.5 * (1.2, 1.0, 0.8) = (216, 240, 264 -> 255).
    assert (up.rgb == np.array([216, 240, 255], np.uint8)).all()


def test_sky_panorama_is_drawn_where_the_sky_is():
    pano = np.zeros((8, 16, 3), np.uint8)
    pano[:4] = (200, 0, 0)  # elevation 0..45 degrees red, above blue
    pano[4:] = (0, 0, 200)
    base = make_scene()
    scene = dataclasses.replace(base, sky_texture=pano)
    with SceneRenderer(base, CAM) as a, SceneRenderer(scene, CAM) as b:
        for p in POSES:
            fa, fb = a.render(p), b.render(p)
            assert np.array_equal(fa.train_id, fb.train_id)
            sky = fa.train_id == 10
            assert sky.any()
            assert np.array_equal(fa.rgb[~sky], fb.rgb[~sky])
            assert set(map(tuple, np.unique(fb.rgb[sky], axis=0))) <= {(200, 0, 0), (0, 0, 200)}
        # Looking 60 degrees up, the centre row sees elevation 60: blue; pitched 20 up, the bottom of the sky is red.
        assert tuple(b.render(CameraPose(0.0, 0.0, 1.5, math.pi, math.radians(60))).rgb[40, 32]) == (0, 0, 200)
        assert tuple(b.render(CameraPose(0.0, 0.0, 1.5, math.pi, math.radians(20))).rgb[40, 32]) == (200, 0, 0)


def test_bad_sky_panorama_is_refused():
    with pytest.raises(RenderError, match="sky_texture"):
        SceneRenderer(dataclasses.replace(make_scene(), sky_texture=np.zeros((4, 4), np.uint8)), CAM)


@pytest.fixture(scope="module")
def tiny_world():
    from worlds import WorldConfig, generate_world

    return generate_world(WorldConfig.preset("tiny"), 0)


def _frames(world, spec, poses):
    from worlds import build_scene, with_session

    with SceneRenderer(build_scene(with_session(world, spec), spec.name), CAM) as r:
        return [r.render(p) for p in poses]


def test_appearance_factors_leave_rendered_labels_byte_identical(tiny_world):
    from render.chunks import session_frames

    spec = tiny_world.session("SU")
    poses = list(session_frames(tiny_world, "SU", 1.0, CAM).poses[::15][:6])
    base = _frames(tiny_world, spec, poses)
    variants = {
        "seed": spec.replace(appearance_seed=spec.appearance_seed + 7),
        "shift": spec.replace(appearance_shift=1.0),
        "tiny shift": spec.replace(appearance_shift=1e-3),
    }
    diff = {}
    for name, v in variants.items():
        frames = _frames(tiny_world, v, poses)
        for fa, fb in zip(base, frames, strict=True):
            assert fa.train_id.tobytes() == fb.train_id.tobytes(), name
            assert np.array_equal(fa.depth, fb.depth), name
        diff[name] = np.mean(
            [np.abs(a.rgb.astype(int) - b.rgb.astype(int)).mean() for a, b in zip(base, frames, strict=True)]
        )
    assert diff["shift"] > 20 and diff["seed"] > 3  # a strong shift; another session's look
    assert diff["tiny shift"] < 1.0  # shift -> 0 reaches the nominal look
    again = _frames(tiny_world, spec, poses)
    assert all(a.packed.tobytes() == b.packed.tobytes() for a, b in zip(base, again, strict=True))  # deterministic
