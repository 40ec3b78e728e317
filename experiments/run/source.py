"""Where the sessions come from: the :class:`DataSource` record and the synthetic world's renders.

:func:`render_world` is the cached world + render stage of ``s3g demo``, which the
stress suites share (their clean sessions are the demo's renders).
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass, field
from pathlib import Path

from experiments.run.config import ExperimentConfig
from experiments.run.pipeline import Pipeline

__all__ = ["DataSource", "render_world"]


@dataclass(frozen=True)
class DataSource:
    """Where the sessions are.

    Attributes:
        kind: ``"synthetic"`` or ``"nclt"``.
        root: dataset root (NCLT layout).
        labels_root: label folder mirroring ``images/``; None = ``root/labels``.
        sessions: season code (EX, WI, ...) -> session folder name.
        meta: JSON-ready description (world preset, seeds, paths...).
    """

    kind: str
    root: Path
    labels_root: Path | None
    sessions: dict[str, str]
    meta: dict = field(default_factory=dict)


def render_world(cfg: ExperimentConfig, pipe: Pipeline, executor=None):
    """Generate the world and render its sessions (both cached). Returns ``(world, dataset_root, world_key)``.

    ``executor`` (see :mod:`experiments.executors`) runs the render chunks; None: ``cfg.workers`` local processes.
    """
    from render import CameraSpec, pixel_code_digest, render_dataset
    from render.camera import NCLT_CAM5_FOCAL_HALF
    from worlds import WorldConfig, generate_world, save_world

    pipe.header("world", f"preset {cfg.world_preset}, seed {cfg.seed}")
    world = generate_world(WorldConfig.preset(cfg.world_preset), cfg.seed)
    text = world.to_json()
    wkey = hashlib.sha256(text.encode()).hexdigest()[:16]
    wdir = pipe.stage(
        "world", wkey, lambda out: save_world(world, out / "world.json"), meta={"preset": cfg.world_preset}
    )
    w, h = cfg.render_size
    # Keep the field of view of NCLT Cam5 at any size: the focal length scales with the width.
    camera = CameraSpec(width=w, height=h, focal_px=NCLT_CAM5_FOCAL_HALF * w / 616)
    rkey = cfg.stage_key("render_size", "render_step_m", "render_lod", "sessions", extra=wkey + pixel_code_digest())
    pipe.header("render", f"{len(cfg.sessions)} sessions at {w}x{h}, every {cfg.render_step_m} m")
    workers = cfg.workers or os.cpu_count() or 1

    def build(out: Path) -> None:
        render_dataset(
            wdir / "world.json",
            list(cfg.sessions),
            out / "data",
            camera=camera,
            step=cfg.render_step_m,
            workers=workers,
            lod=cfg.render_lod,
            progress=pipe.progress,
            executor=executor,
        )

    rdir = pipe.stage("render", rkey, build, atomic=False, meta={"world": wkey, "size": [w, h]})
    return world, rdir / "data", wkey
