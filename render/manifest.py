"""The dataset manifest: what was rendered, how, and a hash of every byte of it.

``manifest.json`` is written last, once every frame exists. It holds the format
version, the world's seed and config, each session's seeds, frame count and rigs,
the rigs (each camera's settings and yaw offset, by rig name), NCLT's lb3/Cam5 camera
when the dataset holds it, the label map (Cityscapes trainIds) with its checksum, and a content
hash over every other file of the dataset (sorted relative path + SHA-256 of the
bytes), so two datasets are the same iff their ``content_sha256`` agree.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from pathlib import Path

from common.trainids import TRAIN_ID_NAMES, VOID

__all__ = [
    "FORMAT",
    "FORMAT_VERSION",
    "label_map",
    "content_sha256",
    "sha256_file",
    "session_block",
    "camera_settings",
    "rig_block",
    "manifest_rigs",
    "rig_conflict",
]

FORMAT = "s3g-nclt-synthetic"
FORMAT_VERSION = 1


def label_map() -> dict:
    """The label map block: encoding, id -> name, void value and a checksum of the table."""
    names = {str(i): n for i, n in enumerate(TRAIN_ID_NAMES)}
    table = json.dumps(names, sort_keys=True, separators=(",", ":"))
    return {
        "encoding": "cityscapes_train_id",
        "names": names,
        "void": VOID,
        "sha256": hashlib.sha256(table.encode()).hexdigest(),
    }


def sha256_file(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def content_sha256(root: Path, files: list[Path]) -> str:
    """Hash of ``files`` (paths under ``root``): sorted relative paths and their SHA-256."""
    h = hashlib.sha256()
    for rel in sorted(p.relative_to(root).as_posix() for p in files):
        h.update(rel.encode() + b"\0" + sha256_file(Path(root) / rel).encode() + b"\n")
    return h.hexdigest()


def session_block(spec, n_frames: int, first_utime: int, last_utime: int) -> dict:
    """Manifest entry of one session from its ``worlds.SessionSpec``."""
    fields = dataclasses.asdict(spec) if dataclasses.is_dataclass(spec) else dict(vars(spec))
    seeds = {k: v for k, v in fields.items() if k.endswith("_seed")}
    return {
        "season": fields.get("season"),
        "date": fields.get("date"),
        "seeds": seeds,
        "frames": int(n_frames),
        "first_utime": int(first_utime),
        "last_utime": int(last_utime),
        "spec": fields,
    }


def camera_settings(camera, source: str) -> dict:
    """The manifest block of one camera's intrinsics and mounting (a ``CameraSpec``)."""
    cam = dataclasses.asdict(camera)
    cam.update(model="pinhole", fx=camera.focal_px, fy=camera.focal_px, cx=camera.cx, cy=camera.cy, source=source)
    return cam


def rig_block(rig, sources: dict[str, str]) -> dict:
    """The manifest block of a ``render.rigs.Rig``: its folder and each camera's settings and yaw offset."""
    cameras = {}
    for c in rig.cameras:
        cameras[c.name] = {**camera_settings(c.spec, sources[c.name]), "yaw_offset_deg": math.degrees(c.yaw_offset)}
    return {"folder": rig.folder, "description": rig.description, "cameras": cameras}


def manifest_rigs(manifest: dict) -> dict:
    """The ``rigs`` block of a manifest; one written before rigs existed holds ``nclt-cam5`` (its ``camera``)."""
    if "rigs" in manifest:
        return dict(manifest["rigs"])
    if "camera" in manifest:
        cam = {**manifest["camera"], "yaw_offset_deg": 0.0}
        return {"nclt-cam5": {"folder": "lb3", "description": "", "cameras": {"Cam5": cam}}}
    return {}


def rig_conflict(old_rigs: dict, name: str, block: dict) -> str | None:
    """Why ``block`` (rig ``name``) cannot join a dataset holding ``old_rigs``, or None.

    A camera folder (rig folder and ``Cam<k>``) holds the frames of one camera: a rig that
    writes into a folder another rig (or an earlier run of the same one) wrote must bring
    the same camera settings.
    """
    for other, ob in old_rigs.items():
        if ob.get("folder") != block["folder"]:
            continue
        for cam, settings in block["cameras"].items():
            if cam in ob.get("cameras", {}) and ob["cameras"][cam] != settings:
                return (
                    f"{block['folder']}/{cam} was rendered by rig {other} with other camera settings "
                    f"({json.dumps(ob['cameras'][cam], sort_keys=True)[:120]})"
                )
    return None
