"""The :class:`World` container and its JSON form, with a schema version and field-naming validation.

The container lives with its codec so that ``World.to_json`` needs no lazy import
(the generator in :mod:`worlds.world` imports this module, never the reverse).

The text is deterministic: sorted keys, compact separators, floats as Python's
shortest round-trip repr (generation already rounds coordinates to millimetres).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.files import atomic_write_bytes
from worlds.config import MAX_WORLD_SIDE, WorldConfig
from worlds.errors import WorldError
from worlds.layout import RECORD_TYPES, Layout
from worlds.records import decode, encode
from worlds.route import Route
from worlds.sessions import SessionSpec

__all__ = ["World", "world_to_json", "world_from_json", "save_world", "load_world", "SCHEMA", "SCHEMA_VERSION"]

SCHEMA = "s3g-world"
SCHEMA_VERSION = 1
_TOP_LEVEL = frozenset({"schema", "schema_version", "seed", "config", "layout", "route", "sessions"})


@dataclass(frozen=True)
class World:
    """A generated campus: config, root seed, static layout, nominal route and sessions."""

    config: WorldConfig
    seed: int
    layout: Layout
    route: Route
    sessions: tuple[SessionSpec, ...]

    def __post_init__(self) -> None:
        names = [s.name for s in self.sessions]
        if len(set(names)) != len(names):
            raise WorldError(f"sessions: duplicate session names in {names}")

    @property
    def session_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.sessions)

    def session(self, name: str) -> SessionSpec:
        """The session called ``name``; unknown names raise :class:`WorldError`."""
        for s in self.sessions:
            if s.name == name:
                return s
        raise WorldError(f"session: unknown session {name!r} (world has {list(self.session_names)})")

    def to_json(self) -> str:
        """Deterministic JSON text (sorted keys, schema version) of the whole world."""
        return world_to_json(self)

    @staticmethod
    def from_json(text: str, source: str = "<string>") -> World:
        """Parse and validate :meth:`to_json` output; bad input raises WorldError naming ``source``."""
        return world_from_json(text, source)


def world_to_json(world) -> str:
    """The world as deterministic JSON text."""
    doc = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "seed": world.seed,
        "config": world.config.to_dict(),
        "layout": {k: [encode(r) for r in getattr(world.layout, k)] for k in RECORD_TYPES},
        "route": encode(world.route),
        "sessions": [encode(s) for s in world.sessions],
    }
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=False) + "\n"


def _list(doc: dict, key: str, source: str, path: str) -> list:
    if key not in doc:
        raise WorldError(f"{source}: {path}.{key}: missing field")
    v = doc[key]
    if not isinstance(v, list):
        raise WorldError(f"{source}: {path}.{key}: expected a list, got {type(v).__name__}")
    return v


def world_from_json(text: str, source: str = "<string>"):
    """Parse and validate world JSON.

    Raises:
        WorldError: truncated or invalid JSON, wrong schema or version, unknown
            fields, classes or seasons, negative or non-finite sizes; the message
            names ``source`` and the field.
    """
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise WorldError(
            f"{source}: truncated or invalid JSON (line {exc.lineno}, column {exc.colno}): {exc.msg}"
        ) from None
    if not isinstance(doc, dict):
        raise WorldError(f"{source}: expected a JSON object, got {type(doc).__name__}")
    unknown = sorted(set(doc) - _TOP_LEVEL)
    if unknown:
        raise WorldError(f"{source}: {unknown[0]}: unknown field (expected one of {sorted(_TOP_LEVEL)})")
    if doc.get("schema") != SCHEMA:
        raise WorldError(f"{source}: schema: expected {SCHEMA!r}, got {doc.get('schema')!r}")
    if doc.get("schema_version") != SCHEMA_VERSION:
        raise WorldError(f"{source}: schema_version: expected {SCHEMA_VERSION}, got {doc.get('schema_version')!r}")
    seed = doc.get("seed")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise WorldError(f"{source}: seed: expected a non-negative integer, got {seed!r}")
    try:
        config = decode(WorldConfig, doc.get("config"), source, "config")
    except WorldError as exc:
        raise WorldError(str(exc).replace(f"{source}: config: config: ", f"{source}: config.")) from None
    lay = doc.get("layout")
    if not isinstance(lay, dict):
        raise WorldError(f"{source}: layout: expected an object, got {type(lay).__name__}")
    unknown = sorted(set(lay) - set(RECORD_TYPES))
    if unknown:
        raise WorldError(f"{source}: layout.{unknown[0]}: unknown field")
    groups = {}
    for key, cls in RECORD_TYPES.items():
        items = _list(lay, key, source, "layout")
        groups[key] = tuple(decode(cls, it, source, f"layout.{key}[{i}]") for i, it in enumerate(items))
    layout = Layout(**groups)
    n_nodes = len(layout.nodes)
    for i, r in enumerate(layout.roads):
        if r.start >= n_nodes or r.end >= n_nodes or len(r.points) < 2:
            raise WorldError(f"{source}: layout.roads[{i}]: node index out of range or fewer than 2 points")
    route = decode(Route, doc.get("route"), source, "route")
    if len(route.points) < 2:
        raise WorldError(f"{source}: route.points: needs at least 2 points, got {len(route.points)}")
    _check_extent(config, layout, route, source)
    sessions = tuple(
        decode(SessionSpec, s, source, f"sessions[{i}]") for i, s in enumerate(_list(doc, "sessions", source, ""))
    )
    return World(config, seed, layout, route, sessions)


#: How far outside ``[0, size_x] x [0, size_y]`` a coordinate in world.json may lie, metres.
WORLD_MARGIN = 100.0
#: Largest height of any object in world.json, metres.
MAX_OBJECT_HEIGHT = 500.0
_LENGTHS = ("width", "sidewalk_width", "turn_radius", "trunk_radius", "crown_radius", "radius", "size", "length")


def _check_extent(config, layout, route, source: str) -> None:
    """Every coordinate within the world (plus ``WORLD_MARGIN``), every size finite and bounded."""
    lo, hi = -WORLD_MARGIN, max(config.size_x, config.size_y) + WORLD_MARGIN
    for where, rec in [(f"layout.{k}[{i}]", r) for k in RECORD_TYPES for i, r in enumerate(getattr(layout, k))] + [
        ("route", route)
    ]:
        for name, v in vars(rec).items():
            if isinstance(v, str) or name in ("start", "end", "roads", "material", "shape_seed"):
                continue
            a = np.asarray(v, dtype=np.float64)
            if not np.isfinite(a).all():
                raise WorldError(f"{source}: {where}.{name}: expected finite numbers")
            if name in ("x", "y", "points", "rects") and a.size and not (lo <= a.min() and a.max() <= hi):
                raise WorldError(f"{source}: {where}.{name}: coordinates outside the world [{lo}, {hi}] m")
            if name in ("height", "roof_height") and not 0 <= a.max() <= MAX_OBJECT_HEIGHT:
                raise WorldError(f"{source}: {where}.{name}: {a.max()!r} m is outside [0, {MAX_OBJECT_HEIGHT}]")
            if name in _LENGTHS and a.size and a.max() > MAX_WORLD_SIDE:
                raise WorldError(f"{source}: {where}.{name}: {a.max()!r} m exceeds the limit {MAX_WORLD_SIDE}")
    pts = np.asarray(route.points, dtype=np.float64).reshape(-1, 2)
    if not np.hypot(*np.diff(pts, axis=0).T).sum() > 0:
        raise WorldError(f"{source}: route.points: the route has zero length")


def save_world(world, path: str | Path) -> Path:
    """Write ``world.to_json()`` to ``path`` atomically; returns the path."""
    path = Path(path)
    atomic_write_bytes(path, world.to_json().encode())
    return path


def load_world(path: str | Path):
    """Read a world written by :func:`save_world` (errors name the file)."""
    path = Path(path)
    return world_from_json(path.read_text(), source=str(path))
