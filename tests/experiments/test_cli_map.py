"""``s3g map``: export a rendered session, read it back; bad map files exit 2 with one line."""

from __future__ import annotations

import json

import numpy as np
import pytest
from tiny_data import render_tiny

from experiments.cli import main
from s3g.codec import GraphDescriptor
from s3g.graph_dataset import build_graph_dataset
from s3g.maps import load_map


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    return render_tiny(tmp_path_factory.mktemp("map"))


def test_export_info_import(data, tmp_path, capsys) -> None:
    out = tmp_path / "wi.s3gm"
    assert main(["map", "export", "--data", str(data), "--session", "WI", "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out)
    ds = build_graph_dataset(data, "WI", progress=False)
    m = load_map(out)
    assert summary["frames"] == len(ds) == len(m) and summary["bytes"] == out.stat().st_size
    assert [GraphDescriptor.from_graph(it.graph) for it in ds] == list(m.graphs)
    np.testing.assert_array_equal(m.poses[:, [0, 1, 5]], ds.poses[:, [0, 1, 5]])
    assert summary["bytes_per_km"] == pytest.approx(summary["bytes"] / summary["route_km"], rel=1e-3)
    half = tmp_path / "half.s3gm"
    assert main(["map", "export", "--data", str(data), "--session", "WI", "--out", str(half), "--every", "2"]) == 0
    assert json.loads(capsys.readouterr().out)["frames"] == (len(ds) + 1) // 2
    assert main(["map", "info", str(out)]) == 0
    assert json.loads(capsys.readouterr().out)["frames"] == len(ds)
    csv = tmp_path / "wi.csv"
    assert main(["map", "import", str(out), "--out", str(csv)]) == 0
    rows = csv.read_text().splitlines()
    assert rows[0] == "utime,x,y,yaw,codes" and len(rows) == len(ds) + 1
    assert int(rows[1].split(",")[0]) == int(ds.utimes[0])


@pytest.mark.parametrize("blob", [b"", b"NOPE1234567890", b"S3GM\x01\x00\x00\x00\x00\x00\x00"])
def test_bad_map_exits_2(tmp_path, capsys, blob) -> None:
    bad = tmp_path / "bad.s3gm"
    bad.write_bytes(blob)
    assert main(["map", "info", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.s3gm" in err[0]


def test_truncated_export_exits_2(data, tmp_path, capsys) -> None:
    out = tmp_path / "wi.s3gm"
    assert main(["map", "export", "--data", str(data), "--session", "SP", "--out", str(out)]) == 0
    out.write_bytes(out.read_bytes()[:-3])
    capsys.readouterr()
    assert main(["map", "import", str(out), "--out", str(tmp_path / "x.csv")]) == 2
    assert "CRC" in capsys.readouterr().err
