"""Cityscapes label spaces and the 7 S3G categories.

The stack reads Cityscapes *trainIds* (0..18, 255 = void; names, colours and the
labelId table are :mod:`common.trainids`). They are grouped into
the paper's 7 categories, in this fixed order used everywhere downstream:

=====  ============
index  category
=====  ============
0      sky
1      tree
2      building
3      pole
4      road
5      traffic sign
6      others
=====  ============

Example:
    >>> import numpy as np
    >>> to_categories(np.array([[10, 8, 2, 255]], dtype=np.uint8)).tolist()
    [[0, 1, 2, 255]]
"""

from __future__ import annotations

import numpy as np

from common.trainids import CITYSCAPES_PALETTE, LABEL_ID_TO_TRAIN_ID, TRAIN_ID_NAMES, VOID
from s3g.errors import LabelError

__all__ = [
    "CATEGORIES",
    "NUM_CATEGORIES",
    "VOID",
    "TRAIN_ID_NAMES",
    "TRAIN_ID_TO_CATEGORY",
    "LABEL_ID_TO_TRAIN_ID",
    "CITYSCAPES_PALETTE",
    "CATEGORY_PALETTE",
    "to_categories",
    "label_ids_to_train_ids",
    "check_train_ids",
    "check_label_array",
    "check_train_id_values",
    "colorize_train_ids",
    "colorize_categories",
]

CATEGORIES: tuple[str, ...] = ("sky", "tree", "building", "pole", "road", "traffic sign", "others")
NUM_CATEGORIES = len(CATEGORIES)

# trainId -> category index; 255 (void) stays 255.
_SKY, _TREE, _BUILDING, _POLE, _ROAD, _SIGN, _OTHERS = range(7)
TRAIN_ID_TO_CATEGORY: dict[int, int] = {
    0: _ROAD,
    1: _ROAD,
    2: _BUILDING,
    3: _OTHERS,
    4: _OTHERS,
    5: _POLE,
    6: _SIGN,
    7: _SIGN,
    8: _TREE,
    9: _OTHERS,
    10: _SKY,
    11: _OTHERS,
    12: _OTHERS,
    13: _OTHERS,
    14: _OTHERS,
    15: _OTHERS,
    16: _OTHERS,
    17: _OTHERS,
    18: _OTHERS,
}

# Colours per category (RGB): the Cityscapes colour of each group's main class
# (sky, vegetation, building, pole, road, traffic sign, car).
CATEGORY_PALETTE = np.zeros((256, 3), dtype=np.uint8)
CATEGORY_PALETTE[:7] = CITYSCAPES_PALETTE[[10, 8, 2, 5, 0, 7, 13]]


def _lut(table: dict[int, int], void: int = VOID) -> tuple[np.ndarray, np.ndarray]:
    lut = np.full(256, void, dtype=np.uint8)
    valid = np.zeros(256, dtype=bool)
    for k, v in table.items():
        lut[k] = v
        valid[k] = True
    return lut, valid


_CAT_LUT, _TRAIN_VALID = _lut(TRAIN_ID_TO_CATEGORY)
_TRAIN_VALID[VOID] = True
_LABEL_LUT, _LABEL_VALID = _lut(LABEL_ID_TO_TRAIN_ID)


def _check_array(a: np.ndarray, what: str) -> None:
    if not isinstance(a, np.ndarray):
        raise LabelError(f"{what}: expected a numpy array, got {type(a).__name__}")
    if a.ndim != 2:
        raise LabelError(f"{what}: expected a 2-D H×W array, got shape {a.shape}")
    if a.dtype != np.uint8:
        raise LabelError(f"{what}: expected dtype uint8, got {a.dtype}")
    if a.size == 0:
        raise LabelError(f"{what}: empty image of shape {a.shape}")


def _check_values(a: np.ndarray, valid: np.ndarray, what: str) -> None:
    if valid[a].all():  # a LUT pass is cheaper than np.bincount on uint8 (benchmarks/bench_graph.py)
        return
    bad = np.flatnonzero(np.bincount(a.ravel(), minlength=256).astype(bool) & ~valid)
    if bad.size:
        vals = ", ".join(str(int(v)) for v in bad[:8])
        raise LabelError(f"{what}: unknown label value(s) {vals}")


def check_label_array(a: np.ndarray, what: str = "train_ids") -> None:
    """Raise :class:`LabelError` unless ``a`` is a non-empty (H, W) uint8 numpy array."""
    _check_array(a, what)


def check_train_id_values(values: np.ndarray, what: str = "train_ids") -> None:
    """Raise :class:`LabelError` naming the values in uint8 ``values`` that are not trainIds.

    ``values`` may have any shape, e.g. the distinct values of an image.
    """
    _check_values(np.asarray(values, dtype=np.uint8), _TRAIN_VALID, what)


def check_train_ids(train_ids: np.ndarray, what: str = "train_ids") -> None:
    """Raise :class:`LabelError` unless ``train_ids`` is an H×W uint8 array of trainIds.

    Valid values are 0..18 and 255 (void). The message names the first bad values.
    """
    _check_array(train_ids, what)
    _check_values(train_ids, _TRAIN_VALID, what)


def to_categories(train_ids: np.ndarray, *, check: bool = True) -> np.ndarray:
    """Map a trainId image to category indices.

    Args:
        train_ids: (H, W) uint8 Cityscapes trainIds, 255 = void.
        check: validate shape, dtype and values first.

    Returns:
        (H, W) uint8 category indices 0..6, 255 = void. The input is not modified.
    """
    if check:
        check_train_ids(train_ids)
    return _CAT_LUT[train_ids]


def label_ids_to_train_ids(label_ids: np.ndarray, what: str = "label_ids") -> np.ndarray:
    """Map a Cityscapes labelId image (H, W) uint8 to trainIds with the official table.

    Raises:
        LabelError: not a non-empty 2-D uint8 array, or a value that is not a labelId
            (0..33); ``what`` names the array or file in the message.
    """
    _check_array(label_ids, what)
    _check_values(label_ids, _LABEL_VALID, what)
    return _LABEL_LUT[label_ids]


def colorize_train_ids(train_ids: np.ndarray) -> np.ndarray:
    """(H, W) uint8 trainIds -> (H, W, 3) uint8 RGB with the Cityscapes palette."""
    return CITYSCAPES_PALETTE[train_ids]


def colorize_categories(categories: np.ndarray) -> np.ndarray:
    """(H, W) uint8 categories -> (H, W, 3) uint8 RGB with :data:`CATEGORY_PALETTE`."""
    return CATEGORY_PALETTE[categories]
