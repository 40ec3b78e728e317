"""`s3g render --color-labels` companions and metadata, and `s3g video` (a GIF of the expected frame count)."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
from PIL import Image
from tiny_data import SIZE, render_tiny

from common.trainids import CITYSCAPES_PALETTE
from experiments.cli import main
from experiments.report.video import BAR_ROWS
from s3g.datasets import load_session
from s3g.label_io import read_label_png


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    return render_tiny(tmp_path_factory.mktemp("video"), "--color-labels")


def test_color_label_companions(data):
    sess = load_session(data, "WI")  # the companions do not disturb the loader
    for f in sess.frames[:3]:
        comp = data / "labels_color" / "WI" / "lb3" / "Cam5" / f"{f.utime}_color.png"
        rgb = cv2.imread(str(comp))[:, :, ::-1]
        assert np.array_equal(rgb, CITYSCAPES_PALETTE[read_label_png(f.label_path)])


def test_intrinsics_and_tum(data):
    w, h = SIZE
    doc = json.loads((data / "camera" / "Cam5.json").read_text())
    man = json.loads((data / "manifest.json").read_text())
    f = man["camera"]["focal_px"]
    assert doc["K"] == [[f, 0, w / 2 - 0.5], [0, f, h / 2 - 0.5], [0, 0, 1]] and doc["D"] == [0.0] * 5
    fs = cv2.FileStorage(str(data / "camera" / "Cam5.yaml"), cv2.FILE_STORAGE_READ)
    assert np.allclose(fs.getNode("camera_matrix").mat(), doc["K"])
    assert int(fs.getNode("image_width").real()) == w
    sess = load_session(data, "SP")
    rows = [r.split() for r in (data / "ground_truth" / "SP.tum").read_text().splitlines() if not r.startswith("#")]
    assert len(rows) == len(sess)
    for r, fr in zip(rows, sess.frames, strict=True):
        assert float(r[0]) == pytest.approx(fr.utime / 1e6, abs=1e-6)
        assert np.allclose([float(v) for v in r[1:4]], fr.pose[:3], atol=1e-6)
        q = np.array([float(v) for v in r[4:]])
        assert abs(np.linalg.norm(q) - 1) < 1e-6
        # Yaw from the quaternion (ZYX): atan2(2(qw qz + qx qy), 1 - 2(qy^2 + qz^2)).
        x, y, z, qw = q
        yaw = np.arctan2(2 * (qw * z + x * y), 1 - 2 * (y * y + z * z))
        assert np.isclose(np.angle(np.exp(1j * (yaw - fr.pose[5]))), 0, atol=1e-6)


def test_video_gif_has_one_frame_per_dataset_frame(data, tmp_path, capsys):
    out = tmp_path / "wi.gif"
    assert main(["video", "--data", str(data), "--session", "WI", "--out", str(out), "--no-progress"]) == 0
    n = len(load_session(data, "WI"))
    with Image.open(out) as im:
        assert im.n_frames == n
        assert im.size == (3 * SIZE[0], SIZE[1] + BAR_ROWS)
    capsys.readouterr()
    assert main(["video", "--data", str(data), "--session", "WI", "--out", str(tmp_path / "x.avi")]) == 2
    assert ".gif or .mp4" in capsys.readouterr().err


def test_video_every_k(data, tmp_path):
    out = tmp_path / "wi2.gif"
    assert main(["video", "--data", str(data), "--session", "WI", "--out", str(out), "--every", "3"]) == 0
    n = len(load_session(data, "WI"))
    with Image.open(out) as im:
        assert im.n_frames == len(range(0, n, 3))
