"""Training on a subset of the training split (``train_segnet(train_frames=k)``, ``s3g segment train --frames``)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from s3g.segment_train import SegTrainConfig, evenly_spaced, split_frames, train_segnet
from s3g.segmenter import SegmenterConfig

torch.set_num_threads(1)


@pytest.mark.parametrize(("n", "k"), [(10, 1), (10, 3), (10, 9), (826, 240), (7, 6)])
def test_evenly_spaced_takes_k_distinct_frames_from_first_to_last(n, k):
    idx = evenly_spaced(n, k)
    assert idx.size == k and np.all(np.diff(idx) > 0) and idx[0] == 0
    assert idx[-1] == n - 1 or k == 1  # one frame: the first
    gaps = np.diff(idx)
    assert k < 3 or gaps.max() - gaps.min() <= 1  # even spacing, to rounding


def test_evenly_spaced_all_frames_for_zero_or_too_many():
    assert (
        evenly_spaced(5, 0).tolist() == evenly_spaced(5, 5).tolist() == evenly_spaced(5, 99).tolist() == [0, 1, 2, 3, 4]
    )
    assert evenly_spaced(0, 3).tolist() == []


def _frames(n: int = 11, h: int = 24, w: int = 16) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(3)
    labels = np.full((n, h, w), 10, np.uint8)
    labels[:, h // 2 :] = 0
    for k in range(n):
        labels[k, 2 : h // 2 + 3, rng.integers(2, w - 2)] = 5
    images = np.clip(labels[..., None].astype(np.int16) * 20 + rng.integers(0, 40, (n, h, w, 3)), 0, 255)
    return images.astype(np.uint8), labels


def test_train_frames_is_training_on_those_frames_with_the_same_held_out_block():
    images, labels = _frames()
    mc = SegmenterConfig(width=16, height=24)
    tc = SegTrainConfig(epochs=2, batch_size=2, val_fraction=0.25, val_gap=1, val_every=1)
    sub, hist = train_segnet(images, labels, mc, tc, seed=4, train_frames=4, progress=False)
    tr, va = split_frames(len(images), tc.val_fraction, tc.val_gap)
    keep = tr[evenly_spaced(tr.size, 4)]
    assert keep.size == 4 and not set(keep.tolist()) & set(va.tolist())
    # An independent route to the same net: the four frames alone, no held-out block (scoring draws nothing).
    alone = SegTrainConfig(epochs=2, batch_size=2, val_fraction=0.0)
    ref, _ = train_segnet(images[keep], labels[keep], mc, alone, seed=4, progress=False)
    for (name, a), b in zip(sub.state_dict().items(), ref.state_dict().values(), strict=True):
        assert torch.equal(a, b), name
    assert all("val_miou" in h for h in hist)  # still scored on the held-out block of the full split
    full, _ = train_segnet(images, labels, mc, tc, seed=4, progress=False)
    assert any(
        not torch.equal(a, b) for a, b in zip(full.state_dict().values(), sub.state_dict().values(), strict=True)
    )  # all 6 frames: another net


@pytest.mark.parametrize("bad", [-1, 1.5, True, "3"])
def test_bad_train_frames_is_one_line(bad):
    images, labels = _frames(6)
    with pytest.raises(ValueError, match="train_frames") as e:
        train_segnet(
            images,
            labels,
            SegmenterConfig(width=16, height=24),
            SegTrainConfig(epochs=1),
            seed=0,
            train_frames=bad,
            progress=False,
        )
    assert "\n" not in str(e.value)


def test_load_training_frames_reads_only_the_chosen_frames(tmp_path):
    """``frames=k`` gives the arrays of loading every frame and keeping ``evenly_spaced(N, k)``."""
    import cv2
    from place_sessions import write_session

    from s3g.segment_train import load_training_frames

    labels_dir = write_session(tmp_path, "S1")  # 18 frames
    images_dir = tmp_path / "images" / "S1" / "lb3" / "Cam5"
    images_dir.mkdir(parents=True)
    for p in sorted(labels_dir.glob("*.png")):
        ids = cv2.imread(str(p), cv2.IMREAD_UNCHANGED)
        cv2.imwrite(str(images_dir / p.name), np.stack([ids * 9, ids * 5 + 7, 255 - ids * 11], -1).astype(np.uint8))
    mc = SegmenterConfig(width=40, height=32)
    all_images, all_labels = load_training_frames(tmp_path, "S1", mc, progress=False)
    assert all_images.shape == (18, 32, 40, 3) and all_labels.shape == (18, 32, 40)
    for k in (1, 5, 18, 40):
        images, labels = load_training_frames(tmp_path, "S1", mc, frames=k, progress=False)
        keep = evenly_spaced(18, k)
        assert np.array_equal(images, all_images[keep]) and np.array_equal(labels, all_labels[keep])
    assert len(load_training_frames(tmp_path, "S1", mc, frames=5, progress=False)[0]) == 5
    for bad in (-1, 2.5, True):
        with pytest.raises(ValueError, match="frames must be a non-negative integer"):
            load_training_frames(tmp_path, "S1", mc, frames=bad, progress=False)
