"""Stress sweeps: occlusion, drift, segmentation noise and landmark sparsity, each a knob with a measured level.

One sweep takes a suite and levels in [0, 1] (0 = clean, 1 = the suite's heaviest
setting) and, for every level, builds the query sessions of every (map, test)
pair, evaluates them with the cross-season runner
(:class:`experiments.run.experiment.Experiment`) and keeps top-1 of GCN, kNN and NBNN,
with (NNQL planner, and fitted Q on belief features) and without (passive random and
fixed 10 m steps) viewpoint planning (:mod:`experiments.stress.planners`).

- ``occlusion``: ``level * occ_density`` occluders per 100 m, their clearance to
  the camera's drift band shrinking from ``occ_gap_far`` to ``occ_gap_near`` metres.
  Measured: the mean per-frame occlusion ratio of the query frames.
- ``drift``: the query follows the map session's path shifted by ``level`` times
  (``drift_lateral`` m, ``drift_heading_deg``, ``drift_height`` m, ``drift_pitch_deg``);
  ``drift_factor`` sweeps one of them alone. Measured: the mean logged drift.
- ``segnoise``: :mod:`experiments.stress.segnoise` at severity ``level`` on the queries'
  cached ground-truth labels (nothing is re-rendered); with a user segmenter
  (:mod:`experiments.stress.segmenter`) one more row runs it on the queries' rendered RGB.
  Measured: the fraction of query pixels whose label differs from the ground truth.
- ``landmarks``: every session re-rendered in a world whose route has ``level`` of its length
  in landmark-sparse gaps (:mod:`worlds.landmarks`); level 0 is the clean sessions.
  Measured: the fraction of the route with no building within the clearance.

Everything is cached in one stage cache, laid out as ``s3g demo``'s: the clean
sessions are the demo's render stage (rendered once for all suites and levels; with
``--cache DEMO/cache`` not at all), and each stressed query is one more session folder
in that dataset (``<test>_<suite><level*100>``). The runner's stage cache makes every
level after the first reuse the GCNs and planners, which depend only on clean sessions.
Stressed queries get the season code ``<test>q`` so their episode seeds are the same at every level.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from common.files import atomic_write_json
from common.seeds import derive_seed
from experiments.run.config import ExperimentConfig
from experiments.run.experiment import METHODS, TABLE_A_COMBOS, Experiment
from experiments.run.pipeline import Pipeline
from experiments.run.protocol import pair_name, summarize_cell
from experiments.run.source import DataSource
from experiments.stress.levels import StressConfig, StressError
from experiments.stress.planners import EXTRA_POLICIES, extra_stats, vp_gains

__all__ = ["StressExperiment", "run_stress", "POLICIES", "RUNNER_POLICIES"]

#: (policy in the runner, label): without and with viewpoint planning.
RUNNER_POLICIES = (("random", "VPR"), ("nnql", "VPR+VP"))
#: Every policy of a stress curve: the runner's, then fixed 10 m and fitted Q on belief features.
POLICIES = RUNNER_POLICIES + EXTRA_POLICIES


def _experiment_config(base: ExperimentConfig, cfg: StressConfig) -> ExperimentConfig:
    maps = sorted({m for m, _ in cfg.pairs})
    sessions = (base.train_session, *[m for m in maps if m != base.train_session], *[f"{t}q" for _, t in cfg.pairs])
    pairs = tuple((m, f"{t}q") for m, t in cfg.pairs)
    labels = base.labels
    if cfg.suite == "appearance" and not labels.startswith(("learned", "user:")):
        labels = "learned"  # ground-truth labels do not see the look: a segmenter reads the RGB
    return base.replace(sessions=tuple(dict.fromkeys(sessions)), pairs=pairs, labels=labels)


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
        pols = tuple(p for p, _ in RUNNER_POLICIES)
        return [(meth, self.feature, self.merge, meth == "gcn", pols) for meth in METHODS]


def _cells(exp: Experiment, ecfg: ExperimentConfig, cfg: StressConfig) -> list[dict]:
    out = []
    for meth in METHODS:
        extra = extra_stats(exp, ecfg, cfg, meth)
        by_label = {}
        for pol, label in POLICIES:
            per_pair = (
                extra[pol]
                if pol in extra
                else {
                    pair_name(p): exp.episode_stats(meth, cfg.feature, cfg.merge, meth == "gcn", p, pol)
                    for p in ecfg.pairs
                }
            )
            by_label[label] = per_pair
            rng = np.random.default_rng(derive_seed(ecfg.seed, "stress-bootstrap", meth, pol, bits=32))
            cell = summarize_cell(per_pair, rng=rng, cfg=ecfg)
            out.append(
                {
                    "method": meth,
                    "policy": label,
                    "top1_pct": cell["top1_pct"],
                    "ci_lo_pct": cell["ci95_pct"][0],
                    "ci_hi_pct": cell["ci95_pct"][1],
                    "per_pair_pct": cell["per_pair_pct"],
                }
            )
        rng = np.random.default_rng(derive_seed(ecfg.seed, "stress-gain", meth, bits=32))
        gains = vp_gains(by_label, rng=rng, n_boot=ecfg.bootstrap)
        for row in out[-len(POLICIES) :]:
            if row["policy"] in gains:  # VP gain over the random step, paired, [lo, mean, hi] points
                row["gain_pct"] = gains[row["policy"]]
    return out


def segmenter_measures(gt: DataSource, exp: Experiment, codes: list[str]) -> dict[str, float]:
    """The mean over ``codes`` of the labels' mIoU (19 trainIds, 7 categories) against the ground truth."""
    from experiments.run.label_sources import label_scores

    if exp.labels_info["labels"] == "gt":
        return {"seg_miou": 1.0, "seg_category_miou": 1.0}
    sc = label_scores(gt, exp.src, codes)
    return {k: float(np.mean([s[k.replace("seg_", "")] or 0.0 for s in sc.values()])) for k in _SEG_KEYS}


_SEG_KEYS = ("seg_miou", "seg_category_miou")


def common_level0_note(cfg: StressConfig, ecfg: ExperimentConfig, base: ExperimentConfig) -> str:
    """How this suite's level 0 relates to the clean run that every suite's level 0 shares."""
    parts = ["level 0 is the common clean run: the clean test sessions on their own route"]
    if cfg.suite == "occlusion":
        parts.append(
            "the row 'occluders 0 (own objects removed)' is this suite's own origin (its levels > 0 remove "
            "the query's own parked cars and pedestrians before adding occluders)"
        )
    if cfg.suite == "drift":
        parts.append(
            "the row 'drift 0 (on the map's path)' is this suite's own origin (its levels > 0 drive the "
            "map session's path, shifted): the step from level 0 to it is the change of route alone"
        )
    if ecfg.labels != base.labels:
        parts.append(
            f"this suite reads labels `{ecfg.labels}`; the row '0 (labels {base.labels})' is the common "
            "level 0 under the other suites' labels"
        )
    if cfg.suite == "landmarks" and cfg.lead_vehicle:
        parts.append("with --lead-vehicle its level-0 queries also follow a car, unlike the common run")
    if cfg.max_frames and cfg.suite not in ("segnoise",):
        parts.append(f"its re-rendered queries stop after {cfg.max_frames} frames; level 0 has the whole route")
    return "; ".join(parts) + "."


def run_stress(
    cfg: StressConfig,
    base: ExperimentConfig,
    out: str | Path,
    *,
    cache: str | Path | None = None,
    progress: bool = True,
    executor=None,
) -> dict:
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
    from experiments.stress.data import StressData
    from experiments.stress.report import write_outputs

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
    runs = [(lv, f"{lv:g}", queries[lv], ecfg) for lv in levels]
    runs += [(None, label, q, ecfg) for label, q in data.origins.items()]
    if ecfg.labels != base.labels and 0.0 in queries:  # the common level 0, under the base labels
        runs.append((None, f"0 (labels {base.labels})", queries[0.0], ecfg.replace(labels=base.labels)))
    runs += [(None, "segmenter", extra, ecfg)] if extra else []
    for lv, label, q, rcfg in runs:
        if progress:
            print(f"stress {cfg.suite}: level {label}", file=sys.stderr, flush=True)
        sessions = {r: r for r in ecfg.sessions if not r.endswith("q")}
        sessions.update({r: f for r, f in data.replaced.get(lv, {}).items() if r in sessions})
        sessions.update({f"{t}q": q[t][0] for _, t in cfg.pairs})
        src = DataSource("synthetic", data.root, None, sessions, {"suite": cfg.suite, "level": label})
        t0 = time.perf_counter()
        exp = StressExperiment(src, rcfg, pipe, cfg.feature, cfg.merge).run()
        timings["eval_s"].append(time.perf_counter() - t0)
        measured = {k: float(np.mean([q[t][1][k] for _, t in cfg.pairs])) for k in q[cfg.pairs[0][1]][1]}
        if cfg.suite == "appearance":
            measured.update(segmenter_measures(src, exp, [f"{t}q" for _, t in cfg.pairs]))
        for c in _cells(exp, rcfg, cfg):
            rows.append({"suite": cfg.suite, "level": lv, "label": label, **measured, **c})
    results = {
        "suite": cfg.suite,
        "stress": cfg.to_dict(),
        "experiment": ecfg.to_dict(),
        "labels": ecfg.labels,
        "common_level0": common_level0_note(cfg, ecfg, base),
        "rows": rows,
        "agreement": data.agreement(cfg) if extra else None,
    }
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(out / f"stress_{cfg.suite}.json", results)  # same config and seed: same bytes
    write_outputs(results, out)
    # Wall-clock figures and paths vary between identical runs: kept apart from the results.
    atomic_write_json(out / f"stress_{cfg.suite}_run.json", {"data_root": str(data.root), "timings": timings})
    return {**results, "data_root": str(data.root), "timings": timings}
