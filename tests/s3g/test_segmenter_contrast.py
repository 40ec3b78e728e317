"""The segmenter's local-contrast input channels: hand-computed values, the net around them, old model folders."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from s3g.segment_eval import confusion, iou_scores
from s3g.segment_train import SegTrainConfig, train_segnet
from s3g.segmenter import SegmenterConfig, SegNet, local_contrast, predict_train_ids
from s3g.segmenter_files import load_segnet, save_segnet

torch.set_num_threads(1)
SIGN, BUILDING, SKY = 7, 2, 10


def test_local_contrast_hand_computed_3x3():
    """One bright pixel in the middle of a dark 3 x 3 image: the centre's window holds all nine, a corner's four."""
    x = torch.zeros(1, 1, 3, 3)
    x[0, 0, 1, 1] = 1.0
    got = local_contrast(x)[0, 0]
    centre = 4 * np.sqrt(1 / 9 - 1 / 81 + 1e-4)  # mean 1/9, mean of squares 1/9
    corner = 4 * np.sqrt(1 / 4 - 1 / 16 + 1e-4)  # 4 pixels inside the image, one of them bright
    edge = 4 * np.sqrt(1 / 6 - 1 / 36 + 1e-4)  # 6 pixels inside
    want = np.array([[corner, edge, corner], [edge, centre, edge], [corner, edge, corner]])
    assert np.allclose(got.numpy(), want, atol=1e-6)


def test_local_contrast_is_the_windowed_standard_deviation_and_mirrors_with_the_image():
    g = torch.Generator().manual_seed(3)
    x = torch.randn(2, 3, 7, 6, generator=g)
    got = local_contrast(x)
    xn = x.numpy()
    for b, c, i, j in [(0, 0, 0, 0), (1, 2, 3, 4), (0, 1, 6, 5), (1, 0, 2, 0)]:
        win = xn[b, c, max(i - 1, 0) : i + 2, max(j - 1, 0) : j + 2]
        assert got[b, c, i, j].item() == pytest.approx(4 * np.sqrt(win.var() + 1e-4), rel=1e-4)
    assert torch.allclose(local_contrast(x.flip(-1)), got.flip(-1), atol=1e-6)
    flat = local_contrast(torch.full((1, 3, 5, 5), 0.7))
    assert torch.allclose(flat, torch.full_like(flat, 0.04), atol=1e-4)  # flat ground: 4 * sqrt(1e-4)


@pytest.mark.parametrize("fold", [1, 2])
def test_the_net_takes_six_channels_per_pixel_fuses_and_round_trips(tmp_path, fold):
    cfg = SegmenterConfig(width=24, height=20, space_to_depth=fold, local_contrast=True)
    with torch.random.fork_rng():
        torch.manual_seed(0)
        net = SegNet(cfg).eval()
    assert net.stem[0].in_channels == net.detail[0].in_channels == 6 * fold * fold
    x = torch.rand(2, 3, 20, 24, generator=torch.Generator().manual_seed(1))
    with torch.inference_mode():
        y, yf = net(x), net.fused()(x)
    assert y.shape == (2, 19, 20, 24)
    assert torch.allclose(y, yf, rtol=1e-4, atol=1e-4 * float(y.abs().max()))
    d = save_segnet(tmp_path / "m", net)
    assert json.loads((d / "config.json").read_text())["model"]["local_contrast"] is True
    loaded, _ = load_segnet(d)
    assert loaded.config.local_contrast
    with torch.inference_mode():
        assert torch.allclose(loaded(x), yf, atol=1e-6)


def test_a_folder_written_before_the_field_loads_rgb_only_and_a_bad_value_is_refused(tmp_path):
    with torch.random.fork_rng():
        torch.manual_seed(0)
        net = SegNet(SegmenterConfig(width=24, height=20))
    d = save_segnet(tmp_path / "old", net)
    c = json.loads((d / "config.json").read_text())
    del c["model"]["local_contrast"]  # as folders were written before the field
    (d / "config.json").write_text(json.dumps(c))
    model, _ = load_segnet(d)
    assert not model.config.local_contrast and model.stem[0].in_channels == 3
    with pytest.raises(ValueError, match="SegmenterConfig.local_contrast: expected true or false"):
        SegmenterConfig(local_contrast=1)


def _flat_signs_on_brick(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Frames whose sign is a flat grey square on a building textured with the same mean grey, under a sky.

    The sign's colour is the building's mean: only its flatness tells it apart.
    """
    rng = np.random.default_rng(seed)
    h, w = 40, 32
    labels = np.full((n, h, w), BUILDING, np.uint8)
    labels[:, :8] = SKY
    rgb = np.empty((n, h, w, 3), np.uint8)
    for k in range(n):
        texture = 128 + 60 * rng.choice([-1, 1], size=(h, w))  # brick: a strong pixel-scale texture around 128
        img = np.repeat(texture[..., None], 3, axis=2)
        img[:8] = (70, 130, 180)
        y, x = rng.integers(10, h - 12), rng.integers(2, w - 12)
        labels[k, y : y + 10, x : x + 10] = SIGN
        img[y : y + 10, x : x + 10] = 128
        rgb[k] = np.clip(img + rng.integers(-4, 5, size=img.shape), 0, 255)
    return rgb, labels


def test_a_local_contrast_net_overfits_flat_signs_on_a_texture_of_their_colour():
    images, labels = _flat_signs_on_brick(8)
    cfg = SegmenterConfig(width=32, height=40, local_contrast=True)
    tc = SegTrainConfig(epochs=40, batch_size=4, lr=2e-2, val_fraction=0.0, jitter=0.1, patch=1.0)
    model, history = train_segnet(images, labels, cfg, tc, seed=0, progress=False)
    assert history[-1]["train_loss"] < history[0]["train_loss"] / 4
    conf = sum(confusion(predict_train_ids(model, im), lab) for im, lab in zip(images, labels, strict=True))
    s = iou_scores(conf)
    assert s["per_class"]["traffic sign"] > 0.8 and s["per_class"]["building"] > 0.9, s
