"""The Cityscapes trainId label space: names, ids and colours (cityscapesScripts ``helpers/labels.py``).

trainIds 0..18 name the 19 evaluated classes; 255 is void. This is the public
format between the simulator and the stack: ``worlds`` colours its objects with
these ids, ``render`` writes them as PNGs and ``s3g`` reads them.

Example:
    >>> TRAIN_IDS["vegetation"], TRAIN_ID_NAMES[9], CITYSCAPES_PALETTE[13].tolist()
    (8, 'terrain', [0, 0, 142])
"""

from __future__ import annotations

import numpy as np

__all__ = ["TRAIN_ID_NAMES", "TRAIN_IDS", "VOID", "CITYSCAPES_PALETTE", "LABEL_ID_TO_TRAIN_ID"]

VOID = 255

TRAIN_ID_NAMES: tuple[str, ...] = (
    "road",
    "sidewalk",
    "building",
    "wall",
    "fence",
    "pole",
    "traffic light",
    "traffic sign",
    "vegetation",
    "terrain",
    "sky",
    "person",
    "rider",
    "car",
    "truck",
    "bus",
    "train",
    "motorcycle",
    "bicycle",
)

#: class name -> trainId (the inverse of :data:`TRAIN_ID_NAMES`).
TRAIN_IDS: dict[str, int] = {name: i for i, name in enumerate(TRAIN_ID_NAMES)}

# Official labelId -> trainId. labelId -1 (license plate) cannot occur in an 8-bit PNG and is left out.
LABEL_ID_TO_TRAIN_ID: dict[int, int] = {
    0: 255,
    1: 255,
    2: 255,
    3: 255,
    4: 255,
    5: 255,
    6: 255,
    7: 0,
    8: 1,
    9: 255,
    10: 255,
    11: 2,
    12: 3,
    13: 4,
    14: 255,
    15: 255,
    16: 255,
    17: 5,
    18: 255,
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
    29: 255,
    30: 255,
    31: 16,
    32: 17,
    33: 18,
}

#: (256, 3) uint8 official Cityscapes RGB colour per trainId; void and unused ids are black.
CITYSCAPES_PALETTE = np.zeros((256, 3), dtype=np.uint8)
CITYSCAPES_PALETTE[:19] = [
    (128, 64, 128),
    (244, 35, 232),
    (70, 70, 70),
    (102, 102, 156),
    (190, 153, 153),
    (153, 153, 153),
    (250, 170, 30),
    (220, 220, 0),
    (107, 142, 35),
    (152, 251, 152),
    (70, 130, 180),
    (220, 20, 60),
    (255, 0, 0),
    (0, 0, 142),
    (0, 0, 70),
    (0, 60, 100),
    (0, 80, 100),
    (0, 0, 230),
    (119, 11, 32),
]
CITYSCAPES_PALETTE.flags.writeable = False
