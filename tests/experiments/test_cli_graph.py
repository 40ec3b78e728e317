"""``s3g graph``: JSON output, overlay, and every bad-input case of the issue."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from experiments.cli import main
from experiments.report.overlay import draw_overlay, write_png
from s3g.graph import build_scene_graph
from s3g.labels import CATEGORY_PALETTE

ROOT = Path(__file__).resolve().parents[2]


def _png(path: Path, img: np.ndarray) -> Path:
    ok, buf = cv2.imencode(".png", img)
    assert ok
    path.write_bytes(buf.tobytes())
    return path


def test_prints_graph_and_overlay(tmp_path, capsys, frame_train_ids_path, frame_train_ids) -> None:
    out = tmp_path / "ov.png"
    assert main(["graph", str(frame_train_ids_path), "--overlay", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    doc = json.loads(captured.out)
    assert captured.out.count("\n") == 1
    assert set(doc) == {"width", "height", "nodes", "edges", "bits"}
    g = build_scene_graph(frame_train_ids)
    assert (doc["width"], doc["height"]) == (256, 128)
    assert [n["code"] for n in doc["nodes"]] == g.code.tolist()
    assert set(doc["nodes"][0]) == {"code", "category", "bearing", "range", "area", "centroid"}
    assert doc["nodes"][0]["category"] in ("sky", "building", "tree")
    assert doc["edges"] == [[i, j, a] for (i, j), a in zip(g.edge_index.T.tolist(), g.edge_attr.tolist(), strict=True)]
    assert doc["bits"]["fixed"]["nodes"] == 8 * g.num_nodes
    assert doc["bits"]["entropy"]["total"] < doc["bits"]["fixed"]["total"]
    ov = cv2.imread(str(out), cv2.IMREAD_COLOR)
    assert ov.shape == (128, 256, 3)
    assert not list(tmp_path.glob(".*.tmp"))


def test_modes(capsys, frame_train_ids_path, frame_label_ids_path) -> None:
    counts = {}
    for flags in ([], ["--no-merge"], ["--absorb"]):
        assert main(["graph", str(frame_train_ids_path), *flags]) == 0
        counts[tuple(flags)] = len(json.loads(capsys.readouterr().out)["nodes"])
    assert counts[("--no-merge",)] > counts[()]
    assert main(["graph", str(frame_label_ids_path), "--labelids"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert abs(len(doc["nodes"]) - counts[()]) <= 3  # same frame, labelIds mapped


def _bad_files(tmp_path: Path, frame_train_ids_path: Path, frame_rgb_path: Path) -> dict[str, Path]:
    data = frame_train_ids_path.read_bytes()
    cut = tmp_path / "truncated.png"
    cut.write_bytes(data[: len(data) // 2])
    corrupt = bytearray(data)
    corrupt[100] ^= 0x55
    (tmp_path / "corrupt.png").write_bytes(bytes(corrupt))
    return {
        "missing": tmp_path / "missing.png",
        "truncated": cut,
        "corrupt": tmp_path / "corrupt.png",
        "rgb": frame_rgb_path,
        "unknown labels": _png(tmp_path / "unknown.png", np.full((8, 8), 77, np.uint8)),
        "wrong dtype (16-bit)": _png(tmp_path / "u16.png", np.zeros((8, 8), np.uint16)),
    }


@pytest.mark.parametrize("case", ["missing", "truncated", "corrupt", "rgb", "unknown labels", "wrong dtype (16-bit)"])
def test_bad_input_in_process(case, tmp_path, capsys, frame_train_ids_path, frame_rgb_path) -> None:
    path = _bad_files(tmp_path, frame_train_ids_path, frame_rgb_path)[case]
    out = tmp_path / "ov.png"
    assert main(["graph", str(path), "--overlay", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("s3g graph: error: ") and str(path) in lines[0]
    assert not out.exists() and not list(tmp_path.glob(".ov.png*"))


def test_overlay_folder_missing(capsys, frame_train_ids_path, tmp_path) -> None:
    assert main(["graph", str(frame_train_ids_path), "--overlay", str(tmp_path / "no" / "ov.png")]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and len(captured.err.splitlines()) == 1


def test_all_void_is_valid(tmp_path, capsys) -> None:
    path = _png(tmp_path / "void.png", np.full((16, 16), 255, np.uint8))
    assert main(["graph", str(path), "--overlay", str(tmp_path / "o.png")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["nodes"] == [] and doc["edges"] == []
    assert (tmp_path / "o.png").exists()


def test_subprocess_no_traceback(tmp_path, frame_train_ids_path) -> None:
    exe = ROOT / ".venv" / "bin" / "s3g"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "experiments.cli"]
    cut = tmp_path / "cut.png"
    cut.write_bytes(frame_train_ids_path.read_bytes()[:700])
    res = subprocess.run(
        [*cmd, "graph", str(cut), "--overlay", str(tmp_path / "o.png")], capture_output=True, text=True, timeout=60
    )
    assert res.returncode == 2
    assert res.stdout == ""
    assert "Traceback" not in res.stderr and len(res.stderr.splitlines()) == 1
    assert not (tmp_path / "o.png").exists()


def test_draw_overlay_and_write_png(tmp_path, frame_train_ids) -> None:
    g = build_scene_graph(frame_train_ids)
    rgb = draw_overlay(frame_train_ids, g)
    assert rgb.shape == (128, 256, 3) and rgb.dtype == np.uint8
    x, y = np.round(g.centroid[0]).astype(int)
    assert rgb[y, x].tolist() == CATEGORY_PALETTE[g.category[0]].tolist()  # node disc in its colour
    void = frame_train_ids == 255
    far = cv2.erode(void.astype(np.uint8), np.ones((15, 15), np.uint8)).astype(bool)
    assert (rgb[far] == 0).all()  # void stays black away from the drawing
    write_png(tmp_path / "a.png", rgb)
    back = cv2.cvtColor(cv2.imread(str(tmp_path / "a.png")), cv2.COLOR_BGR2RGB)
    np.testing.assert_array_equal(back, rgb)
    with pytest.raises(ValueError, match="uint8"):
        write_png(tmp_path / "b.png", rgb.astype(np.float32))
