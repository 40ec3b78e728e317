"""Small helpers shared by every package: atomic writes, factor seeds, trainIds, source hashes.

``common`` imports only the standard library and numpy, never another package
of this project, so ``worlds``, ``render``, ``s3g`` and ``experiments`` can all
use it without bending the one-way data flow.
"""

from __future__ import annotations

from common.files import (
    atomic_dir,
    atomic_open,
    atomic_write_bytes,
    atomic_write_json,
    atomic_write_text,
)
from common.seeds import derive_seed, factor_rng, factor_seed
from common.source_hash import source_digest
from common.trainids import CITYSCAPES_PALETTE, TRAIN_ID_NAMES, TRAIN_IDS, VOID

__all__ = [
    "atomic_dir",
    "atomic_open",
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "derive_seed",
    "factor_rng",
    "factor_seed",
    "source_digest",
    "CITYSCAPES_PALETTE",
    "TRAIN_ID_NAMES",
    "TRAIN_IDS",
    "VOID",
]
