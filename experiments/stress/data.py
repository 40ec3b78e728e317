"""The sweep's dataset root: clean sessions rendered once, one folder per stressed query.

Layout (NCLT, as :mod:`render.dataset` writes it, plus the stress logs)::

    ROOT/world.json, manifest.json                  # the clean sessions' dataset
    ROOT/ground_truth/groundtruth_<session>.csv
    ROOT/images/<session>/lb3/Cam5/<utime>.png       # not for segnoise folders (labels only)
    ROOT/labels/<session>/lb3/Cam5/<utime>.png
    ROOT/stress/occlusion_<session>.csv              # per-frame occlusion ratio
    ROOT/stress/drift_<session>.csv                  # per-frame drift of the query vs its map
    ROOT/stress/<session>.done                       # the variant's key, written last
    ROOT/stress/world_lm<level>_<hash>.json          # a landmarks level's sparser world

A variant whose ``.done`` holds its key is never rebuilt; a changed setting (level,
camera, step, code inputs in the key) gives a new key and a rebuild.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import sys
from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_write_bytes, atomic_write_text
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet
from common.seeds import derive_seed
from experiments.executors import InlineExecutor, LocalProcessExecutor
from experiments.run.config import ExperimentConfig
from experiments.run.pipeline import Pipeline
from experiments.run.source import render_world
from experiments.stress.landmarks import landmark_queries
from experiments.stress.levels import drift_at, level_tag, occluders_at
from experiments.stress.segmenter import label_agreement, load_segmenter
from experiments.stress.segnoise import SegNoise, apply_segnoise, load_confusion
from experiments.stress.sessions import Variant, read_drift_csv, render_variant
from render.camera import NCLT_CAM5_FOCAL_HALF, CameraSpec
from render.occlusion import occlusion_csv_path, read_occlusion_csv
from render.png import encode_png
from s3g.datasets import CAMERA_SUBDIR, load_session
from s3g.label_io import read_label_png

__all__ = ["StressData", "level_tag", "ORIGINS"]

#: Suites whose level-0 query is a re-render, not the clean session: the label of that run's extra row.
ORIGINS = {"occlusion": "occluders 0 (own objects removed)", "drift": "drift 0 (on the map's path)"}


def _render_job(args: tuple) -> tuple[str, dict]:
    root, world_path, variant, camera, step, max_frames, lod = args
    return variant.name, render_variant(root, world_path, variant, camera, step, max_frames, lod=lod)


def _segnoise_job(args: tuple) -> tuple[str, int, int]:
    """Noisy labels of some frames of one session (a picklable pool task): (folder, wrong px, total px)."""
    name, paths, utimes, dst, model, season, seed, src = args
    wrong = total = 0
    for path, ut in zip(paths, utimes, strict=True):
        ids = read_label_png(path)
        # One generator per frame, keyed by session and time, the same at every severity.
        rng = np.random.default_rng(derive_seed(seed, "segnoise", src, ut, bits=32))
        new = apply_segnoise(ids, model, season, rng)
        wrong += int(np.count_nonzero(new != ids))
        total += ids.size
        atomic_write_bytes(Path(dst) / f"{ut}.png", encode_png(new))
    return name, wrong, total


class StressData:
    """Builds and caches the sessions of a sweep.

    The clean sessions are the ``s3g demo`` render stage of ``pipe``
    (:func:`experiments.run.source.render_world`): with the demo's cache, a sweep
    renders no clean frame and its GCNs and planners are the demo's.

    Args:
        base: experiment settings (world preset, seed, sessions, render size and step).
        pipe: the stage cache.
        workers: render processes (unused with an ``executor``).
        max_frames: cap on the frames of each stressed query (0 = the whole route).
        progress: bars on stderr.
        executor: runs the clean render chunks, the variant renders and the segnoise chunks
            (:mod:`experiments.executors`; its workers must see the cache folder); None:
            ``workers`` local processes, or this process for one worker or one job. The
            results never depend on it: every job writes the same files whatever runs it.
    """

    def __init__(
        self,
        base: ExperimentConfig,
        pipe: Pipeline,
        *,
        workers: int = 1,
        max_frames: int = 0,
        progress: bool = True,
        executor=None,
    ) -> None:
        self.base = base
        self.pipe = pipe
        self.max_frames = int(max_frames)
        self.workers = max(1, int(workers))
        self.progress = progress
        self.executor = executor
        w, h = base.render_size
        self.camera = CameraSpec(width=w, height=h, focal_px=NCLT_CAM5_FOCAL_HALF * w / 616)  # as s3g demo
        self.step = float(base.render_step_m)
        self._world = None
        self.root = Path()
        #: level -> {session: folder} of the sessions a level replaces besides the queries (landmarks).
        self.replaced: dict[float, dict[str, str]] = {}
        #: label -> {test session: (folder, measured)}: a suite's own level-0 queries, when they are not
        #: the clean sessions that every suite's level 0 shares (:data:`ORIGINS`); filled by :meth:`queries`.
        self.origins: dict[str, dict[str, tuple[str, dict]]] = {}

    def prepare_clean(self) -> None:
        """Render (or find) the clean sessions of ``base.sessions``, shared by every suite and level."""
        cfg = dataclasses.replace(self.base, workers=self.workers)
        self._world, self.root, _ = render_world(cfg, self.pipe, executor=self.executor)
        self.world_path = self.root / "world.json"

    def world(self):
        if self._world is None:
            raise RuntimeError("StressData.prepare_clean() first")
        return self._world

    def _map(self, fn, jobs: list):
        """``fn(job)`` for every job, yielding results as they finish (any order), on the executor."""
        if self.executor is not None:
            for _, r in self.executor.map_unordered(fn, jobs):
                yield r
            return
        n = min(self.workers, len(jobs))
        with InlineExecutor() if n <= 1 else LocalProcessExecutor(n) as ex:
            for _, r in ex.map_unordered(fn, jobs):
                yield r

    # --------------------------------------------------------------- variants
    def _key(self, payload: dict) -> str:
        from render import pixel_code_digest  # the renderer's code: a change re-renders the variants

        cam = {"size": [self.camera.width, self.camera.height], "focal": self.camera.focal_px}
        return json.dumps(
            {
                **payload,
                "camera": cam,
                "step": self.step,
                "max_frames": self.max_frames,
                "lod": self.base.render_lod,
                "pixels": pixel_code_digest(),
                "seed": self.base.seed,
                "world": self.base.world_preset,
            },
            sort_keys=True,
        )

    def _done(self, name: str, key: str) -> bool:
        p = self.root / "stress" / f"{name}.done"
        return p.is_file() and p.read_text() == key

    def _mark(self, name: str, key: str) -> None:
        atomic_write_text(self.root / "stress" / f"{name}.done", key)

    def render(self, variants: list[Variant], capped: set[str] | None = None) -> None:
        """Render the variants not yet done; ``max_frames`` caps those in ``capped`` (None: all)."""
        todo = [v for v in variants if not self._done(v.name, self._key({"variant": v.key()}))]
        if not todo:
            return
        jobs = [
            (
                str(self.root),
                str(self.world_path),
                v,
                self.camera,
                self.step,
                self.max_frames if capped is None or v.name in capped else 0,
                self.base.render_lod,
            )
            for v in todo
        ]
        bar = tqdm(
            total=len(jobs),
            desc="stress sessions",
            unit="session",
            disable=not self.progress,
            file=sys.stderr,
            dynamic_ncols=True,
        )
        by_name = {v.name: v for v in todo}
        try:
            for name, _ in self._map(_render_job, jobs):  # marked by the client once its job finished
                self._mark(name, self._key({"variant": by_name[name].key()}))
                bar.update(1)
        finally:
            bar.close()

    def queries(self, cfg, levels: list[float]) -> dict[float, dict[str, tuple[str, dict]]]:
        """Per level, per test session: (folder name, measured level dict); builds what is missing."""
        self.world()
        tests = [t for _, t in cfg.pairs]
        out: dict[float, dict[str, tuple[str, dict]]] = {lv: {} for lv in levels}
        if cfg.suite == "occlusion":
            zero = {t: Variant(f"{t}_occ000", t, occluders=occluders_at(cfg, 0.0)) for t in tests}
            self.render(list(zero.values()))  # the occluder-free frames every other level reuses
            clean = {t: str(self.root / "labels" / zero[t].name / CAMERA_SUBDIR) for t in tests}
            tag = "lead" if cfg.lead_vehicle else ""
            vs = [
                Variant(f"{t}_occ{tag}{level_tag(lv)}", t, occluders=occluders_at(cfg, lv), clean_labels=clean[t])
                if lv > 0
                else zero[t]
                for lv in levels
                for t in tests
            ]
            self.render(vs)
            for v, (lv, t) in zip(vs, [(lv, t) for lv in levels for t in tests], strict=True):
                log = read_occlusion_csv(occlusion_csv_path(self.root, v.name))
                out[lv][t] = (v.name, {"occlusion_ratio": float(log["ratio"].mean())})
        elif cfg.suite == "drift":
            maps = dict((t, m) for m, t in cfg.pairs)
            tag = "" if cfg.drift_factor == "all" else f"{cfg.drift_factor}_"
            vs = [
                Variant(f"{t}_drift{tag}{level_tag(lv)}", t, drift=drift_at(cfg, lv), map_session=maps[t])
                for lv in levels
                for t in tests
            ]
            self.render(vs)
            for v, (lv, t) in zip(vs, [(lv, t) for lv in levels for t in tests], strict=True):
                log = read_drift_csv(self.root / "stress" / f"drift_{v.name}.csv")
                out[lv][t] = (
                    v.name,
                    {k: float(np.mean(log[k])) for k in ("lateral_m", "heading_deg", "height_m", "pitch_deg")},
                )
        elif cfg.suite == "landmarks":
            landmark_queries(self, cfg, levels, out)
        elif cfg.suite == "appearance":  # the query's route, objects and labels; only its look shifts
            self.render(
                [Variant(f"{t}_app{level_tag(lv)}", t, appearance_shift=lv) for lv in levels if lv for t in tests]
            )
            for lv in levels:
                out[lv].update({t: (f"{t}_app{level_tag(lv)}" if lv else t, {"appearance_shift": lv}) for t in tests})
        else:
            model = SegNoise(severity=0.0, **({"confusion": load_confusion(cfg.confusion)} if cfg.confusion else {}))
            todo = []
            for lv in levels:
                for t in tests:
                    if lv == 0:  # severity 0 is the identity: the clean labels themselves
                        out[lv][t] = (t, {"pixel_error": 0.0})
                    else:
                        todo.append((lv, t, f"{t}_sn{level_tag(lv)}", dataclasses.replace(model, severity=lv)))
            errs = self._segnoise(todo)
            for lv, t, name, _ in todo:
                out[lv][t] = (name, {"pixel_error": errs[name]})
        if cfg.suite in ORIGINS and 0.0 in out:  # level 0 is the common clean run; the suite's own origin aside
            self.origins = {ORIGINS[cfg.suite]: out[0.0]}
            out[0.0] = {t: (t, dict.fromkeys(m, 0.0)) for t, (_, m) in out[0.0].items()}
        return out

    # --------------------------------------------------------------- labels
    def _label_variant(self, src: str, name: str, key: str, make) -> float:
        """Write labels/<name> from ``make(utime, gt_ids) -> ids`` over src's frames; returns pixel error."""
        done = self.root / "stress" / f"{name}.done"
        if self._done(name, key):
            return float(json.loads(done.with_suffix(".json").read_text())["pixel_error"])
        data = load_session(self.root, src)
        dst = self.root / "labels" / name / CAMERA_SUBDIR
        shutil.rmtree(dst, ignore_errors=True)
        dst.mkdir(parents=True)
        gt = self.root / "ground_truth"
        atomic_write_bytes(gt / f"groundtruth_{name}.csv", (gt / f"groundtruth_{src}.csv").read_bytes())
        wrong = total = 0
        for f in tqdm(
            data.frames, desc=f"labels {name}", unit="img", disable=not self.progress, leave=False, file=sys.stderr
        ):
            ids = read_label_png(f.label_path)
            new = make(f, ids)
            wrong += int(np.count_nonzero(new != ids))
            total += ids.size
            atomic_write_bytes(dst / f"{f.utime}.png", encode_png(new))
        err = wrong / max(total, 1)
        atomic_write_text(done.with_suffix(".json"), json.dumps({"pixel_error": err}))
        self._mark(name, key)
        return err

    def _segnoise(self, todo: list[tuple[float, str, str, SegNoise]]) -> dict[str, float]:
        """Noisy labels of every (level, test, folder, model) in ``todo``, in parallel; pixel error per folder."""
        errs, jobs, keys = {}, [], {}
        for _, src, name, model in todo:
            key = self._key({"segnoise": repr(model), "src": src})
            done = self.root / "stress" / f"{name}.done"
            if self._done(name, key):
                errs[name] = float(json.loads(done.with_suffix(".json").read_text())["pixel_error"])
                continue
            frames = load_session(self.root, src).frames
            dst = self.root / "labels" / name / CAMERA_SUBDIR
            shutil.rmtree(dst, ignore_errors=True)
            dst.mkdir(parents=True)
            gt = self.root / "ground_truth"
            atomic_write_bytes(gt / f"groundtruth_{name}.csv", (gt / f"groundtruth_{src}.csv").read_bytes())
            season = self.world().session(src).season
            n = max(1, self.executor.workers if self.executor is not None else self.workers)
            for k in range(n):  # interleaved chunks: equal work per process (the sums do not depend on n)
                part = frames[k::n]
                jobs.append(
                    (
                        name,
                        [str(f.label_path) for f in part],
                        [int(f.utime) for f in part],
                        str(dst),
                        model,
                        season,
                        self.base.seed,
                        src,
                    )
                )
            keys[name] = key
        counts = {n: [0, 0] for n in keys}
        if jobs:
            for name, wrong, total in tqdm(
                self._map(_segnoise_job, jobs),
                total=len(jobs),
                desc="segnoise labels",
                unit="chunk",
                disable=not self.progress,
                leave=False,
                file=sys.stderr,
            ):
                counts[name][0] += wrong
                counts[name][1] += total
        for name, (wrong, total) in counts.items():
            errs[name] = wrong / max(total, 1)
            atomic_write_text((self.root / "stress" / f"{name}.json"), json.dumps({"pixel_error": errs[name]}))
            self._mark(name, keys[name])
        return errs

    def segmenter_queries(self, cfg) -> dict[str, tuple[str, dict]]:
        """The queries labelled by the user's segmenter on their rendered RGB."""
        seg = load_segmenter(cfg.segmenter)
        stamp = os.stat(cfg.segmenter).st_mtime_ns if Path(str(cfg.segmenter)).is_file() else 0
        out = {}
        for _, t in cfg.pairs:
            key = self._key({"segmenter": str(cfg.segmenter), "mtime": stamp, "src": t})

            def make(f, ids):
                rgb = cv2.cvtColor(cv2.imread(str(f.image_path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
                return seg(rgb, where=str(f.image_path))

            out[t] = (f"{t}_seg", {"pixel_error": self._label_variant(t, f"{t}_seg", key, make)})
        return out

    def agreement(self, cfg) -> dict[str, dict]:
        """Per clean session and season: the segmenter's pixel accuracy and mIoU against the ground truth."""
        seg = load_segmenter(cfg.segmenter)
        sessions = sorted({self.base.train_session, *[m for m, _ in cfg.pairs], *[t for _, t in cfg.pairs]})
        out = {}
        for s in sessions:
            data = load_session(self.root, s, require_images=True)
            conf = np.zeros((19, 19), np.int64)
            for f in data.frames[:: max(1, len(data.frames) // 100)]:  # about 100 frames per session
                rgb = cv2.cvtColor(cv2.imread(str(f.image_path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
                conf += label_agreement(seg(rgb, where=str(f.image_path)), read_label_png(f.label_path))
            inter = np.diag(conf).astype(np.float64)
            union = conf.sum(0) + conf.sum(1) - inter
            present = conf.sum(1) > 0
            iou = np.divide(inter, union, out=np.zeros_like(inter), where=union > 0)
            out[s] = {
                "season": self.world().session(s).season,
                "pixel_acc": float(inter.sum() / max(conf.sum(), 1)),
                "miou": float(iou[present].mean()) if present.any() else 0.0,
            }
        return out
