"""Level of detail in the renderer (render.lod): selection by distance, sub-pixel culling, back faces,
--lod off, and the datasets' bytes with it on."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from render_scenes import box_part, ground_map

from render import CameraSpec, DatasetError, SceneRenderer, render_dataset
from render.camera import CameraPose
from render.lod import LOD_TOLERANCE_PX, SUBPIXEL_PX, back_facing, face_planes, facing_groups, lod_levels
from worlds.primitives import place
from worlds.scene import MeshLod, MeshPart, Scene

CAM = CameraSpec(64, 80, 40.0)
POSE = CameraPose(x=0.0, y=0.0, height=1.5, heading=0.0)


def _scene(*parts) -> Scene:
    return Scene(tuple(parts), ground_map(), np.array([70, 130, 180], np.uint8), np.array([0.3, 0.2, 0.9]))


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(1e-3, 2.0), min_size=1, max_size=4),
    st.floats(1.0, 500.0),
    st.floats(1.0, 500.0),
    st.floats(0.1, 5.0),
    st.floats(50.0, 1000.0),
)
def test_levels_get_coarser_with_distance(errs, d1, d2, radius, focal):
    errors = np.array([[0.0, *sorted(errs)]])
    near, far = sorted((d1, d2))
    eye = np.zeros((1, 3))
    levels = [
        int(lod_levels(np.array([[d + radius, 0.0, 0.0]]), np.array([radius]), errors, eye, focal, 0.05)[0])
        for d in (near, far)
    ]
    # Coarser (or left out) further away, never finer.
    assert levels[1] == -1 or (levels[0] != -1 and levels[1] >= levels[0])
    for d, lv in zip((near, far), levels, strict=True):
        if lv >= 0:  # the chosen level's error spans at most the tolerance at the part's nearest point
            assert errors[0, lv] * focal <= LOD_TOLERANCE_PX * max(d, 0.05) * (1 + 1e-9)
            if lv + 1 < errors.shape[1]:  # and the next coarser one would not
                assert errors[0, lv + 1] * focal > LOD_TOLERANCE_PX * max(d, 0.05) * (1 - 1e-9)
        else:
            assert 2 * radius * focal < SUBPIXEL_PX * (d + radius) * (1 + 1e-9)


def test_levels_use_the_nearest_of_several_poses():
    errors = np.array([[0.0, 0.05]])
    centre, radius = np.array([[100.0, 0.0, 0.0]]), np.array([1.0])
    far_eye, near_eye = np.array([[0.0, 0.0, 0.0]]), np.array([[95.0, 0.0, 0.0]])
    assert lod_levels(centre, radius, errors, far_eye, 400.0, 0.05)[0] == 1
    assert lod_levels(centre, radius, errors, np.vstack([far_eye, near_eye]), 400.0, 0.05)[0] == 0


def test_sub_pixel_parts_are_not_drawn():
    # A 2 cm cube 30 m ahead spans 0.03 px at f = 40: left out with lod on, drawn (or not) as before with it off.
    tiny = box_part("tiny", 5, (29.99, -0.01, 1.49), (30.01, 0.01, 1.51), (1, 1, 1, 1))
    big = box_part("big", 2, (30.0, -3.0, 0.0), (32.0, 3.0, 3.0), (0.5, 0.5, 0.5, 1))
    scene = _scene(tiny, big)
    with SceneRenderer(scene, CAM, lod=True) as r:
        assert r.lod_levels([POSE]).tolist() == [-1, 0]
        frame = r.render(POSE)
        assert not np.any(frame.train_id == 5) and np.any(frame.train_id == 2)
    with SceneRenderer(scene, CAM, lod=False) as r:
        assert r.lod_levels([POSE]).tolist() == [0, 0]


def _tree(dist: float) -> MeshPart:
    v, f = place("blob", (1.0, 1.0, 1.0), 0.0, (dist, 0.0, 2.0))
    cv, cf = place("octa", (1.2, 1.2, 1.2), 0.0, (dist, 0.0, 2.0))
    coarse = MeshLod(cv.astype(np.float32), cf.astype(np.int32), 0.2)
    return MeshPart(
        "tree", 8, v.astype(np.float32), f.astype(np.int32), np.array([0, 1, 0, 1], np.float32), lods=(coarse,)
    )


def test_far_tree_uses_its_coarse_mesh_and_lod_off_the_full_one():
    near, far = _tree(10.0), dataclasses.replace(_tree(60.0), name="far")
    scene = _scene(near, far)
    with SceneRenderer(scene, CAM, lod=True) as on, SceneRenderer(scene, CAM, lod=False) as off:
        # f = 40 px: the 0.2 m error spans 0.8 px at 10 m (-> coarse), 0.13 px at 60 m; both coarse.
        assert on.lod_levels([POSE]).tolist() == [1, 1]
        assert off.lod_levels([POSE]).tolist() == [0, 0]
        a, b = on.render(POSE), off.render(POSE)
        assert np.any(a.train_id == 8) and np.any(b.train_id == 8)
        assert not np.array_equal(a.train_id, b.train_id)  # the octahedron's silhouette differs
    with SceneRenderer(scene, CameraSpec(640, 800, 400.0), lod=True) as fine:
        # f = 400 px: 8 px of error at 10 m (-> full), 1.4 px at 60 m (-> still full at 1 px tolerance).
        assert fine.lod_levels([POSE]).tolist() == [0, 0]


def test_lod_off_draws_what_a_scene_without_lods_draws():
    tree = _tree(12.0)
    bare = dataclasses.replace(tree, lods=())
    with SceneRenderer(_scene(tree), CAM, lod=False) as a, SceneRenderer(_scene(bare), CAM) as b:
        assert len(a._bodies) == 1
        for pose in (POSE, dataclasses.replace(POSE, heading=0.3)):
            assert a.render(pose).packed.tobytes() == b.render(pose).packed.tobytes()


def test_facing_groups_and_back_faces_of_a_box():
    v, f = place("box", (2.0, 2.0, 2.0), 0.0, (10.0, 0.0, 0.0))
    groups = facing_groups(v, f)
    assert [len(g) for g in groups] == [2] * 6 and sorted(np.concatenate(groups).tolist()) == list(range(12))
    planes = [face_planes(v, f[g]) for g in groups]
    # Axis order +x, -x, +y, -y, +z, -z. Straight ahead of the -x face, between the side planes,
    # between the bottom and the top: only the -x face faces the eye.
    assert [back_facing(p, np.array([[0.0, 0.0, 1.5]])) for p in planes] == [True, False, True, True, True, True]
    # Off to the left (+y) and above: the -x, +y and top faces face it; with both eyes, their union.
    assert [back_facing(p, np.array([[0.0, 5.0, 3.0]])) for p in planes] == [True, False, False, True, False, True]
    both = np.array([[0.0, 0.0, 1.5], [0.0, 5.0, 3.0]])
    assert [back_facing(p, both) for p in planes] == [True, False, False, True, False, True]


def test_skipping_back_faces_of_closed_parts_changes_no_pixel():
    parts = [
        dataclasses.replace(
            box_part(f"b{k}", 2, (8 + 5 * k, -6 + 4 * k, 0.0), (11 + 5 * k, -3 + 4 * k, 4.0), (0.6, 0.5, 0.4, 1)),
            closed=True,
        )
        for k in range(3)
    ]
    scene = _scene(*parts)
    poses = [dataclasses.replace(POSE, heading=h, x=x) for h, x in ((0.0, 0.0), (0.4, 2.0), (-0.3, 5.0))]
    with SceneRenderer(scene, CAM, lod=True) as on, SceneRenderer(scene, CAM, lod=False) as off:
        assert len(on._bodies) > len(off._bodies)
        for pose in poses:
            on.select_lod([pose])
            assert on.render(pose).packed.tobytes() == off.render(pose).packed.tobytes()
            assert on._hidden.sum() > 0  # some back faces were left out


# -- datasets ---------------------------------------------------------------------------------

DCAM = CameraSpec(64, 80, 20.0)


@pytest.fixture(scope="module")
def world_json(tmp_path_factory):
    import worlds

    path = tmp_path_factory.mktemp("world") / "world.json"
    path.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
    return path


def _labels(root):
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted((root / "labels").rglob("*.png"))}


def test_lod_dataset_bytes_do_not_depend_on_workers_chunks_or_resume(world_json, tmp_path):
    a = render_dataset(world_json, ["SU"], tmp_path / "A", camera=DCAM, step=3.0, workers=1, progress=False)
    b = render_dataset(
        world_json, ["SU"], tmp_path / "B", camera=DCAM, step=3.0, workers=2, chunk_frames=5, progress=False
    )
    assert a.content_sha256 == b.content_sha256
    # Resume: delete every third frame's files; the frames re-rendered alone match.
    files = sorted((tmp_path / "B" / "labels").rglob("*.png"))
    for p in files[::3]:
        p.unlink()
        (tmp_path / "B" / "images" / p.relative_to(tmp_path / "B" / "labels")).unlink()
    c = render_dataset(world_json, ["SU"], tmp_path / "B", camera=DCAM, step=3.0, workers=1, progress=False)
    assert c.rendered == len(files[::3]) and c.content_sha256 == a.content_sha256


def test_lod_off_is_recorded_and_not_mixed(world_json, tmp_path):
    on = render_dataset(world_json, ["SU"], tmp_path / "on", camera=DCAM, step=3.0, workers=1, progress=False)
    off = render_dataset(
        world_json, ["SU"], tmp_path / "off", camera=DCAM, step=3.0, workers=1, lod=False, progress=False
    )
    assert json.loads((tmp_path / "off" / "manifest.json").read_text())["render"]["lod"] == "off"
    assert json.loads((tmp_path / "on" / "manifest.json").read_text())["render"]["lod"] == "on"
    assert on.content_sha256 != off.content_sha256  # at f = 20 px far trees are coarse and twigs left out
    la, lb = _labels(tmp_path / "on"), _labels(tmp_path / "off")
    assert la.keys() == lb.keys()
    with pytest.raises(DatasetError, match="render settings"):
        render_dataset(world_json, ["SU"], tmp_path / "on", camera=DCAM, step=3.0, lod=False, progress=False)
