"""Label sources: where the protocol's trainId labels come from (``ExperimentConfig.labels``).

- ``"gt"``: the dataset's own labels (the renderer's ground truth, or ``DataSource.labels_root``).
- ``"learned"``: the small learned segmenter (:mod:`s3g.segmenter`) trained once on the
  training session's RGB and ground-truth labels (a cached ``segmenter`` stage keyed by
  those frames, the training and model settings, the seed and the code), then applied to
  every session's RGB, as ``s3g segment apply`` does.
- ``"segnoise:<severity>"``: the segmentation-error model of :mod:`experiments.stress.segnoise`
  on the ground-truth labels (a number in [0, 1] or a preset name: ``mild``, ``severe``...),
  one generator per frame keyed by session and time, as the segnoise stress suite draws them.
- ``"user:<spec>"``: a user's segmenter (:mod:`experiments.stress.segmenter`: a TorchScript
  file or ``module:function``) on every session's RGB.

Every source but ``gt`` writes a label folder that mirrors ``images/``
(``CACHE/labels/<key>/<session>/lb3/Cam5/<utime>.png``, 8-bit trainIds at the ground-truth
label resolution), which :func:`prepare_labels` hands on as the data source's
``labels_root``. A session folder is written once: ``CACHE/labels/<key>/.done/<session>``
holds a digest of its input files, and a changed input rewrites it. The learned source's
half-size net labels on ``cfg.workers`` processes of one thread (:data:`LABEL_THREADS`), the
same bytes for any number of them.

Example:
    >>> parse_labels("segnoise:mild")
    LabelSource(kind='segnoise', severity=0.25, spec=None)
    >>> parse_labels("gt").name, parse_labels("user:pkg.mod:seg").spec
    ('gt', 'pkg.mod:seg')
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import json
import os
import shutil
from pathlib import Path
from typing import TYPE_CHECKING

import cv2
import numpy as np

from experiments.run.label_spec import LABEL_KINDS, LabelSource, parse_labels

if TYPE_CHECKING:
    from experiments.run.config import ExperimentConfig
    from experiments.run.pipeline import Pipeline
    from experiments.run.source import DataSource

__all__ = [
    "LABEL_KINDS",
    "SEGMENTER_THREADS",
    "LABEL_THREADS",
    "LabelSource",
    "torch_threads",
    "parse_labels",
    "segmenter_configs",
    "train_segmenter",
    "prepare_labels",
]

#: Season of each default session code (a stress query's code adds a trailing ``q``).
_CODE_SEASON = {"EX": "spring", "WI": "winter", "SP": "spring", "SU": "summer", "AU": "autumn"}
#: torch CPU threads of the learned segmenter's training: fixed, so that its weights are the same bytes on any
#: machine (float sums split over threads differ in the last bits).
SEGMENTER_THREADS = 2
#: torch CPU threads of each labelling job of the half-size net (``segment_input = "half"``), fixed in the same
#: way; its jobs run on ``cfg.workers`` processes. It gains little from a second thread (at one, torch runs its
#: 1x1 convolutions on a slower path): on the demo's render one process of 2 threads labelled 47 frames/s,
#: 2 processes of 1 thread 67. The folded net (``"fold"``) shares out: it labels in this process on
#: :data:`SEGMENTER_THREADS` threads (2 threads ran it 1.9 times as fast as 1, 2 processes of 1 thread 0.8
#: times). Either net's labels were the same bytes on 1 and 2 threads.
LABEL_THREADS = 1
#: Frames of a session per labelling job: a multiple of every ``frames_per_pass``, so that each forward
#: pass holds the same frames as a serial run's.
LABEL_CHUNK = 128
#: Frames (over every session to label) from which the learned labels are written on worker processes:
#: starting one, torch and the model loaded, takes a few seconds, a frame about 25 ms.
LABEL_PARALLEL_FRAMES = 400


def segmenter_configs(cfg: ExperimentConfig):
    """``(SegmenterConfig, SegTrainConfig)`` of the learned source (``cfg.segment_input``).

    ``half`` (the default): input at half the render size, the logits resized to the labels'. Half
    size, not full: at the budget of ``make demo`` the full-size input gave no better held-out mIoU and
    cost four times the inference time (``benchmarks/bench_segment.py --full-size``). ``fold``: input at
    the render size folded 2 x 2 into channels (the net runs at half resolution, its logits at full)
    and the flip average at inference, the net of ``s3g segment train``. Either takes ``cfg.segment_dilation``
    and ``cfg.segment_local_contrast``.
    """
    from s3g.segmenter import SegmenterConfig

    w, h = cfg.render_size
    net = {"dilation": cfg.segment_dilation, "local_contrast": cfg.segment_local_contrast}
    if cfg.segment_input == "fold":
        return SegmenterConfig(width=w, height=h, space_to_depth=2, flip_average=True, **net), cfg.segment
    return SegmenterConfig(width=max(16, w // 2), height=max(16, h // 2), **net), cfg.segment


@contextlib.contextmanager
def _thread_count(get, set_, n: int):
    """``set_(n)`` inside the block, then ``set_`` back to what ``get()`` said before it."""
    before = get()
    set_(n)
    try:
        yield
    finally:
        set_(before)


def torch_threads(n: int):
    """Run torch on ``n`` CPU threads inside the block, then restore the caller's count."""
    import torch

    return _thread_count(torch.get_num_threads, torch.set_num_threads, n)


def _cv2_threads(n: int):
    """OpenCV's own thread pool (the logits' resize; ``OMP_NUM_THREADS`` does not size it) at ``n`` inside the block."""
    return _thread_count(cv2.getNumThreads, cv2.setNumThreads, n)


def _files_digest(*folders: Path) -> str:
    """Names, sizes and modification times of every file in ``folders`` (a re-render changes it).

    The folders count by their absolute paths: a cache given as ``results/demo/cache`` and as its full path
    are the same entries.
    """
    h = hashlib.sha256()
    for folder in folders:
        h.update(str(Path(folder).resolve()).encode())
        if folder.is_dir():
            for p in sorted(folder.iterdir()):
                st = p.stat()
                h.update(f"{p.name}|{st.st_size}|{st.st_mtime_ns}|".encode())
    return h.hexdigest()[:16]


def _folders(src: DataSource, folder: str) -> tuple[Path, Path]:
    from s3g.datasets import CAMERA_SUBDIR

    gt = Path(src.labels_root) if src.labels_root is not None else src.root / "labels"
    return src.root / "images" / folder / CAMERA_SUBDIR, gt / folder / CAMERA_SUBDIR


def train_segmenter(cfg: ExperimentConfig, pipe: Pipeline, src: DataSource) -> Path:
    """The learned segmenter of ``cfg`` trained on the training session (a cached ``segmenter`` stage).

    Returns:
        the model folder (``model.pt`` + ``config.json``, as ``s3g segment train`` writes).
    """
    import s3g.segment_features
    import s3g.segment_loss
    import s3g.segment_ops
    import s3g.segment_sample
    import s3g.segment_train
    import s3g.segmenter
    import s3g.segmenter_files
    from common.source_hash import source_digest

    mc, tc = segmenter_configs(cfg)
    folder = src.sessions[cfg.train_session]
    key_text = json.dumps(
        {
            "model": mc.to_dict(),
            "train": dataclasses.asdict(tc),
            "seed": cfg.seed,
            "frames": cfg.segment_frames,
            "session": folder,
            "files": _files_digest(*_folders(src, folder)),
            "code": source_digest(
                s3g.segmenter,
                s3g.segmenter_files,
                s3g.segment_train,
                s3g.segment_loss,
                s3g.segment_features,
                s3g.segment_ops,
                s3g.segment_sample,
            ),
            "threads": SEGMENTER_THREADS,
        },
        sort_keys=True,
    )
    key = hashlib.sha256(key_text.encode()).hexdigest()[:16]
    n = cfg.segment_frames or "all"
    pipe.header("train segmenter", f"on {n} {cfg.train_session} frames at {mc.width}x{mc.height}, {tc.epochs} epochs")

    def build(out: Path) -> None:
        from common.seeds import derive_seed
        from s3g.segment_train import load_training_frames, train_segnet
        from s3g.segmenter_files import save_segnet

        seed = derive_seed(cfg.seed, "segmenter", bits=32)
        images, labels = load_training_frames(
            src.root, folder, mc, labels_root=src.labels_root, frames=cfg.segment_frames, progress=pipe.progress
        )
        with torch_threads(SEGMENTER_THREADS):
            model, history = train_segnet(images, labels, mc, tc, seed=seed, progress=pipe.progress)
        train = {"session": folder, "frames": len(images), "threads": SEGMENTER_THREADS}
        save_segnet(
            out, model, {"seed": seed, "train": train, "hyperparameters": dataclasses.asdict(tc), "history": history}
        )

    return pipe.stage("segmenter", key, build, meta={"session": folder, "size": [mc.width, mc.height]})


def _season(code: str) -> str:
    return _CODE_SEASON.get(code[:2], "summer")


def _label_dir(out_root: Path, folder: str) -> Path:
    """``out_root/<folder>/lb3/Cam5``, emptied (created when missing)."""
    from s3g.datasets import CAMERA_SUBDIR

    dst = out_root / folder / CAMERA_SUBDIR
    shutil.rmtree(dst, ignore_errors=True)
    dst.mkdir(parents=True)
    return dst


def _write_ids(dst: Path, utime, ids: np.ndarray, hw: tuple[int, int]) -> None:
    """``dst/<utime>.png``: 8-bit trainIds at ``hw`` (H, W); an output of another size is resized to it (nearest)."""
    from common.files import atomic_write_bytes
    from render.png import encode_png

    ids = np.ascontiguousarray(ids, dtype=np.uint8)
    if ids.shape != hw:
        ids = cv2.resize(ids, (hw[1], hw[0]), interpolation=cv2.INTER_NEAREST)
    atomic_write_bytes(dst / f"{utime}.png", encode_png(ids), fsync=False)


def _write_folder(out_root: Path, folder: str, frames, make, hw: tuple[int, int]) -> None:
    """``out_root/<folder>/lb3/Cam5/<utime>.png`` for every frame, replacing the folder.

    ``make(frames, hw)`` yields ``(frame, trainIds)`` for every frame, in order. ``hw`` is the ground-truth
    label resolution (H, W).
    """
    dst = _label_dir(out_root, folder)
    for f, ids in make(frames, hw):
        _write_ids(dst, f.utime, ids, hw)


@functools.lru_cache(maxsize=1)
def _segnet(model_dir: str, weights_sha256: str):
    """The model of ``model_dir``, loaded once per process and weights (a retrained folder is loaded afresh)."""
    from s3g.segmenter_files import load_segnet

    return load_segnet(Path(model_dir))[0]


def _learned_job(args: tuple) -> int:
    """Label a run of a session's frames with the learned segmenter (a worker-process job); returns the count.

    ``args``: ``(model folder, its weights' SHA-256, torch threads, [(image path, utime), ...], hw, destination
    folder)``; the PNGs are written here.
    """
    from s3g.segment_eval import predict_images, read_rgb

    model_dir, sha, threads, items, hw, dst = args
    with torch_threads(threads), _cv2_threads(threads):
        preds = predict_images(_segnet(model_dir, sha), ((read_rgb(path), hw, utime) for path, utime in items))
        for utime, ids in preds:
            _write_ids(Path(dst), utime, ids, hw)
    return len(items)


def _write_learned(cfg: ExperimentConfig, pipe: Pipeline, model_dir: Path, todo: list) -> None:
    """Write the learned labels of every ``(session folder, frames, hw, destination, stamp, text)`` of ``todo``.

    The sessions' frames go out in runs of :data:`LABEL_CHUNK` to :func:`_learned_job`: for the half-size net on
    ``cfg.workers`` processes of :data:`LABEL_THREADS` threads (0: one per core; in this process below
    :data:`LABEL_PARALLEL_FRAMES` frames), for the folded net in this process (see :data:`LABEL_THREADS`). Each
    session's stamp is written once its last run is back. The labels are the same bytes for any number of workers.
    """
    from common.files import atomic_write_text
    from common.progress import progress_bar
    from experiments.run.jobs import parallel_map

    sha = json.loads((model_dir / "config.json").read_text())["weights_sha256"]
    total = sum(len(t[1]) for t in todo)
    if _segnet(str(model_dir), sha).config.space_to_depth > 1:
        workers, threads = 1, SEGMENTER_THREADS
    else:
        workers = (cfg.workers or os.cpu_count() or 1) if total >= LABEL_PARALLEL_FRAMES else 1
        threads = LABEL_THREADS
    jobs, owner = [], []
    for k, (_, frames, hw, dst, _, _) in enumerate(todo):
        for a in range(0, len(frames), LABEL_CHUNK):
            run = [(str(f.image_path), f.utime) for f in frames[a : a + LABEL_CHUNK]]
            jobs.append((str(model_dir), sha, threads, run, tuple(hw), str(dst)))
            owner.append(k)
    left = [owner.count(k) for k in range(len(todo))]
    with progress_bar(total=total, desc="labels learned", unit="frame", disable=not pipe.progress, leave=False) as bar:
        for k, n in zip(owner, parallel_map(_learned_job, jobs, workers), strict=True):
            bar.update(n)
            left[k] -= 1
            if not left[k]:
                atomic_write_text(todo[k][4], todo[k][5])


def _per_frame(make):
    """``make(frame, hw) -> trainIds`` as :func:`_write_folder`'s ``make``."""
    return lambda frames, hw: ((f, make(f, hw)) for f in frames)


def prepare_labels(cfg: ExperimentConfig, pipe: Pipeline, src: DataSource) -> tuple[DataSource, dict]:
    """The data source whose ``labels_root`` is ``cfg.labels``'s label folder, and a JSON-ready record.

    For ``gt`` the source is returned unchanged. Otherwise every session of ``src.sessions``
    is labelled once into ``CACHE/labels/<key>/`` (see the module docstring).

    Returns:
        ``(source, record)``: record holds ``labels`` (the canonical name) and, for
        ``learned``, ``segmenter`` (the first 16 hex digits of the model weights' SHA-256).
    """
    from common.files import atomic_write_text
    from s3g.datasets import load_session
    from s3g.label_io import read_label_png
    from s3g.segment_eval import read_rgb

    ls = parse_labels(cfg.labels)
    record: dict = {"labels": ls.name}
    if ls.kind == "gt":
        return src, record
    if ls.kind == "learned":
        model_dir = train_segmenter(cfg, pipe, src)
        # The weights' digest, not the cache key (which hashes paths and file times): results.json stays
        # byte-identical wherever the cache lies.
        record["segmenter"] = json.loads((model_dir / "config.json").read_text())["weights_sha256"][:16]
        tag = f"learned|{model_dir.name}"
        make_for = None  # written by _write_learned
    elif ls.kind == "segnoise":
        from common.seeds import derive_seed
        from experiments.stress.segnoise import SegNoise, apply_segnoise

        noise = SegNoise(severity=float(ls.severity))
        tag = f"segnoise|{noise!r}|{cfg.seed}"

        def make_for(code):
            def make(f, hw):  # keyed as the segnoise suite keys its draws: session folder and time
                rng = np.random.default_rng(derive_seed(cfg.seed, "segnoise", src.sessions[code], f.utime, bits=32))
                return apply_segnoise(read_label_png(f.label_path), noise, _season(code), rng)

            return _per_frame(make)
    else:
        from experiments.stress.segmenter import load_segmenter

        seg = load_segmenter(ls.spec)
        stamp = os.stat(ls.spec).st_mtime_ns if Path(ls.spec).is_file() else 0
        tag = f"user|{ls.spec}|{stamp}"

        def make_for(code):
            return _per_frame(lambda f, hw: seg(read_rgb(f.image_path), where=str(f.image_path)))

    root = pipe.entry("labels", hashlib.sha256(f"{tag}|{src.root.resolve()}".encode()).hexdigest()[:16])
    pipe.header("labels", f"{ls.name}: {len(src.sessions)} sessions")
    todo = []
    sessions = sorted(src.sessions.items())
    for code, folder in sessions if make_for is None else pipe.bar(sessions, f"labels {ls.name}", unit="session"):
        done = root / ".done" / folder
        want = f"{tag}|{_files_digest(*_folders(src, folder))}"
        if not pipe.fresh and done.is_file() and done.read_text() == want:
            continue
        data = load_session(src.root, folder, labels_root=src.labels_root, require_images=ls.kind != "segnoise")
        hw = read_label_png(data.frames[0].label_path).shape if data.frames else (0, 0)
        if make_for is None:  # the learned source: every session's frames at once, on worker processes
            todo.append((folder, data.frames, hw, _label_dir(root, folder), done, want))
            continue
        _write_folder(root, folder, data.frames, make_for(code), hw)
        atomic_write_text(done, want)
    if todo:
        _write_learned(cfg, pipe, model_dir, todo)
    return dataclasses.replace(src, labels_root=root), record
