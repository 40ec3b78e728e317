"""Datasets from the `tiny` world: layout, loader round trip, resume, determinism, errors."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

import worlds
from render import CameraSpec, DatasetError, render_dataset
from render.chunks import session_frames
from render.files import frame_path
from s3g.datasets import load_session
from s3g.label_io import read_label_png

CAM = CameraSpec(64, 80, 20.0)
STEP = 3.0
VALID_IDS = set(range(19)) | {255}  # Cityscapes trainIds and void (e.g. benches)
SESSIONS = ["WI", "SU"]


@pytest.fixture(scope="session")
def world_json(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "world.json"
    path.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
    return path


@pytest.fixture(scope="session")
def dataset(world_json, tmp_path_factory):
    out = tmp_path_factory.mktemp("ds") / "A"
    summary = render_dataset(world_json, SESSIONS, out, camera=CAM, step=STEP, workers=1, depth=True, progress=False)
    return out, summary


def _all_files(root):
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_layout_and_manifest(dataset, world_json):
    root, summary = dataset
    world = worlds.World.from_json(world_json.read_text())
    man = json.loads((root / "manifest.json").read_text())
    assert man["content_sha256"] == summary.content_sha256
    assert man["world"]["seed"] == 0 and man["world"]["preset"] == "tiny"
    assert sorted(man["sessions"]) == sorted(SESSIONS)
    for name in SESSIONS:
        n = len(session_frames(world, name, STEP, CAM).utimes)
        assert man["sessions"][name]["frames"] == n == summary.frames[name]
        assert man["sessions"][name]["seeds"]["drift_seed"] == world.session(name).drift_seed
        for kind in ("images", "labels", "depth"):
            assert len(list((root / kind / name / "lb3" / "Cam5").glob("*.png"))) == n
    assert (root / "world.json").read_text() == world.to_json()


def test_label_map_names_the_19_train_ids():
    from render.manifest import label_map

    names = label_map()["names"]
    assert [int(k) for k in names] == list(range(19))
    assert (names["0"], names["8"], names["18"], label_map()["void"]) == ("road", "vegetation", "bicycle", 255)


def test_loader_round_trip(dataset, world_json):
    root, _ = dataset
    world = worlds.World.from_json(world_json.read_text())
    for name in SESSIONS:
        frames = session_frames(world, name, STEP, CAM)
        sess = load_session(root, name, require_images=True)
        assert sess.skipped_nan_rows == 0 and sess.skipped_unmatched == 0
        assert np.array_equal(sess.utimes, frames.utimes)
        np.testing.assert_allclose(sess.poses, frames.ned, atol=1e-6)
        # x north matches world x; y east is minus world y
        np.testing.assert_allclose(sess.poses[:, 1], [-p.y for p in frames.poses], atol=1e-6)
        assert np.all(np.diff(sess.utimes) == int(STEP * 1e6))  # 1 m/s
        for f in sess.frames[::5]:
            ids = read_label_png(f.label_path)  # validates trainIds
            assert ids.shape == (80, 64) and set(np.unique(ids).tolist()) <= VALID_IDS


def test_depth_png_is_millimetres_of_ground(dataset, world_json):
    import cv2

    root, _ = dataset
    world = worlds.World.from_json(world_json.read_text())
    frames = session_frames(world, "WI", STEP, CAM)
    checked = 0
    for ut, pose in list(zip(frames.utimes, frames.poses, strict=True))[::4]:
        d = cv2.imread(str(frame_path(root, "depth", "WI", ut)), cv2.IMREAD_UNCHANGED)
        lab = cv2.imread(str(frame_path(root, "labels", "WI", ut)), cv2.IMREAD_UNCHANGED)
        assert d.dtype == np.uint16 and (d[lab == 10] == 0).all()
        r = 79  # bottom row: ground unless something stands right in front
        b = (r + 0.5 - 40) / 20.0
        t = pose.height / (b * np.cos(pose.pitch) - np.sin(pose.pitch))
        road = np.isin(lab[r], [0, 1, 9])
        assert np.all(np.abs(d[r][road].astype(float) - t * 1000) <= 1.0)
        checked += road.sum()
    assert checked > 100


def test_resume_after_crash_gives_same_bytes(dataset, world_json, tmp_path):
    root, summary = dataset
    copy = tmp_path / "B"
    shutil.copytree(root, copy)
    (copy / "manifest.json").unlink()
    labels = sorted((copy / "labels" / "WI" / "lb3" / "Cam5").glob("*.png"))
    for p in labels[2:5]:
        p.unlink()
    images = sorted((copy / "images" / "SU" / "lb3" / "Cam5").glob("*.png"))
    images[0].unlink()
    stray = images[1].with_name(f".{images[1].name}.0badc0de.tmp")
    stray.write_bytes(b"half a PNG")
    again = render_dataset(world_json, SESSIONS, copy, camera=CAM, step=STEP, workers=1, depth=True, progress=False)
    assert again.rendered == 4
    assert not stray.exists()
    assert _all_files(copy) == _all_files(root)
    # A complete dataset re-renders nothing.
    assert (
        render_dataset(
            world_json, SESSIONS, copy, camera=CAM, step=STEP, workers=1, depth=True, progress=False
        ).rendered
        == 0
    )


def test_same_bytes_with_two_workers(dataset, world_json, tmp_path):
    root, summary = dataset
    out = tmp_path / "C"
    s2 = render_dataset(
        world_json, SESSIONS, out, camera=CAM, step=STEP, workers=2, depth=True, progress=False, chunk_frames=5
    )
    assert s2.content_sha256 == summary.content_sha256
    assert _all_files(out) == _all_files(root)


def test_refuses_other_world_and_other_settings(dataset, world_json, tmp_path):
    root, _ = dataset
    other = tmp_path / "other.json"
    other.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=1).to_json())
    with pytest.raises(DatasetError, match="different world"):
        render_dataset(other, ["WI"], root, camera=CAM, step=STEP, workers=1, progress=False)
    with pytest.raises(DatasetError, match="camera"):
        render_dataset(
            world_json, ["WI"], root, camera=CameraSpec(32, 40, 10.0), step=STEP, depth=True, workers=1, progress=False
        )


def test_refuses_to_resume_with_the_other_renderer(dataset, world_json):
    """Level of detail on (the numba rasterizer) and off (TinyRenderer) are different renderers:
    a dataset of one is never resumed by the other, so no folder mixes their frames."""
    root, _ = dataset
    settings = json.loads((root / "manifest.json").read_text())["render"]
    assert (settings["renderer"], settings["lod"]) == ("raster", "on")
    with pytest.raises(DatasetError, match="other render settings"):
        render_dataset(
            world_json, SESSIONS, root, camera=CAM, step=STEP, depth=True, lod=False, workers=1, progress=False
        )


def test_pixel_code_digest_covers_the_rasterizer(monkeypatch):
    """The render caches key on the source of worlds and render: editing the rasterizer changes the key."""
    import inspect

    import render
    import render.raster

    before = render.pixel_code_digest()
    assert before == render.pixel_code_digest() and len(before) == 16
    source = inspect.getsource(render.raster)
    monkeypatch.setattr(
        inspect, "getsource", lambda m, _g=inspect.getsource: _g(m) + ("#" if m is render.raster else "")
    )
    assert inspect.getsource(render.raster) == source + "#"
    assert render.pixel_code_digest() != before


def test_bad_inputs(world_json, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="bad.json"):
        render_dataset(bad, ["WI"], tmp_path / "o1", camera=CAM, progress=False)
    with pytest.raises(ValueError, match="XX"):
        render_dataset(world_json, ["XX"], tmp_path / "o2", camera=CAM, progress=False)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(DatasetError, match="output folder"):
        render_dataset(world_json, ["WI"], blocker / "sub", camera=CAM, progress=False)


def test_kill_minus_nine_then_resume_gives_same_bytes(dataset, world_json, tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    root, _ = dataset
    out = tmp_path / "K"
    cmd = [
        sys.executable,
        "-m",
        "experiments.cli",
        "render",
        "--world",
        str(world_json),
        "--sessions",
        "WI,SU",
        "--out",
        str(out),
        "--size",
        "64x80",
        "--focal",
        "20",
        "--step",
        str(STEP),
        "--depth",
        "--workers",
        "1",
        "--no-progress",
    ]
    proc = subprocess.Popen(
        cmd, cwd=Path(__file__).resolve().parents[2], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    labels = out / "labels" / "WI" / "lb3" / "Cam5"
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline:
        if labels.is_dir() and len(list(labels.glob("*.png"))) >= 3:
            os.kill(proc.pid, signal.SIGKILL)
            break
        time.sleep(0.005)
    proc.wait()
    killed = proc.returncode == -signal.SIGKILL
    assert killed, "the render finished before it could be killed"
    assert not (out / "manifest.json").exists()
    render_dataset(world_json, SESSIONS, out, camera=CAM, step=STEP, workers=1, depth=True, progress=False)
    assert _all_files(out) == _all_files(root)
