"""The learned segmenter: scores on hand-computed cases, overfitting, determinism, and its model files."""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json

import numpy as np
import pytest
import torch

import s3g.segment_loss as sl
from common.trainids import CITYSCAPES_PALETTE
from s3g.errors import ModelError
from s3g.segment_eval import category_confusion, confusion, iou_scores, predict_images
from s3g.segment_loss import class_weights, lovasz_categories
from s3g.segment_loss import pixel_loss as _loss
from s3g.segment_train import SegTrainConfig, augment, class_row_counts, split_frames, train_segnet
from s3g.segmenter import (
    SegmenterConfig,
    SegNet,
    _depth_to_space,
    _space_to_depth,
    predict_batch,
    predict_train_ids,
    to_input,
)
from s3g.segmenter_files import load_segnet, save_segnet

torch.set_num_threads(1)

CLASSES = (0, 2, 5, 8, 10, 13)  # road, building, pole, vegetation, sky, car
POLE = 5


def _synthetic(n: int = 8, h: int = 40, w: int = 32, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Frames where each pixel's colour (its class's Cityscapes colour, plus noise) determines its class.

    Each frame has a pole: a 1-pixel-wide vertical line over the sky (a thin class, 2-3 % of the pixels).
    """
    rng = np.random.default_rng(seed)
    labels = np.empty((n, h, w), dtype=np.uint8)
    for k in range(n):
        lab = np.full((h, w), 10, np.uint8)
        lab[h // 2 :] = 0
        for c in (2, 8, 13):
            y, x = rng.integers(0, h - 10), rng.integers(0, w - 10)
            lab[y : y + rng.integers(6, 14), x : x + rng.integers(6, 14)] = c
        lab[2 : h // 2 + 4, rng.integers(2, w - 2)] = POLE
        lab[0, :3] = 255  # void pixels are ignored
        labels[k] = lab
    rgb = CITYSCAPES_PALETTE[labels].astype(np.int16) + rng.integers(-12, 13, size=(*labels.shape, 3))
    return np.clip(rgb, 0, 255).astype(np.uint8), labels


def test_iou_hand_computed_4x4():
    truth = np.array([[0, 0, 2, 2], [0, 0, 2, 2], [8, 8, 8, 8], [255, 255, 10, 10]], np.uint8)
    pred = np.array([[0, 0, 0, 2], [0, 0, 2, 2], [8, 8, 2, 8], [8, 0, 10, 11]], np.uint8)
    s = iou_scores(confusion(pred, truth))
    # road: TP 4, FP 1 (0,2), FN 0 -> 4/5; building: TP 3, FP 1 (2,2), FN 1 -> 3/5
    # vegetation: TP 3, FN 1 -> 3/4; sky: TP 1, FN 1 -> 1/2; person (11): FP 1 -> 0; void pixels left out.
    assert s["per_class"]["road"] == pytest.approx(4 / 5)
    assert s["per_class"]["building"] == pytest.approx(3 / 5)
    assert s["per_class"]["vegetation"] == pytest.approx(3 / 4)
    assert s["per_class"]["sky"] == pytest.approx(1 / 2)
    assert s["per_class"]["person"] == 0.0
    assert s["per_class"]["car"] is None  # in neither: not averaged
    assert s["miou"] == pytest.approx((4 / 5 + 3 / 5 + 3 / 4 + 1 / 2 + 0) / 5)
    assert s["pixels"] == 14 and s["pixel_acc"] == pytest.approx(11 / 14)
    # Categories: road, building, tree, sky, others (person). others: TP 0, FP 1 -> 0.
    assert s["per_category"]["road"] == pytest.approx(4 / 5)
    assert s["per_category"]["others"] == 0.0
    assert s["category_miou"] == pytest.approx((4 / 5 + 3 / 5 + 3 / 4 + 1 / 2 + 0) / 5)


@pytest.mark.parametrize("num_classes", [19, 7, 256])
def test_confusion_of_uint8_labels_is_the_general_count(num_classes):
    """The uint8 fast path against the int64 masks, with void, out-of-range values and every pair present."""
    rng = np.random.default_rng(num_classes)
    truth = rng.integers(0, 256, (37, 41)).astype(np.uint8)
    pred = rng.integers(0, 256, (37, 41)).astype(np.uint8)
    truth[:5], pred[:, :3] = 255, 7
    fast = confusion(pred, truth, num_classes)
    general = confusion(pred.astype(np.int64), truth.astype(np.int64), num_classes)
    assert fast.dtype == general.dtype == np.int64 and fast.shape == (num_classes, num_classes)
    assert np.array_equal(fast, general) and fast.sum() == np.sum((truth < num_classes) & (pred < num_classes))


def test_category_confusion_merges_trainids():
    truth = np.array([0, 1, 6, 7, 13], np.uint8)  # road, sidewalk (road), light, sign (sign), car
    pred = np.array([1, 0, 7, 6, 14], np.uint8)  # confused only within a category
    cat = category_confusion(confusion(pred, truth))
    assert np.array_equal(cat, np.diag(np.diag(cat))) and cat.sum() == 5
    s = iou_scores(confusion(pred, truth))
    assert s["category_miou"] == 1.0 and s["miou"] == 0.0


def test_split_and_augment_keep_labels_aligned():
    tr, va = split_frames(20, 0.2, 2)
    assert va.tolist() == [8, 9, 10, 11] and not set(tr) & set(range(6, 14))
    rgb, lab = _synthetic(1)
    a, b = augment(rgb[0], lab[0], np.random.default_rng(3), SegTrainConfig(jitter=0.0, patch=1.0))
    assert a.shape == rgb[0].shape and b.shape == lab[0].shape and a.dtype == np.uint8
    # No colour jitter: each augmented pixel's colour still names its (augmented) label.
    nearest = np.argmin(
        ((a[..., None, :].astype(int) - CITYSCAPES_PALETTE[list(CLASSES)].astype(int)) ** 2).sum(-1), -1
    )
    keep = (b != 255) & (b != POLE)  # the 1-px pole's colour blurs into its neighbours' under the zoom
    assert (np.array(CLASSES)[nearest][keep] == b[keep]).mean() > 0.97


def test_overfits_a_tiny_set():
    images, labels = _synthetic(8)
    cfg = SegmenterConfig(width=32, height=40)
    # 90 epochs: at 60 the pole's IoU over seeds 0..3 was 0.80..0.97 on one CPU (0.80 at seed 0, on the
    # threshold), at 90 it is 0.91..0.97.
    tc = SegTrainConfig(epochs=90, batch_size=4, lr=2e-2, val_fraction=0.0, jitter=0.1, crop_min=0.8, patch=1.0)
    model, history = train_segnet(images, labels, cfg, tc, seed=0, progress=False)
    assert history[-1]["train_loss"] < history[0]["train_loss"] / 4
    conf = sum(confusion(predict_train_ids(model, im), lab) for im, lab in zip(images, labels, strict=True))
    s = iou_scores(conf)
    assert s["miou"] > 0.9 and s["pixel_acc"] > 0.97, s  # what errs are boundary pixels of small boxes
    assert s["per_class"]["pole"] > 0.8, s  # 1 px wide: lost at half-resolution logits, kept at full resolution
    assert set(np.unique(predict_train_ids(model, images[0]))) <= set(CLASSES)


def _trained(seed: int, tmp_path, name: str, weights: str = "none"):
    images, labels = _synthetic(4, 24, 16)
    cfg = SegmenterConfig(width=16, height=24)
    tc = SegTrainConfig(epochs=2, batch_size=2, val_fraction=0.0, class_weights=weights)
    model, history = train_segnet(images, labels, cfg, tc, seed=seed, progress=False)
    return save_segnet(tmp_path / name, model, {"seed": seed, "history": history})


def test_same_seed_same_weight_bytes(tmp_path):
    before = torch.random.get_rng_state()
    a, b, c = _trained(1, tmp_path, "a"), _trained(1, tmp_path, "b"), _trained(2, tmp_path, "c")
    assert torch.equal(before, torch.random.get_rng_state())  # the caller's RNG is untouched
    assert (a / "model.pt").read_bytes() == (b / "model.pt").read_bytes()
    assert (a / "model.pt").read_bytes() != (c / "model.pt").read_bytes()


def test_class_weights_inverse_sqrt_freq_hand_computed():
    # shares 0.9 / 0.1: sqrt sum = 0.94868 + 0.31623 = 1.26491 -> w = 1/(0.94868*1.26491), 1/(0.31623*1.26491)
    lab = np.array([[2] * 9 + [13], [255] * 10], dtype=np.uint8)
    w = class_weights(lab)
    assert w.shape == (19,) and w.dtype == np.float32
    np.testing.assert_allclose(w[[2, 13]], [5 / 6, 2.5], rtol=1e-6)
    assert float(0.9 * w[2] + 0.1 * w[13]) == pytest.approx(1.0)  # pixel-weighted mean 1
    assert np.all(np.delete(w, [2, 13]) == 1.0)  # absent classes are neutral
    more_void = np.concatenate([lab, np.full((5, 10), 255, np.uint8)])
    np.testing.assert_array_equal(class_weights(more_void), w)  # void pixels do not count
    # shares 0.99 / 0.01: sqrt sum 0.99499 + 0.1; raw rare weight 9.13 stays under 10, clip 5 caps it
    rare, z = np.array([0] * 99 + [5], dtype=np.uint8), 0.99**0.5 + 0.1
    np.testing.assert_allclose(class_weights(rare)[[0, 5]], [1 / (0.99**0.5 * z), 1 / (0.1 * z)], rtol=1e-5)
    np.testing.assert_allclose(class_weights(rare, clip=5.0)[[0, 5]], [1 / (0.99**0.5 * z), 5.0], rtol=1e-5)
    assert class_weights(lab, "none") is None
    with pytest.raises(ValueError, match="no non-void"):
        class_weights(np.full((3, 3), 255, np.uint8))
    with pytest.raises(ValueError, match="mode"):
        class_weights(lab, "inverse-freq")
    with pytest.raises(ValueError, match="class_weights"):
        SegTrainConfig(class_weights="focal")


def test_weighted_loss_is_deterministic_and_changes_training(tmp_path):
    a = _trained(1, tmp_path, "a", "inverse-sqrt-freq")
    b = _trained(1, tmp_path, "b", "inverse-sqrt-freq")
    c = _trained(1, tmp_path, "c")
    assert (a / "model.pt").read_bytes() == (b / "model.pt").read_bytes()
    assert (a / "model.pt").read_bytes() != (c / "model.pt").read_bytes()


def test_save_load_round_trip_and_refusals(tmp_path):
    d = _trained(0, tmp_path, "m")
    model, cfg = load_segnet(d)
    assert cfg["model"]["width"] == 16 and cfg["seed"] == 0 and not model.training
    x = np.random.default_rng(0).integers(0, 256, (24, 16, 3), dtype=np.uint8)
    state = torch.load(io.BytesIO((d / "model.pt").read_bytes()), weights_only=True)
    with torch.random.fork_rng():
        ref = SegNet(model.config)
    ref.load_state_dict(state)
    assert np.array_equal(predict_train_ids(model, x), predict_train_ids(ref.eval(), x))

    w = d / "model.pt"
    good = w.read_bytes()
    w.write_bytes(good[: len(good) // 2])
    with pytest.raises(ModelError, match="checksum") as exc:
        load_segnet(d)
    assert "\n" not in str(exc.value)

    def rewrite(data: bytes, **changes) -> None:
        w.write_bytes(data)
        c = json.loads((d / "config.json").read_text())
        c["weights_sha256"] = hashlib.sha256(data).hexdigest()
        c.update(changes)
        (d / "config.json").write_text(json.dumps(c))

    rewrite(good[: len(good) // 2])
    with pytest.raises(ModelError, match="unreadable weights"):
        load_segnet(d)
    bad = dict(state)
    bad["head.bias"] = torch.full_like(state["head.bias"], float("nan"))
    buf = io.BytesIO()
    torch.save(bad, buf)
    rewrite(buf.getvalue())
    with pytest.raises(ModelError, match="head.bias: NaN"):
        load_segnet(d)
    extra = dict(state, surplus=torch.zeros(1))
    buf = io.BytesIO()
    torch.save(extra, buf)
    rewrite(buf.getvalue())
    with pytest.raises(ModelError, match="do not match"):
        load_segnet(d)
    rewrite(good, colour="blue")
    with pytest.raises(ModelError, match="colour: unknown field"):
        load_segnet(d)
    rewrite(good, colour=None)
    with pytest.raises(ModelError):
        load_segnet(d)
    (d / "config.json").write_text("{not json")
    with pytest.raises(ModelError, match="invalid segmenter config"):
        load_segnet(d)


@pytest.mark.parametrize(
    "field, value", [("space_to_depth", 2.5), ("space_to_depth", 0), ("space_to_depth", True), ("flip_average", "yes")]
)
def test_bad_fold_or_flip_in_a_model_config_is_one_line(tmp_path, field, value):
    d = _trained(0, tmp_path, "m")
    c = json.loads((d / "config.json").read_text())
    c["model"][field] = value
    (d / "config.json").write_text(json.dumps(c))
    with pytest.raises(ModelError, match=f"invalid segmenter config .*{field}") as exc:
        load_segnet(d)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("out_hw", [(40, 32), (7, 5), (80, 64)])
def test_prediction_is_bilinear_logits_then_argmax(out_hw):
    with torch.random.fork_rng():
        torch.manual_seed(0)
        model = SegNet(SegmenterConfig(width=32, height=40)).eval()
    rgb = np.random.default_rng(1).integers(0, 256, (40, 32, 3), dtype=np.uint8)  # at the input size
    x = torch.from_numpy(np.ascontiguousarray(rgb.transpose(2, 0, 1))).float()[None] / 255
    with torch.inference_mode():  # the reference: torch's bilinear resize of the logits
        logits = model(x)
        ref = torch.nn.functional.interpolate(logits, size=out_hw, mode="bilinear").argmax(1)[0]
    pred = predict_train_ids(model, rgb, out_hw)
    assert pred.dtype == np.uint8 and pred.shape == out_hw
    assert (pred == ref.numpy()).mean() > 0.999  # float rounding may flip a near-tie


@pytest.mark.parametrize("wh", [(17, 23), (9, 8), (31, 45)])
def test_logits_at_the_input_size_for_odd_sizes(wh):
    w, h = wh
    with torch.random.fork_rng():
        torch.manual_seed(0)
        model = SegNet(SegmenterConfig(width=w, height=h, detail_channels=4)).eval()
    with torch.inference_mode():
        assert model(torch.rand(2, 3, h, w)).shape == (2, 19, h, w)
    rgb = np.random.default_rng(0).integers(0, 256, (h + 3, w + 5, 3), dtype=np.uint8)  # resized to the input
    assert predict_train_ids(model, rgb).shape == (h + 3, w + 5)
    assert predict_train_ids(model, rgb, (h, w)).shape == (h, w)


def test_older_format_and_bad_detail_channels_are_refused(tmp_path):
    d = _trained(0, tmp_path, "m")
    c = json.loads((d / "config.json").read_text())
    (d / "config.json").write_text(json.dumps(dict(c, format=2)))
    with pytest.raises(ModelError, match="format 2 .*older segmenter format, train it again") as exc:
        load_segnet(d)
    assert "\n" not in str(exc.value)
    c["model"]["detail_channels"] = 0
    (d / "config.json").write_text(json.dumps(c))
    with pytest.raises(ModelError, match="detail_channels"):
        load_segnet(d)


def test_augment_patch_shapes_and_hard_pixel_loss_hand_computed():
    rgb, lab = _synthetic(1, 40, 32)
    a, b = augment(rgb[0], lab[0], np.random.default_rng(0), SegTrainConfig(patch=0.5))
    assert a.shape == (20, 16, 3) and b.shape == (20, 16) and a.dtype == b.dtype == np.uint8
    # Two scored pixels: cross-entropy log 19 (uniform logits) and ~0 (a confident right one); void left out.
    logits = torch.zeros(1, 19, 1, 3)
    logits[0, 4, 0, 1] = 50.0
    y = torch.tensor([[[0, 4, 255]]])
    assert _loss(logits, y, None, 1.0).item() == pytest.approx(np.log(19) / 2, rel=1e-5)
    # plus the mean over the harder half: the uniform pixel alone
    assert _loss(logits, y, None, 0.5).item() == pytest.approx(np.log(19) / 2 + np.log(19), rel=1e-5)
    w = torch.ones(19)
    w[0], w[4] = 3.0, 2.0  # weighted means, as F.cross_entropy's: sum w_i l_i / sum w_i
    assert _loss(logits, y, w, 1.0).item() == pytest.approx(3 * np.log(19) / 5, rel=1e-4)
    assert _loss(logits, y, w, 0.5).item() == pytest.approx(3 * np.log(19) / 5 + np.log(19), rel=1e-4)


def test_class_uniform_windows_find_a_rare_class():
    rgb = np.zeros((40, 32, 3), np.uint8)
    lab = np.zeros((40, 32), np.uint8)
    lab[37, 3] = 5  # one pole pixel near a corner
    lab[:2] = 255  # void is never the drawn class

    def share(cfg: SegTrainConfig) -> float:
        rng = np.random.default_rng(0)
        return np.mean([(augment(rgb, lab, rng, cfg)[1] == 5).any() for _ in range(300)])

    # Two classes present (0 and 5), drawn uniformly: about half the windows are centred on the pole pixel.
    assert 0.4 < share(SegTrainConfig(patch=0.25, crop_min=1.0, class_uniform=1.0)) < 0.6
    assert share(SegTrainConfig(patch=0.25, crop_min=1.0, class_uniform=0.0)) < 0.1  # uniform windows rarely do
    # An all-void frame has no class to draw: the window stays a uniform one.
    assert augment(rgb, np.full_like(lab, 255), np.random.default_rng(1), SegTrainConfig(class_uniform=1.0))[1].shape
    with pytest.raises(ValueError, match="class_uniform"):
        SegTrainConfig(class_uniform=1.5)


def test_class_centred_windows_from_row_counts_are_the_scans():
    """The window found from kept row counts is the one a scan of the frame finds: the k-th pixel, row-major."""
    g = np.random.default_rng(4)
    lab = g.choice(np.array([0, 2, 5, 255], np.uint8), size=(30, 26), p=[0.5, 0.3, 0.05, 0.15])
    rgb = g.integers(0, 256, (30, 26, 3), dtype=np.uint8)
    counts = class_row_counts(lab)
    assert counts.shape == (30, 19) and counts.sum() == int((lab != 255).sum())
    assert np.array_equal(counts[:, 5], (lab == 5).sum(1))
    cfg = SegTrainConfig(patch=0.3, class_uniform=1.0, jitter_fraction=0.0)  # 9 x 8 windows, no jitter
    kept, scanned, ref = np.random.default_rng(9), np.random.default_rng(9), np.random.default_rng(9)
    for _ in range(200):
        a, b = augment(rgb, lab, kept, cfg, counts), augment(rgb, lab, scanned, cfg)
        assert all(np.array_equal(u, v) for u, v in zip(a, b, strict=True))
        # the scan by hand: the same draws, the window's centre on the drawn class's k-th pixel
        ref.uniform(1.0, 1.0), ref.integers(0, 22), ref.integers(0, 19), ref.random()
        c = np.array([0, 2, 5])[int(ref.integers(3))]
        ys, xs = np.nonzero(lab == c)
        k = int(ref.integers(ys.size))
        y0, x0 = int(np.clip(ys[k] - 4, 0, 21)), int(np.clip(xs[k] - 4, 0, 18))
        flip = -1 if ref.random() < 0.5 else 1
        ref.random()  # the jitter draw (none jittered)
        assert np.array_equal(b[1], lab[y0 : y0 + 9, x0 : x0 + 8][:, ::flip])
        assert np.array_equal(b[0], rgb[y0 : y0 + 9, x0 : x0 + 8][:, ::flip])


def test_resize_labels_votes_by_area():
    from s3g.segment_train import resize_labels

    blocks = np.kron(np.array([[0, 5, 255], [10, 2, 5]], np.uint8), np.ones((2, 2), np.uint8))
    assert np.array_equal(resize_labels(blocks, (3, 2)), [[0, 5, 255], [10, 2, 5]])
    thin = np.zeros((4, 4), np.uint8)
    thin[:, 1] = 5  # a one-pixel pole covers half of each left output pixel: a tie, the lower label wins
    assert np.array_equal(resize_labels(thin, (2, 2)), [[0, 0], [0, 0]])
    thin[:3, 0] = 5  # now all 4 input pixels of the top-left output pixel are pole, 3 of 4 of the bottom-left
    assert np.array_equal(resize_labels(thin, (2, 2)), [[5, 0], [5, 0]])
    assert np.array_equal(resize_labels(blocks, (6, 4)), blocks)


@pytest.mark.parametrize("wh", [(32, 40), (17, 23)])
def test_merges_equal_the_concatenate_then_convolve_decoder(wh):
    """The 1x1 convolution applied before each upsampling is the textbook decoder to float rounding."""
    w, h = wh
    with torch.random.fork_rng():
        torch.manual_seed(0)
        model = SegNet(SegmenterConfig(width=w, height=h, detail_channels=4)).eval()
    x = torch.rand(2, 3, h, w)
    up = model._up
    with torch.inference_mode():
        z = (x - model.mean) / model.std
        s0 = model.stem(z)
        s1 = model.enc1(s0)
        s2 = model.enc2(s1)
        y = model.enc3(s2)
        for block, skip in ((model.dec2, s2), (model.dec1, s1), (model.dec0, s0), (model.fuse, model.detail(z))):
            y = block(torch.cat([up(y, skip), skip], 1))
        ref = model.head(y)
        out = model(x)
    assert out.shape == ref.shape == (2, 19, h, w)
    assert torch.allclose(out, ref, atol=1e-4, rtol=1e-4)
    assert out.is_contiguous(memory_format=torch.channels_last)


@pytest.mark.parametrize("n", [9, 10, 17])
def test_upsampling_puts_a_stride_2_pixel_back_on_the_input_pixel_it_was_centred_on(n):
    """A ramp sampled by a stride-2, padding-1 convolution (the centre tap) comes back as the ramp."""
    ramp = torch.arange(n, dtype=torch.float32)
    img = (ramp[:, None] * 100 + ramp[None, :]).view(1, 1, n, n)  # value 100 * row + column
    pick = torch.zeros(1, 1, 3, 3)
    pick[0, 0, 1, 1] = 1.0
    low = torch.nn.functional.conv2d(img, pick, stride=2, padding=1)  # pixel j = input 2 j
    assert low.shape[-1] == -(-n // 2)
    out = SegNet._up(low, img)
    assert out.shape == img.shape
    m = 2 * (low.shape[-1] - 1)  # the last input pixel a low-res pixel sits on
    assert torch.allclose(out[..., : m + 1, : m + 1], img[..., : m + 1, : m + 1], atol=1e-4)
    assert torch.equal(out[..., m + 1 :, :], out[..., m : m + 1, :].expand_as(out[..., m + 1 :, :]))  # repeated


def test_jitter_fraction_leaves_that_share_of_patches_in_their_rendered_colours():
    rgb = np.random.default_rng(0).integers(0, 256, (20, 16, 3), dtype=np.uint8)
    lab = np.zeros((20, 16), np.uint8)

    def unchanged(cfg: SegTrainConfig, n: int = 400) -> float:
        rng = np.random.default_rng(1)
        same = 0
        for _ in range(n):
            img, _ = augment(rgb, lab, rng, cfg)
            same += np.array_equal(img, rgb) or np.array_equal(img, rgb[:, ::-1])
        return same / n

    base = dict(patch=1.0, crop_min=1.0, class_uniform=0.0, jitter=0.3)
    assert unchanged(SegTrainConfig(**base, jitter_fraction=1.0)) == 0.0
    assert unchanged(SegTrainConfig(**base, jitter_fraction=0.0)) == 1.0
    assert 0.4 < unchanged(SegTrainConfig(**base, jitter_fraction=0.5)) < 0.6
    with pytest.raises(ValueError, match="jitter_fraction"):
        SegTrainConfig(jitter_fraction=1.5)


def test_space_to_depth_layout_and_round_trip():
    """Channel ``(i s + j) C + c`` of the folded tensor holds pixel ``(s y + i, s x + j)`` of channel ``c``."""
    x = torch.arange(2 * 3 * 4 * 6, dtype=torch.float32).view(2, 3, 4, 6)
    y = _space_to_depth(x, 2)
    assert y.shape == (2, 12, 2, 3) and y.is_contiguous(memory_format=torch.channels_last)
    for i, j, c, yy, xx in [(0, 0, 0, 0, 0), (1, 0, 2, 1, 2), (0, 1, 1, 0, 1), (1, 1, 0, 1, 0)]:
        assert y[1, (i * 2 + j) * 3 + c, yy, xx] == x[1, c, 2 * yy + i, 2 * xx + j]
    assert torch.equal(_depth_to_space(y, 2), x)
    assert torch.equal(_depth_to_space(_space_to_depth(x[..., :3, :3], 3), 3), x[..., :3, :3])


@pytest.mark.parametrize("wh", [(17, 23), (32, 40)])
def test_space_to_depth_net_has_logits_at_the_input_size_and_sees_each_pixel(wh):
    w, h = wh
    with torch.random.fork_rng():
        torch.manual_seed(0)
        model = SegNet(SegmenterConfig(width=w, height=h, detail_channels=4, space_to_depth=2)).eval()
    x = torch.rand(1, 3, h, w)
    with torch.inference_mode():
        out = model(x)
        x2 = x.clone()
        x2[0, :, 5, 7] = 1.0 - x2[0, :, 5, 7]  # one full-resolution pixel
        diff = (model(x2) - out).abs()[0].sum(0)
    assert out.shape == (1, 19, h, w)
    # Its own logits change, and its 2 x 2 block-mates' differently: the folded net tells them apart.
    assert diff[5, 7] > 0 and not torch.allclose(diff[4:6, 6:8], diff[5, 7].expand(2, 2))


def test_space_to_depth_net_overfits_a_one_pixel_pole_at_full_resolution():
    images, labels = _synthetic(8)
    cfg = SegmenterConfig(width=32, height=40, space_to_depth=2)
    tc = SegTrainConfig(epochs=60, batch_size=4, lr=2e-2, val_fraction=0.0, jitter=0.1, patch=1.0)
    model, _ = train_segnet(images, labels, cfg, tc, seed=0, progress=False)
    conf = sum(confusion(predict_train_ids(model, im), lab) for im, lab in zip(images, labels, strict=True))
    s = iou_scores(conf)
    assert s["pixel_acc"] > 0.97 and s["per_class"]["pole"] > 0.8, s  # the net runs at 16x20, its poles at 1 px


def test_flip_average_is_the_mean_of_the_frame_and_its_mirror():
    rgb = np.random.default_rng(2).integers(0, 256, (40, 32, 3), dtype=np.uint8)
    with torch.random.fork_rng():
        torch.manual_seed(0)
        plain = SegNet(SegmenterConfig(width=16, height=20)).eval()
    with torch.no_grad():
        plain.head.weight.mul_(100.0)  # an untrained net's logits barely vary: make its argmax vary across the frame
    flip = SegNet(SegmenterConfig(width=16, height=20, flip_average=True)).eval()
    flip.load_state_dict(plain.state_dict())
    x = torch.from_numpy(to_input(rgb, plain.config))[None]
    with torch.inference_mode():
        mean = 0.5 * (plain(x) + plain(x.flip(-1)).flip(-1))
        ref = torch.nn.functional.interpolate(mean, size=(40, 32), mode="bilinear").argmax(1)[0].numpy()
    pred = predict_train_ids(flip, rgb)
    assert (pred == ref).mean() > 0.999
    assert (pred != predict_train_ids(plain, rgb)).any()  # the mirror image changes some decisions
    with pytest.raises(ValueError, match="flip_average"):
        SegmenterConfig(flip_average=1)


def test_lovasz_of_hard_predictions_is_one_minus_the_category_miou():
    # 2 x 3 pixels; truth: sky sky pole / road(0) sidewalk(1, road) void; predicted: sky pole pole / road road car.
    y = torch.tensor([[[10, 10, 5], [0, 1, 255]]])
    pred = [10, 5, 5, 0, 0, 13]
    logits = torch.full((1, 19, 2, 3), -60.0)
    for k, t in enumerate(pred):
        logits[0, t, k // 3, k % 3] = 60.0
    # sky: 1 / 2; pole: 1 / 2; road: 2 / 2 (sidewalk is road); void ignored (its car prediction too).
    assert lovasz_categories(logits, y).item() == pytest.approx(1 - (0.5 + 0.5 + 1.0) / 3, abs=1e-6)
    assert lovasz_categories(logits, y, stride=2).item() == pytest.approx(1 - (1.0 + 1.0) / 2, abs=1e-6)  # (0,0), (0,2)


def test_lovasz_left_out_pixels_change_the_loss_by_less_than_eps(monkeypatch):
    g = torch.Generator().manual_seed(0)
    logits = (torch.randn(2, 19, 12, 10, generator=g) * 6).requires_grad_()
    y = torch.randint(0, 19, (2, 12, 10), generator=g)
    y[0, :2] = 255
    kept = lovasz_categories(logits, y)
    kept.backward()
    assert logits.grad.abs().sum() > 0
    eps = sl.LOVASZ_EPS
    monkeypatch.setattr(sl, "LOVASZ_EPS", -1.0)  # every pixel sorted
    full = lovasz_categories(logits, y)
    assert 0 <= (full - kept).item() < eps


@pytest.mark.parametrize("stride", [0, 9, 2.5, True])
def test_lovasz_stride_must_be_an_integer_in_range(stride):
    with pytest.raises(ValueError, match="lovasz_stride: expected an integer in 1..8"):
        SegTrainConfig(lovasz_stride=stride)


def _net_with_stats(config: SegmenterConfig, seed: int = 0) -> SegNet:
    """An untrained net whose BatchNorms have non-trivial running statistics and whose argmax varies."""
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        net = SegNet(config)
        with torch.no_grad():
            for m in net.modules():
                if isinstance(m, torch.nn.BatchNorm2d):
                    m.running_mean.uniform_(-0.2, 0.2)
                    m.running_var.uniform_(0.5, 2.0)
                    m.weight.uniform_(0.5, 1.5)
                    m.bias.uniform_(-0.2, 0.2)
            net.head.weight.mul_(100.0)
    return net.eval()


@pytest.mark.parametrize("fold", [1, 2])
def test_fused_net_is_the_same_function_without_batchnorm(tmp_path, fold):
    net = _net_with_stats(SegmenterConfig(width=24, height=20, space_to_depth=fold))
    fused = net.fused()
    assert fused.is_fused and not net.is_fused
    assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in fused.modules())
    x = torch.rand(2, 3, 20, 24, generator=torch.Generator().manual_seed(1))
    with torch.inference_mode():
        a, b = net(x), fused(x)
    assert torch.allclose(a, b, rtol=1e-4, atol=1e-4 * float(a.abs().max()))
    with pytest.raises(ValueError, match="fused inference copy"):
        save_segnet(tmp_path / "f", fused)
    d = save_segnet(tmp_path / "m", net)
    loaded, _ = load_segnet(d)
    assert loaded.is_fused
    raw, _ = load_segnet(d, fused=False)
    assert not raw.is_fused and all(torch.equal(v, net.state_dict()[k]) for k, v in raw.state_dict().items())


@pytest.mark.parametrize(("fold", "wh"), [(2, (24, 20)), (2, (25, 21)), (1, (24, 20)), (3, (24, 19))])
def test_flip_average_at_the_fold_resolution_is_the_full_resolution_mean(fold, wh):
    """The folded-level mirror (block column and pixel column reversed) gives the full-resolution mean's argmax."""
    w, h = wh
    images, labels = _synthetic(4, h, w)
    cfg = SegmenterConfig(width=w, height=h, space_to_depth=fold, flip_average=True)
    tc = SegTrainConfig(epochs=3, batch_size=2, lr=2e-2, val_fraction=0.0, patch=1.0)
    net = train_segnet(images, labels, cfg, tc, seed=0, progress=False)[0].fused()
    x = torch.from_numpy(to_input(images[0], net.config))[None]
    with torch.inference_mode():
        mean = 0.5 * (net(x) + net(x.flip(-1)).flip(-1))
    ref = mean[0].argmax(0).numpy()
    pred = predict_train_ids(net, images[0])
    assert pred.shape == (h, w) and pred.dtype == np.uint8
    assert (pred == ref).mean() > 0.999  # the sums are the same numbers; only an exact tie could differ
    net.config = dataclasses.replace(net.config, flip_average=False)
    assert len(np.unique(pred)) > 2 and (pred != predict_train_ids(net, images[0])).any()  # not a trivial frame


@pytest.mark.parametrize("stride", [1, 2])
def test_lovasz_value_and_gradient_match_an_autograd_sort(monkeypatch, stride):
    monkeypatch.setattr(sl, "LOVASZ_EPS", -1.0)  # every pixel sorted, as the reference does
    g = torch.Generator().manual_seed(stride)
    logits = (3 * torch.randn(3, 19, 14, 10, generator=g)).contiguous(memory_format=torch.channels_last)
    y = torch.randint(0, 19, (3, 14, 10), generator=g)
    y[0, :4] = 255
    grads = []
    for fn in (lovasz_categories, sl.lovasz_float_sort):
        x = logits.clone().requires_grad_()
        v = fn(x, y, stride)
        v.backward()
        grads.append((v.item(), x.grad))
    assert grads[0][0] == pytest.approx(grads[1][0], abs=1e-6)
    assert torch.allclose(grads[0][1], grads[1][1], atol=1e-7)


def test_validation_every_k_epochs_leaves_the_weights_alone():
    images, labels = _synthetic(4, 20, 16)
    cfg = SegmenterConfig(width=16, height=20)
    nets = {}
    for every in (1, 3):
        tc = SegTrainConfig(epochs=4, batch_size=2, val_fraction=0.25, val_gap=0, val_every=every, patch=1.0)
        net, hist = train_segnet(images, labels, cfg, tc, seed=0, progress=False)
        nets[every] = net
        assert [h["epoch"] for h in hist if "val_miou" in h] == ([1, 2, 3, 4] if every == 1 else [3, 4])
    assert all(torch.equal(v, nets[3].state_dict()[k]) for k, v in nets[1].state_dict().items())
    with pytest.raises(ValueError, match="val_every: expected an integer"):
        SegTrainConfig(val_every=0)


def _margin(net: SegNet, rgb: np.ndarray) -> np.ndarray:
    """Per pixel of the frame at the input size: the gap between its top two flip-averaged logits."""
    x = torch.from_numpy(to_input(rgb, net.config))[None]
    with torch.inference_mode():
        y = net(x)
        if net.config.flip_average:
            y = 0.5 * (y + net(x.flip(-1)).flip(-1))
    top = y[0].topk(2, dim=0).values
    return (top[0] - top[1]).numpy()


@pytest.mark.parametrize(
    ("fold", "flip", "wh", "out_hw"),
    [(1, False, (24, 20), (40, 48)), (2, True, (24, 20), None), (2, True, (33, 29), None), (2, False, (24, 20), None)],
)
def test_a_batch_predicts_what_each_frame_predicts_alone(fold, flip, wh, out_hw):
    w, h = wh
    images, labels = _synthetic(6, h, w, seed=2)
    cfg = SegmenterConfig(width=w, height=h, space_to_depth=fold, flip_average=flip)
    tc = SegTrainConfig(epochs=3, batch_size=2, lr=2e-2, val_fraction=0.0, patch=1.0)
    net = train_segnet(images, labels, cfg, tc, seed=0, progress=False)[0].fused()
    rgbs = list(images)
    batch = predict_batch(net, rgbs, out_hw)
    assert batch.dtype == np.uint8 and batch.shape == (6, *(out_hw or (h, w)))
    for rgb, ids in zip(rgbs, batch, strict=True):
        alone = predict_train_ids(net, rgb, out_hw)
        assert len(np.unique(alone)) >= 2  # not a trivial frame
        if out_hw is None:  # at the input size: only a near-tie of the top two logits may differ
            assert np.all((ids == alone) | (_margin(net, rgb) < 1e-4))
        else:
            assert (ids == alone).mean() > 0.999
    with pytest.raises(ValueError, match="no frames"):
        predict_batch(net, [])
    with pytest.raises(ValueError, match="different sizes"):
        predict_batch(net, [rgbs[0], rgbs[1][:-1]])
    with pytest.raises(ValueError, match="uint8 RGB"):
        predict_batch(net, [rgbs[0].astype(np.float32)])


def test_predict_images_keeps_order_and_tags_across_sizes_and_batches():
    images, labels = _synthetic(8, 20, 24, seed=3)
    cfg = SegmenterConfig(width=24, height=20, space_to_depth=2, flip_average=True)
    tc = SegTrainConfig(epochs=3, batch_size=2, lr=2e-2, val_fraction=0.0, patch=1.0)
    net = train_segnet(images, labels, cfg, tc, seed=0, progress=False)[0].fused()
    small = [2, 6]  # frames cut to another size, which the net resizes to its input
    items = [(im[:15, :18].copy(), (15, 18), k) if k in small else (im, (20, 24), k) for k, im in enumerate(images)]
    for batch in (1, 3, 8):
        got = list(predict_images(net, iter(items), batch=batch))
        assert [t for t, _ in got] == list(range(len(items)))
        for (rgb, hw, _), (_, ids) in zip(items, got, strict=True):
            assert ids.shape == hw and (ids == predict_train_ids(net, rgb, hw)).mean() > 0.999
    assert list(predict_images(net, iter([]))) == []
    with pytest.raises(ValueError, match="batch must be >= 1"):
        list(predict_images(net, iter(items), batch=0))
