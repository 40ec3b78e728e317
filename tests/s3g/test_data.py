"""s3g.data through a real DataLoader with 2 worker processes, and SceneGraph.to_pyg under PyG's Batch."""

from __future__ import annotations

import pickle

import cv2
import numpy as np
import pytest
import torch
from torch.utils.data import DataLoader

from s3g.data import FrameDataset, TorchGraphDataset, collate_frames, collate_graphs
from s3g.graph import build_scene_graph
from s3g.graph_dataset import build_graph_dataset

N, H, W = 6, 80, 64


def _labels(k: int) -> np.ndarray:
    img = np.full((H, W), 10, dtype=np.uint8)  # sky
    img[48:, :] = 0  # road
    img[20 + k : 48, : 20 + 4 * k] = 2  # a building that grows with k
    img[30:48, 50:54] = 5  # pole
    return img


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    """A 6-frame session "S" with RGB, labels, depth (all but the last frame) and ground truth."""
    root = tmp_path_factory.mktemp("data")
    sub = "S/lb3/Cam5"
    for kind in ("images", "labels", "depth"):
        (root / kind / sub).mkdir(parents=True)
    rows = []
    for k in range(N):
        t = 1_000_000 * (k + 1)
        lab = _labels(k)
        cv2.imwrite(str(root / "labels" / sub / f"{t}.png"), lab)
        bgr = np.zeros((H, W, 3), np.uint8)
        bgr[..., 0], bgr[..., 2] = k, 200  # blue = k, red = 200
        cv2.imwrite(str(root / "images" / sub / f"{t}.png"), bgr)
        if k < N - 1:
            cv2.imwrite(str(root / "depth" / sub / f"{t}.png"), np.full((H, W), 1000 * (k + 1), np.uint16))
        rows.append(f"{t},{10.0 * k},{-2.0 * k},0,0,0,{0.1 * k}")
    (root / "ground_truth").mkdir()
    (root / "ground_truth" / "groundtruth_S.csv").write_text("\n".join(rows) + "\n")
    return root


def test_frame_dataset_items_hold_what_is_on_disk(root):
    ds = FrameDataset(root, "S")
    assert len(ds) == N
    it = ds[2]
    assert it["utime"] == 3_000_000
    assert it["pose"].tolist() == [20.0, -4.0, 0.0, 0.0, 0.0, pytest.approx(0.2)]
    assert it["labels"].dtype == torch.uint8 and torch.equal(it["labels"], torch.from_numpy(_labels(2)))
    assert it["rgb"].shape == (3, H, W) and it["rgb"][:, 0, 0].tolist() == [200, 0, 2]  # RGB, not BGR
    assert it["depth"].dtype == torch.float32 and float(it["depth"][5, 5]) == 3.0  # metres
    assert ds[N - 1]["depth"] is None
    # Poses x 0..50, y -10..0 on the default 10x10 grid: frame k is in cell (2k, 10 - 2k), clipped to 9.
    assert [ds[k]["place_class"] for k in range(N)] == [9, 28, 46, 64, 82, 90]
    with pytest.raises(IndexError, match="out of range"):
        ds[N]
    pickle.loads(pickle.dumps(ds))  # what a worker process receives


def test_frame_loader_with_two_workers(root):
    ds = FrameDataset(root, "S")
    loader = DataLoader(ds, batch_size=2, num_workers=2, collate_fn=collate_frames)
    batches = list(loader)
    assert len(batches) == 3
    b0 = batches[0]
    assert b0["labels"].shape == (2, H, W) and b0["rgb"].shape == (2, 3, H, W)
    assert b0["utime"].tolist() == [1_000_000, 2_000_000]
    assert b0["depth"][:, 0, 0].tolist() == [1.0, 2.0]
    assert batches[2]["depth"] is None  # the last frame has none
    assert torch.cat([b["place_class"] for b in batches]).tolist() == [9, 28, 46, 64, 82, 90]
    with pytest.raises(ValueError, match="empty batch"):
        collate_frames([])


def test_directed_edges_reverse_codes():
    g = build_scene_graph(_labels(3), merge=False)
    ei, ea = g.directed_edges()
    e = g.num_edges
    assert e > 0 and ei.shape == (2, 2 * e) and ea.shape == (2 * e,)
    assert np.array_equal(ei[:, :e], g.edge_index) and np.array_equal(ea[:e], g.edge_attr)
    assert np.array_equal(ei[:, e:], g.edge_index[::-1])
    for (s, t), code in zip(ei.T, ea, strict=True):  # the formula with i = source, j = target
        a, c = g.area, g.centroid
        assert code == (a[s] > a[t]) + 2 * (c[s, 1] < c[t, 1]) + 4 * (c[s, 0] < c[t, 0])
    # Hand case: sky (0) above road (1), equal areas and cx -> i<j code 2, reversed code 0 (ties).
    img = np.full((4, 6), 10, np.uint8)
    img[2:] = 0
    ei2, ea2 = build_scene_graph(img, merge=False).directed_edges()
    assert ei2.tolist() == [[0, 1], [1, 0]] and ea2.tolist() == [2, 0]


def test_graph_loader_with_two_workers(root, tmp_path):
    graphs = build_graph_dataset(root, "S", merge=False, cache_dir=tmp_path, progress=False)
    ds = TorchGraphDataset(graphs)
    loader = DataLoader(ds, batch_size=4, num_workers=2, collate_fn=collate_graphs)
    batches = list(loader)
    assert [int(b["y"].shape[0]) for b in batches] == [4, 2]
    b = batches[0]
    sizes = [graphs[k].graph.num_nodes for k in range(4)]
    assert b["ptr"].tolist() == np.concatenate([[0], np.cumsum(sizes)]).tolist()
    assert b["batch"].tolist() == sum(([k] * n for k, n in enumerate(sizes)), [])
    assert int(b["edge_index"].shape[1]) == 2 * sum(graphs[k].graph.num_edges for k in range(4))
    # Each edge stays inside its own graph.
    assert torch.equal(b["batch"][b["edge_index"][0]], b["batch"][b["edge_index"][1]])
    assert b["x"].tolist() == np.concatenate([graphs[k].graph.code for k in range(4)]).tolist()
    assert b["regions"].shape == (4, 3, 7)


def test_to_pyg_batch():
    pytest.importorskip("torch_geometric")
    from torch_geometric.data import Batch
    from torch_geometric.utils import is_undirected

    gs = [build_scene_graph(_labels(k), merge=False) for k in (0, 4)]
    datas = [g.to_pyg() for g in gs]
    assert datas[0].num_nodes == gs[0].num_nodes
    assert is_undirected(datas[0].edge_index)  # both directions (the codes differ per direction)
    batch = Batch.from_data_list(datas)
    assert batch.num_graphs == 2
    assert int(batch.edge_index.shape[1]) == 2 * (gs[0].num_edges + gs[1].num_edges)
    assert batch.batch.tolist() == [0] * gs[0].num_nodes + [1] * gs[1].num_nodes
    assert batch.edge_attr.tolist() == np.concatenate([g.directed_edges()[1] for g in gs]).tolist()
