"""World generation parameters: a frozen dataclass with presets, loadable from TOML or JSON.

Example:
    >>> cfg = WorldConfig.preset("tiny")
    >>> cfg.name, cfg.route_length
    ('tiny', 100.0)
    >>> WorldConfig(size_x=-1.0)
    Traceback (most recent call last):
    ...
    worlds.errors.WorldError: config: size_x: must be > 0, got -1.0
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path

import tomllib

from worlds.errors import WorldError
from worlds.records import decode

__all__ = ["WorldConfig", "PRESETS", "load_config", "MAX_WORLD_SIDE", "MAX_GROUND_CELLS", "SIZE_LIMITS"]

#: Largest world extent (``size_x``, ``size_y``), metres.
MAX_WORLD_SIDE = 2000.0
#: Largest ground map, cells: (size_x / ground_resolution) * (size_y / ground_resolution).
MAX_GROUND_CELLS = 1 << 26
#: Bounds ``(lowest, highest)`` of the fields that set how much is generated; checked before generation.
SIZE_LIMITS = {
    "size_x": (20.0, MAX_WORLD_SIDE),
    "size_y": (20.0, MAX_WORLD_SIDE),
    "block_size": (10.0, MAX_WORLD_SIDE),
    "building_max_height": (0.0, 500.0),
    "route_length": (1.0, 100_000.0),
    "tree_spacing": (1.0, MAX_WORLD_SIDE),
    "street_light_spacing": (1.0, MAX_WORLD_SIDE),
    "utility_pole_spacing": (1.0, MAX_WORLD_SIDE),
    "mesh_tile": (1.0, MAX_WORLD_SIDE),
    "park_clusters_per_hectare": (0.0, 100.0),
    "benches_per_100m": (0.0, 100.0),
    "terrain_patches_per_hectare": (0.0, 100.0),
    "diagonal_count": (0, 100),
    "dead_end_count": (0, 100),
}

_POSITIVE = (
    "size_x",
    "size_y",
    "block_size",
    "border",
    "road_width",
    "main_road_width",
    "sidewalk_width",
    "building_min_frontage",
    "building_max_frontage",
    "building_min_depth",
    "building_max_depth",
    "building_min_height",
    "building_max_height",
    "building_gap",
    "tree_spacing",
    "street_light_spacing",
    "utility_pole_spacing",
    "route_length",
    "ground_resolution",
    "mesh_tile",
)
_FRACTIONS = (
    "edge_drop_fraction",
    "curve_fraction",
    "evergreen_fraction",
    "tree_row_fraction",
    "wall_fraction",
    "fence_fraction",
    "courtyard_fraction",
    "l_shape_fraction",
    "gabled_fraction",
)


@dataclass(frozen=True)
class WorldConfig:
    """Parameters of a procedurally generated campus. Lengths in metres.

    The world spans x in [0, size_x] (north) and y in [0, size_y] (west). Streets
    form a jittered grid of ``block_size`` spacing inside a ``border`` margin.
    """

    name: str = "campus-small"
    size_x: float = 200.0
    size_y: float = 200.0
    block_size: float = 50.0
    border: float = 25.0
    node_jitter: float = 4.0
    road_width: float = 7.0
    main_road_width: float = 8.5
    sidewalk_width: float = 2.5
    edge_drop_fraction: float = 0.1
    curve_fraction: float = 0.35
    diagonal_count: int = 1
    dead_end_count: int = 2
    building_min_frontage: float = 12.0
    building_max_frontage: float = 30.0
    building_min_depth: float = 9.0
    building_max_depth: float = 20.0
    building_min_height: float = 4.0
    building_max_height: float = 40.0
    building_min_setback: float = 3.0
    building_max_setback: float = 8.0
    building_gap: float = 3.0
    courtyard_fraction: float = 0.12
    l_shape_fraction: float = 0.25
    gabled_fraction: float = 0.35
    tree_spacing: float = 10.0
    tree_row_fraction: float = 0.6
    evergreen_fraction: float = 0.3
    park_clusters_per_hectare: float = 0.6
    street_light_spacing: float = 28.0
    utility_pole_spacing: float = 40.0
    wall_fraction: float = 0.12
    fence_fraction: float = 0.15
    benches_per_100m: float = 0.8
    terrain_patches_per_hectare: float = 1.0
    route_length: float = 800.0
    route_closed: bool = True
    ground_resolution: float = 0.25
    mesh_tile: float = 50.0
    #: Landmark-sparse stretches (:mod:`worlds.landmarks`): share of the route with no building
    #: within ``landmark_clearance`` m, in gaps of ``landmark_gap_length`` m. 0 = none.
    landmark_gaps: float = 0.0
    landmark_gap_length: float = 60.0
    landmark_clearance: float = 20.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.type == "float" and (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)):
                raise WorldError(f"config: {f.name}: expected a finite number, got {v!r}")
            if f.type == "int" and (isinstance(v, bool) or not isinstance(v, int) or v < 0):
                raise WorldError(f"config: {f.name}: expected a non-negative integer, got {v!r}")
        for name in _POSITIVE:
            if getattr(self, name) <= 0:
                raise WorldError(f"config: {name}: must be > 0, got {getattr(self, name)!r}")
        for name, (lo, hi) in SIZE_LIMITS.items():
            if not lo <= getattr(self, name) <= hi:
                raise WorldError(f"config: {name}: must be in [{lo}, {hi}], got {getattr(self, name)!r}")
        cells = (self.size_x / self.ground_resolution) * (self.size_y / self.ground_resolution)
        if cells > MAX_GROUND_CELLS:
            raise WorldError(
                f"config: ground_resolution: {self.ground_resolution!r} m over {self.size_x!r} x {self.size_y!r} m "
                f"makes {cells:.0f} ground cells, over the limit {MAX_GROUND_CELLS}"
            )
        for name in _FRACTIONS:
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise WorldError(f"config: {name}: must be in [0, 1], got {getattr(self, name)!r}")
        for name in (
            "node_jitter",
            "building_min_setback",
            "park_clusters_per_hectare",
            "benches_per_100m",
            "terrain_patches_per_hectare",
        ):
            if getattr(self, name) < 0:
                raise WorldError(f"config: {name}: must be >= 0, got {getattr(self, name)!r}")
        for lo, hi in (
            ("building_min_frontage", "building_max_frontage"),
            ("building_min_depth", "building_max_depth"),
            ("building_min_height", "building_max_height"),
            ("building_min_setback", "building_max_setback"),
        ):
            if getattr(self, lo) > getattr(self, hi):
                raise WorldError(f"config: {lo}: {getattr(self, lo)!r} exceeds {hi} {getattr(self, hi)!r}")
        inner = min(self.size_x, self.size_y) - 2 * self.border
        if inner < 20.0:
            raise WorldError(
                f"config: border: {self.border!r} leaves less than 20 m of street grid in "
                f"{self.size_x!r} x {self.size_y!r}"
            )
        if self.ground_resolution > 1.0:
            raise WorldError(f"config: ground_resolution: must be <= 1 m, got {self.ground_resolution!r}")
        for name, lo, hi in (("landmark_gaps", 0.0, 1.0), ("landmark_gap_length", 10.0, 1000.0)):
            if not lo <= getattr(self, name) <= hi:
                raise WorldError(f"config: {name}: must be in [{lo}, {hi}], got {getattr(self, name)!r}")
        if not 0.0 <= self.landmark_clearance <= MAX_WORLD_SIDE:
            raise WorldError(
                f"config: landmark_clearance: must be in [0, {MAX_WORLD_SIDE}], got {self.landmark_clearance!r}"
            )

    @staticmethod
    def preset(name: str) -> WorldConfig:
        """The named preset: ``"tiny"``, ``"campus-small"`` or ``"campus"``."""
        try:
            return PRESETS[name]
        except (KeyError, TypeError):  # TypeError: an unhashable value from a file
            raise WorldError(f"preset: unknown preset {name!r} (expected one of {sorted(PRESETS)})") from None

    def to_dict(self) -> dict:
        """All fields as a plain dict (what :func:`load_config` reads back).

        The landmark fields (added after generator version 3) are left out while at their
        defaults, so that a world without gaps keeps its bytes.
        """
        out = dataclasses.asdict(self)
        for f in dataclasses.fields(self):
            if f.name.startswith("landmark_") and out[f.name] == f.default:
                del out[f.name]
        return out


PRESETS: dict[str, WorldConfig] = {
    "tiny": WorldConfig(
        name="tiny",
        size_x=110.0,
        size_y=90.0,
        block_size=50.0,
        border=25.0,
        node_jitter=0.0,
        diagonal_count=0,
        dead_end_count=1,
        edge_drop_fraction=0.0,
        park_clusters_per_hectare=1.0,
        route_length=100.0,
        route_closed=False,
    ),
    "campus-small": WorldConfig(),
    "campus": WorldConfig(
        name="campus",
        size_x=480.0,
        size_y=480.0,
        block_size=82.0,
        border=35.0,
        node_jitter=7.0,
        diagonal_count=2,
        dead_end_count=4,
        edge_drop_fraction=0.15,
        building_max_frontage=40.0,
        building_max_depth=26.0,
        route_length=3200.0,
    ),
}


def load_config(path: str | Path) -> WorldConfig:
    """Read a :class:`WorldConfig` from a ``.toml`` or ``.json`` file.

    A key ``preset = "campus"`` starts from that preset; the other keys override it.

    Raises:
        WorldError: unreadable syntax, unknown keys or bad values, naming the file and field.
        OSError: the file cannot be read.
    """
    path = Path(path)
    text = path.read_text()
    try:
        data = tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise WorldError(f"{path}: cannot parse config: {exc}") from None
    if not isinstance(data, dict):
        raise WorldError(f"{path}: config must be a table/object, got {type(data).__name__}")
    if isinstance(data.get("world"), dict):
        extra = sorted(set(data) - {"world"})
        if extra:
            raise WorldError(f"{path}: {extra[0]}: unknown field (a [world] table must be the whole config)")
        data = data["world"]
    data = dict(data)
    base = WorldConfig.preset(data.pop("preset")) if "preset" in data else WorldConfig()
    merged = {**base.to_dict(), **data}
    try:
        return decode(WorldConfig, merged, str(path), "config")
    except WorldError as exc:
        raise WorldError(str(exc).replace(f"{path}: config: config:", f"{path}: config:")) from None
