"""read_label_png: valid files and every kind of bad file."""

from __future__ import annotations

import struct
import zlib

import cv2
import numpy as np
import pytest

from s3g.errors import ImageError, LabelError
from s3g.label_io import check_png_bytes, read_label_png


def _png(tmp_path, name, img) -> object:
    path = tmp_path / name
    ok, buf = cv2.imencode(".png", img)
    assert ok
    path.write_bytes(buf.tobytes())
    return path


def test_reads_real_frame(frame_train_ids_path, frame_train_ids) -> None:
    img = read_label_png(frame_train_ids_path)
    assert img.shape == (128, 256) and img.dtype == np.uint8
    np.testing.assert_array_equal(img, frame_train_ids)
    assert check_png_bytes(frame_train_ids_path.read_bytes())[:2] == (256, 128)


def test_truncated_at_every_length_rejected(tmp_path, frame_train_ids_path) -> None:
    data = frame_train_ids_path.read_bytes()
    path = tmp_path / "cut.png"
    for cut in list(range(0, 64)) + list(range(64, len(data), 37)) + [len(data) - 1]:
        path.write_bytes(data[:cut])
        with pytest.raises(ImageError, match="truncated|empty|not a PNG"):
            read_label_png(path)


def test_corrupt_byte_rejected(tmp_path, frame_train_ids_path) -> None:
    data = bytearray(frame_train_ids_path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path = tmp_path / "bad.png"
    path.write_bytes(bytes(data))
    with pytest.raises(ImageError, match="CRC"):
        read_label_png(path)


def test_other_bad_files(tmp_path, frame_rgb_path) -> None:
    with pytest.raises(ImageError, match="not found"):
        read_label_png(tmp_path / "missing.png")
    with pytest.raises(ImageError, match="colour"):
        read_label_png(frame_rgb_path)
    (tmp_path / "t.png").write_text("hello")
    with pytest.raises(ImageError, match="not a PNG"):
        read_label_png(tmp_path / "t.png")
    with pytest.raises(ImageError, match="16-bit"):
        read_label_png(_png(tmp_path, "d.png", np.zeros((4, 4), np.uint16)))
    with pytest.raises(LabelError, match="100"):
        read_label_png(_png(tmp_path, "v.png", np.full((4, 4), 100, np.uint8)))


def test_zero_size_png_rejected(tmp_path) -> None:
    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    data = (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", 0, 4, 8, 0, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(b""))
        + chunk(b"IEND", b"")
    )
    (tmp_path / "z.png").write_bytes(data)
    with pytest.raises(ImageError, match="empty"):
        read_label_png(tmp_path / "z.png")


def test_grey_as_three_channels_accepted(tmp_path) -> None:
    grey = np.array([[0, 10], [255, 13]], dtype=np.uint8)
    img = read_label_png(_png(tmp_path, "g.png", np.dstack([grey] * 3)))
    np.testing.assert_array_equal(img, grey)


def test_label_ids(tmp_path) -> None:
    path = _png(tmp_path, "l.png", np.array([[7, 26, 0]], dtype=np.uint8))
    assert read_label_png(path, label_ids=True).tolist() == [[0, 13, 255]]
    with pytest.raises(LabelError, match="26"):
        read_label_png(path)
