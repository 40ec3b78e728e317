"""Stress sweeps: occlusion, viewpoint drift and segmentation noise, each a knob with a measured level.

One sweep takes a suite and levels in [0, 1] (0 = clean, 1 = the suite's heaviest
setting) and, for every level, builds the query sessions of every (map, test)
pair, evaluates them with the cross-season runner
(:class:`experiments.runner.Experiment`) and keeps top-1 of GCN, kNN and NBNN,
with (NNQL planner) and without (passive random step) viewpoint planning.

- ``occlusion``: ``level * occ_density`` occluders per 100 m, their clearance to
  the camera's drift band shrinking from ``occ_gap_far`` to ``occ_gap_near`` metres.
  Measured: the mean per-frame occlusion ratio of the query frames.
- ``drift``: the query follows the map session's path shifted by ``level`` times
  (``drift_lateral`` m, ``drift_heading_deg``, ``drift_height`` m, ``drift_pitch_deg``);
  ``drift_factor`` sweeps one of them alone. Measured: the mean logged drift.
- ``segnoise``: :mod:`experiments.segnoise` at severity ``level`` on the queries'
  cached ground-truth labels (nothing is re-rendered); with a user segmenter
  (:mod:`experiments.segmenter`) one more row runs it on the queries' rendered RGB.
  Measured: the fraction of query pixels whose label differs from the ground truth.

Everything is cached in one stage cache, laid out as ``s3g demo``'s: the clean
sessions are the demo's render stage (rendered once for all suites and levels; with
``--cache DEMO/cache`` not at all), and each stressed query is one more session folder
in that dataset (``<test>_<suite><level*100>``). The runner's stage cache makes every
level after the first reuse the GCNs and planners, which depend only on clean sessions.
Stressed queries get the season code ``<test>q`` so their episode seeds are the same at every level.
"""

from __future__ import annotations

import dataclasses
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from common.files import atomic_write_json
from common.seeds import derive_seed
from experiments.config import ExperimentConfig
from experiments.pipeline import Pipeline
from experiments.protocol import pair_name, summarize_cell
from experiments.runner import METHODS, TABLE_A_COMBOS, DataSource, Experiment
from experiments.segnoise import PRESETS as SEGNOISE_PRESETS

if TYPE_CHECKING:
    from experiments.stress_sessions import DriftSpec, OccluderSpec

__all__ = ["SUITES", "LEVEL_NAMES", "StressConfig", "StressError", "StressExperiment", "parse_levels", "occluders_at", "drift_at",
           "run_stress", "POLICIES"]  # fmt: skip

SUITES = ("occlusion", "drift", "segnoise")
#: Named levels per suite.
LEVEL_NAMES: dict[str, dict[str, float]] = {
    "occlusion": {"none": 0.0, "light": 0.25, "moderate": 0.5, "heavy": 0.75, "extreme": 1.0},
    "drift": {"none": 0.0, "small": 0.25, "medium": 0.5, "large": 0.75, "extreme": 1.0},
    "segnoise": dict(SEGNOISE_PRESETS),
}
DRIFT_FACTORS = ("all", "lateral", "heading", "height", "pitch")
#: (policy in the runner, label): without and with viewpoint planning.
POLICIES = (("random", "VPR"), ("nnql", "VPR+VP"))


class StressError(ValueError):
    """A bad stress setting: unknown suite, bad levels, pairs or factor."""


@dataclass(frozen=True)
class StressConfig:
    """One stress sweep.

    Attributes:
        suite: ``occlusion``, ``drift`` or ``segnoise``.
        levels: sorted levels in [0, 1].
        pairs: (map season, test season) pairs; the test sessions are stressed.
        feature, merge: the graph features and region merging of the curves (Table A's column).
        occ_density: occluders per 100 m of route at level 1.
        occ_gap_far, occ_gap_near: clearance to the camera's drift band at levels 0+ and 1, metres.
        lead_vehicle: add a car driving ahead of the camera at every level > 0, its gap shrinking
            from ``lead_gap_far`` to ``lead_gap_near`` metres.
        drift_factor: ``all`` or one of ``lateral``, ``heading``, ``height``, ``pitch``.
        drift_lateral, drift_heading_deg, drift_height, drift_pitch_deg: drift at level 1.
        confusion: optional JSON confusion matrix for the segnoise model.
        segmenter: optional TorchScript file or ``module:function`` run on the queries' RGB.
        workers: render processes (0 = one per CPU core).
        max_frames: cap on the frames of each stressed query (0 = the whole route; for smoke runs).
    """

    suite: str
    levels: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    pairs: tuple[tuple[str, str], ...] = (("SU", "AU"),)
    feature: str = "brs"
    merge: bool = True
    occ_density: float = 60.0
    occ_gap_far: float = 3.0
    occ_gap_near: float = 0.3
    lead_vehicle: bool = False
    lead_gap_far: float = 20.0
    lead_gap_near: float = 4.0
    drift_factor: str = "all"
    drift_lateral: float = 3.0
    drift_heading_deg: float = 20.0
    drift_height: float = -0.5
    drift_pitch_deg: float = -5.0
    confusion: str | None = None
    segmenter: str | None = None
    workers: int = 0
    max_frames: int = 0

    def __post_init__(self) -> None:
        if self.suite not in SUITES:
            raise StressError(f"suite: unknown suite {self.suite!r} (expected one of {list(SUITES)})")
        lv = self.levels
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in lv):
            lv = tuple(float(v) for v in lv)
            object.__setattr__(self, "levels", lv)
        if not lv or any(not (isinstance(v, float) and 0.0 <= v <= 1.0) for v in lv) or list(lv) != sorted(set(lv)):
            raise StressError(f"levels: expected distinct increasing numbers in [0, 1], got {list(lv)}")
        tests = [t for _, t in self.pairs]
        if not self.pairs or any(m == t for m, t in self.pairs) or len(set(tests)) != len(tests):
            raise StressError(f"pairs: expected (map, test) pairs of different sessions, each test session once, "
                              f"got {[f'{m}:{t}' for m, t in self.pairs]}")
        if self.drift_factor not in DRIFT_FACTORS:
            raise StressError(f"drift factor: unknown {self.drift_factor!r} (expected one of {list(DRIFT_FACTORS)})")
        if not (self.occ_density >= 0 and 0 <= self.occ_gap_near <= self.occ_gap_far):
            raise StressError("occlusion: expected occ_density >= 0 and 0 <= occ_gap_near <= occ_gap_far")
        if not 1.0 <= self.lead_gap_near <= self.lead_gap_far:
            raise StressError("occlusion: expected 1 <= lead_gap_near <= lead_gap_far metres")

    def to_dict(self) -> dict:
        return json.loads(json.dumps(dataclasses.asdict(self)))


def parse_levels(suite: str, text: str) -> tuple[float, ...]:
    """Levels from ``"0,0.25,1"`` or names (``"none,heavy"``); sorted and de-duplicated.

    Raises:
        StressError: an unknown suite, a value outside [0, 1], an unknown name or an empty list.
    """
    if suite not in SUITES:
        raise StressError(f"suite: unknown suite {suite!r} (expected one of {list(SUITES)})")
    names = LEVEL_NAMES[suite]
    out = []
    for tok in [t.strip() for t in str(text).split(",") if t.strip()]:
        if tok in names:
            out.append(names[tok])
            continue
        try:
            v = float(tok)
        except ValueError:
            raise StressError(f"--levels: {tok!r} is neither a number in [0, 1] nor one of {list(names)}") from None
        if not 0.0 <= v <= 1.0:
            raise StressError(f"--levels: {tok!r} is outside [0, 1]")
        out.append(v)
    if not out:
        raise StressError(f"--levels: no levels in {text!r}")
    return tuple(sorted(set(out)))


def occluders_at(cfg: StressConfig, level: float) -> OccluderSpec:
    """Occluders of ``level``: density grows and the clearance shrinks linearly."""
    from experiments.stress_sessions import OccluderSpec  # imports pybullet: only when needed

    lead = cfg.lead_gap_far + (cfg.lead_gap_near - cfg.lead_gap_far) * level if cfg.lead_vehicle and level > 0 else None
    return OccluderSpec(density=cfg.occ_density * level,
                        gap=cfg.occ_gap_far + (cfg.occ_gap_near - cfg.occ_gap_far) * level, lead_gap=lead)  # fmt: skip


def drift_at(cfg: StressConfig, level: float) -> DriftSpec:
    """Drift of ``level`` (only ``cfg.drift_factor``'s component unless it is ``all``)."""
    from experiments.stress_sessions import DriftSpec

    on = {k: cfg.drift_factor in ("all", k) for k in DRIFT_FACTORS[1:]}
    return DriftSpec(
        lateral=level * cfg.drift_lateral * on["lateral"], heading=float(np.radians(level * cfg.drift_heading_deg)) * on["heading"],
        height=level * cfg.drift_height * on["height"], pitch=float(np.radians(level * cfg.drift_pitch_deg)) * on["pitch"],
    )  # fmt: skip


def _experiment_config(base: ExperimentConfig, cfg: StressConfig) -> ExperimentConfig:
    maps = sorted({m for m, _ in cfg.pairs})
    sessions = (base.train_session, *[m for m in maps if m != base.train_session], *[f"{t}q" for _, t in cfg.pairs])
    pairs = tuple((m, f"{t}q") for m, t in cfg.pairs)
    return base.replace(sessions=tuple(dict.fromkeys(sessions)), pairs=pairs)


class StressExperiment(Experiment):
    """The runner restricted to what a stress curve needs.

    Score tables: the planners' training tables (map-season queries, unchanged by the
    stress, so the planners stay cached) and the stressed queries' tables for the curve's
    feature and merge; no season-confusion or Table B tables. Cells: GCN, kNN and NBNN
    with the passive random step and with the NNQL planner.
    """

    def __init__(self, source: DataSource, cfg: ExperimentConfig, pipe: Pipeline, feature: str, merge: bool) -> None:
        super().__init__(source, cfg, pipe)
        self.feature, self.merge = feature, merge

    def _score_requests(self) -> list[tuple[str, str, bool, bool, str, str]]:
        cfg, ex = self.cfg, self.cfg.train_session
        maps = sorted({m for m, _ in cfg.pairs})
        req = []
        for meth in METHODS:
            gcn = meth == "gcn"
            for f, mg in TABLE_A_COMBOS:
                req += [(meth, f, mg, gcn, "-" if gcn else ex, m) for m in maps]
            req += [(meth, self.feature, self.merge, gcn, "-" if gcn else m, t) for m, t in cfg.pairs]
        return list(dict.fromkeys(req))

    def _cells(self) -> list[tuple[str, str, bool, bool, tuple[str, ...]]]:
        return [(meth, self.feature, self.merge, meth == "gcn", tuple(p for p, _ in POLICIES)) for meth in METHODS]


def _cells(exp: Experiment, ecfg: ExperimentConfig, cfg: StressConfig) -> list[dict]:
    out = []
    for meth in METHODS:
        for pol, label in POLICIES:
            per_pair = {pair_name(p): exp.episode_stats(meth, cfg.feature, cfg.merge, meth == "gcn", p, pol)
                        for p in ecfg.pairs}  # fmt: skip
            rng = np.random.default_rng(derive_seed(ecfg.seed, "stress-bootstrap", meth, pol, bits=32))
            cell = summarize_cell(per_pair, rng=rng, cfg=ecfg)
            out.append({"method": meth, "policy": label, "top1_pct": cell["top1_pct"],
                        "ci_lo_pct": cell["ci95_pct"][0], "ci_hi_pct": cell["ci95_pct"][1],
                        "per_pair_pct": cell["per_pair_pct"]})  # fmt: skip
    return out


def run_stress(cfg: StressConfig, base: ExperimentConfig, out: str | Path, *, cache: str | Path | None = None,
               progress: bool = True, executor=None) -> dict:  # fmt: skip
    """Run the sweep ``cfg`` over the experiment settings ``base``; write ``out/stress_<suite>.*``.

    Args:
        cfg: suite, levels and factor ranges.
        base: experiment config (world preset, render size, training, protocol).
        out: output folder (CSV, PNG, stress.md, stress_<suite>.json).
        cache: stage cache (default ``out/cache``), shared by all suites; ``s3g demo``'s cache works
            too, and then its clean renders, GCNs and planners are reused.
        progress: headers and tqdm bars on stderr.
        executor: runs the clean render, the stressed-query renders and the segnoise chunks
            (:mod:`experiments.executors`; its workers must see ``cache``). None: ``cfg.workers``
            local processes. The results are byte-identical whatever the executor.

    Returns:
        The JSON-ready results (also written to ``out/stress_<suite>.json``), plus ``data_root``
        and wall-clock ``timings`` (written to ``out/stress_<suite>_run.json``).
    """
    from experiments.stress_data import StressData
    from experiments.stress_report import write_outputs

    out = Path(out)
    cache = Path(cache) if cache is not None else out / "cache"
    ecfg = _experiment_config(base, cfg)
    workers = cfg.workers or base.workers or (os.cpu_count() or 1)
    missing = sorted({s for p in cfg.pairs for s in p} - set(base.sessions))
    if missing:
        raise StressError(f"pairs: sessions {missing} are not in the experiment's sessions {list(base.sessions)}")
    pipe = Pipeline(cache, progress=progress)
    data = StressData(base, pipe, workers=workers, max_frames=cfg.max_frames, progress=progress, executor=executor)
    t0 = time.perf_counter()
    data.prepare_clean()
    timings = {"clean_s": time.perf_counter() - t0}
    levels = list(cfg.levels)
    rows: list[dict] = []
    t0 = time.perf_counter()
    queries = data.queries(cfg, levels)  # level -> {test session: (folder, measured dict)}
    extra = data.segmenter_queries(cfg) if cfg.suite == "segnoise" and cfg.segmenter else None
    timings["queries_s"] = time.perf_counter() - t0
    timings["eval_s"] = []
    runs = [(lv, f"{lv:g}", queries[lv]) for lv in levels] + ([("segmenter", "segmenter", extra)] if extra else [])
    for lv, label, q in runs:
        if progress:
            print(f"stress {cfg.suite}: level {label}", file=sys.stderr, flush=True)
        sessions = {r: r for r in ecfg.sessions if not r.endswith("q")}
        sessions.update({f"{t}q": q[t][0] for _, t in cfg.pairs})
        src = DataSource("synthetic", data.root, None, sessions, {"suite": cfg.suite, "level": label})
        t0 = time.perf_counter()
        exp = StressExperiment(src, ecfg, pipe, cfg.feature, cfg.merge).run()
        timings["eval_s"].append(time.perf_counter() - t0)
        measured = {k: float(np.mean([q[t][1][k] for _, t in cfg.pairs])) for k in q[cfg.pairs[0][1]][1]}
        for c in _cells(exp, ecfg, cfg):
            rows.append({"suite": cfg.suite, "level": lv if isinstance(lv, float) else None, "label": label,
                         **measured, **c})  # fmt: skip
    results = {"suite": cfg.suite, "stress": cfg.to_dict(), "experiment": ecfg.to_dict(), "rows": rows,
               "agreement": data.agreement(cfg) if extra else None}  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(out / f"stress_{cfg.suite}.json", results)  # same config and seed: same bytes
    write_outputs(results, out)
    # Wall-clock figures and paths vary between identical runs: kept apart from the results.
    atomic_write_json(out / f"stress_{cfg.suite}_run.json", {"data_root": str(data.root), "timings": timings})
    return {**results, "data_root": str(data.root), "timings": timings}

