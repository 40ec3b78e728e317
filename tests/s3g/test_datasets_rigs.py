"""s3g.datasets loads any (session, rig, camera): fake NCLT Cam0-Cam5 folders and a rig's own folders."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from s3g.datasets import frame_path, groundtruth_path, load_session
from s3g.errors import DatasetError


def _png(path, value):
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), np.full((3, 4), value, np.uint8))


def _paths(session):
    return [(f.utime, f.label_path, f.image_path, tuple(f.pose)) for f in session]


def _gt(path, utimes, z):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(f"{t},{i}.0,0,{z},0,0,0\n" for i, t in enumerate(utimes)))


def test_nclt_cam0_to_cam5(tmp_path):
    ut = [1000, 2000, 3000]
    _gt(groundtruth_path(tmp_path, "2012-01-08"), ut, -1.5)
    for k in range(6):
        for t in ut[: k % 3 + 1]:  # a different frame count per camera, to tell them apart
            _png(frame_path(tmp_path, "labels", "2012-01-08", t, None, k), k)
    for k in range(6):
        s = load_session(tmp_path, "2012-01-08", camera=k)
        assert len(s) == k % 3 + 1
        assert s.frames[0].label_path == tmp_path / "labels" / "2012-01-08" / "lb3" / f"Cam{k}" / "1000.png"
        assert cv2.imread(str(s.frames[0].label_path), cv2.IMREAD_UNCHANGED)[0, 0] == k
    by_name = load_session(tmp_path, "2012-01-08", rig="lb3", camera="Cam2")
    assert _paths(by_name) == _paths(load_session(tmp_path, "2012-01-08", camera=2))
    assert len(load_session(tmp_path, "2012-01-08")) == 3  # the default is still lb3/Cam5 (5 % 3 + 1)


def test_rig_folder_and_its_ground_truth(tmp_path):
    ut = [10, 20]
    _gt(groundtruth_path(tmp_path, "WI"), ut, -1.5)
    _gt(tmp_path / "ground_truth" / "ground-robot" / "groundtruth_WI.csv", ut, -0.4)
    for t in ut:
        _png(tmp_path / "labels" / "WI" / "ground-robot" / "Cam0" / f"{t}.png", 1)
        _png(tmp_path / "images" / "WI" / "ground-robot" / "Cam0" / f"{t}.png", 2)
        _png(tmp_path / "labels" / "WI" / "lb3" / "Cam5" / f"{t}.png", 3)
    s = load_session(tmp_path, "WI", rig="ground-robot", camera="Cam0", require_images=True)
    assert [f.utime for f in s] == ut and np.allclose(s.poses[:, 2], -0.4)
    assert s.frames[1].image_path == tmp_path / "images" / "WI" / "ground-robot" / "Cam0" / "20.png"
    assert np.allclose(load_session(tmp_path, "WI").poses[:, 2], -1.5)
    # the nclt-* rigs are the Ladybug3's: its lb3 folder and flat ground truth
    assert _paths(load_session(tmp_path, "WI", rig="nclt-ladybug")) == _paths(load_session(tmp_path, "WI"))
    with pytest.raises(DatasetError, match="label folder .*legged/Cam0"):
        _gt(tmp_path / "ground_truth" / "legged" / "groundtruth_WI.csv", ut, -0.7)
        load_session(tmp_path, "WI", rig="legged", camera=0)
    with pytest.raises(DatasetError, match="ground truth .*car-forward"):
        load_session(tmp_path, "WI", rig="car-forward", camera=0)
    with pytest.raises(DatasetError, match="camera: expected Cam<k>"):
        load_session(tmp_path, "WI", camera="front")
    with pytest.raises(DatasetError, match="rig: expected"):
        load_session(tmp_path, "WI", rig="../x")
