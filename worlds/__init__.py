"""Procedurally generated campus worlds, as plain data (numpy + trimesh only).

Example:
    >>> from worlds import WorldConfig, generate_world, build_scene, session_track
    >>> world = generate_world(WorldConfig.preset("tiny"), seed=0)
    >>> scene = build_scene(world, "WI")
    >>> track = session_track(world, "WI", step=1.0)
    >>> bool(track.along_m[1] - track.along_m[0] == 1.0)
    True
"""

from worlds.codec import load_world, save_world
from worlds.config import WorldConfig, load_config
from worlds.errors import WorldError
from worlds.gltf import export_glb
from worlds.scene import GroundMap, Lighting, MeshPart, Scene, Track
from worlds.scene_build import build_scene
from worlds.sessions import SessionSpec, default_sessions, make_session
from worlds.track import nominal_poses, session_track
from worlds.world import GENERATOR_VERSION, World, generate_world, with_session

__all__ = [
    "GroundMap",
    "Lighting",
    "MeshPart",
    "Scene",
    "Track",
    "WorldConfig",
    "load_config",
    "WorldError",
    "World",
    "generate_world",
    "with_session",
    "SessionSpec",
    "default_sessions",
    "make_session",
    "build_scene",
    "session_track",
    "nominal_poses",
    "GENERATOR_VERSION",
    "save_world",
    "load_world",
    "export_glb",
]
