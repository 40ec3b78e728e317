"""The renders of the cross-robot protocol: each robot's rig, and one multi-rig dataset of their sessions.

Each robot is its rig's forward camera (:func:`robot_rig`), scaled from its own resolution
as the config's ``render_size`` is from NCLT Cam5's 616x808. :func:`render_robots` renders
every robot's sessions into one dataset in the multi-rig layout
(``<kind>/<session>/<rig>/Cam<k>/``, :mod:`common.layout`): a cached and resumable stage
like the main render, whose ``nclt-cam5`` frames it reuses.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

__all__ = ["robot_rig", "render_robots"]

_REF_PIXELS = 616 * 808  # NCLT Cam5 at half scale, the nclt-cam5 rig's size


def robot_rig(name: str, render_size: tuple[int, int]):
    """The rig of robot ``name`` as the cross-robot protocol renders it: its forward camera only.

    The forward camera is the one at yaw offset 0 (else the first). ``nclt-cam5`` renders at
    ``render_size`` with the main protocol's focal length; every other rig is scaled by the
    same factor ``sqrt(W * H / (616 * 808))`` (0.5 at campus-small's 308x404), keeping its field
    of view: each robot keeps the share of its own sensor's resolution that nclt-cam5 has.

    Raises:
        render.CameraError: an unknown rig name.
    """
    from render.camera import NCLT_CAM5_FOCAL_HALF
    from render.rigs import get_rig

    rig = get_rig(name)
    cam = next((c for c in rig.cameras if c.yaw_offset == 0.0), rig.cameras[0])
    rig = dataclasses.replace(rig, cameras=(cam,))
    w, h = render_size
    if name == "nclt-cam5":
        return rig.with_overrides(size=(w, h), focal_px=NCLT_CAM5_FOCAL_HALF * w / 616)
    s = math.sqrt(w * h / _REF_PIXELS)
    return rig.with_overrides(size=(max(8, round(cam.spec.width * s)), max(8, round(cam.spec.height * s))))


def _link_main_frames(main_root: Path, out: Path, sessions) -> None:
    """Hard-link (else copy) the main render's lb3/Cam5 frames and ground truth into ``out``.

    ``nclt-cam5`` renders exactly the main protocol's frames; :func:`render.render_dataset` then
    finds them whole and renders none of them again. Cache writes replace files (``os.replace``),
    never edit them in place, so the two entries never change each other's files.
    """
    import os
    import shutil

    def link(src: Path, dst: str) -> None:
        try:
            os.link(src, dst)
        except OSError:
            shutil.copy2(src, dst)

    for s in sessions:
        for kind in ("images", "labels"):
            src = main_root / kind / s / "lb3" / "Cam5"
            if src.is_dir():
                shutil.copytree(src, out / kind / s / "lb3" / "Cam5", copy_function=link, dirs_exist_ok=True)
        gt = main_root / "ground_truth" / f"groundtruth_{s}.csv"
        if gt.is_file() and not (out / "ground_truth" / gt.name).exists():
            (out / "ground_truth").mkdir(parents=True, exist_ok=True)
            link(gt, str(out / "ground_truth" / gt.name))


def render_robots(cfg, pipe, world_json: Path, executor=None, main_root: Path | None = None) -> Path:
    """Render every robot's sessions into one multi-rig dataset (a cached, resumable stage); its root.

    ``main_root``: the main protocol's render (``nclt-cam5`` at ``render_size``), whose frames
    the ``nclt-cam5`` robot reuses instead of rendering them again.
    """
    import os

    from render import CameraSpec, pixel_code_digest, render_dataset
    from render.camera import NCLT_CAM5_FOCAL_HALF

    rigs = [robot_rig(r, cfg.render_size) for r in cfg.robots]
    sizes = {r.name: [r.cameras[0].spec.width, r.cameras[0].spec.height] for r in rigs}
    key = cfg.stage_key(
        "render_size",
        "render_step_m",
        "render_lod",
        "sessions",
        extra=f"{world_json.parent.name}|{sizes}|{pixel_code_digest()}",
    )
    pipe.header("render robots", f"{len(rigs)} rigs x {len(cfg.sessions)} sessions ({sizes})")
    w, h = cfg.render_size
    main_spec = CameraSpec(width=w, height=h, focal_px=NCLT_CAM5_FOCAL_HALF * w / 616)  # as render_world's

    def build(out: Path) -> None:
        for rig in rigs:
            if main_root is not None and rig.name == "nclt-cam5" and rig.cameras[0].spec == main_spec:
                _link_main_frames(Path(main_root), out / "data", cfg.sessions)
            render_dataset(
                world_json,
                list(cfg.sessions),
                out / "data",
                rig=rig,
                step=cfg.render_step_m,
                lod=cfg.render_lod,
                workers=cfg.workers or os.cpu_count() or 1,
                progress=pipe.progress,
                executor=executor,
            )

    return pipe.stage("robots-render", key, build, atomic=False, meta={"rigs": sizes}) / "data"
