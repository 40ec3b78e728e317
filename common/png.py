"""PNG validation before any decoder sees the bytes: structure, header, limits and image data.

libpng (behind ``cv2.imdecode``) prints ``libpng error: ...`` / ``libpng warning: ...``
on stderr for files whose chunk CRCs are valid but whose header is absurd or whose
image data is broken, and allocates whatever the header asks for. So a PNG is
checked here first, with zlib alone: the signature, every chunk's length and
CRC-32, IHDR first and IEND last, a legal bit depth / colour type pair, the
dimension limits below, and the inflated image data (exactly the size the header
implies, every row's filter byte in 0..4). A file that passes decodes without a
word from libpng; one that fails raises one :class:`PngError` naming the file.
:func:`critical_png_bytes` also drops ancillary chunks (text, ICC profiles,
gamma), whose contents libpng would otherwise warn about.

Limits (checked before anything is allocated):

==================  ==========  ==========================================
name                value       guards
==================  ==========  ==========================================
``MAX_PNG_SIDE``    16384       IHDR width and height, pixels
``MAX_PNG_PIXELS``  2**26       width x height (64 Mi pixels)
==================  ==========  ==========================================

Example:
    >>> import struct, zlib
    >>> def chunk(k, d): return struct.pack(">I", len(d)) + k + d + struct.pack(">I", zlib.crc32(k + d))
    >>> ihdr = struct.pack(">IIBBBBB", 2, 1, 8, 0, 0, 0, 0)
    >>> def png(rows): return PNG_SIGNATURE + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows))
    >>> def png(rows, head=png): return head(rows) + chunk(b"IEND", b"")
    >>> check_png_bytes(png(b"\\0ab"))
    (2, 1, 8, 0)
    >>> check_png_bytes(png(b"\\0a"))  # CRCs fine, one pixel short
    Traceback (most recent call last):
    ...
    common.png.PngError: <bytes>: corrupt PNG (image data holds 2 bytes, the 2x1 header needs 3)
"""

from __future__ import annotations

import struct
import zlib

__all__ = ["PNG_SIGNATURE", "MAX_PNG_SIDE", "MAX_PNG_PIXELS", "PngError", "check_png_bytes", "critical_png_bytes"]

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: Largest width or height accepted in a PNG header, pixels.
MAX_PNG_SIDE = 16384
#: Largest width x height accepted in a PNG header.
MAX_PNG_PIXELS = 1 << 26
# Legal bit depths per colour type, and channels per pixel.
_DEPTHS = {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16), 6: (8, 16)}
_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
_CRITICAL = (b"IHDR", b"PLTE", b"IDAT", b"IEND", b"tRNS")
_ADAM7 = ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2))


class PngError(ValueError):
    """A file is not a sound PNG (the message names it)."""


def _chunks(data: bytes, name: str) -> list[tuple[bytes, int, int]]:
    """``(type, body_start, body_end)`` of every chunk up to IEND, CRCs checked."""
    if len(data) == 0:
        raise PngError(f"{name}: empty file")
    if not data.startswith(PNG_SIGNATURE):
        raise PngError(f"{name}: not a PNG file (bad signature)")
    pos, out = len(PNG_SIGNATURE), []
    while True:
        if pos + 12 > len(data):
            raise PngError(f"{name}: truncated PNG (chunk header at byte {pos} is cut off, no IEND)")
        length, ctype = struct.unpack(">I4s", data[pos : pos + 8])
        end = pos + 12 + length
        if length > 2**31 - 1 or end > len(data):
            raise PngError(f"{name}: truncated PNG (chunk {ctype!r} at byte {pos} runs past the end)")
        (crc,) = struct.unpack(">I", data[end - 4 : end])
        if zlib.crc32(data[pos + 4 : end - 4]) != crc:
            raise PngError(f"{name}: corrupt PNG (CRC mismatch in chunk {ctype!r} at byte {pos})")
        if not out and (ctype != b"IHDR" or length != 13):
            raise PngError(f"{name}: corrupt PNG (first chunk is {ctype!r}, not a 13-byte IHDR)")
        out.append((ctype, pos + 8, end - 4))
        if ctype == b"IEND":
            return out
        pos = end


def _check_header(ihdr: tuple, name: str) -> int:
    """Check IHDR fields and limits; the exact inflated size of the image data."""
    w, h, depth, ctype, comp, filt, inter = ihdr
    if w == 0 or h == 0:
        raise PngError(f"{name}: empty image ({w}x{h} pixels)")
    if w > MAX_PNG_SIDE or h > MAX_PNG_SIDE or w * h > MAX_PNG_PIXELS:
        raise PngError(
            f"{name}: PNG header size {w}x{h} exceeds the limit ({MAX_PNG_SIDE} px a side, {MAX_PNG_PIXELS} pixels)"
        )
    if depth not in _DEPTHS.get(ctype, ()):
        raise PngError(f"{name}: corrupt PNG header (bit depth {depth} with colour type {ctype})")
    if comp != 0 or filt != 0 or inter not in (0, 1):
        raise PngError(f"{name}: corrupt PNG header (compression {comp}, filter {filt}, interlace {inter})")
    bits = _CHANNELS[ctype] * depth
    passes = ((w, h, 0, 0, 1, 1),) if inter == 0 else tuple((w, h, *p) for p in _ADAM7)
    size = 0
    for pw, ph, x0, y0, dx, dy in passes:
        cols, rows = max(0, -(-(pw - x0) // dx)), max(0, -(-(ph - y0) // dy))
        if cols and rows:
            size += rows * (1 + (cols * bits + 7) // 8)
    return size


def _check_data(data: bytes, chunks: list, size: int, ihdr: tuple, name: str) -> None:
    """Inflate the IDAT stream (never past ``size`` + 1 bytes) and check its length and filter bytes."""
    inflater, got, rows = zlib.decompressobj(), bytearray(), []
    try:
        for ctype, a, b in chunks:
            if ctype == b"IDAT" and len(got) <= size:
                got += inflater.decompress(data[a:b], size + 1 - len(got))
        if len(got) <= size:
            got += inflater.flush()
    except zlib.error as exc:
        raise PngError(f"{name}: corrupt PNG (image data does not inflate: {exc})") from None
    w, h = ihdr[0], ihdr[1]
    if len(got) != size:
        raise PngError(f"{name}: corrupt PNG (image data holds {len(got)} bytes, the {w}x{h} header needs {size})")
    bits = _CHANNELS[ihdr[3]] * ihdr[2]
    passes = ((0, 0, 1, 1),) if ihdr[6] == 0 else _ADAM7
    pos = 0
    for x0, y0, dx, dy in passes:
        cols, rows = max(0, -(-(w - x0) // dx)), max(0, -(-(h - y0) // dy))
        if not (cols and rows):
            continue
        stride = 1 + (cols * bits + 7) // 8
        filters = got[pos : pos + rows * stride : stride]
        if max(filters) > 4:
            raise PngError(f"{name}: corrupt PNG (row filter type {max(filters)}, expected 0..4)")
        pos += rows * stride


def _validate(data: bytes, name: str) -> tuple[tuple, list]:
    chunks = _chunks(data, name)
    _, a, b = chunks[0]
    ihdr = struct.unpack(">IIBBBBB", data[a:b])
    size = _check_header(ihdr, name)
    if not any(c == b"IDAT" for c, _, _ in chunks):
        raise PngError(f"{name}: corrupt PNG (no IDAT chunk)")
    if ihdr[3] == 3 and not any(c == b"PLTE" for c, _, _ in chunks):
        raise PngError(f"{name}: corrupt PNG (palette image without PLTE chunk)")
    _check_data(data, chunks, size, ihdr, name)
    return ihdr, chunks


def check_png_bytes(data: bytes, name: str = "<bytes>") -> tuple[int, int, int, int]:
    """Validate a PNG file held in memory (see the module docstring for what is checked).

    Args:
        data: the whole file.
        name: how to name the file in error messages.

    Returns:
        ``(width, height, bit_depth, colour_type)`` from the IHDR chunk.

    Raises:
        PngError: not a PNG, truncated, a CRC mismatch, an illegal or oversized
            header, or image data that does not match the header.
    """
    ihdr, _ = _validate(data, name)
    return ihdr[0], ihdr[1], ihdr[2], ihdr[3]


def critical_png_bytes(data: bytes, name: str = "<bytes>") -> tuple[tuple[int, int, int, int], bytes]:
    """Validate ``data`` (as :func:`check_png_bytes`) and keep only its critical chunks (and tRNS).

    Returns:
        ``((width, height, bit_depth, colour_type), png_bytes)``: the header fields
        and a PNG that decodes to the same pixels, without ancillary chunks.
    """
    ihdr, chunks = _validate(data, name)
    keep = b"".join(data[a - 8 : b + 4] for c, a, b in chunks if c in _CRITICAL)
    return (ihdr[0], ihdr[1], ihdr[2], ihdr[3]), PNG_SIGNATURE + keep
