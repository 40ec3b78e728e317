"""The world generator (the :class:`World` container itself lives in :mod:`worlds.codec`).

Example:
    >>> w = generate_world(WorldConfig.preset("tiny"), seed=0)
    >>> w.session_names
    ('EX', 'WI', 'SP', 'SU', 'AU')
    >>> w.to_json() == generate_world(WorldConfig.preset("tiny"), seed=0).to_json()
    True
"""

from __future__ import annotations

import dataclasses

import numpy as np

from common.seeds import factor_rng
from worlds.buildings import place_buildings
from worlds.codec import SCHEMA_VERSION, World
from worlds.config import WorldConfig
from worlds.errors import WorldError
from worlds.furniture import (
    place_barriers,
    place_benches,
    place_patches,
    place_poles,
    place_signs,
    place_trees,
)
from worlds.landmarks import clear_stretches, gap_stretches
from worlds.layout import Layout
from worlds.route import generate_route
from worlds.seeding import check_seed
from worlds.sessions import SessionSpec, default_sessions
from worlds.siteplan import SitePlan
from worlds.streets import generate_streets

__all__ = ["World", "generate_world", "generate_layout", "with_session", "SCHEMA_VERSION", "GENERATOR_VERSION"]

#: Bumped whenever the same (config, seed) generates different worlds or scenes; include it in cache keys.
GENERATOR_VERSION = 5


def with_session(world: World, spec: SessionSpec) -> World:
    """``world`` with ``spec`` added (or replacing the session of the same name); layout untouched."""
    others = tuple(s for s in world.sessions if s.name != spec.name)
    if len(others) == len(world.sessions):
        return dataclasses.replace(world, sessions=world.sessions + (spec,))
    return dataclasses.replace(world, sessions=tuple(spec if s.name == spec.name else s for s in world.sessions))


def generate_layout(config: WorldConfig, seed: int) -> Layout:
    """The static layout of root ``seed``; each stage has its own factor-keyed generator."""
    nodes, roads = generate_streets(config, factor_rng(seed, "layout", "streets"))
    plan = SitePlan(config.size_x, config.size_y, nodes, roads)
    buildings, paths = place_buildings(roads, plan, config, factor_rng(seed, "layout", "buildings"))
    trees = place_trees(roads, plan, config, factor_rng(seed, "layout", "trees"))
    poles = place_poles(roads, plan, config, factor_rng(seed, "layout", "poles"))
    signs = place_signs(nodes, roads, plan, factor_rng(seed, "layout", "signs"))
    walls, fences = place_barriers(roads, plan, config, factor_rng(seed, "layout", "barriers"))
    benches = place_benches(roads, plan, config, factor_rng(seed, "layout", "benches"))
    patches = place_patches(plan, config, factor_rng(seed, "layout", "patches"))
    return Layout(
        nodes,
        roads,
        tuple(paths),
        tuple(buildings),
        tuple(trees),
        tuple(poles),
        tuple(signs),
        tuple(walls),
        tuple(fences),
        tuple(benches),
        tuple(patches),
    )


def generate_world(config: WorldConfig, seed: int, sessions: tuple[SessionSpec, ...] | None = None) -> World:
    """Generate a world from ``config`` and root ``seed``.

    Args:
        config: world parameters (see :meth:`WorldConfig.preset`).
        seed: non-negative root seed; layout, route, seasons, session objects and
            drift each derive their own seed from it.
        sessions: session specs; defaults to the paper's five (:func:`default_sessions`).

    Returns:
        The world (plain data; meshes are built on demand by :func:`build_scene`).
    """
    if not isinstance(config, WorldConfig):
        raise WorldError(f"config: expected a WorldConfig, got {type(config).__name__}")
    seed = check_seed(seed)
    layout = generate_layout(config, seed)
    route = generate_route(layout.nodes, layout.roads, config, factor_rng(seed, "layout", "route"))
    if config.landmark_gaps > 0:  # the route never depends on the buildings: clear them afterwards
        pts = np.asarray(route.points)
        gaps = gap_stretches(pts, config.landmark_gaps, config.landmark_gap_length, factor_rng(seed, "layout", "gaps"))
        keep = clear_stretches(layout.buildings, pts, gaps, config.landmark_clearance)
        # Entrance paths are made one per building, in the buildings' order.
        layout = dataclasses.replace(
            layout,
            buildings=tuple(b for b, k in zip(layout.buildings, keep, strict=True) if k),
            sidewalks=tuple(p for p, k in zip(layout.sidewalks, keep, strict=True) if k),
        )
    return World(config, seed, layout, route, default_sessions(seed) if sessions is None else tuple(sessions))
