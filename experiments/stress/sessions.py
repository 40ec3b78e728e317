"""Stressed query sessions: occluders at a set density and distance, and a drifted camera path.

A *variant* is one query session of a sweep level, rendered into the sweep's dataset
root next to the clean sessions:

- **occlusion**: the base session's season and camera path with its own dynamic
  objects removed and ``density`` occluders per 100 m of route (parked cars,
  pedestrians, bicycles) whose near side keeps ``gap`` metres from the edge of the
  camera's drift band; :mod:`worlds.occluders` builds them (nested levels, own seed).
  The occlusion ratio of every frame is logged (:mod:`render.occlusion`).
- **drift**: the base session's season and objects seen from the *map* session's
  camera path shifted by a constant lateral offset (left positive), heading, height
  and pitch change. The drift actually rendered, query pose minus map pose per
  frame, is logged to ``stress/drift_<session>.csv``.
- **world**: the base session unchanged, in another world file (the landmarks suite's
  sparser world of the same seed); nothing is logged. With occluders too, the occlusion
  variant is rendered in that world.
- **appearance**: the base session with ``appearance_shift`` set (the appearance suite): the
  same route, objects and labels, another look; nothing is logged.

Seeds are keyed by factor (``"stress", "occluders", base session``), so the
occluders never depend on the level, the drift or the other sessions.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

import worlds
from common.files import atomic_write_text
from render.camera import CameraPose, CameraSpec
from render.chunks import session_frames
from render.occlusion import render_session
from worlds.occluders import (
    SLOT_M,
    OccluderSpec,
    lead_vehicle_scene,
    occluded_scene,
    occluder_parts,
)

__all__ = [
    "OccluderSpec",
    "DriftSpec",
    "Variant",
    "occluder_parts",
    "lead_vehicle_scene",
    "drifted_poses",
    "pose_drift",
    "drift_csv_path",
    "read_drift_csv",
    "render_variant",
    "SLOT_M",
]


@dataclass(frozen=True)
class DriftSpec:
    """Constant viewpoint change of a query relative to the map session.

    Attributes:
        lateral: sideways offset, metres, positive to the left of the map's heading.
        heading: yaw change, radians, counter-clockwise.
        height: camera height change, metres.
        pitch: pitch change, radians, positive up.
    """

    lateral: float = 0.0
    heading: float = 0.0
    height: float = 0.0
    pitch: float = 0.0


@dataclass(frozen=True)
class Variant:
    """One stressed session to render.

    Attributes:
        name: its session folder name.
        base: the clean session whose season (and seeds) it takes.
        occluders: set for an occlusion variant.
        drift: set for a drift variant.
        map_session: the session whose camera path a drift variant follows.
        clean_labels: for occlusion variants, the folder of the occluder-free level's labels.
        world: for world variants, the world file to render from, relative to the dataset root.
        appearance_shift: for appearance variants, the session's ``appearance_shift`` in [0, 1].
    """

    name: str
    base: str
    occluders: OccluderSpec | None = None
    drift: DriftSpec | None = None
    map_session: str | None = None
    clean_labels: str | None = None
    world: str | None = None
    appearance_shift: float | None = None

    def key(self) -> str:
        """Canonical JSON of the variant (its render cache key, with camera and step)."""
        d = asdict(self)
        for name in ("world", "appearance_shift"):  # the keys of variants from before these existed
            if d[name] is None:
                del d[name]
        return json.dumps(d, sort_keys=True)


def drifted_poses(map_poses: list[CameraPose], drift: DriftSpec) -> list[CameraPose]:
    """The map path with ``drift`` applied to every pose (lateral along each pose's left normal)."""
    out = []
    for p in map_poses:
        nx, ny = -math.sin(p.heading), math.cos(p.heading)
        out.append(
            CameraPose(
                p.x + drift.lateral * nx,
                p.y + drift.lateral * ny,
                p.height + drift.height,
                p.heading + drift.heading,
                p.pitch + drift.pitch,
            )
        )
    return out


def pose_drift(map_poses: np.ndarray, query_poses: np.ndarray) -> np.ndarray:
    """(N, 4) float64 per-frame drift: lateral m (left +), heading rad, height m, pitch rad.

    Args:
        map_poses, query_poses: (N, 5) float64 rows x, y, height, heading, pitch (world frame).
    """
    m, q = np.asarray(map_poses, np.float64), np.asarray(query_poses, np.float64)
    d = q[:, :2] - m[:, :2]
    lat = -d[:, 0] * np.sin(m[:, 3]) + d[:, 1] * np.cos(m[:, 3])
    dh = np.angle(np.exp(1j * (q[:, 3] - m[:, 3])))
    return np.stack([lat, dh, q[:, 2] - m[:, 2], q[:, 4] - m[:, 4]], axis=1)


def drift_csv_path(root: str | Path, session: str) -> Path:
    """``root/stress/drift_<session>.csv``."""
    return Path(root) / "stress" / f"drift_{session}.csv"


def read_drift_csv(path: str | Path) -> dict[str, np.ndarray]:
    """The drift log as (N,) arrays ``utime``, ``lateral_m``, ``heading_deg``, ``height_m``, ``pitch_deg``."""
    path = Path(path)
    lines = path.read_text().splitlines()
    head = lines[0].split(",") if lines else []
    if head != ["utime", "lateral_m", "heading_deg", "height_m", "pitch_deg"]:
        raise ValueError(f"{path}: line 1: expected header utime,lateral_m,heading_deg,height_m,pitch_deg")
    try:
        rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]], np.float64).reshape(-1, 5)
    except ValueError:
        raise ValueError(f"{path}: malformed row") from None
    out = {k: rows[:, i] for i, k in enumerate(head)}
    out["utime"] = rows[:, 0].astype(np.int64)
    return out


def _pose_rows(poses: list[CameraPose]) -> np.ndarray:
    return np.array([[p.x, p.y, p.height, p.heading, p.pitch] for p in poses], np.float64).reshape(-1, 5)


def render_variant(
    root: str | Path,
    world_path: str | Path,
    v: Variant,
    camera: CameraSpec,
    step: float,
    max_frames: int = 0,
    progress: bool = False,
    lod: bool = True,
) -> dict:
    """Render variant ``v`` into ``root`` and log its per-frame measure; returns a summary dict.

    ``lod`` must match the session renders of ``root`` (``ExperimentConfig.render_lod``), so that a
    variant that changes no geometry draws their labels byte for byte.
    """
    from render.chunks import load_world

    world = load_world(Path(root) / v.world if v.world is not None else Path(world_path))
    base = world.session(v.base)
    n_cap = max_frames if max_frames > 0 else None
    if v.occluders is not None:
        spec = base.replace(name=v.name, parked_car_density=0.0, pedestrian_density=0.0, bicycle_density=0.0)
        w2 = worlds.with_session(world, spec)
        scene = occluded_scene(w2, v.name, v.occluders, v.base)
        fr = session_frames(w2, v.name, step, camera)
        poses, ut = list(fr.poses[:n_cap]), fr.utimes[:n_cap]
        lead = v.occluders.lead_gap
        follow = lead_vehicle_scene(spec, lead, scene.light_dir, w2.config.mesh_tile) if lead is not None else None
        ratio = render_session(
            root,
            v.name,
            scene,
            poses,
            ut,
            camera,
            measure_occlusion=True,
            clean_labels=v.clean_labels,
            follow=follow,
            progress=progress,
            lod_poses=fr.poses,
            lod=lod,
        )
        return {"frames": len(poses), "occlusion_mean": float(np.mean(ratio)) if len(ratio) else 0.0}
    if (v.world is not None or v.appearance_shift is not None) and v.occluders is None and v.drift is None:
        look = {} if v.appearance_shift is None else {"appearance_shift": float(v.appearance_shift)}
        w2 = worlds.with_session(world, world.session(v.base).replace(name=v.name, **look))
        fr = session_frames(w2, v.name, step, camera)
        poses, ut = list(fr.poses[:n_cap]), fr.utimes[:n_cap]
        scene = worlds.build_scene(w2, v.name)
        render_session(root, v.name, scene, poses, ut, camera, progress=progress, lod_poses=fr.poses, lod=lod)
        return {"frames": len(poses)}
    if v.drift is None or v.map_session is None:
        raise ValueError(f"stress variant {v.name}: needs occluders, or a drift and a map session")
    d = v.drift
    # Widen the band parked cars keep clear of, so that the shifted camera never drives into one.
    spec = base.replace(name=v.name, lateral_drift_max=world.session(v.map_session).lateral_drift_max + abs(d.lateral))
    w2 = worlds.with_session(world, spec)
    scene = worlds.build_scene(w2, v.name)
    map_fr = session_frames(world, v.map_session, step, camera)
    route = drifted_poses(list(map_fr.poses), d)
    poses = route[: len(map_fr.poses[:n_cap])]
    ut = session_frames(w2, v.name, step, camera).utimes[: len(poses)]
    render_session(root, v.name, scene, poses, ut, camera, progress=progress, lod_poses=route, lod=lod)
    drift = pose_drift(_pose_rows(list(map_fr.poses[: len(poses)])), _pose_rows(poses))
    rows = ["utime,lateral_m,heading_deg,height_m,pitch_deg"]
    rows += [
        f"{int(t)},{a:.6f},{math.degrees(b):.6f},{c:.6f},{math.degrees(e):.6f}"
        for t, (a, b, c, e) in zip(ut, drift, strict=True)
    ]
    path = drift_csv_path(root, v.name)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, "\n".join(rows) + "\n")
    return {
        "frames": len(poses),
        "lateral_m": float(np.mean(drift[:, 0])),
        "heading_deg": float(np.degrees(np.mean(drift[:, 1]))),
        "height_m": float(np.mean(drift[:, 2])),
        "pitch_deg": float(np.degrees(np.mean(drift[:, 3]))),
    }
