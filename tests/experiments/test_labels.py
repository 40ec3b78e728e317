"""Label sources: ``ExperimentConfig.labels``, the learned segmenter stage and the label folders it writes."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from common.seeds import derive_seed
from experiments.run.config import ConfigError, ExperimentConfig, load_config
from experiments.run.labels import LabelSource, parse_labels, prepare_labels
from experiments.run.pipeline import Pipeline
from experiments.run.source import DataSource, render_world
from experiments.stress.segnoise import SegNoise, apply_segnoise
from s3g.datasets import CAMERA_SUBDIR
from s3g.label_io import read_label_png
from tests.experiments.stress_small import SMALL


def test_parse_labels_values():
    assert parse_labels("gt") == LabelSource("gt")
    assert parse_labels("learned") == LabelSource("learned")
    assert parse_labels("segnoise:0.4") == LabelSource("segnoise", severity=0.4)
    assert parse_labels("segnoise:severe").name == "segnoise:1"
    assert parse_labels("user:my_pkg.seg:run") == LabelSource("user", spec="my_pkg.seg:run")
    assert parse_labels("user:models/seg.pt").spec == "models/seg.pt"


@pytest.mark.parametrize(
    "value, msg",
    [
        ("truth", "unknown label source"),
        ("segnoise:1.5", "must be in [0, 1]"),
        ("segnoise:loud", "expected segnoise:<severity>"),
        ("segnoise", "expected segnoise:<severity>"),
        ("learned:x", "takes no argument"),
        ("user:", "expected user:"),
        (3, "expects str"),
    ],
)
def test_bad_labels_name_the_field_and_value(value, msg):
    with pytest.raises(ConfigError) as ei:
        ExperimentConfig.from_dict({"labels": value}, source="cfg.json")
    text = str(ei.value)
    assert text.startswith("cfg.json: labels") and msg in text and "\n" not in text


def test_labels_in_config_files_and_dict(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text('preset = "quick"\nlabels = "segnoise:mild"\n[segment]\nepochs = 3\n')
    cfg = load_config(p)
    assert cfg.labels == "segnoise:mild" and cfg.segment.epochs == 3
    d = cfg.to_dict()
    assert d["labels"] == "segnoise:mild" and d["segment"]["epochs"] == 3
    assert ExperimentConfig().labels == "gt"
    # The label source is part of the config hash; a stage keyed on other fields ignores it.
    assert cfg.stage_key() != cfg.replace(labels="gt").stage_key()
    assert cfg.stage_key("render_size") == cfg.replace(labels="gt").stage_key("render_size")
    with pytest.raises(ConfigError, match="segment.lr"):
        cfg.replace(**{"segment.lr": -1.0})


def test_segment_input_half_by_default_fold_is_the_segment_commands_net(tmp_path):
    from experiments.cli.segment import DEFAULT_SPACE_TO_DEPTH
    from experiments.run.labels import segmenter_configs

    half, _ = segmenter_configs(ExperimentConfig())
    assert (half.width, half.height, half.space_to_depth, half.flip_average) == (154, 202, 1, False)
    assert "segment_input" not in ExperimentConfig().to_dict()  # configs written before the field: unchanged
    p = tmp_path / "c.toml"
    p.write_text('segment_input = "fold"\nrender_size = [160, 120]\n[segment]\nlovasz = 1.0\nlovasz_stride = 2\n')
    cfg = load_config(p)
    fold, tc = segmenter_configs(cfg)
    assert (fold.width, fold.height, fold.flip_average) == (160, 120, True)
    assert fold.space_to_depth == DEFAULT_SPACE_TO_DEPTH and (tc.lovasz, tc.lovasz_stride) == (1.0, 2)
    assert cfg.to_dict()["segment_input"] == "fold" and cfg.stage_key() != cfg.replace(segment_input="half").stage_key()
    for bad in ({"segment_input": "full"}, {"segment_input": "fold", "render_size": [5000, 400]}):
        with pytest.raises(ConfigError, match="^cfg.json: segment_input"):
            ExperimentConfig.from_dict(bad, source="cfg.json")


def test_segment_local_contrast_reaches_the_learned_sources_net_and_is_validated(tmp_path):
    from experiments.run.labels import segmenter_configs

    plain = ExperimentConfig()
    assert "segment_local_contrast" not in plain.to_dict()  # configs written before the field: unchanged
    assert not segmenter_configs(plain)[0].local_contrast
    p = tmp_path / "c.toml"
    p.write_text('segment_local_contrast = true\nsegment_input = "fold"\n')
    cfg = load_config(p)
    mc = segmenter_configs(cfg)[0]
    assert mc.local_contrast and mc.space_to_depth == 2 and cfg.to_dict()["segment_local_contrast"] is True
    assert segmenter_configs(cfg.replace(segment_input="half"))[0].local_contrast
    assert cfg.stage_key() != cfg.replace(segment_local_contrast=False).stage_key()
    for bad in (1, "true", None):
        with pytest.raises(ConfigError, match="^cfg.json: segment_local_contrast") as exc:
            ExperimentConfig.from_dict({"segment_local_contrast": bad}, source="cfg.json")
        assert "\n" not in str(exc.value)


def test_segment_loss_sample_reaches_the_learned_sources_training_and_is_validated(tmp_path):
    from experiments.run.labels import segmenter_configs

    plain = ExperimentConfig()
    assert "loss_sample" not in plain.to_dict()["segment"]  # every pixel: configs written before the field
    assert segmenter_configs(plain)[1].loss_sample == 1.0
    p = tmp_path / "c.toml"
    p.write_text("[segment]\nloss_sample = 0.25\n")
    cfg = load_config(p)
    assert segmenter_configs(cfg)[1].loss_sample == 0.25 and cfg.to_dict()["segment"]["loss_sample"] == 0.25
    assert ExperimentConfig.from_dict(cfg.to_dict()) == cfg
    assert cfg.stage_key() != plain.stage_key()
    for bad in (0, 1.5, True):
        with pytest.raises(ConfigError, match="^cfg.json: segment.loss_sample") as exc:
            ExperimentConfig.from_dict({"segment": {"loss_sample": bad}}, source="cfg.json")
        assert "\n" not in str(exc.value)


def test_segment_dilation_reaches_the_learned_sources_net_and_is_validated(tmp_path):
    from experiments.cli.segment import _dilation
    from experiments.run.labels import segmenter_configs
    from s3g.segmenter import CONTEXT_DILATION

    for cfg in (ExperimentConfig(), ExperimentConfig().replace(segment_input="fold")):
        assert segmenter_configs(cfg)[0].dilation == CONTEXT_DILATION == _dilation("2,2,2,4")
    p = tmp_path / "c.toml"
    p.write_text("segment_dilation = [1, 1, 1, 1]\n")
    cfg = load_config(p)
    assert segmenter_configs(cfg)[0].dilation == (1, 1, 1, 1) and cfg.to_dict()["segment_dilation"] == [1, 1, 1, 1]
    assert cfg.stage_key() != ExperimentConfig().stage_key()  # the learned source's cache follows the net
    for bad in ([1, 1, 1], [0, 2, 2, 2], [2, 2, 2, 17], "2,2,2,4"):
        with pytest.raises(ConfigError, match="^cfg.json: segment_dilation") as exc:
            ExperimentConfig.from_dict({"segment_dilation": bad}, source="cfg.json")
        assert "\n" not in str(exc.value)


# --------------------------------------------------------------------------- label folders on a small render
@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """(config, cache folder, clean data source) of the shared small stress world."""
    d = {k: v for k, v in SMALL.items() if k != "preset"}
    cfg = ExperimentConfig.preset("quick").replace(**d, workers=1, **{"segment.epochs": 3})
    cache = tmp_path_factory.mktemp("labels-cache")
    _, root, _ = render_world(cfg, Pipeline(cache, progress=False))
    return cfg, cache, DataSource("synthetic", root, None, {s: s for s in cfg.sessions})


def _stems(folder):
    return sorted(p.stem for p in folder.iterdir())


def test_learned_labels_train_once_mirror_images_and_are_trainids(small):
    cfg, cache, src = small
    cfg = cfg.replace(labels="learned")
    pipe = Pipeline(cache, progress=False)
    out, rec = prepare_labels(cfg, pipe, src)
    assert rec["labels"] == "learned" and out.root == src.root and out.labels_root != src.labels_root
    assert pipe.cache_hits == [] and "segmenter" in pipe.timings  # trained here
    for s in cfg.sessions:
        images = src.root / "images" / s / CAMERA_SUBDIR
        labels = out.labels_root / s / CAMERA_SUBDIR
        assert _stems(labels) == _stems(images) and len(_stems(labels)) > 5
        gt_shape = read_label_png(next((src.root / "labels" / s / CAMERA_SUBDIR).glob("*.png"))).shape
        for png in sorted(labels.glob("*.png"))[:5]:
            ids = cv2.imread(str(png), cv2.IMREAD_UNCHANGED)
            assert ids.dtype == np.uint8 and ids.shape == gt_shape
            assert set(np.unique(ids)) <= set(range(19)) | {255}
    stamps = {p: p.stat().st_mtime_ns for p in out.labels_root.rglob("*.png")}
    # A second run in a new process-like pipeline: the segmenter is a cache hit, no label is rewritten.
    pipe2 = Pipeline(cache, progress=False)
    out2, rec2 = prepare_labels(cfg, pipe2, src)
    assert rec2 == rec and out2.labels_root == out.labels_root
    assert [h.split("/")[0] for h in pipe2.cache_hits] == ["segmenter"]
    assert {p: p.stat().st_mtime_ns for p in out.labels_root.rglob("*.png")} == stamps
    # A changed training setting retrains (a new key) and relabels into another folder.
    pipe3 = Pipeline(cache, progress=False)
    out3, rec3 = prepare_labels(cfg.replace(**{"segment.epochs": 2}), pipe3, src)
    assert rec3["segmenter"] != rec["segmenter"] and pipe3.cache_hits == []
    assert out3.labels_root != out.labels_root


def test_learned_labels_on_worker_processes_are_the_in_process_bytes(small, monkeypatch):
    """Runs of a few frames on 2 spawned workers write what one process writes, and what the model predicts."""
    import experiments.run.labels as labels
    from s3g.segment_eval import read_rgb
    from s3g.segmenter import predict_train_ids
    from s3g.segmenter_files import load_segnet

    cfg, cache, src = small
    cfg = cfg.replace(labels="learned")
    serial, _ = prepare_labels(cfg, Pipeline(cache, progress=False), src)  # workers = 1: in this process
    root = serial.labels_root
    want = {p.relative_to(root): p.read_bytes() for p in sorted(root.rglob("*.png"))}
    frames = {s: len(list((src.root / "images" / s / CAMERA_SUBDIR).iterdir())) for s in cfg.sessions}
    monkeypatch.setattr(labels, "LABEL_PARALLEL_FRAMES", 1)
    monkeypatch.setattr(labels, "LABEL_CHUNK", 10)  # several runs per session, the last one short
    assert all(n > 20 and n % 10 for n in frames.values()), frames
    for stamp in (root / ".done").iterdir():
        stamp.unlink()
    import experiments.run.jobs as jobs

    seen, parallel_map = [], jobs.parallel_map

    def spy(fn, items, workers):
        seen.append((workers, sorted({job[2] for job in items}), len(items)))
        return parallel_map(fn, items, workers)

    monkeypatch.setattr(jobs, "parallel_map", spy)
    pipe = Pipeline(cache, progress=False)
    par, _ = prepare_labels(cfg.replace(workers=2), pipe, src)
    assert seen == [(2, [labels.LABEL_THREADS], sum(-(-n // 10) for n in frames.values()))]
    assert par.labels_root == root and [h.split("/")[0] for h in pipe.cache_hits] == ["segmenter"]
    got = {p.relative_to(root): p.read_bytes() for p in sorted(root.rglob("*.png"))}
    assert got.keys() == want.keys() and sum(frames.values()) == len(got)
    assert [k for k in want if got[k] != want[k]] == []
    assert sorted(p.name for p in (root / ".done").iterdir()) == sorted(cfg.sessions)
    # The bytes are the model's own prediction at the ground truth's resolution.
    model = load_segnet(labels.train_segmenter(cfg, Pipeline(cache, progress=False), src))[0]  # a cache hit
    session = sorted(cfg.sessions)[0]
    image = sorted((src.root / "images" / session / CAMERA_SUBDIR).iterdir())[5]
    png = root / session / CAMERA_SUBDIR / f"{image.stem}.png"
    hw = read_label_png(src.root / "labels" / session / CAMERA_SUBDIR / png.name).shape
    assert np.array_equal(read_label_png(png), predict_train_ids(model, read_rgb(image), hw))


def test_a_corrupt_image_on_a_labelling_worker_is_one_error_naming_it(small, monkeypatch, tmp_path):
    import hashlib
    import shutil

    import experiments.run.labels as labels
    from s3g.errors import ImageError

    cfg, cache, src = small
    root = tmp_path / "data"
    shutil.copytree(src.root, root)
    session = sorted(cfg.sessions)[0]
    bad = sorted((root / "images" / session / CAMERA_SUBDIR).iterdir())[7]
    bad.write_bytes(b"not a png")
    monkeypatch.setattr(labels, "LABEL_PARALLEL_FRAMES", 1)
    pipe = Pipeline(cache, progress=False)
    copy = DataSource("synthetic", root, None, src.sessions)
    model_dir = labels.train_segmenter(cfg.replace(labels="learned"), pipe, copy)  # trained on the copy's EX
    with pytest.raises(ImageError, match=f"^{bad}: not a readable image$"):
        prepare_labels(cfg.replace(labels="learned", workers=2), pipe, copy)
    key = hashlib.sha256(f"learned|{model_dir.name}|{root.resolve()}".encode()).hexdigest()[:16]
    out = pipe.entry("labels", key)
    assert (out / session / CAMERA_SUBDIR).is_dir()  # the copy's label folder, started
    assert not (out / ".done").exists()  # and no session marked done: a rerun labels them all again


def test_folded_nets_labels_run_in_this_process_on_the_segmenter_threads(small, monkeypatch):
    import experiments.run.jobs as jobs
    import experiments.run.labels as labels

    cfg, cache, src = small
    cfg = cfg.replace(labels="learned", segment_input="fold", workers=2)
    monkeypatch.setattr(labels, "LABEL_PARALLEL_FRAMES", 1)
    seen, parallel_map = [], jobs.parallel_map

    def spy(fn, items, workers):
        seen.append((workers, sorted({job[2] for job in items})))
        return parallel_map(fn, items, workers)

    monkeypatch.setattr(jobs, "parallel_map", spy)
    out, _ = prepare_labels(cfg, Pipeline(cache, progress=False), src)
    assert seen == [(1, [labels.SEGMENTER_THREADS])]
    assert all(len(list((out.labels_root / s / CAMERA_SUBDIR).glob("*.png"))) > 20 for s in cfg.sessions)


def test_gt_source_is_the_dataset_itself(small):
    cfg, cache, src = small
    out, rec = prepare_labels(cfg, Pipeline(cache, progress=False), src)
    assert out is src and rec == {"labels": "gt"}


def test_segnoise_source_is_the_segnoise_model_per_frame(small):
    cfg, cache, src = small
    zero, _ = prepare_labels(cfg.replace(labels="segnoise:0"), Pipeline(cache, progress=False), src)
    noisy, rec = prepare_labels(cfg.replace(labels="segnoise:0.5"), Pipeline(cache, progress=False), src)
    assert rec == {"labels": "segnoise:0.5"}
    gt_dir = src.root / "labels" / "AU" / CAMERA_SUBDIR
    frames = sorted(gt_dir.glob("*.png"))
    for png in frames:  # severity 0 is the identity
        assert np.array_equal(read_label_png(zero.labels_root / "AU" / CAMERA_SUBDIR / png.name), read_label_png(png))
    # An independent draw with the segnoise suite's key (seed, "segnoise", session, utime) gives the same labels.
    png = frames[len(frames) // 2]
    rng = np.random.default_rng(derive_seed(cfg.seed, "segnoise", "AU", int(png.stem), bits=32))
    want = apply_segnoise(read_label_png(png), SegNoise(severity=0.5), "autumn", rng)
    got = read_label_png(noisy.labels_root / "AU" / CAMERA_SUBDIR / png.name)
    assert np.array_equal(got, want) and not np.array_equal(got, read_label_png(png))


def test_user_source_runs_the_segmenter_on_rgb(small, tmp_path, monkeypatch):
    cfg, cache, src = small
    mod = tmp_path / "flat_seg.py"
    mod.write_text("import numpy as np\n\ndef seg(rgb):\n    return np.full(rgb.shape[:2], 8, np.uint8)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    out, rec = prepare_labels(cfg.replace(labels="user:flat_seg:seg"), Pipeline(cache, progress=False), src)
    assert rec == {"labels": "user:flat_seg:seg"}
    pngs = list((out.labels_root / "SU" / CAMERA_SUBDIR).glob("*.png"))
    assert pngs and all((read_label_png(p) == 8).all() for p in pngs[:5])


def test_results_json_records_the_source(tmp_path):
    """``build_results`` puts the label record at the top level and in the config (cheap check on the dict)."""
    from experiments.report.tables import labels_name, table_a_markdown

    res = {"labels": {"labels": "learned", "segmenter": "abc"}, "config": {"labels": "learned"}}
    assert labels_name(res) == "learned" and labels_name({}) == "gt"
    res |= {
        "table_a": {"cells": []},
        "protocol": {"pairs": [["SU", "AU"]], "episodes_per_pair": 1, "viewpoints_per_episode": 2},
    }
    res["protocol"] |= {"ci_method": "bootstrap", "passive_desc": "random"}
    assert "Labels: `learned`" in table_a_markdown(res)
    json.dumps(res)


def test_label_folder_digest_is_the_same_for_a_relative_and_an_absolute_path(small, monkeypatch):
    from experiments.run.labels import _files_digest

    _, _, src = small
    folder = src.root / "images" / sorted(src.sessions)[0] / CAMERA_SUBDIR
    monkeypatch.chdir(src.root)
    rel = folder.relative_to(src.root)
    assert not rel.is_absolute() and _files_digest(rel) == _files_digest(folder)
    assert _files_digest(folder) != _files_digest(folder.parent)


def test_graph_builds_on_workers_are_the_serial_builds(small, monkeypatch):
    import contextlib

    import experiments.run.jobs as jobs
    from experiments.executors import LocalProcessExecutor
    from s3g.graph_dataset import build_graph_dataset

    cfg, _, src = small
    seasons = list(cfg.sessions)
    assert isinstance(jobs.graph_executor(cfg, src, seasons), contextlib.nullcontext)  # workers = 1
    two = cfg.replace(workers=2)
    assert isinstance(jobs.graph_executor(two, src, seasons), contextlib.nullcontext)  # too few frames to pay
    monkeypatch.setattr(jobs, "GRAPH_PARALLEL_FRAMES", 1)
    session = src.sessions[seasons[0]]
    with jobs.graph_executor(two, src, seasons) as ex:
        assert isinstance(ex, LocalProcessExecutor) and ex.workers == 2
        par = build_graph_dataset(src.root, session, merge=True, use_cache=False, progress=False, executor=ex)
    ser = build_graph_dataset(src.root, session, merge=True, use_cache=False, progress=False)
    assert len(par.items) == len(ser.items) > 5
    for a, b in zip(par.items, ser.items, strict=True):
        assert a.utime == b.utime and np.array_equal(a.pose, b.pose) and np.array_equal(a.regions, b.regions)
        assert np.array_equal(a.graph.code, b.graph.code) and np.array_equal(a.graph.edge_attr, b.graph.edge_attr)
