"""Camera rigs: presets, the default rig byte for byte, a second rig in its own folders, resume."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import worlds
from common.layout import camera_subdir, frame_path, rig_folder, rig_meta_dir
from render import CameraError, CameraSpec, render_dataset
from render.camera import NCLT_CAM5_FOCAL_HALF
from render.rigs import RIGS, Rig, RigCamera, get_rig
from s3g.label_io import read_label_png

STEP = 6.0
SIZE = (40, 52)


@pytest.fixture(scope="module")
def world_json(tmp_path_factory):
    path = tmp_path_factory.mktemp("rigworld") / "world.json"
    path.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
    return path


def _files(root):
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_presets_valid():
    assert {"nclt-cam5", "nclt-ladybug", "car-forward", "ground-robot", "legged"} <= set(RIGS)
    assert get_rig(None) is RIGS["nclt-cam5"]
    assert RIGS["nclt-cam5"].cameras == (RigCamera("Cam5", CameraSpec()),)
    lady = RIGS["nclt-ladybug"]
    assert lady.camera_names == ("Cam1", "Cam2", "Cam3", "Cam4", "Cam5") and lady.folder == "lb3"
    yaws = sorted(round(math.degrees(c.yaw_offset)) % 360 for c in lady.cameras)
    assert yaws == [0, 72, 144, 216, 288]  # 72 deg apart, one full turn
    assert all(c.spec == CameraSpec() for c in lady.cameras)  # one sensor type, Cam5's
    car, ground, legged = RIGS["car-forward"], RIGS["ground-robot"], RIGS["legged"]
    assert car.cameras[0].spec.width > car.cameras[0].spec.height and 1.5 <= car.height <= 1.8
    assert ground.height == pytest.approx(0.4) and legged.height == pytest.approx(0.7)
    for rig in (car, ground, legged):
        assert rig.folder == rig.name
    # car-forward: 90 deg horizontal field of view over 960 px -> f = 480 px
    assert car.cameras[0].spec.focal_px == pytest.approx(480.0)


def test_bad_rigs():
    with pytest.raises(CameraError, match="unknown name 'nope'"):
        get_rig("nope")
    with pytest.raises(CameraError, match="repeat"):
        Rig("x", (RigCamera("Cam0", CameraSpec()), RigCamera("Cam0", CameraSpec())))
    with pytest.raises(CameraError, match="different heights"):
        Rig("x", (RigCamera("Cam0", CameraSpec(mount_height=1.0)), RigCamera("Cam1", CameraSpec())))
    with pytest.raises(ValueError, match="Cam<k>"):
        RigCamera("front", CameraSpec())
    with pytest.raises(CameraError, match="lower-case"):
        Rig("Bad/Name", (RigCamera("Cam0", CameraSpec()),))


def test_layout_paths():
    assert camera_subdir().as_posix() == "lb3/Cam5"
    assert rig_folder("nclt-ladybug") == rig_folder("lb3") == "lb3"
    assert frame_path("D", "images", "WI", 7, "legged", 0).as_posix() == "D/images/WI/legged/Cam0/7.png"
    assert rig_meta_dir("D/camera", "nclt-cam5").as_posix() == "D/camera"
    with pytest.raises(ValueError, match="camera"):
        camera_subdir(None, "cam5")


def test_overrides_keep_the_field_of_view():
    rig = RIGS["nclt-cam5"].with_overrides(size=SIZE)
    spec = rig.cameras[0].spec
    assert (spec.width, spec.height) == SIZE
    assert spec.focal_px == NCLT_CAM5_FOCAL_HALF * 52 / 808  # the expression `s3g render` always used
    assert spec.vertical_fov_deg == pytest.approx(CameraSpec().vertical_fov_deg)


def test_default_rig_matches_the_camera_path(world_json, tmp_path):
    """rig=None, rig="nclt-cam5" and the camera= path of before rigs write the same bytes."""
    cam = CameraSpec(*SIZE, NCLT_CAM5_FOCAL_HALF * SIZE[1] / 808)
    a = render_dataset(world_json, ["WI"], tmp_path / "a", camera=cam, step=STEP, workers=1, progress=False)
    rig = RIGS["nclt-cam5"].with_overrides(size=SIZE)
    b = render_dataset(
        world_json, ["WI"], tmp_path / "b", rig=rig, step=STEP, workers=2, chunk_frames=4, progress=False
    )
    assert a.content_sha256 == b.content_sha256
    assert _files(tmp_path / "a") == _files(tmp_path / "b")
    assert not (tmp_path / "a" / "ground_truth" / "nclt-cam5").exists()
    with pytest.raises(ValueError, match="not both"):
        render_dataset(world_json, ["WI"], tmp_path / "c", camera=cam, rig=rig, step=STEP, progress=False)


def test_second_rig_in_its_own_folders(world_json, tmp_path):
    out = tmp_path / "D"
    base = render_dataset(world_json, ["WI"], out, camera=CameraSpec(*SIZE, 13.0), step=STEP, workers=1, progress=False)
    before = _files(out)
    car = RIGS["car-forward"].with_overrides(size=(48, 27))
    s = render_dataset(world_json, ["WI"], out, rig=car, step=STEP, workers=1, progress=False)
    n = base.frames["WI"]
    assert s.frames["WI"] == n and s.rendered == n
    after = _files(out)
    # the default rig's files are untouched (only the manifest changed)
    assert {k: v for k, v in before.items() if k != "manifest.json"} == {
        k: after[k] for k in before if k != "manifest.json"
    }
    labels = sorted((out / "labels" / "WI" / "car-forward" / "Cam0").glob("*.png"))
    assert len(labels) == n and read_label_png(labels[0]).shape == (27, 48)
    k = json.loads((out / "camera" / "car-forward" / "Cam0.json").read_text())
    assert (k["width"], k["height"]) == (48, 27) and k["K"][0][0] == pytest.approx(24.0)
    assert k["mount"]["height_m"] == pytest.approx(1.65)
    gt = np.loadtxt(out / "ground_truth" / "car-forward" / "groundtruth_WI.csv", delimiter=",")
    gt0 = np.loadtxt(out / "ground_truth" / "groundtruth_WI.csv", delimiter=",")
    assert np.allclose(gt[:, 3], -1.65) and not np.allclose(gt0[:, 3], -1.65)  # NED: z down
    assert np.array_equal(gt[:, :3], gt0[:, :3]) and np.allclose(gt[:, 6], gt0[:, 6])  # same route, times, heading
    man = json.loads((out / "manifest.json").read_text())
    assert sorted(man["rigs"]) == ["car-forward", "nclt-cam5"] and man["sessions"]["WI"]["rigs"] == sorted(man["rigs"])
    assert man["rigs"]["car-forward"]["folder"] == "car-forward" and "camera" in man
    assert man["content_sha256"] != base.content_sha256
    # resume: nothing to render, the same content hash; the default rig again resumes too
    again = render_dataset(world_json, ["WI"], out, rig=car, step=STEP, workers=1, progress=False)
    assert again.rendered == 0 and again.content_sha256 == s.content_sha256
    d = render_dataset(world_json, ["WI"], out, camera=CameraSpec(*SIZE, 13.0), step=STEP, workers=1, progress=False)
    assert d.rendered == 0 and d.content_sha256 == s.content_sha256
    # the same rig at another size cannot join
    with pytest.raises(ValueError, match="car-forward/Cam0 was rendered by rig car-forward"):
        render_dataset(world_json, ["WI"], out, rig=RIGS["car-forward"].with_overrides(size=(32, 18)), step=STEP)


def test_ladybug_turns_its_cameras(world_json, tmp_path):
    out = tmp_path / "L"
    rig = Rig("nclt-ladybug", tuple(c for c in RIGS["nclt-ladybug"].with_overrides(size=(24, 32)).cameras[::2]))
    render_dataset(world_json, ["WI"], out, rig=rig, step=STEP, workers=1, progress=False)
    labels = {c: sorted((out / "labels" / "WI" / "lb3" / c).glob("*.png")) for c in rig.camera_names}
    assert len({len(v) for v in labels.values()}) == 1
    first = [read_label_png(labels[c][0]) for c in rig.camera_names]
    assert not np.array_equal(first[0], first[1])  # Cam1 and Cam3 look different ways
    doc = json.loads((out / "camera" / "Cam1.json").read_text())
    assert doc["mount"]["yaw_offset_deg"] == pytest.approx(72.0)
    assert "mount" not in json.loads((out / "camera" / "Cam5.json").read_text())  # as NCLT's Cam5 alone
