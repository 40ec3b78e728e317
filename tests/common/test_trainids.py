"""The one trainId table agrees with its users: s3g categories, worlds classes, the render manifest."""

import numpy as np

from common.trainids import (
    CITYSCAPES_PALETTE,
    LABEL_ID_TO_TRAIN_ID,
    TRAIN_ID_NAMES,
    TRAIN_IDS,
    VOID,
)


def test_table_shape():
    assert len(TRAIN_ID_NAMES) == 19 and len(set(TRAIN_ID_NAMES)) == 19
    assert TRAIN_IDS["road"] == 0 and TRAIN_IDS["bicycle"] == 18 and VOID == 255
    assert sorted(v for v in LABEL_ID_TO_TRAIN_ID.values() if v != VOID) == list(range(19))
    assert CITYSCAPES_PALETTE.shape == (256, 3) and CITYSCAPES_PALETTE.dtype == np.uint8
    assert len({tuple(c) for c in CITYSCAPES_PALETTE[:19].tolist()}) == 19
    assert not CITYSCAPES_PALETTE[19:].any()


def test_s3g_categories_use_the_table():
    from s3g.labels import CATEGORIES, CATEGORY_PALETTE, TRAIN_ID_TO_CATEGORY

    assert sorted(TRAIN_ID_TO_CATEGORY) == list(range(len(TRAIN_ID_NAMES)))
    by_name = {n: CATEGORIES[TRAIN_ID_TO_CATEGORY[i]] for i, n in enumerate(TRAIN_ID_NAMES)}
    assert (by_name["vegetation"], by_name["sky"], by_name["sidewalk"], by_name["traffic light"]) == (
        "tree",
        "sky",
        "road",
        "traffic sign",
    )
    # Each category's colour is the Cityscapes colour of one of its trainIds.
    for c in range(len(CATEGORIES)):
        members = [i for i, k in TRAIN_ID_TO_CATEGORY.items() if k == c]
        assert any((CATEGORY_PALETTE[c] == CITYSCAPES_PALETTE[i]).all() for i in members), CATEGORIES[c]


def test_worlds_and_render_use_the_table():
    from render.manifest import label_map
    from worlds.classes import CLASS_NAMES

    for i, name in CLASS_NAMES.items():
        assert name == ("static" if i == VOID else TRAIN_ID_NAMES[i])
    assert label_map()["names"] == {str(i): n for i, n in enumerate(TRAIN_ID_NAMES)}
