"""Edge-sampled losses: which positions are edges, what gets drawn, and that share 1 is the every-pixel loss."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest
import torch
from torch import nn

from s3g.segment_loss import fold_labels, lovasz_categories, lovasz_rows, pixel_loss, pixel_rows, row_loss
from s3g.segment_sample import edge_positions, sampled_rows
from s3g.segment_train import SegTrainConfig, train_segnet
from s3g.segmenter import SegmenterConfig, SegNet


def _brute_edges(y: np.ndarray, fold: int, h: int, w: int) -> np.ndarray:
    """Independent form: loop over pixels, test the 4 neighbours inside the image."""
    b, hh, ww = y.shape
    out = np.zeros((b, h, w), bool)
    for k in range(b):
        for i in range(hh):
            for j in range(ww):
                for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                    a, c = i + di, j + dj
                    if 0 <= a < hh and 0 <= c < ww and y[k, a, c] != y[k, i, j]:
                        out[k, i // fold, j // fold] = True
    return out.reshape(-1)


@pytest.mark.parametrize("fold,hw", [(1, (7, 9)), (2, (8, 6)), (2, (7, 9)), (3, (10, 8))])
def test_edge_positions_match_a_pixel_loop(fold, hw):
    g = torch.Generator().manual_seed(fold)
    y = torch.randint(0, 3, (2, *hw), generator=g)
    y[1] = 4  # one flat frame: no edge at all
    y[1, 2:4, 3] = 255  # a void strip is a region like any other
    h, w = -(-hw[0] // fold), -(-hw[1] // fold)
    got = edge_positions(y, fold, (h, w)).numpy()
    assert np.array_equal(got, _brute_edges(y.numpy(), fold, h, w))
    # by hand: the strip's two pixels and their six other neighbours, in the blocks that hold them
    pixels = [(2, 3), (3, 3), (1, 3), (4, 3), (2, 2), (3, 2), (2, 4), (3, 4)]
    assert got.reshape(2, h, w)[1].sum() == len({(i // fold, j // fold) for i, j in pixels})


def _case(fold: int, hw=(10, 12)):
    """A small dilated net with random BatchNorm affines and statistics, an input batch, and its labels."""
    g = torch.Generator().manual_seed(3)
    cfg = SegmenterConfig(
        width=hw[1], height=hw[0], channels=(8, 8, 8, 8), detail_channels=4, space_to_depth=fold, dilation=(2, 2, 2, 2)
    )
    with torch.random.fork_rng():
        torch.manual_seed(3)
        net = SegNet(cfg)
    with torch.no_grad():
        for m in net.modules():
            if isinstance(m, nn.BatchNorm2d):
                for t in (m.weight, m.bias, m.running_mean):
                    t.copy_(torch.randn(t.shape, generator=g))
                m.running_var.copy_(torch.rand(m.running_var.shape, generator=g) + 0.5)
    x = torch.rand(2, 3, *hw, generator=g)
    y = torch.zeros((2, *hw), dtype=torch.int64)
    y[:, 3:6, 4:7] = 5  # one square of class 5 per frame, void in one corner
    y[0, :2, :2] = 255
    return net, x, y


@pytest.mark.parametrize("train", [False, True])
@pytest.mark.parametrize("fold", [1, 2])
def test_share_one_gives_the_every_pixel_rows_losses_and_statistics(fold, train):
    """Share 1: the folded logits' rows; in training mode with the same BatchNorm statistics and running updates."""
    net, x, y = _case(fold)
    net.train(train)
    other = copy.deepcopy(net)
    with torch.no_grad():
        rows, lab = sampled_rows(net, x, y, 1.0, np.random.default_rng(0))
        logits = other.folded_logits(x)
    ref_rows, ref_lab = pixel_rows(logits, y, fold)
    assert torch.equal(lab, ref_lab)
    assert torch.allclose(rows, ref_rows, atol=1e-4)
    for a, b in zip(net.state_dict().values(), other.state_dict().values(), strict=True):
        assert torch.allclose(a.double(), b.double(), atol=1e-5)
    weight = torch.linspace(0.5, 2.0, 19)
    assert float(row_loss(rows, lab, weight, 1.0)) == pytest.approx(float(pixel_loss(logits, y, weight, 1.0, fold)))
    assert float(lovasz_rows(rows, lab)) == pytest.approx(float(lovasz_categories(logits, y, 1, fold)), abs=1e-5)


def test_a_share_keeps_every_edge_and_draws_the_rest_uniformly():
    fold = 2
    net, x, y = _case(fold, hw=(40, 48))
    h, w = 20, 24
    # a trunk whose channel 0 holds each position's index and an identity tail: the rows name their positions
    index = torch.arange(2 * h * w, dtype=torch.float32).reshape(2, h, w)
    net.trunk = lambda _: torch.stack([index] + [index * 0] * (19 * fold * fold - 1), 1)
    net.tail_rows = lambda rows: rows
    edge = edge_positions(y, fold, (h, w)).numpy()
    n, share = edge.size, 0.3
    seen = np.zeros(n)
    full_lab = fold_labels(y, fold, (h, w))
    for seed in range(200):
        rows, lab = sampled_rows(net, x, y, share, np.random.default_rng(seed))
        assert rows.shape == (round(share * n) * fold * fold, 19) and lab.shape == (rows.shape[0],)
        pos = rows[:: fold * fold, 0].long().numpy()
        assert np.all(np.diff(pos) > 0)  # in order, each once
        seen[pos] += 1
        assert torch.equal(lab.reshape(-1, fold * fold), full_lab[pos])
    assert np.all(seen[edge] == 200)  # every edge position, every time
    off = seen[~edge] / 200
    want = (round(share * n) - edge.sum()) / (~edge).sum()
    assert off.mean() == pytest.approx(want, rel=1e-9)  # the draw fills the share exactly
    assert off.min() > want / 3 and off.max() < 1  # and reaches every other position


def test_edges_beyond_the_share_are_all_kept_and_nothing_is_drawn():
    net, x, y = _case(1)
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    with torch.no_grad():
        rows, _ = sampled_rows(net, x, y, 0.01, rng)
    assert rows.shape[0] == int(edge_positions(y, 1, (10, 12)).sum())
    assert rng.bit_generator.state == state


def test_in_training_the_tails_batch_statistics_are_the_drawn_rows():
    """The tail's first BatchNorm moves its running mean by 0.1 times the drawn rows' mean, not the whole map's."""
    net, x, y = _case(2, hw=(40, 48))
    net.train()
    bn = net.fuse[3][1]
    before = bn.running_mean.clone()
    with torch.no_grad():
        t = copy.deepcopy(net).trunk(x).permute(0, 2, 3, 1).reshape(-1, bn.num_features)
        edge = torch.from_numpy(edge_positions(y, 2, (20, 24)).numpy())
        sampled_rows(net, x, y, 0.01, np.random.default_rng(0))  # the edges fill the share: the rows are theirs
    want = 0.9 * before + 0.1 * t[edge].mean(0)
    assert torch.allclose(bn.running_mean, want, atol=1e-5)
    assert not torch.allclose(bn.running_mean, 0.9 * before + 0.1 * t.mean(0), atol=1e-3)
    assert int(bn.num_batches_tracked) == 1


def test_features_are_the_trunk_then_the_tail_row_by_row():
    net, x, _ = _case(2)
    net.eval()
    with torch.no_grad():
        t = net.trunk(x)
        rows = net.tail_rows(t.permute(0, 2, 3, 1).reshape(-1, t.shape[1]))
        ref = net.folded_logits(x)
    assert torch.equal(net.features(x), net.fuse[3][1:](t))
    assert torch.allclose(rows, ref.permute(0, 2, 3, 1).reshape(rows.shape), atol=1e-4)


def test_loss_sample_is_validated():
    for bad in (0.0, -0.5, 1.5, True):
        with pytest.raises(ValueError, match="loss_sample"):
            SegTrainConfig(loss_sample=bad)


def _frames(n=6, h=24, w=20):
    """Frames of flat colours: sky over a building, a pole, road; labels pixel-aligned."""
    images = np.zeros((n, h, w, 3), np.uint8)
    labels = np.zeros((n, h, w), np.uint8)
    for k in range(n):
        x = 4 + (k % 3) * 4
        labels[k, :8], labels[k, 8:16], labels[k, 16:] = 10, 2, 0
        labels[k, 4:18, x : x + 2] = 5
        for t, rgb in ((10, (90, 140, 230)), (2, (150, 60, 50)), (0, (80, 80, 80)), (5, (200, 200, 60))):
            images[k][labels[k] == t] = rgb
    return images, labels


@pytest.mark.parametrize("fold", [1, 2])
def test_training_with_a_loss_sample_learns_and_is_reproducible(fold):
    images, labels = _frames()
    mc = SegmenterConfig(width=20, height=24, channels=(8, 8, 8, 8), detail_channels=8, space_to_depth=fold)
    tc = SegTrainConfig(
        epochs=40, batch_size=3, lr=2e-2, patch=1.0, val_fraction=0.0, jitter_fraction=0.0, lovasz=1.0, loss_sample=0.3
    )
    nets = [train_segnet(images, labels, mc, tc, seed=1, progress=False) for _ in range(2)]
    for a, b in zip(nets[0][0].state_dict().values(), nets[1][0].state_dict().values(), strict=True):
        assert torch.equal(a, b)
    first, last = nets[0][1][0]["train_loss"], nets[0][1][-1]["train_loss"]
    assert last < 0.5 * first
    one = [
        train_segnet(images, labels, mc, dataclasses.replace(tc, epochs=1, loss_sample=r), seed=1, progress=False)
        for r in (0.3, 1.0)
    ]
    assert not torch.equal(one[0][0].head.weight, one[1][0].head.weight)  # the sampled path is the one trained


@pytest.mark.parametrize("stride", [1, 2])
def test_the_sampled_lovasz_term_reads_one_row_in_stride_squared(stride, monkeypatch):
    import s3g.segment_train as st

    seen = []

    def spy(rows, lab):
        seen.append((rows.shape[0], lab.shape[0]))
        return rows.sum() * 0.0

    def rows_spy(model, x, y, share, rng):
        rows, lab = sampled_rows(model, x, y, share, rng)
        seen.append(("all", rows.shape[0]))
        return rows, lab

    monkeypatch.setattr(st, "lovasz_rows", spy)
    monkeypatch.setattr(st, "sampled_rows", rows_spy)
    images, labels = _frames()
    mc = SegmenterConfig(width=20, height=24, channels=(8, 8, 8, 8), detail_channels=8, space_to_depth=2)
    tc = SegTrainConfig(
        epochs=1, batch_size=3, patch=1.0, val_fraction=0.0, lovasz=1.0, lovasz_stride=stride, loss_sample=0.3
    )
    train_segnet(images, labels, mc, tc, seed=0, progress=False)
    assert len(seen) == 4  # two batches: the drawn rows, then the Lovasz term's
    for (tag, p), (n, m) in zip(seen[::2], seen[1::2], strict=True):
        assert tag == "all" and n == m == -(-p // stride**2)
