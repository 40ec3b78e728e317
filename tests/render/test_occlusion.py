"""Occlusion ratio: exact on a hand-made scene, monotone in occluder density on the tiny world, logged."""

from __future__ import annotations

import numpy as np
import pytest
from render_scenes import SKY, box_part, ground_map

import worlds
from render.camera import CameraPose, CameraSpec
from render.chunks import session_frames
from render.occlusion import (
    OcclusionError,
    occlusion_counts,
    occlusion_csv_path,
    read_occlusion_csv,
    render_session,
    without_occluders,
)
from s3g.label_io import read_label_png
from worlds.occluders import OccluderSpec, lead_vehicle_scene, occluder_parts
from worlds.scene import Scene

CAM = CameraSpec(64, 80, 40.0)


def _wall_and_car() -> Scene:
    parts = (
        box_part("wall", 2, (20, -8, 0), (21, 8, 10), (0.7, 0.6, 0.5, 1)),
        box_part("car", 13, (10, -2, 0.5), (11, 2, 2.5), (0.2, 0.2, 0.6, 1)),
    )
    return Scene(parts, ground_map(), SKY, np.array([0.3, 0.2, 0.9]))


def test_ratio_exact_on_hand_made_scene(tmp_path):
    # Camera 1.5 m up looking north (+x), f = 40 px, centre (32, 40). The wall's front face
    # (x = 20) projects to u in [16, 48], v in [23, 43]: 32 x 20 = 640 pixel centres. The car's
    # front face (x = 10, its only visible face) projects to u in [24, 40], v in [36, 44], of
    # which rows 36..42 lie on the wall: 16 x 7 = 112 hidden landmark pixels.
    pose = CameraPose(0.0, 0.0, 1.5, 0.0, 0.0)
    ratio = render_session(tmp_path, "S", _wall_and_car(), [pose], [1000], CAM, measure_occlusion=True, progress=False)
    log = read_occlusion_csv(occlusion_csv_path(tmp_path, "S"))
    assert log["landmark_px"].tolist() == [640] and log["hidden_px"].tolist() == [112]
    assert ratio.tolist() == [pytest.approx(112 / 640)] and log["ratio"][0] == pytest.approx(0.175)
    labels = read_label_png(tmp_path / "labels" / "S" / "lb3" / "Cam5" / "1000.png")
    assert (labels[36:44, 24:40] == 13).all() and (labels[23:36, 16:48] == 2).all()
    gt = (tmp_path / "ground_truth" / "groundtruth_S.csv").read_text().splitlines()
    assert gt[0].startswith("1000,0.000000,0.000000,-1.500000")


def test_without_occluders_keeps_static_parts():
    scene = _wall_and_car()
    clean = without_occluders(scene)
    assert [p.name for p in clean.parts] == ["wall"] and clean.ground is scene.ground


def test_counts_validate_shapes():
    with pytest.raises(OcclusionError, match="shape"):
        occlusion_counts(np.zeros((2, 3), np.uint8), np.zeros((3, 2), np.uint8))


@pytest.fixture(scope="module")
def tiny():
    world = worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0)
    base = world.session("SU").replace(name="SUo", parked_car_density=0.0, pedestrian_density=0.0, bicycle_density=0.0)
    return worlds.with_session(world, base)


def test_ratio_grows_monotonically_with_density(tiny, tmp_path):
    spec = tiny.session("SUo")
    base = worlds.build_scene(tiny, "SUo")
    frames = session_frames(tiny, "SUo", 6.0, CAM)
    poses, ut = list(frames.poses), frames.utimes
    ratios, counts = [], []
    for density in (0.0, 20.0, 70.0):
        extra = occluder_parts(tiny, spec, OccluderSpec(density=density, gap=0.5), "SU")
        counts.append(len(extra))
        scene = Scene(base.parts + extra, base.ground, base.sky_rgb, base.light_dir)
        ratios.append(
            render_session(
                tmp_path / f"d{density}", "SUo", scene, poses, ut, CAM, measure_occlusion=True, progress=False
            )
        )
    r = np.stack(ratios)
    assert counts[0] == 0 and (r[0] == 0).all()
    # Denser levels hold a superset of the sparser levels' occluders: every frame is monotone...
    assert (np.diff(r, axis=0) >= -1e-12).all()
    # ... and the mean grows strictly.
    assert (np.diff(r.mean(axis=1)) > 0).all(), r.mean(axis=1)
    assert r[-1].mean() > 0.02


def test_cached_clean_labels_give_the_same_ratio(tiny, tmp_path):
    spec = tiny.session("SUo")
    base = worlds.build_scene(tiny, "SUo")
    frames = session_frames(tiny, "SUo", 20.0, CAM)
    poses, ut = list(frames.poses), frames.utimes
    render_session(tmp_path / "clean", "SUo", base, poses, ut, CAM, measure_occlusion=True, progress=False)
    scene = Scene(
        base.parts + occluder_parts(tiny, spec, OccluderSpec(60.0, 0.3), "SU"),
        base.ground,
        base.sky_rgb,
        base.light_dir,
    )
    fresh = render_session(tmp_path / "a", "SUo", scene, poses, ut, CAM, measure_occlusion=True, progress=False)
    reuse = render_session(
        tmp_path / "b",
        "SUo",
        scene,
        poses,
        ut,
        CAM,
        measure_occlusion=True,
        progress=False,
        clean_labels=tmp_path / "clean" / "labels" / "SUo" / "lb3" / "Cam5",
    )
    assert np.array_equal(fresh, reuse) and fresh.max() > 0


def test_bad_log(tmp_path):
    p = tmp_path / "occ.csv"
    p.write_text("utime,ratio\n1,0.5\n")
    with pytest.raises(OcclusionError, match="line 1"):
        read_occlusion_csv(p)
    p.write_text("utime,ratio,landmark_px,hidden_px\n1,x,3,4\n")
    with pytest.raises(OcclusionError, match="line 2"):
        read_occlusion_csv(p)


def test_lead_vehicle_composite_equals_the_car_in_the_world(tmp_path):
    static = _wall_and_car()
    wall_only = Scene(static.parts[:1], static.ground, static.sky_rgb, static.light_dir)
    spec = worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).session("SU")
    follow = lead_vehicle_scene(spec, 6.0, static.light_dir)
    # The same car placed in the world 6 m ahead of a camera at the origin looking north.
    in_world = Scene(wall_only.parts + follow.parts, static.ground, static.sky_rgb, static.light_dir)
    pose = [CameraPose(0.0, 0.0, 1.5, 0.0, 0.0)]
    r_follow = render_session(
        tmp_path / "f", "S", wall_only, pose, [1], CAM, measure_occlusion=True, follow=follow, progress=False
    )
    r_world = render_session(tmp_path / "w", "S", in_world, pose, [1], CAM, measure_occlusion=True, progress=False)
    a = read_label_png(tmp_path / "f" / "labels" / "S" / "lb3" / "Cam5" / "1.png")
    b = read_label_png(tmp_path / "w" / "labels" / "S" / "lb3" / "Cam5" / "1.png")
    assert (a == 13).sum() > 50 and np.mean(a == b) > 0.995
    assert r_follow[0] == pytest.approx(r_world[0], abs=0.005) and r_follow[0] > 0.03
