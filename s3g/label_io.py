"""Reading Cityscapes label PNGs, with validation.

``cv2.imdecode`` returns None on a truncated PNG but also lets libpng print its
own complaint on stderr, allocates whatever an absurd header asks for, and a
damaged chunk can in principle decode to a partial image. So the PNG is verified
first by :mod:`common.png` (chunk structure and CRCs, a legal header within
``MAX_PNG_SIDE`` / ``MAX_PNG_PIXELS``, image data of exactly the header's size)
and stripped of ancillary chunks: bad files are rejected with one
:class:`~s3g.errors.ImageError` naming the file, and libpng never complains.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

import common.png as _png
from common.png import PNG_SIGNATURE
from s3g.errors import ImageError
from s3g.labels import check_label_array, check_train_ids, label_ids_to_train_ids

__all__ = ["PNG_SIGNATURE", "check_png_bytes", "read_label_png"]

_COLOUR_TYPES = {0: "greyscale", 2: "RGB", 3: "palette", 4: "greyscale+alpha", 6: "RGBA"}


def check_png_bytes(data: bytes, name: str = "<bytes>") -> tuple[int, int, int, int]:
    """Validate a PNG held in memory (see :func:`common.png.check_png_bytes`).

    Returns:
        ``(width, height, bit_depth, colour_type)`` from the IHDR chunk.

    Raises:
        ImageError: not a PNG, truncated, a CRC mismatch, an illegal header or one
            over the size limits (``common.png.MAX_PNG_SIDE``, ``MAX_PNG_PIXELS``),
            or image data that does not match the header.
    """
    try:
        return _png.check_png_bytes(data, name)
    except _png.PngError as exc:
        raise ImageError(str(exc)) from None


def read_label_png(path: str | Path, *, label_ids: bool = False) -> np.ndarray:
    """Read a single-channel label PNG as (H, W) uint8 Cityscapes trainIds.

    Args:
        path: the PNG file. An 8-bit greyscale PNG; a 3/4-channel PNG whose colour
            channels are all equal is accepted as greyscale.
        label_ids: the file holds Cityscapes labelIds (``*_gtFine_labelIds.png``);
            they are mapped to trainIds with the official table.

    Returns:
        (H, W) uint8 trainIds, 255 = void.

    Raises:
        ImageError: missing, unreadable, corrupt or truncated file, a palette or
            16-bit PNG, or a colour image where labels were expected.
        LabelError: values that are not trainIds (or labelIds).
    """
    path = Path(path)
    if not path.is_file():
        raise ImageError(f"{path}: file not found")
    data = path.read_bytes()
    try:
        (_, _, depth, ctype), data = _png.critical_png_bytes(data, str(path))
    except _png.PngError as exc:
        raise ImageError(str(exc)) from None
    if ctype == 3:
        raise ImageError(f"{path}: a palette PNG; label images must be 8-bit greyscale")
    if depth != 8:
        raise ImageError(f"{path}: a {depth}-bit PNG; label images must be 8-bit greyscale")
    img = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise ImageError(f"{path}: not a readable image (corrupt PNG data)")
    if img.ndim == 3:
        chans = img.shape[2]
        if not (np.array_equal(img[..., 0], img[..., 1]) and np.array_equal(img[..., 1], img[..., 2])):
            raise ImageError(
                f"{path}: a {chans}-channel colour ({_COLOUR_TYPES.get(ctype, '?')}) image "
                "where a single-channel label image was expected"
            )
        img = np.ascontiguousarray(img[..., 0])
    check_label_array(img, what=str(path))
    if label_ids:
        return label_ids_to_train_ids(img, what=str(path))
    check_train_ids(img, what=str(path))
    return img
