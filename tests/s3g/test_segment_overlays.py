"""The worst frames of a segmenter's evaluation, and their error overlays, on hand-made labels."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from common.trainids import CITYSCAPES_PALETTE
from experiments.report.segment_report import ERROR_RGB, error_overlays
from s3g.segment_eval import WorstFrames

ROAD, SIDEWALK, BUILDING, POLE, LIGHT, SIGN, VEG, SKY, VOID = 0, 1, 2, 5, 6, 7, 8, 10, 255


def test_worst_frames_count_category_errors_on_labelled_pixels():
    truth = np.array([[ROAD, SIDEWALK, SIGN], [VEG, SKY, VOID]], np.uint8)
    preds = [
        # 0: the same categories everywhere (sidewalk for road, light for sign), the void pixel mislabelled: no error
        [[SIDEWALK, ROAD, LIGHT], [VEG, SKY, BUILDING]],
        # 1: two errors (road as building, sky as void: a void prediction is wrong)
        [[BUILDING, ROAD, SIGN], [VEG, VOID, SKY]],
        # 2: three errors
        [[POLE, POLE, POLE], [VEG, SKY, SKY]],
        # 3: two errors (tree and sky swapped)
        [[ROAD, ROAD, SIGN], [SKY, VEG, SKY]],
        # 4, 5: one error, two errors
        [[ROAD, ROAD, SIGN], [SKY, SKY, SKY]],
        [[ROAD, ROAD, SIGN], [SKY, VEG, SKY]],
    ]
    whole = WorstFrames(1, 6)
    halves = WorstFrames(2, 6)  # frames 0-2 and 3-5: in the second, 3 and 5 tie and the earlier stays
    thirds = WorstFrames(3, 6)  # 0-1, 2-3, 4-5
    for i, p in enumerate(preds):
        for w in (whole, halves, thirds):
            w.offer(i, truth, np.array(p, np.uint8))
    assert [(f["index"], f["errors"], f["pixels"]) for f in whole.frames] == [(2, 3, 5)]
    assert [(f["index"], f["errors"]) for f in halves.frames] == [(2, 3), (3, 2)]
    assert [(f["index"], f["errors"]) for f in thirds.frames] == [(2, 3), (1, 2), (5, 2)]
    assert np.array_equal(thirds.frames[1]["truth"], truth) and np.array_equal(thirds.frames[1]["pred"], preds[1])
    assert len(WorstFrames(10, 3).frames) == 0 and WorstFrames(10, 3).k == 3  # no more stretches than frames
    none = WorstFrames(0, 1)
    none.offer(0, truth, truth)
    assert none.frames == []
    with pytest.raises(ValueError, match="frame index 6 outside 0..5"):
        whole.offer(6, truth, truth)
    for bad in ((-1, 3), (1.5, 3), (True, 3), (2, -1)):
        with pytest.raises(ValueError, match="WorstFrames"):
            WorstFrames(*bad)


def test_error_overlay_panels_hand_checked(tmp_path):
    h, w = 3, 4
    rgb = np.arange(h * w * 3, dtype=np.uint8).reshape(h, w, 3) * 5
    truth = np.full((h, w), BUILDING, np.uint8)
    truth[0, 0] = VOID
    pred = truth.copy()
    pred[0, 0] = SKY  # void truth: not an error
    pred[1, 2] = SKY  # an error
    pred[2, 3] = VOID  # an error
    big = cv2.resize(rgb, (2 * w, 2 * h), interpolation=cv2.INTER_NEAREST)  # resized back to the labels' size
    path = error_overlays([{"title": "a", "rgb": big, "truth": truth, "pred": pred}], tmp_path / "e.png")
    img = cv2.imread(str(path))[:, :, ::-1]
    bar = 18
    assert img.shape == (bar + bar + h, 4 * w, 3)
    row = img[2 * bar :]
    assert np.array_equal(row[:, :w], cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA))
    assert np.array_equal(row[:, w : 2 * w], CITYSCAPES_PALETTE[truth])
    assert np.array_equal(row[:, 2 * w : 3 * w], CITYSCAPES_PALETTE[pred])
    err = row[:, 3 * w :]
    wrong = np.zeros((h, w), bool)
    wrong[1, 2] = wrong[2, 3] = True
    assert (err[wrong] == ERROR_RGB).all()
    assert np.array_equal(err[~wrong], (row[:, :w][~wrong].astype(np.float32) * 0.4).astype(np.uint8))


def test_error_overlays_refuse_no_rows_and_misfit_arrays(tmp_path):
    with pytest.raises(ValueError, match="no frames"):
        error_overlays([], tmp_path / "e.png")
    t = np.zeros((3, 4), np.uint8)
    with pytest.raises(ValueError, match="do not fit"):
        error_overlays(
            [
                {"title": "a", "rgb": np.zeros((3, 4, 3), np.uint8), "truth": t, "pred": t},
                {"title": "b", "rgb": np.zeros((3, 4, 3), np.uint8), "truth": t, "pred": t[:2]},
            ],
            tmp_path / "e.png",
        )
    assert not (tmp_path / "e.png").exists()
