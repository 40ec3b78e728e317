"""A tiny rendered dataset (the ``tiny`` world, sessions WI and SP, 40x52 px, a frame every 6 m)."""

from __future__ import annotations

from pathlib import Path

import worlds
from experiments.cli import main

SIZE = (40, 52)


def render_tiny(base: Path, *extra: str) -> Path:
    """Render the tiny world's WI and SP sessions under ``base``; returns the dataset root."""
    world = base / "world.json"
    world.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
    out = base / "DATA"
    argv = ["render", "--world", str(world), "--sessions", "WI,SP", "--out", str(out), "--size", "40x52"]
    rc = main(argv + ["--step", "6", "--workers", "1", "--depth", "--no-progress", *extra])
    assert rc == 0
    return out
