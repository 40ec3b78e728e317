"""A small, fast, deterministic PNG encoder (filter type 0, zlib level 1).

libpng through OpenCV is slow on a 616 x 808 RGB frame even at compression 0
(its row filtering); rendered frames are mostly flat colour, so unfiltered rows
with fast deflate are both smaller and faster (``benchmarks/bench_render.py``
reports the writer's overhead, PNG encoding included).
The bytes depend only on the pixels (and the zlib library), which keeps the
dataset byte-identical whatever the worker count. Any PNG reader reads them.

Reading goes through :func:`read_png`, which validates the file with
:mod:`common.png` (chunks, CRCs, header limits, image data size) before cv2 sees
it, so a damaged file is one :class:`PngError` naming it and libpng stays quiet;
:func:`frame_png_ok` is the resume check of a rendered frame.

Example:
    >>> import numpy as np, cv2
    >>> img = np.arange(12, dtype=np.uint8).reshape(3, 4)
    >>> np.array_equal(cv2.imdecode(np.frombuffer(encode_png(img), np.uint8), cv2.IMREAD_UNCHANGED), img)
    True
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

from common.png import PngError, check_png_bytes, critical_png_bytes

__all__ = ["encode_png", "read_png", "frame_png_ok", "PngError"]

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


def read_png(path: str | Path) -> np.ndarray:
    """Read a PNG as cv2 does (``IMREAD_UNCHANGED``, BGR order), after validating it.

    Raises:
        PngError: missing, truncated, corrupt or oversized file (the message names it).
    """
    import cv2

    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise PngError(f"{path}: cannot read ({exc.strerror or exc})") from None
    _, data = critical_png_bytes(data, str(path))
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise PngError(f"{path}: not a readable image (corrupt PNG data)")
    return img


def frame_png_ok(path: str | Path, width: int, height: int, kind: str) -> bool:
    """Whether ``path`` is a whole PNG of a ``width`` x ``height`` frame of ``kind``.

    ``kind`` is ``"rgb"`` (8-bit RGB), ``"label"`` (8-bit grey) or ``"depth"`` (16-bit
    grey), as :func:`encode_png` writes them. Every chunk's CRC is checked and the
    image data is inflated to exactly the header's size, so a truncated or
    bit-flipped file is caught without decoding pixels through libpng.
    """
    want = {"rgb": (8, 2), "label": (8, 0), "depth": (16, 0)}[kind]
    try:
        data = Path(path).read_bytes()
        return check_png_bytes(data, str(path)) == (width, height, *want)
    except (OSError, PngError):
        return False
