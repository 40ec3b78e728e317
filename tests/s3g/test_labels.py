"""Category and label-space maps, palettes and validation."""

from __future__ import annotations

import numpy as np
import pytest

from s3g.errors import LabelError
from s3g.label_io import read_label_png
from s3g.labels import (
    CATEGORIES,
    CATEGORY_PALETTE,
    CITYSCAPES_PALETTE,
    LABEL_ID_TO_TRAIN_ID,
    TRAIN_ID_TO_CATEGORY,
    check_train_ids,
    colorize_categories,
    colorize_train_ids,
    label_ids_to_train_ids,
    to_categories,
)


def test_categories_in_order() -> None:
    assert CATEGORIES == ("sky", "tree", "building", "pole", "road", "traffic sign", "others")


def test_train_id_table_from_issue() -> None:
    expected = {10: 0, 8: 1, 2: 2, 5: 3, 0: 4, 1: 4, 6: 5, 7: 5}
    expected.update({t: 6 for t in (3, 4, 9, *range(11, 19))})
    assert TRAIN_ID_TO_CATEGORY == expected
    img = np.array([list(range(19)) + [255]], dtype=np.uint8)
    assert to_categories(img).tolist() == [[expected[t] for t in range(19)] + [255]]


def test_label_id_table_official() -> None:
    # cityscapesScripts helpers/labels.py: (labelId, trainId) for every class with a trainId.
    official = {
        7: 0,
        8: 1,
        11: 2,
        12: 3,
        13: 4,
        17: 5,
        19: 6,
        20: 7,
        21: 8,
        22: 9,
        23: 10,
        24: 11,
        25: 12,
        26: 13,
        27: 14,
        28: 15,
        31: 16,
        32: 17,
        33: 18,
    }
    for lid in range(34):
        assert LABEL_ID_TO_TRAIN_ID[lid] == official.get(lid, 255), lid
    out = label_ids_to_train_ids(np.array([[7, 26, 0, 33]], dtype=np.uint8))
    assert out.tolist() == [[0, 13, 255, 18]]


def test_unknown_values_named() -> None:
    with pytest.raises(LabelError, match="19, 77"):
        check_train_ids(np.array([[19, 77, 0]], dtype=np.uint8))
    with pytest.raises(LabelError, match="34"):
        label_ids_to_train_ids(np.array([[34]], dtype=np.uint8))
    with pytest.raises(LabelError, match="empty"):
        to_categories(np.zeros((3, 0), dtype=np.uint8))
    with pytest.raises(LabelError, match="uint8"):
        to_categories(np.zeros((3, 3), dtype=np.uint16))


def test_palettes() -> None:
    assert CITYSCAPES_PALETTE.shape == CATEGORY_PALETTE.shape == (256, 3)
    assert CITYSCAPES_PALETTE[13].tolist() == [0, 0, 142]  # car
    assert len({tuple(c) for c in CATEGORY_PALETTE[:7].tolist()}) == 7
    img = np.array([[10, 255]], dtype=np.uint8)
    assert colorize_train_ids(img).tolist() == [[[70, 130, 180], [0, 0, 0]]]
    assert colorize_categories(to_categories(img)).shape == (1, 2, 3)


def test_real_frame_label_ids_agree(frame_train_ids_path, frame_label_ids_path) -> None:
    shipped = read_label_png(frame_train_ids_path)
    mapped = read_label_png(frame_label_ids_path, label_ids=True)
    # The bundled 256×128 PNGs were downscaled separately: boundaries differ slightly.
    assert (shipped == mapped).mean() >= 0.99
