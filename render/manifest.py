"""The dataset manifest: what was rendered, how, and a hash of every byte of it.

``manifest.json`` is written last, once every frame exists. It holds the format
version, the world's seed and config, each session's seeds and frame count, the
camera, the label map (Cityscapes trainIds) with its checksum, and a content
hash over every other file of the dataset (sorted relative path + SHA-256 of the
bytes), so two datasets are the same iff their ``content_sha256`` agree.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

from common.trainids import TRAIN_ID_NAMES, VOID

__all__ = ["FORMAT", "FORMAT_VERSION", "label_map", "content_sha256", "sha256_file"]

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
