"""The NCLT-layout loader on a hand-made fixture with real NCLT quirks.

Real NCLT: ``ground_truth/groundtruth_<date>.csv`` without header, columns
utime,x,y,z,roll,pitch,yaw; rows of NaN where the SLAM solution has gaps;
images as ``.tiff`` under ``images/<date>/lb3/Cam5/``; labels are the user's own
segmenter output in a separate folder mirroring ``images/``.
"""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from s3g.datasets import groundtruth_path, load_session, parse_groundtruth_lines
from s3g.errors import DatasetError

DATE = "2012-01-22"
# utime, x, y, z, roll, pitch, yaw: the real column order; the third row is a NaN gap.
GT_ROWS = [
    "1326030000000000,0.0,0.0,-0.1,0.01,0.02,0.5",
    "1326030000200000,0.2,0.1,-0.1,0.01,0.02,0.6",
    "1326030000400000,nan,nan,nan,nan,nan,nan",
    "1326030000600000,0.6,0.3,-0.1,0.01,0.02,0.7",
    "1326030000800000,0.8,0.4,-0.1,0.01,0.02,0.8",
]
IMAGE_UTIMES = [1326030000000100, 1326030000400050, 1326030000790000]


@pytest.fixture()
def nclt(tmp_path):
    root, seg = tmp_path / "nclt", tmp_path / "segmenter"
    gt = groundtruth_path(root, DATE)
    gt.parent.mkdir(parents=True)
    gt.write_text("\n".join(GT_ROWS) + "\n")
    img_dir, lab_dir = root / "images" / DATE / "lb3" / "Cam5", seg / DATE / "lb3" / "Cam5"
    img_dir.mkdir(parents=True)
    lab_dir.mkdir(parents=True)
    for k, t in enumerate(IMAGE_UTIMES):
        assert cv2.imwrite(str(img_dir / f"{t}.tiff"), np.full((16, 12, 3), 40 * k, np.uint8))
        assert cv2.imwrite(str(lab_dir / f"{t}.png"), np.full((16, 12), [2, 8, 10][k], np.uint8))
    return root, seg


def test_loads_real_layout_skipping_nan_rows(nclt):
    root, seg = nclt
    sess = load_session(root, DATE, labels_root=seg, require_images=True)
    assert sess.name == DATE and len(sess) == 3
    assert sess.skipped_nan_rows == 1 and sess.skipped_unmatched == 0
    assert sess.utimes.tolist() == IMAGE_UTIMES
    # Nearest valid row: the NaN row at ...400000 is gone, so ...400050 matches ...600000
    # (199950 us away) rather than ...200000 (200050 us away).
    np.testing.assert_allclose(sess.poses[:, 0], [0.0, 0.6, 0.8])
    np.testing.assert_allclose(sess.poses[1], [0.6, 0.3, -0.1, 0.01, 0.02, 0.7])
    f = sess.frames[1]
    assert f.image_path.suffix == ".tiff" and f.label_path.parent.parts[-3:] == (DATE, "lb3", "Cam5")
    np.testing.assert_allclose(f.xy, [0.6, 0.3])
    assert cv2.imread(str(f.image_path)).shape == (16, 12, 3)


def test_frames_far_from_ground_truth_are_dropped(nclt):
    root, seg = nclt
    sess = load_session(root, DATE, labels_root=seg, max_dt_us=100)
    assert sess.utimes.tolist() == [IMAGE_UTIMES[0]] and sess.skipped_unmatched == 2


def test_missing_pieces_name_the_path(nclt, tmp_path):
    root, seg = nclt
    with pytest.raises(DatasetError, match="groundtruth_2099-01-01.csv"):
        load_session(root, "2099-01-01", labels_root=seg)
    with pytest.raises(DatasetError, match="label folder"):
        load_session(root, DATE)  # no root/labels for real NCLT
    next((root / "images" / DATE / "lb3" / "Cam5").glob("*.tiff")).unlink()
    with pytest.raises(DatasetError, match="image for utime"):
        load_session(root, DATE, labels_root=seg, require_images=True)


def test_malformed_rows_name_file_and_line(nclt):
    root, seg = nclt
    gt = groundtruth_path(root, DATE)
    gt.write_text(GT_ROWS[0] + "\n" + "1326030000200000,0.2,0.1\n")
    with pytest.raises(DatasetError, match=r"groundtruth_2012-01-22.csv:2: expected 7"):
        load_session(root, DATE, labels_root=seg)
    gt.write_text(GT_ROWS[0] + "\nabc,1,2,3,4,5,6\n")
    with pytest.raises(DatasetError, match=":2: non-numeric"):
        load_session(root, DATE, labels_root=seg)


def test_parse_sorts_rows_and_accepts_blank_lines_and_exponents():
    t, p, n_nan = parse_groundtruth_lines(["3,1,1,1,0,0,0", "", "1.0e0,0,0,0,0,0,0", "2,nan,nan,nan,nan,nan,nan"])
    assert t.tolist() == [1, 3] and n_nan == 1
    np.testing.assert_array_equal(p[:, 0], [0, 1])
