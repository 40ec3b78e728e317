"""The losses on a fold-s net's folded logits equal the losses on the unfolded logits (value and gradient)."""

from __future__ import annotations

import pytest
import torch

from s3g import segment_loss as sl
from s3g.segment_loss import lovasz_categories, pixel_loss, pixel_rows
from s3g.segmenter import _depth_to_space


def _case(seed: int, fold: int, hw: tuple[int, int]):
    """Random folded logits ``(B, s s 19, ceil(H / s), ceil(W / s))``, channels-last, and labels ``(B, H, W)``."""
    g = torch.Generator().manual_seed(seed)
    h, w = -(-hw[0] // fold), -(-hw[1] // fold)
    folded = (3 * torch.randn(2, fold * fold * 19, h, w, generator=g)).contiguous(memory_format=torch.channels_last)
    y = torch.randint(0, 19, (2, *hw), generator=g)
    y[0, :2] = 255
    return folded, y


def _unfolded(folded: torch.Tensor, fold: int, hw: tuple[int, int]) -> torch.Tensor:
    """The net's :meth:`~s3g.segmenter.SegNet.forward`: the unfold, cropped to the input's size."""
    return _depth_to_space(folded, fold)[..., : hw[0], : hw[1]]


def test_pixel_rows_pair_each_logit_row_with_its_pixel():
    fold, (hh, ww) = 2, (5, 7)  # odd sides: the last row and column of blocks are half padding
    folded, y = _case(0, fold, (hh, ww))
    rows, labels = pixel_rows(folded, y, fold=fold)
    full = _unfolded(folded, fold, (hh, ww))
    h, w = 3, 4
    assert rows.shape == (2 * h * w * fold * fold, 19)
    for b in range(2):
        for yy in range(fold * h):
            for xx in range(fold * w):
                k = (((b * h + yy // fold) * w + xx // fold) * fold + yy % fold) * fold + xx % fold
                if yy < hh and xx < ww:
                    assert torch.equal(rows[k], full[b, :, yy, xx]) and labels[k] == y[b, yy, xx]
                else:
                    assert labels[k] == 255  # padding


@pytest.mark.parametrize("fold", [2, 3])
@pytest.mark.parametrize("hw", [(12, 10), (11, 9)])
@pytest.mark.parametrize("hard", [1.0, 0.3])
def test_pixel_loss_on_folded_logits_matches_the_unfolded(fold, hw, hard):
    folded, y = _case(fold, fold, hw)
    weight = torch.linspace(0.5, 3.0, 19)
    out = []
    for unfold in (False, True):
        x = folded.clone().requires_grad_()
        v = pixel_loss(_unfolded(x, fold, hw), y, weight, hard) if unfold else pixel_loss(x, y, weight, hard, fold)
        v.backward()
        out.append((v.item(), x.grad))
    assert out[0][0] == pytest.approx(out[1][0], rel=1e-6)
    assert torch.allclose(out[0][1], out[1][1], atol=1e-7)


@pytest.mark.parametrize("fold,stride", [(2, 1), (2, 2), (2, 3), (2, 4), (3, 2)])
def test_lovasz_on_folded_logits_matches_the_unfolded(monkeypatch, fold, stride):
    monkeypatch.setattr(sl, "LOVASZ_EPS", -1.0)  # every pixel sorted: no cut-off that depends on the order
    hw = (13, 10)
    folded, y = _case(10 * fold + stride, fold, hw)
    out = []
    for unfold in (False, True):
        x = folded.clone().requires_grad_()
        v = lovasz_categories(_unfolded(x, fold, hw), y, stride) if unfold else lovasz_categories(x, y, stride, fold)
        v.backward()
        out.append((v.item(), x.grad))
    assert out[0][0] == pytest.approx(out[1][0], abs=1e-6)
    assert torch.allclose(out[0][1], out[1][1], atol=1e-7)
    assert out[0][1].abs().sum() > 0


def test_fold_one_rows_are_the_plain_view():
    g = torch.Generator().manual_seed(1)
    logits = torch.randn(2, 19, 6, 4, generator=g).contiguous(memory_format=torch.channels_last)
    y = torch.randint(0, 19, (2, 6, 4), generator=g)
    rows, labels = pixel_rows(logits, y, 1, 2)
    assert torch.equal(rows, logits[..., ::2, ::2].permute(0, 2, 3, 1).reshape(-1, 19))
    assert torch.equal(labels, y[..., ::2, ::2].reshape(-1))
