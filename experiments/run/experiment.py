"""The experiment runner: graphs -> GCN models -> score tables -> planners -> episodes.

It works on any NCLT-layout dataset (synthetic renders or real NCLT) through
:class:`DataSource`, which maps the protocol's season codes (EX, WI, SP, SU,
AU) to session folders. Each stage is cached by :class:`experiments.run.pipeline.Pipeline`
under a content key (hashes of its input arrays plus the settings it uses), so a
second run reuses everything and a changed input or setting rebuilds only what
depends on it.

The outputs of :meth:`Experiment.run` are plain arrays and dicts;
:mod:`experiments.report.results` turns them into ``results.json``, tables, plots and
``report.md``.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

import s3g.baselines
import s3g.env
import s3g.episodes
import s3g.gcn
import s3g.particle_filter
import s3g.planner
import s3g.training
from common.files import atomic_open, atomic_write_bytes
from common.seeds import derive_seed
from common.source_hash import source_digest
from experiments.run.config import ExperimentConfig
from experiments.run.jobs import (
    _cached_only,
    _episodes_job,
    _gcn_job,
    _nnql_job,
    _write_files,
    graph_executor,
    parallel_map,
    score_key,
)
from experiments.run.labels import prepare_labels
from experiments.run.pipeline import Pipeline
from experiments.run.planning import PlanningRun, run_planning
from experiments.run.protocol import (
    SessionTable,
    pair_name,
    session_table,
)
from experiments.run.scoring import digest_arrays, fit_baseline, predict_all
from experiments.run.source import DataSource
from s3g.episodes import EpisodeStats
from s3g.graph_dataset import GraphDataset, build_graph_dataset
from s3g.places import PlaceGrid
from s3g.planner import NNQL, FixedStep, RandomStep
from s3g.training import load_model

__all__ = ["Experiment", "GCN_SPECS", "TABLE_A_COMBOS", "METHODS", "POLICIES"]

METHODS = ("gcn", "knn", "nbnn")
#: (feature, merge) of every Table A column.
TABLE_A_COMBOS = (("s", True), ("brs", True), ("s", False), ("brs", False))
#: GCN models trained on EX: (feature, merge, edges). Table A uses edges=True
#: (nodes + edges, the paper's method); Table B adds 3-hot and the predefined-regions
#: graph (which has no edge codes); the edge ablation adds BRS nodes-only.
GCN_SPECS = (
    ("s", True, True),
    ("brs", True, True),
    ("s", False, True),
    ("brs", False, True),
    ("3hot", True, True),
    ("grid", True, False),
    ("brs", True, False),
)
#: Policies evaluated: passive random step, passive fixed step, and the NNQL planner.
POLICIES = ("random", "fixed", "nnql")


class Experiment:
    """One run of the protocol over a data source.

    Args:
        source: the sessions.
        cfg: the experiment config.
        pipe: stage runner (cache and progress).
    """

    gcn_specs = GCN_SPECS  #: the GCNs trained (a subclass may train fewer)

    def __init__(self, source: DataSource, cfg: ExperimentConfig, pipe: Pipeline) -> None:
        self.src, self.cfg, self.pipe = source, cfg, pipe
        self.seasons = list(cfg.sessions)
        self.datasets: dict[tuple[str, bool], GraphDataset] = {}
        self.tables: dict[str, SessionTable] = {}
        self.grid: PlaceGrid | None = None
        self.scores: dict[str, np.ndarray] = {}
        self.models: dict[tuple[str, bool, bool], object] = {}
        self.model_info: dict[str, dict] = {}
        self.planners: dict[tuple[str, str, bool, str], NNQL] = {}
        self.planner_keys: dict[tuple[str, str, bool, str], str] = {}
        self.episodes: dict[str, EpisodeStats] = {}
        self.baselines_fitted: dict[str, object] = {}
        self.planning: PlanningRun | None = None
        #: The label source actually read (:func:`experiments.run.labels.prepare_labels`'s record).
        self.labels_info: dict = {"labels": cfg.labels}

    # ------------------------------------------------------------------ graphs
    def build_graphs(self) -> None:
        """Scene graphs of every session, with and without region merging (cached), from ``cfg.labels``'s labels."""
        self.src, self.labels_info = prepare_labels(self.cfg, self.pipe, self.src)
        self.pipe.header("graphs", f"{len(self.seasons)} sessions x merge/no-merge")
        cache = self.pipe.cache_root / "graphs"
        if self.pipe.fresh and cache.exists():
            shutil.rmtree(cache)
        with graph_executor(self.cfg, self.src, self.seasons) as executor:
            for season in self.seasons:
                for merge in (True, False):
                    self.datasets[(season, merge)] = build_graph_dataset(
                        self.src.root,
                        self.src.sessions[season],
                        merge=merge,
                        labels_root=self.src.labels_root,
                        cache_dir=cache,
                        progress=self.pipe.progress,
                        executor=executor,
                    )
        ex = self.datasets[(self.cfg.train_session, True)]
        self.grid = PlaceGrid.from_poses(ex.poses[:, :2], nx=self.cfg.grid[0], ny=self.cfg.grid[1])
        for season in self.seasons:
            ds = self.datasets[(season, True)]
            self.tables[season] = session_table(season, ds.utimes, ds.poses[:, :2], ds.labels(self.grid))

    def _dataset_digest(self, season: str, merge: bool) -> str:
        ds = self.datasets[(season, merge)]
        codes = np.concatenate([it.graph.code for it in ds.items] + [np.zeros(0, np.int64)])
        attrs = np.concatenate([it.graph.edge_attr for it in ds.items] + [np.zeros(0, np.int64)])
        n = np.array([it.graph.num_nodes for it in ds.items], np.int64)
        regions = np.array([it.regions for it in ds.items], np.float32)
        return digest_arrays(ds.utimes, ds.poses, codes, attrs, n, regions, extra=f"{season}|{merge}")

    # ------------------------------------------------------------------ models
    def train_models(self) -> None:
        """The GCNs of :data:`GCN_SPECS`, trained once on the training session (cached)."""
        cfg = self.cfg
        ex = cfg.train_session
        self.pipe.header("train GCN", f"{len(self.gcn_specs)} models on {ex}")
        labels = self.tables[ex].place
        c = self.grid.num_classes
        tc = cfg.train
        specs = []
        for feature, merge, edges in self.gcn_specs:
            mc = replace(cfg.gcn, features=feature, edges=edges, num_classes=c)
            seed = derive_seed(cfg.seed, "gcn", feature, int(merge), int(edges), bits=32)
            desc = json.dumps(
                {"model": mc.to_dict(), "train": tc.__dict__, "seed": seed, "grid": self.grid.to_dict()}, sort_keys=True
            )
            key = digest_arrays(
                labels, extra=self._dataset_digest(ex, merge) + desc + source_digest(s3g.gcn, s3g.training)
            )
            job = (list(self.datasets[(ex, merge)].items), labels, mc, tc, seed, self.grid, merge)
            specs.append(((feature, merge, edges), key, job))
        todo = [sp for sp in specs if not self.pipe.is_cached("models", sp[1])]
        for sp in specs:
            if sp[1] not in {t[1] for t in todo}:
                self.pipe.stage("models", sp[1], _cached_only)  # a cache hit: recorded, nothing built
        work = sum(len(sp[2][0]) for sp in todo) * cfg.train.epochs
        t, before = time.perf_counter(), self.pipe.timings.get("models", 0.0)
        results = parallel_map(_gcn_job, [sp[2] for sp in todo], self.workers(work))
        for ((feature, merge, edges), key, _), files in self.pipe.bar(
            zip(todo, results, strict=True), "GCN models", total=len(todo), unit="model"
        ):
            self.pipe.stage(
                "models",
                key,
                lambda out, files=files: _write_files(out, files),
                meta={"feature": feature, "merge": merge, "edges": edges},
            )
        # Worker time (parallel_map) plus the writes, less what stage() already counted in this window.
        self.pipe.add_time("models", time.perf_counter() - t - (self.pipe.timings.get("models", 0.0) - before))
        for (feature, merge, edges), key, job in specs:
            clf, _, info = load_model(self.pipe.entry("models", key))
            self.models[(feature, merge, edges)] = clf
            self.model_info[f"{feature}|{int(merge)}|{int(edges)}"] = {
                "key": key,
                "seed": job[4],
                "best_epoch": info.get("best_epoch"),
                "epochs_run": len(info.get("history", [])),
            }

    # ------------------------------------------------------------------ scores
    def _score_requests(self) -> list[tuple[str, str, bool, bool, str, str]]:
        cfg, ex = self.cfg, self.cfg.train_session
        req = []
        for feature, merge, edges in self.gcn_specs:
            for q in self.seasons:
                req.append(("gcn", feature, merge, edges, "-", q))
        maps = sorted({m for m, _ in cfg.pairs})
        for method in ("knn", "nbnn"):
            for feature, merge in TABLE_A_COMBOS:
                for m in maps:  # the planner's training domain: map-season queries, EX database
                    req.append((method, feature, merge, False, ex, m))
                for m, t in cfg.pairs:  # evaluation: test-season queries, map-season database
                    req.append((method, feature, merge, False, m, t))
            for db in self.seasons:  # season confusion, BRS with merging
                for q in self.seasons:
                    req.append((method, "brs", True, False, db, q))
        return list(dict.fromkeys(req))

    def compute_scores(self) -> None:
        """Every score table the protocol needs, as one cached stage."""
        reqs = self._score_requests()
        self.pipe.header("score tables", f"{len(reqs)} (method, feature, merge, db, query) tables")
        parts = [self.model_info[k]["key"] for k in sorted(self.model_info)]
        parts += [self._dataset_digest(r, m) for r in self.seasons for m in (True, False)]
        key = digest_arrays(
            extra="|".join(parts)
            + f"|k={self.cfg.knn_k}|"
            + json.dumps(self.grid.to_dict())
            + source_digest(s3g.baselines, s3g.gcn)
        )

        def build(out: Path) -> None:
            tables: dict[str, np.ndarray] = {}
            fitted: dict[tuple, object] = {}
            for method, feature, merge, edges, db, q in self.pipe.bar(reqs, "scores", unit="table"):
                items = self.datasets[(q, merge)].items
                if method == "gcn":
                    clf = self.models[(feature, merge, edges)]
                else:
                    fk = (method, feature, merge, db)
                    if fk not in fitted:
                        fitted[fk] = fit_baseline(
                            method,
                            feature,
                            self.datasets[(db, merge)].items,
                            self.tables[db].place,
                            self.grid.num_classes,
                            self.cfg.knn_k,
                        )
                    clf = fitted[fk]
                tables[score_key(method, feature, merge, edges, db, q)] = predict_all(clf, items)
            with atomic_open(out / "scores.npz") as fh:
                np.savez(fh, **{k.replace("|", "~"): v for k, v in tables.items()})

        path = self.pipe.stage("scores", key, build, meta={"tables": len(reqs)})
        with np.load(path / "scores.npz", allow_pickle=False) as z:
            self.scores = {k.replace("~", "|"): z[k] for k in z.files}

    def eval_scores(self, method: str, feature: str, merge: bool, edges: bool, map_season: str, query_season: str):
        """Score table of the test session for one pair (GCN: its own; baselines: map database)."""
        db = "-" if method == "gcn" else map_season
        return self.scores[score_key(method, feature, merge, edges, db, query_season)]

    def train_scores(self, method: str, feature: str, merge: bool, edges: bool, map_season: str):
        """Score table of the map session as NNQL training queries (baselines: EX database)."""
        db = "-" if method == "gcn" else self.cfg.train_session
        return self.scores[score_key(method, feature, merge, edges, db, map_season)]

    # ---------------------------------------------------------------- planners
    def train_planners(self) -> None:
        """NNQL per (method, feature, merge, map season), trained through the env on the map season."""
        cfg = self.cfg
        maps = sorted({m for m, _ in cfg.pairs})
        jobs = [(meth, f, mg, m) for meth in METHODS for f, mg in TABLE_A_COMBOS for m in maps]
        self.pipe.header("train NNQL", f"{len(jobs)} planners x {cfg.nnql_episodes} episodes on the map seasons")
        ncfg = cfg.nnql
        specs = []
        for meth, f, mg, m in jobs:
            edges = meth == "gcn"
            sc = self.train_scores(meth, f, mg, edges, m)
            tab = self.tables[m]
            seed = derive_seed(cfg.seed, "nnql", meth, f, int(mg), m, bits=32)
            desc = json.dumps(
                {
                    "nnql": ncfg.__dict__,
                    "episodes": cfg.nnql_episodes,
                    "seed": seed,
                    "env": asdict(cfg.env),
                    "filter": asdict(cfg.filter),
                },
                sort_keys=True,
            )
            key = digest_arrays(
                sc, tab.along_m, tab.place, extra=desc + source_digest(s3g.env, s3g.particle_filter, s3g.planner)
            )
            specs.append(((meth, f, mg, m), key, (sc, tab.along_m, tab.place, cfg.to_dict(), ncfg.__dict__, seed)))
        todo = [sp for sp in specs if not self.pipe.is_cached("planners", sp[1])]
        for sp in specs:
            if sp[1] not in {t[1] for t in todo}:
                self.pipe.stage("planners", sp[1], _cached_only)  # a cache hit: recorded, nothing built
        work = len(todo) * cfg.nnql_episodes * cfg.env.horizon
        t, before = time.perf_counter(), self.pipe.timings.get("planners", 0.0)
        results = parallel_map(_nnql_job, [sp[2] for sp in todo], self.workers(work))
        for (job, key, _), blob in self.pipe.bar(
            zip(todo, results, strict=True), "NNQL planners", total=len(todo), unit="planner"
        ):
            self.pipe.stage(
                "planners",
                key,
                lambda out, blob=blob: atomic_write_bytes(out / "nnql.npz", blob),
                meta=dict(zip(("method", "feature", "merge", "map"), job, strict=True)),
            )
        # Worker time (parallel_map) plus the writes, less what stage() already counted in this window.
        self.pipe.add_time("planners", time.perf_counter() - t - (self.pipe.timings.get("planners", 0.0) - before))
        for job, key, _ in specs:
            self.planners[job] = NNQL.load(self.pipe.entry("planners", key) / "nnql.npz")
            self.planner_keys[job] = key

    def workers(self, work: int) -> int:
        """Worker processes for a stage of ``work`` units (optimizer or filter steps).

        Config ``workers`` (0 = CPU cores) when the stage is big enough to repay
        spawning processes (each imports torch: seconds), else 1 (in-process).
        """
        return (self.cfg.workers or os.cpu_count() or 1) if work > 50_000 else 1

    # -------------------------------------------------------------- evaluation
    def _cells(self) -> list[tuple[str, str, bool, bool, tuple[str, ...]]]:
        """(method, feature, merge, edges, policies) of every evaluated cell."""
        cells = [(meth, f, mg, meth == "gcn", POLICIES) for meth in METHODS for f, mg in TABLE_A_COMBOS]
        cells += [
            ("gcn", "3hot", True, True, ("random", "fixed")),
            ("gcn", "grid", True, False, ("random", "fixed")),
            ("gcn", "brs", True, False, ("random", "fixed")),
        ]
        return cells

    def policy(self, kind: str, meth: str, feature: str, merge: bool, map_season: str, seed: int):
        """The step policy of one evaluation run."""
        if kind == "random":
            return RandomStep(
                np.random.default_rng(derive_seed(seed, "random-step", bits=32)), self.cfg.env.num_actions
            )
        if kind == "fixed":
            return FixedStep(self.cfg.fixed_step_m, self.cfg.env.num_actions)
        return self.planners[(meth, feature, merge, map_season)]

    def evaluate(self) -> None:
        """Episodes of every cell, pair and policy (one cached stage)."""
        cfg = self.cfg
        runs = [(c, p, pol) for c in self._cells() for p in cfg.pairs for pol in c[4]]
        self.pipe.header("episodes", f"{len(runs)} runs x {cfg.episodes_per_pair} episodes")
        parts = [digest_arrays(self.eval_scores(m, f, mg, e, p[0], p[1])) for (m, f, mg, e, _), p, _ in runs]
        parts += [k for _, k in sorted(self.planner_keys.items())]
        parts.append(source_digest(s3g.env, s3g.episodes, s3g.particle_filter, s3g.planner))
        proto = cfg.stage_key("seed", "episodes_per_pair", "env", "filter", "fixed_step_m", "pairs")
        key = digest_arrays(*[self.tables[r].along_m for r in self.seasons], extra="|".join(parts) + proto)

        def build(out: Path) -> None:
            jobs = []
            for (meth, f, mg, e, _), (m, t), pol in runs:
                seed = derive_seed(cfg.seed, "episodes", pair_name((m, t)), bits=32)
                jobs.append(
                    (
                        self.tables[t],
                        self.eval_scores(meth, f, mg, e, m, t),
                        self.tables[m],
                        cfg.to_dict(),
                        self.policy(pol, meth, f, mg, m, seed),
                        seed,
                    )
                )
            arrays = {}
            work = len(jobs) * cfg.episodes_per_pair * (cfg.env.horizon + 1)
            done = parallel_map(_episodes_job, jobs, self.workers(work))
            for ((meth, f, mg, e, _), (m, t), pol), st in self.pipe.bar(
                zip(runs, done, strict=True), "episodes", total=len(runs), unit="run"
            ):
                name = f"{meth}~{f}~{int(mg)}~{int(e)}~{pair_name((m, t))}~{pol}"
                arrays[name + "~correct"], arrays[name + "~actions"] = st.correct, st.actions
                arrays[name + "~rewards"] = st.rewards
            with atomic_open(out / "episodes.npz") as fh:
                np.savez(fh, **arrays)

        path = self.pipe.stage("episodes", key, build, meta={"runs": len(runs)})
        with np.load(path / "episodes.npz", allow_pickle=False) as z:
            names = sorted({k.rsplit("~", 1)[0] for k in z.files})
            for n in names:
                self.episodes[n.replace("~", "|")] = EpisodeStats(
                    z[n + "~correct"], z[n + "~actions"], z[n + "~rewards"]
                )

    def episode_stats(self, meth: str, f: str, mg: bool, e: bool, pair: tuple[str, str], pol: str) -> EpisodeStats:
        """Stats of one evaluation run."""
        return self.episodes[f"{meth}|{f}|{int(mg)}|{int(e)}|{pair_name(pair)}|{pol}"]

    def run(self) -> Experiment:
        """All stages, in order."""
        self.build_graphs()
        self.train_models()
        self.compute_scores()
        self.train_planners()
        self.evaluate()
        self.planning = run_planning(self)
        return self
