"""Edge-sampled losses: which positions are edges, what gets drawn, and that share 1 is the every-pixel loss."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from torch import nn

from s3g.segment_loss import lovasz_categories, lovasz_rows, pixel_loss, pixel_rows, row_loss
from s3g.segment_sample import edge_positions, sampled_rows
from s3g.segment_train import SegTrainConfig, train_segnet
from s3g.segmenter import SegmenterConfig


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


def _case(fold: int, hw=(10, 12), c: int = 8):
    g = torch.Generator().manual_seed(3)
    h, w = -(-hw[0] // fold), -(-hw[1] // fold)
    feats = torch.randn(2, c, h, w, generator=g).contiguous(memory_format=torch.channels_last)
    head = nn.Conv2d(c, 19 * fold * fold, 1)
    with torch.no_grad():
        head.weight.copy_(torch.randn(head.weight.shape, generator=g))
    y = torch.zeros((2, *hw), dtype=torch.int64)
    y[:, 3:6, 4:7] = 5  # one square of class 5 per frame, void in one corner
    y[0, :2, :2] = 255
    return feats, head, y


@pytest.mark.parametrize("fold", [1, 2])
def test_share_one_gives_the_every_pixel_rows_and_losses(fold):
    feats, head, y = _case(fold)
    head.requires_grad_(False)
    rows, lab = sampled_rows(feats, head, y, fold, 1.0, np.random.default_rng(0))
    ref_rows, ref_lab = pixel_rows(head(feats), y, fold)
    assert torch.equal(lab, ref_lab)
    assert torch.allclose(rows, ref_rows, atol=1e-5)
    weight = torch.linspace(0.5, 2.0, 19)
    assert float(row_loss(rows, lab, weight, 1.0)) == pytest.approx(
        float(pixel_loss(head(feats), y, weight, 1.0, fold))
    )
    assert float(lovasz_rows(rows, lab)) == pytest.approx(float(lovasz_categories(head(feats), y, 1, fold)), abs=1e-6)


def test_a_share_keeps_every_edge_and_draws_the_rest_uniformly():
    fold = 2
    feats, head, y = _case(fold, hw=(40, 48))
    head.requires_grad_(False)
    h, w = 20, 24
    edge = edge_positions(y, fold, (h, w)).numpy()
    n, share = edge.size, 0.3
    seen = np.zeros(n)
    full_rows, full_lab = pixel_rows(head(feats), y, fold)
    for seed in range(200):
        rows, lab = sampled_rows(feats, head, y, fold, share, np.random.default_rng(seed))
        assert rows.shape == (round(share * n) * fold * fold, 19) and lab.shape == (rows.shape[0],)
        # each drawn position's rows are the full rows of that position, in order
        pos = torch.nonzero((full_rows[:: fold * fold, None] == rows[None, :: fold * fold]).all(-1))[:, 0].numpy()
        assert np.all(np.diff(pos) > 0)
        seen[pos] += 1
        assert torch.equal(lab.reshape(-1, fold * fold), full_lab.reshape(-1, fold * fold)[pos])
    assert np.all(seen[edge] == 200)  # every edge position, every time
    off = seen[~edge] / 200
    want = (round(share * n) - edge.sum()) / (~edge).sum()
    assert off.mean() == pytest.approx(want, rel=1e-9)  # the draw fills the share exactly
    assert off.min() > want / 3 and off.max() < 1  # and reaches every other position


def test_edges_beyond_the_share_are_all_kept_and_nothing_is_drawn():
    feats, head, y = _case(1)
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    rows, _ = sampled_rows(feats, head, y, 1, 0.01, rng)
    assert rows.shape[0] == int(edge_positions(y, 1, (10, 12)).sum())
    assert rng.bit_generator.state == state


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
