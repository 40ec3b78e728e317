"""Cityscapes trainIds used by the worlds, and the season names.

The names and ids come from :mod:`common.trainids`, the one table shared with
``render`` and ``s3g``; this module picks the classes a world uses.

Example:
    >>> CLASS_IDS["vegetation"], CLASS_NAMES[TERRAIN]
    (8, 'terrain')
"""

from __future__ import annotations

from common.trainids import TRAIN_IDS, VOID

__all__ = [
    "ROAD",
    "SIDEWALK",
    "BUILDING",
    "WALL",
    "FENCE",
    "POLE",
    "TRAFFIC_LIGHT",
    "TRAFFIC_SIGN",
    "VEGETATION",
    "TERRAIN",
    "SKY",
    "PERSON",
    "CAR",
    "BICYCLE",
    "VOID",
    "BENCH",
    "CLASS_NAMES",
    "CLASS_IDS",
    "SEASONS",
    "class_id",
]

_USED = (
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
    "car",
    "bicycle",
)
(
    ROAD,
    SIDEWALK,
    BUILDING,
    WALL,
    FENCE,
    POLE,
    TRAFFIC_LIGHT,
    TRAFFIC_SIGN,
    VEGETATION,
    TERRAIN,
    SKY,
    PERSON,
    CAR,
    BICYCLE,
) = (TRAIN_IDS[n] for n in _USED)
#: Cityscapes has no bench class: benches are "static", whose trainId is void (255).
BENCH = VOID

#: trainId -> name of the classes a world uses.
CLASS_NAMES: dict[int, str] = {**{TRAIN_IDS[n]: n for n in _USED}, VOID: "static"}
CLASS_IDS: dict[str, int] = {v: k for k, v in CLASS_NAMES.items()}

SEASONS: tuple[str, ...] = ("winter", "spring", "summer", "autumn")


def class_id(name: str, field: str = "class") -> int:
    """The trainId of a class name; unknown names raise :class:`WorldError` naming ``field``."""
    from worlds.errors import WorldError

    try:
        return CLASS_IDS[name]
    except (KeyError, TypeError):
        raise WorldError(f"{field}: unknown class {name!r}") from None
