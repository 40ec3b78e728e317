"""The segmenter's dilated decoder: its convolution and gradients, its config, and old model folders."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from torch import nn

from s3g.errors import ModelError
from s3g.segment_ops import _DilatedDepthwise, _DilatedDepthwiseFn, kernel_gradient
from s3g.segment_train import SegTrainConfig, train_segnet
from s3g.segmenter import CONTEXT_DILATION, SegmenterConfig, SegNet
from s3g.segmenter_files import load_segnet, save_segnet

torch.set_num_threads(1)


@pytest.mark.parametrize("d", [2, 3, 4])
@pytest.mark.parametrize("hw", [(13, 11), (5, 7), (3, 2)])
def test_dilated_depthwise_is_torchs_dilated_convolution_with_the_same_gradients(d, hw):
    """Value and gradients (input, kernel, bias) equal ``nn.Conv2d(dilation=d)``'s, sizes below ``d`` included."""
    g = torch.Generator().manual_seed(d)
    conv = _DilatedDepthwise(6, d)
    ref = nn.Conv2d(6, 6, 3, 1, d, dilation=d, groups=6, bias=True)
    with torch.no_grad():
        conv.weight.copy_(torch.randn(conv.weight.shape, generator=g))
        ref.weight.copy_(conv.weight)
    conv.bias = nn.Parameter(torch.randn(6, generator=g))
    with torch.no_grad():
        ref.bias.copy_(conv.bias)
    x = torch.randn(2, 6, *hw, generator=g).contiguous(memory_format=torch.channels_last).requires_grad_()
    gy = torch.randn(2, 6, *hw, generator=g)
    ours = conv(x)
    theirs = ref(x)
    assert ours.shape == theirs.shape == (2, 6, *hw)
    assert torch.allclose(ours, theirs, atol=1e-5)
    a = torch.autograd.grad(ours, (x, conv.weight, conv.bias), gy)
    b = torch.autograd.grad(theirs, (x, ref.weight, ref.bias), gy)
    for u, v in zip(a, b, strict=True):
        assert torch.allclose(u, v, rtol=1e-5, atol=1e-4)


def test_dilated_depthwise_gradient_passes_gradcheck():
    x = torch.randn(1, 3, 6, 5, dtype=torch.double, requires_grad=True)
    w = torch.randn(3, 1, 3, 3, dtype=torch.double, requires_grad=True)
    b = torch.randn(3, dtype=torch.double, requires_grad=True)
    assert torch.autograd.gradcheck(lambda x, w, b: _DilatedDepthwiseFn.apply(x, w, b, 2), (x, w, b))


def test_the_decoder_blocks_take_the_configured_dilation_and_the_rest_stays_undilated():
    net = SegNet(SegmenterConfig(width=24, height=20, dilation=(2, 3, 4, 5)))
    for block, d in (("dec2", 2), ("dec1", 3), ("dec0", 4), ("fuse", 5)):
        dw = getattr(net, block)[3][0]
        assert isinstance(dw, _DilatedDepthwise) and dw.dilation == (d, d) and dw.padding == (d, d)
    others = [m for n, m in net.named_modules() if isinstance(m, nn.Conv2d) and not n.startswith(("dec", "fuse"))]
    assert others and all(m.dilation == (1, 1) for m in others)
    plain = SegNet(SegmenterConfig(width=24, height=20))
    assert not any(isinstance(m, _DilatedDepthwise) for m in plain.modules())
    # the same parameters, so a dilated net's state dict has the undilated net's keys and shapes
    assert {k: v.shape for k, v in net.state_dict().items()} == {k: v.shape for k, v in plain.state_dict().items()}


@pytest.mark.parametrize("bad", [(1, 1, 1), (0, 1, 1, 1), (1, 1, 1, 17), ("2", 2, 2, 2), (True, 1, 1, 1), 2])
def test_bad_dilation_is_one_line(bad):
    with pytest.raises(ValueError, match="SegmenterConfig.dilation: expected 4 integers in 1..16"):
        SegmenterConfig(dilation=bad)


def _tiny(dilation, seed=0):
    rng = np.random.default_rng(seed)
    labels = np.where(np.arange(20)[:, None] < 10, 10, 0).astype(np.uint8).repeat(24, 1)[None].repeat(4, 0)
    labels[:, 3:15, 11] = 5
    images = np.clip(rng.integers(0, 40, (*labels.shape, 3)) + labels[..., None] * 20, 0, 255).astype(np.uint8)
    cfg = SegmenterConfig(width=24, height=20, space_to_depth=2, dilation=dilation)
    tc = SegTrainConfig(epochs=2, batch_size=2, val_fraction=0.0, patch=1.0)
    return train_segnet(images, labels, cfg, tc, seed=seed, progress=False)[0]


def test_dilated_net_trains_deterministically_fuses_and_round_trips(tmp_path):
    a, b = _tiny(CONTEXT_DILATION), _tiny(CONTEXT_DILATION)
    assert all(torch.equal(v, b.state_dict()[k]) for k, v in a.state_dict().items())
    x = torch.rand(2, 3, 20, 24, generator=torch.Generator().manual_seed(1))
    with torch.inference_mode():
        ya, yf = a(x), a.fused()(x)
    assert torch.allclose(ya, yf, rtol=1e-4, atol=1e-4 * float(ya.abs().max()))
    d = save_segnet(tmp_path / "m", a)
    assert json.loads((d / "config.json").read_text())["model"]["dilation"] == list(CONTEXT_DILATION)
    loaded, _ = load_segnet(d)
    assert loaded.config.dilation == CONTEXT_DILATION
    with torch.inference_mode():
        assert torch.allclose(loaded(x), yf, atol=1e-6)


def test_a_folder_written_before_the_field_loads_undilated_and_a_bad_one_is_refused(tmp_path):
    d = save_segnet(tmp_path / "old", _tiny((1, 1, 1, 1)))
    c = json.loads((d / "config.json").read_text())
    del c["model"]["dilation"]  # as folders were written before the field
    (d / "config.json").write_text(json.dumps(c))
    model, _ = load_segnet(d)
    assert model.config.dilation == (1, 1, 1, 1)
    c["model"]["dilation"] = [2, 2, 0, 2]
    (d / "config.json").write_text(json.dumps(c))
    with pytest.raises(ModelError, match="invalid segmenter config .*dilation") as exc:
        load_segnet(d)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("n", [1, 3, 8])
def test_kernel_gradient_is_the_sum_of_shifted_products_whatever_the_thread_count(n):
    """Each tap against a float64 sum of shifted products; the same bytes on 1, 2 or 4 threads."""
    g = torch.Generator().manual_seed(n)
    x = torch.randn(n, 5, 9, 7, generator=g).contiguous(memory_format=torch.channels_last)
    gy = torch.randn(n, 5, 9, 7, generator=g)
    d = 3
    xp = torch.nn.functional.pad(x.double(), (d, d, d, d))
    taps = [xp[:, :, d * i : d * i + 9, d * j : d * j + 7] for i in range(3) for j in range(3)]
    want = torch.stack([(t * gy.double()).sum((0, 2, 3)) for t in taps], 1).reshape(5, 3, 3)
    before = torch.get_num_threads()
    try:
        got = []
        for t in (1, 2, 4):
            torch.set_num_threads(t)
            got.append(kernel_gradient(x, gy, d))
    finally:
        torch.set_num_threads(before)
    assert got[0].dtype == torch.float64 and got[0].shape == (5, 3, 3)
    assert torch.allclose(got[0], want, rtol=1e-6, atol=1e-6)
    assert all(torch.equal(got[0], v) for v in got[1:])
