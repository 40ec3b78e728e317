"""``s3g segment train/apply/eval`` on a tiny render."""

from __future__ import annotations

import json
from dataclasses import replace

import cv2
import numpy as np
import pytest
import torch
from tiny_data import SIZE, render_tiny

from experiments.cli import main
from s3g.datasets import load_session
from s3g.label_io import read_label_png
from s3g.labels import to_categories
from s3g.segment_eval import confusion, iou_scores, read_rgb
from s3g.segmenter import CONTEXT_DILATION, predict_train_ids
from s3g.segmenter_files import load_segnet

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    base = tmp_path_factory.mktemp("segment")
    data = render_tiny(base)
    model = base / "seg"
    argv = ["segment", "train", "--data", str(data), "--session", "WI", "--out", str(model), "--size", "40x52"]
    assert main(argv + ["--epochs", "2", "--batch", "4", "--threads", "1", "--no-progress"]) == 0
    return base, data, model


def _apply(model, data, sessions: str, out) -> None:
    """``s3g segment apply`` of ``sessions`` into ``out``; it must succeed."""
    assert (
        main(["segment", "apply", "--model", str(model), "--data", str(data), "--session", sessions, "--out", str(out)])
        == 0
    )


def test_train_writes_model_and_record(trained):
    _, _, model = trained
    cfg = json.loads((model / "config.json").read_text())
    assert cfg["model"]["width"] == SIZE[0] and cfg["model"]["height"] == SIZE[1]
    assert [h["epoch"] for h in cfg["history"]] == [1, 2] and cfg["seed"] == 0
    # the command's recipe: folded 2 x 2, the flip average, the Lovasz term on every second pixel
    assert cfg["model"]["space_to_depth"] == 2 and cfg["model"]["flip_average"] is True
    assert cfg["model"]["dilation"] == list(CONTEXT_DILATION) == [2, 2, 2, 4]  # the decoder's context
    assert cfg["hyperparameters"]["lovasz"] == 2.0 and cfg["hyperparameters"]["lovasz_stride"] == 2
    assert cfg["hyperparameters"]["loss_sample"] == 0.25  # the losses at the label edges and a draw of the rest
    assert cfg["train"]["session"] == "WI" and cfg["train"]["train_frames"] + cfg["train"]["val_frames"] > 0


def test_frames_trains_on_that_many_frames_outside_the_same_held_out_block(trained, tmp_path, capsys):
    _, data, model = trained
    full = json.loads((model / "config.json").read_text())["train"]
    argv = ["segment", "train", "--data", str(data), "--session", "WI", "--out", str(tmp_path / "m"), "--frames", "2"]
    assert main(argv + ["--size", "40x52", "--epochs", "1", "--batch", "2", "--threads", "1", "--no-progress"]) == 0
    assert "2 of " in capsys.readouterr().out
    sub = json.loads((tmp_path / "m" / "config.json").read_text())["train"]
    assert full["train_frames"] > 2 and sub["train_frames"] == 2
    assert sub["val_frames"] == full["val_frames"] and sub["frames"] == full["frames"]


def test_loss_sample_one_reads_every_pixel_and_trains_another_net(trained, tmp_path):
    _, data, model = trained
    out = tmp_path / "m"
    argv = ["segment", "train", "--data", str(data), "--session", "WI", "--out", str(out), "--loss-sample", "1"]
    assert main(argv + ["--size", "40x52", "--epochs", "2", "--batch", "4", "--threads", "1", "--no-progress"]) == 0
    assert json.loads((out / "config.json").read_text())["hyperparameters"]["loss_sample"] == 1.0
    assert not torch.equal(load_segnet(out)[0].head.weight, load_segnet(model)[0].head.weight)


def test_local_contrast_trains_a_net_that_apply_reads_back(trained, tmp_path):
    _, data, model = trained
    assert json.loads((model / "config.json").read_text())["model"]["local_contrast"] is False  # off by default
    out = tmp_path / "m"
    argv = ["segment", "train", "--data", str(data), "--session", "WI", "--out", str(out), "--local-contrast"]
    assert main(argv + ["--size", "40x52", "--epochs", "1", "--batch", "4", "--threads", "1", "--no-progress"]) == 0
    assert json.loads((out / "config.json").read_text())["model"]["local_contrast"] is True
    net, _ = load_segnet(out)
    assert net.config.local_contrast and net.stem[0].in_channels == 24  # 6 channels a pixel, folded 2 x 2
    labels = tmp_path / "labels"
    argv = ["segment", "apply", "--model", str(out), "--data", str(data), "--session", "SP", "--out", str(labels)]
    assert main(argv + ["--threads", "1", "--no-progress"]) == 0
    written = sorted((labels / "SP").rglob("*.png"))
    assert [p.stem for p in written] == [f.image_path.stem for f in load_session(data, "SP").frames]
    assert read_label_png(written[0]).shape == read_label_png(load_session(data, "SP").frames[0].label_path).shape


def test_apply_mirrors_images(trained):
    base, data, model = trained
    out = base / "LABELS"
    argv = ["segment", "apply", "--model", str(model), "--data", str(data), "--session", "SP", "--out", str(out)]
    assert main(argv + ["--no-progress"]) == 0
    images = sorted(p.relative_to(data / "images").with_suffix(".png") for p in (data / "images").rglob("*.png"))
    written = sorted(p.relative_to(out) for p in out.rglob("*.png"))
    assert written == [p for p in images if p.parts[0] == "SP"] and written
    for rel in written:
        pred, truth = read_label_png(out / rel), read_label_png(data / "labels" / rel)
        assert pred.dtype == np.uint8 and pred.shape == truth.shape
        assert set(np.unique(pred).tolist()) <= set(range(19)) | {255}
    sess = load_session(data, "SP", labels_root=out)  # the folder serves as labels_root
    assert len(sess) == len(written)


def test_eval_matches_applied_labels(trained, capsys):
    base, data, model = trained
    out, report = base / "LABELS2", base / "report"
    _apply(model, data, "WI,SP", out)
    capsys.readouterr()
    argv = ["segment", "eval", "--model", str(model), "--data", str(data), "--sessions", "WI,SP", "--out", str(report)]
    assert main(argv + ["--no-progress"]) == 0
    printed = capsys.readouterr().out
    rec = json.loads((report / "segmentation.json").read_text())
    for s in ("WI", "SP"):
        conf = sum(
            confusion(read_label_png(f.label_path), read_label_png(data / "labels" / f.label_path.relative_to(out)))
            for f in load_session(data, s, labels_root=out)
        )
        expect = iou_scores(conf)
        assert rec["sessions"][s]["miou"] == pytest.approx(expect["miou"])
        assert rec["sessions"][s]["category_miou"] == pytest.approx(expect["category_miou"])
        assert (report / f"confusion_{s}.png").read_bytes()[:4] == b"\x89PNG"
        assert f"| {s} | {expect['miou']:.3f} |" in printed
    assert "| WI |" in (report / "segmentation.md").read_text()


def test_no_flip_average_predicts_from_the_frame_alone(trained, capsys):
    base, data, model = trained
    argv = ["segment", "apply", "--model", str(model), "--data", str(data), "--session", "SP", "--no-progress"]
    assert main(argv + ["--out", str(base / "FLIP")]) == 0
    assert main(argv + ["--out", str(base / "PLAIN"), "--no-flip-average"]) == 0
    net, _ = load_segnet(model)
    plain = load_segnet(model)[0]
    plain.config = replace(plain.config, flip_average=False)
    frames = load_session(data, "SP")
    for f in frames:
        rel = f.label_path.relative_to(data / "labels")
        hw = read_label_png(f.label_path).shape
        for folder, m in (("FLIP", net), ("PLAIN", plain)):
            # apply runs batches of frames: the same trainIds as one at a time, up to a near-tie's float rounding
            agree = read_label_png(base / folder / rel) == predict_train_ids(m, read_rgb(f.image_path), hw)
            assert agree.mean() > 0.999
    # the two differ somewhere, or the flag would be untested
    assert any(
        not np.array_equal(read_label_png(base / "FLIP" / r), read_label_png(base / "PLAIN" / r))
        for r in (f.label_path.relative_to(data / "labels") for f in frames)
    )
    report = base / "report-plain"
    argv = ["segment", "eval", "--model", str(model), "--data", str(data), "--sessions", "SP", "--out", str(report)]
    assert main(argv + ["--no-progress", "--no-flip-average"]) == 0
    assert json.loads((report / "segmentation.json").read_text())["flip_average"] is False


def test_eval_overlays_show_each_stretchs_frame_with_the_most_category_errors(trained, capsys):
    base, data, model = trained
    labels, report = base / "LABELS3", base / "report-overlays"
    _apply(model, data, "WI", labels)
    argv = ["segment", "eval", "--model", str(model), "--data", str(data), "--sessions", "WI", "--out", str(report)]
    assert main(argv + ["--no-progress", "--overlays", "2"]) == 0
    capsys.readouterr()
    # independently: each applied frame's pixels whose category differs from the truth's (void truth left out)
    counts = []
    for f in load_session(data, "WI", labels_root=labels):
        pred, truth = read_label_png(f.label_path), read_label_png(data / "labels" / f.label_path.relative_to(labels))
        known = truth != 255
        counts.append((-int((known & (to_categories(pred) != to_categories(truth))).sum()), f.image_path.stem))
    half = [sorted(counts[i] for i in range(len(counts)) if i * 2 // len(counts) == j)[0] for j in (0, 1)]
    worst = sorted(half)  # the worst frame of each half of the session (the earlier one on a tie), worst first
    listed = json.loads((report / "segmentation.json").read_text())["overlays"]["WI"]
    assert [(-r["wrong_category_pixels"], r["utime"]) for r in listed] == worst
    h, w = read_label_png(load_session(data, "WI").frames[0].label_path).shape
    png = cv2.imread(str(report / "errors_WI.png"))
    assert png.shape == (18 + 2 * (18 + h), 4 * w, 3)  # a header, then a caption and four panels per frame
    assert not (report / "errors_SP.png").exists()
    assert main(argv[:-1] + [str(base / "report-none"), "--no-progress", "--overlays", "0"]) == 0
    assert not list((base / "report-none").glob("errors_*.png"))
    assert json.loads((base / "report-none" / "segmentation.json").read_text())["overlays"] == {}


@pytest.mark.parametrize(
    "extra",
    [
        ["apply", "--session", "NOPE", "--out", "{base}/x"],
        ["eval", "--sessions", "WI,WI"],
        ["eval", "--sessions", "NOPE"],
        ["eval", "--sessions", "WI", "--overlays", "-1", "--out", "{base}/y"],
        ["eval", "--sessions", "WI", "--overlays", "33", "--out", "{base}/y"],
    ],
)
def test_bad_input_one_line(trained, capsys, extra):
    base, data, model = trained
    argv = ["segment", extra[0], "--model", str(model), "--data", str(data), *[a.format(base=base) for a in extra[1:]]]
    assert main(argv + ["--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("s3g segment: error:") and "\n" not in err


def test_corrupt_model_and_bad_train_args(trained, tmp_path, capsys):
    _, data, model = trained
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "config.json").write_text((model / "config.json").read_text())
    (bad / "model.pt").write_bytes((model / "model.pt").read_bytes()[:100])
    assert main(["segment", "eval", "--model", str(bad), "--data", str(data), "--sessions", "WI"]) == 2
    assert "checksum" in capsys.readouterr().err
    argv = ["segment", "train", "--data", str(data), "--session", "WI", "--out", str(tmp_path / "m"), "--epochs", "0"]
    assert main(argv) == 2
    assert "--epochs" in capsys.readouterr().err and not (tmp_path / "m").exists()
    for flag, value in (
        ("--class-uniform", "1.5"),
        ("--patch", "0"),
        ("--hard-fraction", "2"),
        ("--jitter", "1"),
        ("--jitter-fraction", "-0.1"),
        ("--space-to-depth", "0"),
        ("--space-to-depth", "5"),
        ("--lovasz", "-1"),
        ("--val-every", "0"),
        ("--loss-sample", "0"),
        ("--loss-sample", "1.5"),
        ("--frames", "-1"),
        ("--dilation", "0,1,1,1"),
        ("--dilation", "2,2,2"),
        ("--dilation", "2,x,2,2"),
    ):
        assert main(argv[:-2] + [flag, value]) == 2
        err = capsys.readouterr().err
        assert flag in err and value in err and len(err.strip().splitlines()) == 1 and not (tmp_path / "m").exists()
