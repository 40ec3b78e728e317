"""The static campus layout as plain records (numbers and strings only, JSON-ready).

Every record carries ``label``, its Cityscapes class name; :attr:`train_id` is the
trainId the renderer emits. Positions are world metres (x north, y west), yaws
radians counter-clockwise from +x. Roads carry their kerbside sidewalks
(``sidewalk_width`` on each side); :class:`Sidewalk` records are the other paved
footpaths (building entrances, paths across quads).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from worlds.classes import CLASS_IDS
from worlds.records import Points, Rows

__all__ = [
    "Node",
    "Road",
    "Sidewalk",
    "Building",
    "Tree",
    "Pole",
    "Sign",
    "Barrier",
    "Bench",
    "TerrainPatch",
    "Layout",
    "RECORD_TYPES",
]


class _Labelled:
    label: str

    @property
    def train_id(self) -> int:
        """Cityscapes trainId of this object."""
        return CLASS_IDS[self.label]


@dataclass(frozen=True)
class Node(_Labelled):
    """A street-graph node: a junction, a bend or a dead end (with a turning circle)."""

    x: float
    y: float
    kind: str  # "junction" | "dead_end"
    turn_radius: float = 0.0  # road radius of the turning circle at a dead end, else 0
    label: str = "road"
    _nonneg: ClassVar = frozenset({"turn_radius"})
    _choices: ClassVar = {"kind": {"junction", "dead_end"}, "label": {"road"}}


@dataclass(frozen=True)
class Road(_Labelled):
    """A street between two nodes: a centreline polyline with carriageway and sidewalks."""

    start: int
    end: int
    points: Points
    width: float
    sidewalk_width: float
    kind: str  # "main" | "minor" | "dead_end"
    label: str = "road"
    _nonneg: ClassVar = frozenset({"start", "end", "width", "sidewalk_width"})
    _choices: ClassVar = {"kind": {"main", "minor", "dead_end"}, "label": {"road"}}


@dataclass(frozen=True)
class Sidewalk(_Labelled):
    """A paved footpath off the kerbside sidewalks: a polyline of given width."""

    points: Points
    width: float
    label: str = "sidewalk"
    _nonneg: ClassVar = frozenset({"width"})
    _choices: ClassVar = {"label": {"sidewalk"}}


@dataclass(frozen=True)
class Building(_Labelled):
    """A building: union of non-overlapping rectangles extruded to ``height``.

    ``rects`` rows are (cx, cy, half_length, half_width, yaw). ``roof`` is "flat"
    (a slab of ``roof_height``) or "gabled" (ridge along the rectangle's length).
    """

    rects: Rows
    height: float
    roof: str
    roof_height: float
    material: int
    label: str = "building"
    _nonneg: ClassVar = frozenset({"height", "roof_height", "material"})
    _row_nonneg: ClassVar = {"rects": (2, 3)}
    _choices: ClassVar = {"roof": {"flat", "gabled"}, "label": {"building"}}


@dataclass(frozen=True)
class Tree(_Labelled):
    """A deciduous or evergreen tree; trunk and crown are both vegetation (as in Cityscapes)."""

    x: float
    y: float
    kind: str  # "deciduous" | "evergreen"
    height: float
    trunk_radius: float
    crown_radius: float
    shape_seed: int
    label: str = "vegetation"
    _nonneg: ClassVar = frozenset({"height", "trunk_radius", "crown_radius", "shape_seed"})
    _choices: ClassVar = {"kind": {"deciduous", "evergreen"}, "label": {"vegetation"}}


@dataclass(frozen=True)
class Pole(_Labelled):
    """A street light (with an arm towards ``yaw``) or a utility pole (crossarm across ``yaw``)."""

    x: float
    y: float
    kind: str  # "street_light" | "utility"
    height: float
    radius: float
    yaw: float
    label: str = "pole"
    _nonneg: ClassVar = frozenset({"height", "radius"})
    _choices: ClassVar = {"kind": {"street_light", "utility"}, "label": {"pole"}}


@dataclass(frozen=True)
class Sign(_Labelled):
    """A traffic light or traffic sign on a post (the post is labelled pole); faces ``yaw``."""

    x: float
    y: float
    kind: str  # "traffic_light" | "stop" | "yield" | "speed" | "info"
    height: float
    size: float
    yaw: float
    label: str = "traffic sign"
    _nonneg: ClassVar = frozenset({"height", "size"})
    _choices: ClassVar = {
        "kind": {"traffic_light", "stop", "yield", "speed", "info"},
        "label": {"traffic sign", "traffic light"},
    }


@dataclass(frozen=True)
class Barrier(_Labelled):
    """A wall or fence along a polyline."""

    points: Points
    height: float
    thickness: float
    kind: str  # "wall" | "fence"
    label: str = "wall"
    _nonneg: ClassVar = frozenset({"height", "thickness"})
    _choices: ClassVar = {"kind": {"wall", "fence"}, "label": {"wall", "fence"}}


@dataclass(frozen=True)
class Bench(_Labelled):
    """A park bench facing ``yaw``; Cityscapes calls it "static" (trainId 255, void)."""

    x: float
    y: float
    yaw: float
    length: float
    label: str = "static"
    _nonneg: ClassVar = frozenset({"length"})
    _choices: ClassVar = {"label": {"static"}}


@dataclass(frozen=True)
class TerrainPatch(_Labelled):
    """A flat elliptic patch of bare ground (dirt, gravel, flower bed) on the lawn."""

    x: float
    y: float
    radius_a: float
    radius_b: float
    yaw: float
    material: str  # "dirt" | "gravel" | "flowerbed"
    label: str = "terrain"
    _nonneg: ClassVar = frozenset({"radius_a", "radius_b"})
    _choices: ClassVar = {"material": {"dirt", "gravel", "flowerbed"}, "label": {"terrain"}}


#: Layout field name -> record type, in serialization order.
RECORD_TYPES: dict[str, type] = {
    "nodes": Node,
    "roads": Road,
    "sidewalks": Sidewalk,
    "buildings": Building,
    "trees": Tree,
    "poles": Pole,
    "signs": Sign,
    "walls": Barrier,
    "fences": Barrier,
    "benches": Bench,
    "terrain_patches": TerrainPatch,
}


@dataclass(frozen=True)
class Layout:
    """Everything static in a world (identical in every season and session)."""

    nodes: tuple[Node, ...]
    roads: tuple[Road, ...]
    sidewalks: tuple[Sidewalk, ...]
    buildings: tuple[Building, ...]
    trees: tuple[Tree, ...]
    poles: tuple[Pole, ...]
    signs: tuple[Sign, ...]
    walls: tuple[Barrier, ...]
    fences: tuple[Barrier, ...]
    benches: tuple[Bench, ...]
    terrain_patches: tuple[TerrainPatch, ...]

    def counts(self) -> dict[str, int]:
        """Number of records per layout field."""
        return {k: len(getattr(self, k)) for k in RECORD_TYPES}
