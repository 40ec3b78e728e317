"""A small, fast, deterministic PNG encoder (filter type 0, zlib level 1).

libpng through OpenCV is slow on a 616 x 808 RGB frame even at compression 0
(its row filtering); rendered frames are mostly flat colour, so unfiltered rows
with fast deflate are both smaller and faster (``benchmarks/bench_render.py``
reports the writer's overhead, PNG encoding included).
The bytes depend only on the pixels (and the zlib library), which keeps the
dataset byte-identical whatever the worker count. Any PNG reader reads them.

Example:
    >>> import numpy as np, cv2
    >>> img = np.arange(12, dtype=np.uint8).reshape(3, 4)
    >>> np.array_equal(cv2.imdecode(np.frombuffer(encode_png(img), np.uint8), cv2.IMREAD_UNCHANGED), img)
    True
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

__all__ = ["encode_png"]

_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode_png(img: np.ndarray, level: int = 1) -> bytes:
    """Encode an image as PNG bytes.

    Args:
        img: (H, W) uint8 grey, (H, W) uint16 grey (e.g. depth in mm), or
            (H, W, 3) uint8 RGB (RGB order, not OpenCV's BGR).
        level: zlib compression level 0..9.

    Raises:
        ValueError: another shape or dtype.
    """
    if img.ndim == 2 and img.dtype == np.uint8:
        colour, depth_bits, row = 0, 8, img
    elif img.ndim == 2 and img.dtype == np.uint16:
        colour, depth_bits, row = 0, 16, img.astype(">u2", copy=False).view(np.uint8)
    elif img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8:
        colour, depth_bits, row = 2, 8, img
    else:
        raise ValueError(f"encode_png: unsupported image shape {img.shape} / dtype {img.dtype}")
    h, w = img.shape[:2]
    row = row.reshape(h, -1)
    raw = np.empty((h, row.shape[1] + 1), dtype=np.uint8)
    raw[:, 0] = 0  # filter type None on every row
    raw[:, 1:] = row
    ihdr = struct.pack(">IIBBBBB", w, h, depth_bits, colour, 0, 0, 0)
    return (
        _SIGNATURE
        + _chunk(b"IHDR", ihdr)
        + _chunk(b"IDAT", zlib.compress(memoryview(raw), level))
        + _chunk(b"IEND", b"")
    )
