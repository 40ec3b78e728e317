"""The bad-input corpus: every subcommand, every class of bad input -> exit 2, one stderr line, nothing created.

Each case is (argv, setup); ``setup(tmp)`` writes the inputs and returns the words the
error line must contain. ``OUT`` in argv is ``tmp/out``, which must not exist afterwards.
Cases whose third-party output comes from C (pybullet's banner, libpng) run in a subprocess.
"""

from __future__ import annotations

import errno
import json
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from experiments.cli.app import main
from render.png import encode_png

ROOT = Path(__file__).resolve().parents[2]


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def _png(w: int, h: int, raw: bytes, depth: int = 8, colour: int = 0) -> bytes:
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(raw)) + _chunk(b"IEND", b"")


@pytest.fixture(scope="module")
def tiny_world(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("w") / "w"
    assert main(["world", "--preset", "tiny", "--seed", "1", "--out", str(out), "--no-glb"]) == 0
    return out / "world.json"


def _world_edit(tiny_world: Path, tmp: Path, fn) -> Path:
    doc = json.loads(tiny_world.read_text())
    fn(doc)
    p = tmp / "world.json"
    p.write_text(json.dumps(doc))
    return p


def _config(tmp: Path, doc: dict, name: str = "c.json") -> Path:
    (tmp / name).write_text(json.dumps(doc))
    return tmp / name


# (id, argv builder(tmp, world) -> argv, words the one line must contain)
CASES = [
    ("graph-missing", lambda t, w: ["graph", str(t / "nope.png")], ["nope.png", "not found"]),
    (
        "graph-truncated",
        lambda t, w: ["graph", _w(t, "a.png", encode_png(np.zeros((4, 4), np.uint8))[:-9])],
        ["a.png", "truncated"],
    ),
    (
        "graph-header-huge",
        lambda t, w: ["graph", _w(t, "b.png", _png(100000, 100000, b"\0"))],
        ["b.png", "exceeds the limit"],
    ),
    (
        "graph-bad-depth",
        lambda t, w: ["graph", _w(t, "c.png", _png(2, 2, b"\0\0\0" * 2, depth=3))],
        ["c.png", "bit depth 3"],
    ),
    (
        "world-size",
        lambda t, w: ["world", "--config", str(_config(t, {"size_x": 1e9})), "--out", str(t / "out")],
        ["size_x", "2000"],
    ),
    (
        "world-route-zero",
        lambda t, w: ["world", "--config", str(_config(t, {"route_length": 0})), "--out", str(t / "out")],
        ["route_length"],
    ),
    (
        "world-spacing",
        lambda t, w: ["world", "--config", str(_config(t, {"tree_spacing": 1e-6})), "--out", str(t / "out")],
        ["tree_spacing"],
    ),
    (
        "world-ground",
        lambda t, w: [
            "world",
            "--config",
            str(_config(t, {"size_x": 2000, "size_y": 2000, "ground_resolution": 0.1})),
            "--out",
            str(t / "out"),
        ],
        ["ground_resolution", "ground cells"],
    ),
    ("world-preset", lambda t, w: ["world", "--preset", "huge", "--out", str(t / "out")], ["huge"]),
    (
        "render-size",
        lambda t, w: ["render", "--world", str(w), "--out", str(t / "out"), "--size", "100000x100000"],
        ["--size", "exceeds"],
    ),
    (
        "render-step-inf",
        lambda t, w: ["render", "--world", str(w), "--out", str(t / "out"), "--step", "inf"],
        ["--step", "inf"],
    ),
    (
        "render-step-zero",
        lambda t, w: ["render", "--world", str(w), "--out", str(t / "out"), "--step", "0"],
        ["--step"],
    ),
    (
        "render-session",
        lambda t, w: ["render", "--world", str(w), "--out", str(t / "out"), "--sessions", "XX", "--size", "16x16"],
        ["XX"],
    ),
    (
        "render-height",
        lambda t, w: _render(t, w, lambda d: d["layout"]["buildings"][0].update(height=1e9)),
        ["buildings[0].height"],
    ),
    (
        "render-coord",
        lambda t, w: _render(t, w, lambda d: d["layout"]["trees"][0].update(x=1e7)),
        ["trees[0].x", "outside the world"],
    ),
    (
        "render-route-zero",
        lambda t, w: _render(t, w, lambda d: d["route"].update(points=[d["route"]["points"][0]] * 2)),
        ["route", "zero length"],
    ),
    ("render-world-size", lambda t, w: _render(t, w, lambda d: d["config"].update(size_x=1e9)), ["size_x"]),
    (
        "train-grid",
        lambda t, w: ["train", "--data", str(t), "--session", "A", "--out", str(t / "out"), "--grid", "1000", "1000"],
        ["--grid", "10000"],
    ),
    (
        "train-hidden",
        lambda t, w: ["train", "--data", str(t), "--session", "A", "--out", str(t / "out"), "--hidden", "100000"],
        ["--hidden", "4096"],
    ),
    (
        "train-layers",
        lambda t, w: ["train", "--data", str(t), "--session", "A", "--out", str(t / "out"), "--layers", "1000"],
        ["--layers"],
    ),
    (
        "train-epochs",
        lambda t, w: ["train", "--data", str(t), "--session", "A", "--out", str(t / "out"), "--epochs", "0"],
        ["--epochs"],
    ),
    (
        "train-no-data",
        lambda t, w: ["train", "--data", str(t / "nodata"), "--session", "A", "--out", str(t / "out")],
        ["nodata"],
    ),
    (
        "classify-no-model",
        lambda t, w: [
            "classify",
            "--model",
            str(t / "nomodel"),
            "--data",
            str(t),
            "--session",
            "A",
            "--out",
            str(t / "out"),
        ],
        ["nomodel"],
    ),
    (
        "demo-episodes",
        lambda t, w: ["demo", "--config", str(_config(t, {"episodes_per_pair": 10**9})), "--out", str(t / "out")],
        ["episodes_per_pair"],
    ),
    (
        "demo-grid",
        lambda t, w: ["demo", "--config", str(_config(t, {"grid": [1000, 1000]})), "--out", str(t / "out")],
        ["grid"],
    ),
    (
        "demo-hidden",
        lambda t, w: [
            "demo",
            "--config",
            str(_config(t, {"gcn": {"hidden_channels": 10**6}})),
            "--out",
            str(t / "out"),
        ],
        ["hidden_channels"],
    ),
    (
        "nclt-no-root",
        lambda t, w: ["nclt", "--root", str(t / "noroot"), "--labels", str(t), "--out", str(t / "out")],
        ["noroot"],
    ),
    (
        "nclt-episodes",
        lambda t, w: ["nclt", "--root", str(t), "--labels", str(t), "--out", str(t / "out"), "--episodes", "0"],
        ["episodes_per_pair"],
    ),
    ("stress-suite", lambda t, w: ["stress", "nope", "--out", str(t / "out")], ["nope"]),
    (
        "stress-config",
        lambda t, w: ["stress", "occlusion", "--config", str(_config(t, {"grid": [0, 3]})), "--out", str(t / "out")],
        ["grid"],
    ),
    (
        "export-vpr-no-data",
        lambda t, w: [
            "export",
            "vpr",
            "--data",
            str(t / "nope"),
            "--database",
            "WI",
            "--queries",
            "SP",
            "--out",
            str(t / "out"),
        ],
        ["groundtruth_WI.csv", "not found"],
    ),
    (
        "export-csv-no-data",
        lambda t, w: [
            "export",
            "csv",
            "--data",
            str(t / "nope"),
            "--database",
            "WI",
            "--queries",
            "SP",
            "--out",
            str(t / "out"),
        ],
        ["groundtruth_WI.csv", "not found"],
    ),
    (
        "video-no-data",
        lambda t, w: ["video", "--data", str(t / "nope"), "--session", "WI", "--out", str(t / "out.gif")],
        ["groundtruth_WI.csv", "not found"],
    ),
    (
        "video-bad-suffix",
        lambda t, w: ["video", "--data", str(t / "nope"), "--session", "WI", "--out", str(t / "out")],
        ["--out", ".gif or .mp4"],
    ),
    (
        "map-export-no-data",
        lambda t, w: ["map", "export", "--data", str(t / "nope"), "--session", "WI", "--out", str(t / "out")],
        ["groundtruth_WI.csv", "not found"],
    ),
    ("map-info-truncated", lambda t, w: ["map", "info", _w(t, "m.s3gm", b"S3GMxxxx")], ["m.s3gm", "truncated"]),
    (
        "map-import-truncated",
        lambda t, w: ["map", "import", _w(t, "m.s3gm", b"S3GMxxxx"), "--out", str(t / "out")],
        ["m.s3gm", "truncated"],
    ),
    (
        "segment-train-no-data",
        lambda t, w: ["segment", "train", "--data", str(t / "nope"), "--session", "EX", "--out", str(t / "out")],
        ["groundtruth_EX.csv", "not found"],
    ),
    (
        "segment-apply-no-model",
        lambda t, w: [
            "segment",
            "apply",
            "--model",
            str(t / "m"),
            "--data",
            str(t),
            "--session",
            "WI",
            "--out",
            str(t / "out"),
        ],
        ["config.json", "not found"],
    ),
    (
        "segment-eval-no-model",
        lambda t, w: ["segment", "eval", "--model", str(t / "m"), "--data", str(t), "--sessions", "WI"],
        ["config.json", "not found"],
    ),
    (
        "render-unknown-rig",
        lambda t, w: ["render", "--world", str(w), "--out", str(t / "out"), "--rig", "nope"],
        ["nope"],
    ),
]


def _w(tmp: Path, name: str, data: bytes) -> str:
    (tmp / name).write_bytes(data)
    return str(tmp / name)


def _render(tmp: Path, world: Path, fn) -> list[str]:
    return ["render", "--world", str(_world_edit(world, tmp, fn)), "--out", str(tmp / "out"), "--size", "16x16"]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_exit_2_nothing_created(case, tmp_path, tiny_world, capsys):
    _, build, words = case
    argv = build(tmp_path, tiny_world)
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"s3g {argv[0]}: error: ")
    for w in words:
        assert w in lines[0], lines[0]
    assert not (tmp_path / "out").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def _cli(*argv: str, env: dict | None = None) -> subprocess.CompletedProcess:
    e = {**os.environ, "PYTHONPATH": str(ROOT), **(env or {})}
    return subprocess.run([sys.executable, "-m", "experiments.cli", *argv], capture_output=True, text=True, env=e)


def test_pybullet_banner_and_libpng_stay_quiet(tmp_path, tiny_world):
    r = _cli("render", "--world", str(tiny_world), "--out", str(tmp_path / "out"), "--size", "100000x100000")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "pybullet" not in r.stdout + r.stderr
    assert not (tmp_path / "out").exists()
    bad = _w(tmp_path, "bad.png", _png(4, 4, b"\0\1\2\3\4" * 3))  # CRCs fine, one row short
    r = _cli("graph", bad)
    assert r.returncode == 2 and r.stderr.strip().splitlines() == [r.stderr.strip()] and "libpng" not in r.stderr
    assert "bad.png" in r.stderr


def test_disk_full_world_removes_its_folder(tmp_path, monkeypatch, capsys):
    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("common.files.os.fsync", full)
    out = tmp_path / "out"
    assert main(["world", "--preset", "tiny", "--out", str(out), "--no-glb"]) == 2
    line = capsys.readouterr().err.strip()
    assert "world.json" in line and "No space left" in line and len(line.splitlines()) == 1
    assert not out.exists()
    keep = tmp_path / "keep"
    (keep / "old").mkdir(parents=True)
    assert main(["world", "--preset", "tiny", "--out", str(keep), "--no-glb"]) == 2
    assert sorted(p.name for p in keep.iterdir()) == ["old"]  # a pre-existing folder keeps what it had


@settings(max_examples=40, deadline=None)
@given(w=st.integers(1, 2**31 - 1), h=st.integers(1, 2**31 - 1))
def test_png_header_limit_property(w, h):
    from common.png import MAX_PNG_PIXELS, MAX_PNG_SIDE, PngError, check_png_bytes

    data = _png(w, h, b"\0" * 2)
    if w <= MAX_PNG_SIDE and h <= MAX_PNG_SIDE and w * h <= MAX_PNG_PIXELS:
        if (w, h) != (1, 1):
            with pytest.raises(PngError, match="image data holds"):
                check_png_bytes(data)
    else:
        with pytest.raises(PngError, match="exceeds the limit"):
            check_png_bytes(data)


@settings(max_examples=30, deadline=None)
@given(nx=st.integers(1, 10**6), ny=st.integers(1, 10**6), hidden=st.integers(1, 10**7))
def test_grid_and_hidden_limit_property(nx, ny, hidden):
    from s3g.gcn import MAX_HIDDEN_CHANNELS, GCNConfig
    from s3g.places import MAX_GRID_CELLS, PlaceGrid

    if nx * ny > MAX_GRID_CELLS:
        with pytest.raises(ValueError, match="exceeds the limit"):
            PlaceGrid(0.0, 1.0, 0.0, 1.0, nx, ny)
    else:
        assert PlaceGrid(0.0, 1.0, 0.0, 1.0, nx, ny).num_classes == nx * ny
    if hidden > MAX_HIDDEN_CHANNELS:
        with pytest.raises(ValueError, match="hidden_channels"):
            GCNConfig(hidden_channels=hidden)


def test_resume_repairs_a_truncated_label(tmp_path, tiny_world):
    from render import CameraSpec, render_dataset

    cam = CameraSpec(width=16, height=16, focal_px=8.0)
    out = tmp_path / "d"
    first = render_dataset(tiny_world, ["SU"], out, camera=cam, step=20.0, workers=1, progress=False)
    label = sorted((out / "labels" / "SU" / "lb3" / "Cam5").glob("*.png"))[0]
    whole = label.read_bytes()
    label.write_bytes(whole[: len(whole) // 2])
    again = render_dataset(tiny_world, ["SU"], out, camera=cam, step=20.0, workers=1, progress=False)
    assert (again.repaired, again.rendered) == (1, 1)
    assert label.read_bytes() == whole and again.content_sha256 == first.content_sha256
