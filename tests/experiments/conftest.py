"""A tiny dataset in the real NCLT layout, generated procedurally (no simulator).

Layout (as real NCLT, labels in a separate mirrored folder)::

    ROOT/ground_truth/groundtruth_<date>.csv      # no header, utime,x,y,z,roll,pitch,yaw; one NaN row
    ROOT/images/<date>/lb3/Cam5/<utime>.tiff
    LABELS/<date>/lb3/Cam5/<utime>.png             # Cityscapes trainIds

Each frame's label image is drawn from the place along a loop route: building
blocks whose heights depend on the position, trees whose crowns shrink in
winter, and poles, so that the graphs carry place information and seasons differ.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

DATES = ("2012-05-11", "2012-01-22", "2012-03-31", "2012-08-04", "2012-11-17")
FOLIAGE = {"2012-05-11": 0.8, "2012-01-22": 0.2, "2012-03-31": 0.5, "2012-08-04": 1.0, "2012-11-17": 0.6}


def _label_image(s: float, foliage: float, rng: np.random.Generator, w: int = 64, h: int = 80) -> np.ndarray:
    img = np.full((h, w), 10, dtype=np.uint8)  # sky
    img[int(0.6 * h) :, :] = 0  # road
    img[int(0.6 * h) :, : w // 6] = 1  # sidewalk
    cell = int(s // 8)
    prng = np.random.default_rng(cell)  # the place's fixed layout
    left_h, right_h = prng.integers(10, 40, size=2)
    img[int(0.6 * h) - left_h : int(0.6 * h), : w // 3] = 2
    img[int(0.6 * h) - right_h : int(0.6 * h), 2 * w // 3 :] = 2
    if prng.random() < 0.6:  # a tree whose crown depends on the season
        r = max(2, int(12 * foliage))
        cx = int(prng.integers(w // 3, 2 * w // 3))
        img[int(0.6 * h) - 20 : int(0.6 * h), cx : cx + 2] = 8
        cv2.circle(img, (cx, int(0.6 * h) - 20), r, 8, -1)
    if prng.random() < 0.5:
        px = int(prng.integers(4, w - 4))
        img[int(0.25 * h) : int(0.6 * h), px : px + 2] = 5
    if rng.random() < 0.3:  # a passing car
        cx = int(rng.integers(0, w - 12))
        img[int(0.62 * h) : int(0.72 * h), cx : cx + 12] = 13
    return img


def make_nclt_fixture(root: Path, labels: Path, *, frames: int = 60, dates=DATES, seed: int = 0) -> None:
    """Write the fixture for ``dates`` under ``root`` (images, ground truth) and ``labels``."""
    for k, date in enumerate(dates):
        rng = np.random.default_rng([seed, k])
        t = np.arange(frames) * 1.0 + rng.normal(0, 0.1, frames)
        ang = t / frames * 2 * np.pi
        x, y = 30 * np.cos(ang), 30 * np.sin(ang)
        utime = 1_326_000_000_000_000 + k * 10**12 + (np.arange(frames) * 500_000).astype(np.int64)
        img_dir = root / "images" / date / "lb3" / "Cam5"
        lab_dir = labels / date / "lb3" / "Cam5"
        img_dir.mkdir(parents=True, exist_ok=True)
        lab_dir.mkdir(parents=True, exist_ok=True)
        rows = []
        for i in range(frames):
            s = (ang[i] * 30) % (2 * np.pi * 30)
            lab = _label_image(s, FOLIAGE.get(date, 0.7), rng)
            cv2.imwrite(str(lab_dir / f"{utime[i]}.png"), lab)
            rgb = np.stack([lab * 10, lab * 5, 255 - lab * 10], axis=-1).astype(np.uint8)
            cv2.imwrite(str(img_dir / f"{utime[i]}.tiff"), rgb)
            rows.append(f"{utime[i]},{x[i]:.4f},{y[i]:.4f},0.0,0.0,0.0,{ang[i]:.4f}")
        rows.insert(3, f"{utime[2] + 1},nan,nan,nan,nan,nan,nan")
        gt = root / "ground_truth"
        gt.mkdir(parents=True, exist_ok=True)
        (gt / f"groundtruth_{date}.csv").write_text("\n".join(rows) + "\n")


@pytest.fixture(scope="session")
def nclt_fixture(tmp_path_factory) -> tuple[Path, Path]:
    """(root, labels) of a 5-session, 60-frame NCLT-layout fixture, shared by the session."""
    base = tmp_path_factory.mktemp("nclt")
    root, labels = base / "nclt", base / "labels"
    make_nclt_fixture(root, labels)
    return root, labels
