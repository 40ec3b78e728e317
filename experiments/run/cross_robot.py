"""The cross-robot protocol: a map recorded by one robot, queried by another (config ``robots``).

For every (map robot, query robot) pair of the rigs in ``cfg.robots`` and every season pair
of the main protocol, it runs the main protocol's VPR and VPR+VP episodes with:

- ``gcn-map``: the GCN (BRS features, merging, edges) trained on the *map robot's* EX session;
- ``gcn-pooled``: one GCN trained on *all robots'* EX sessions pooled (the shared vocabulary);
- ``knn`` / ``nbnn``: the map robot's map session as the database;

each in both node encodings of :data:`s3g.encodings.ENCODINGS`: the paper's BRS (image thirds,
area in pixels) and the rig-aware ``brs-rig`` (angles from the optical axis, area over f²),
so the table shows whether a rig-aware vocabulary transfers better between rigs. The NNQL
planner of a row is trained, as in the main protocol, on the map robot's map season.

Each robot is its rig's forward camera (:func:`robot_rig`), rendered into one multi-rig
dataset (``<kind>/<session>/<rig>/Cam<k>/``, :mod:`common.layout`), each at the fraction of
its own resolution that ``render_size`` is of NCLT Cam5's; ``nclt-cam5`` renders exactly the
main protocol's frames. Every stage has the main runner's cache keys and seeds, so where the
setup is the same (the ``nclt-cam5`` diagonal in BRS) the models, planners and numbers are
the main protocol's own.
:mod:`experiments.report.robots` writes ``table_robots.md``.
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np

import s3g.baselines
import s3g.env
import s3g.episodes
import s3g.gcn
import s3g.particle_filter
import s3g.planner
import s3g.training
from common.files import atomic_open
from common.seeds import derive_seed
from common.source_hash import source_digest
from experiments.run.experiment import Experiment
from experiments.run.jobs import _episodes_job, _nnql_job, parallel_map
from experiments.run.protocol import SessionTable, pair_name, session_table
from experiments.run.robot_render import render_robots, robot_rig
from experiments.run.scoring import digest_arrays, fit_baseline, predict_all
from s3g.encodings import ENCODINGS, rig_aware_graph
from s3g.graph_dataset import build_graph_dataset
from s3g.intrinsics import CameraIntrinsics, read_intrinsics
from s3g.planner import NNQL
from s3g.training import load_model

__all__ = ["CLASSIFIERS", "CrossRobot", "run_cross_robot"]

#: Rows of the cross-robot table (each in every encoding).
CLASSIFIERS = ("gcn-map", "gcn-pooled", "knn", "nbnn")


def _cached_batch(pipe, stage: str, keys: dict, run_jobs, write, desc: str) -> None:
    """Build the entries of ``keys`` (name -> cache key) of ``stage`` that are not cached yet.

    ``run_jobs(names)`` returns the results of the missing names, in order (in worker
    processes); ``write(folder, result)`` stores one. A hit is recorded as the main runner does.
    """
    from experiments.run.jobs import _cached_only

    todo = [n for n, k in keys.items() if not pipe.is_cached(stage, k)]
    for n, k in keys.items():
        if n not in todo:
            pipe.stage(stage, k, _cached_only)
    t = time.perf_counter()
    done = run_jobs(todo) if todo else []
    for n, res in pipe.bar(zip(todo, done, strict=True), desc, total=len(todo), unit="job"):
        pipe.stage(stage, keys[n], lambda out, res=res: write(out, res), meta={"cross_robot": str(n)})
    pipe.add_time(f"robot {stage}", time.perf_counter() - t)  # the work ran in worker processes


def _digest(items: list, season: str) -> str:
    """The main runner's dataset digest (``Experiment._dataset_digest``) of a list of graph items."""
    z = np.zeros(0, np.int64)
    return digest_arrays(
        np.array([it.utime for it in items], np.int64),
        np.array([it.pose for it in items], np.float64).reshape(-1, 6),
        np.concatenate([it.graph.code for it in items] + [z]),
        np.concatenate([it.graph.edge_attr for it in items] + [z]),
        np.array([it.graph.num_nodes for it in items], np.int64),
        np.array([it.regions for it in items], np.float32),
        extra=f"{season}|True",
    )


class CrossRobot:
    """The cross-robot stages over a finished main :class:`Experiment` (its grid, pairs, pipeline).

    Args:
        exp: the main experiment (``exp.cfg.robots`` non-empty).
        root: the multi-rig dataset (:func:`render_robots`).
    """

    def __init__(self, exp: Experiment, root: Path) -> None:
        self.exp, self.cfg, self.pipe, self.root = exp, exp.cfg, exp.pipe, Path(root)
        self.robots = list(self.cfg.robots)
        self.cameras: dict[str, tuple[str, CameraIntrinsics]] = {}
        self.items: dict[tuple[str, str, str], list] = {}  # (robot, season, encoding) -> graph items
        self.tables: dict[tuple[str, str], SessionTable] = {}
        self.digests: dict[tuple[str, str, str], str] = {}
        self.models: dict[tuple[str, str], object] = {}  # (robot or "pooled", encoding)
        self.model_keys: dict[tuple[str, str], str] = {}
        self.seeds: dict[str, int] = {}
        self.scores: dict[str, np.ndarray] = {}
        self.planners: dict[tuple[str, str, str, str], NNQL] = {}
        self.planner_keys: dict[tuple[str, str, str, str], str] = {}
        self.episodes: dict[str, s3g.episodes.EpisodeStats] = {}

    # ------------------------------------------------------------------ graphs
    def build_graphs(self) -> None:
        """S2Gs of every robot's sessions (merged, cached), in both encodings, with their tables."""
        cfg, grid = self.cfg, self.exp.grid
        self.pipe.header("robot graphs", f"{len(self.robots)} robots x {len(cfg.sessions)} sessions")
        for r in self.robots:
            cam = robot_rig(r, cfg.render_size).cameras[0].name
            self.cameras[r] = (cam, read_intrinsics(self.root, r, cam))
            for s in cfg.sessions:
                ds = build_graph_dataset(
                    self.root,
                    s,
                    merge=True,
                    cache_dir=self.pipe.cache_root / "graphs",
                    progress=self.pipe.progress,
                    rig=r,
                    camera=cam,
                )
                brs = list(ds.items)
                rig = [dataclasses.replace(it, graph=rig_aware_graph(it.graph, self.cameras[r][1])) for it in brs]
                for enc, items in (("brs", brs), ("brs-rig", rig)):
                    self.items[(r, s, enc)] = items
                    self.digests[(r, s, enc)] = _digest(items, s)
                self.tables[(r, s)] = session_table(s, ds.utimes, ds.poses[:, :2], ds.labels(grid))

    # ------------------------------------------------------------------ models
    def train_models(self) -> None:
        """GCN per (map robot, encoding) on its EX session, and per encoding on all robots' EX pooled."""
        cfg, ex, grid = self.cfg, self.cfg.train_session, self.exp.grid
        mc = dataclasses.replace(cfg.gcn, features="brs", edges=True, num_classes=grid.num_classes)
        src = source_digest(s3g.gcn, s3g.training)
        jobs = {}
        for enc in ENCODINGS:
            groups = {r: [r] for r in self.robots}
            groups["pooled"] = self.robots
            for name, members in groups.items():
                seed = derive_seed(cfg.seed, "gcn", enc, 1, 1, bits=32)  # the main runner's seed of its BRS GCN
                if name == "pooled":
                    seed = derive_seed(cfg.seed, "gcn-pooled", enc, bits=32)
                items = [it for r in members for it in self.items[(r, ex, enc)]]
                labels = np.concatenate([self.tables[(r, ex)].place for r in members])
                desc = json.dumps(
                    {"model": mc.to_dict(), "train": cfg.train.__dict__, "seed": seed, "grid": grid.to_dict()},
                    sort_keys=True,
                )
                digest = "|".join(self.digests[(r, ex, enc)] for r in members)
                key = digest_arrays(labels, extra=digest + desc + src)
                jobs[(name, enc)] = (key, (items, labels, mc, cfg.train, seed, grid, True))
                self.seeds[f"gcn|{name}|{enc}"] = seed
        self.pipe.header("robot GCNs", f"{len(jobs)} models ({len(self.robots)} map robots + pooled, x encodings)")
        work = sum(len(j[0]) for _, j in jobs.values()) * cfg.train.epochs
        from experiments.run.jobs import _gcn_job, _write_files

        _cached_batch(
            self.pipe,
            "models",
            {k: v[0] for k, v in jobs.items()},
            lambda todo: parallel_map(_gcn_job, [jobs[t][1] for t in todo], self.exp.workers(work)),
            lambda out, files: _write_files(out, files),
            "robot GCNs",
        )
        for name, (key, _) in jobs.items():
            self.models[name] = load_model(self.pipe.entry("models", key))[0]
            self.model_keys[name] = key

    # ------------------------------------------------------------------ scores
    def _score_name(self, clf: str, enc: str, mr: str, db: str, qr: str, q: str) -> str:
        if clf == "gcn-pooled":
            mr = "-"
        return f"{clf}|{enc}|{mr}|{'-' if clf.startswith('gcn') else db}|{qr}|{q}"

    def eval_name(self, clf: str, enc: str, mr: str, qr: str, pair: tuple[str, str]) -> str:
        """Score table of query robot ``qr``'s test session against map robot ``mr``'s map season."""
        return self._score_name(clf, enc, mr, pair[0], qr, pair[1])

    def train_name(self, clf: str, enc: str, mr: str, m: str) -> str:
        """Score table of the map robot's map season as NNQL training queries (baselines: its EX database)."""
        return self._score_name(clf, enc, mr, self.cfg.train_session, mr, m)

    def compute_scores(self) -> None:
        """Every score table of the cross-robot runs, as one cached stage."""
        cfg, grid = self.cfg, self.exp.grid
        maps = sorted({m for m, _ in cfg.pairs})
        req = {}
        for clf in CLASSIFIERS:
            for enc in ENCODINGS:
                for mr in self.robots:
                    for m in maps:
                        req[self.train_name(clf, enc, mr, m)] = (clf, enc, mr, cfg.train_session, mr, m)
                    for qr in self.robots:
                        for p in cfg.pairs:
                            req[self.eval_name(clf, enc, mr, qr, p)] = (clf, enc, mr, p[0], qr, p[1])
        self.pipe.header("robot scores", f"{len(req)} score tables")
        parts = [self.model_keys[k] for k in sorted(self.model_keys)] + [self.digests[k] for k in sorted(self.digests)]
        extra = "|".join(parts) + f"|k={cfg.knn_k}|{json.dumps(grid.to_dict())}"
        key = digest_arrays(extra=extra + source_digest(s3g.baselines, s3g.gcn))

        def build(out: Path) -> None:
            fitted, tables = {}, {}
            for name, (clf, enc, mr, db, qr, q) in self.pipe.bar(list(req.items()), "robot scores", unit="table"):
                if clf.startswith("gcn"):
                    model = self.models[("pooled" if clf == "gcn-pooled" else mr, enc)]
                else:
                    fk = (clf, enc, mr, db)
                    if fk not in fitted:
                        db_items, db_place = self.items[(mr, db, enc)], self.tables[(mr, db)].place
                        fitted[fk] = fit_baseline(clf, "brs", db_items, db_place, grid.num_classes, cfg.knn_k)
                    model = fitted[fk]
                tables[name] = predict_all(model, self.items[(qr, q, enc)])
            with atomic_open(out / "scores.npz") as fh:
                np.savez(fh, **{k.replace("|", "~"): v for k, v in tables.items()})

        path = self.pipe.stage("robot-scores", key, build, meta={"tables": len(req)})
        with np.load(path / "scores.npz", allow_pickle=False) as z:
            self.scores = {k.replace("~", "|"): z[k] for k in z.files}

    # ---------------------------------------------------------------- planners
    def train_planners(self) -> None:
        """NNQL per (classifier, encoding, map robot, map season), trained on the map robot's map season."""
        cfg = self.cfg
        maps = sorted({m for m, _ in cfg.pairs})
        src = source_digest(s3g.env, s3g.particle_filter, s3g.planner)
        jobs = {}
        for clf in CLASSIFIERS:
            for enc in ENCODINGS:
                for mr in self.robots:
                    for m in maps:
                        sc, tab = self.scores[self.train_name(clf, enc, mr, m)], self.tables[(mr, m)]
                        # the main runner's seed of the same (method, feature, merge, map season)
                        seed = derive_seed(cfg.seed, "nnql", "gcn" if clf == "gcn-map" else clf, enc, 1, m, bits=32)
                        desc = {
                            "nnql": cfg.nnql.__dict__,
                            "episodes": cfg.nnql_episodes,
                            "seed": seed,
                            "env": dataclasses.asdict(cfg.env),
                            "filter": dataclasses.asdict(cfg.filter),
                        }
                        key = digest_arrays(sc, tab.along_m, tab.place, extra=json.dumps(desc, sort_keys=True) + src)
                        job = (sc, tab.along_m, tab.place, cfg.to_dict(), cfg.nnql.__dict__, seed)
                        jobs[(clf, enc, mr, m)] = (key, job)
                        self.seeds[f"nnql|{clf}|{enc}|{m}"] = seed
        self.pipe.header("robot NNQL", f"{len(jobs)} planners x {cfg.nnql_episodes} episodes")
        work = len(jobs) * cfg.nnql_episodes * cfg.env.horizon
        from common.files import atomic_write_bytes

        _cached_batch(
            self.pipe,
            "planners",
            {k: v[0] for k, v in jobs.items()},
            lambda todo: parallel_map(_nnql_job, [jobs[t][1] for t in todo], self.exp.workers(work)),
            lambda out, blob: atomic_write_bytes(out / "nnql.npz", blob),
            "robot NNQL",
        )
        for k, (key, _) in jobs.items():
            self.planners[k] = NNQL.load(self.pipe.entry("planners", key) / "nnql.npz")
            self.planner_keys[k] = key

    # -------------------------------------------------------------- evaluation
    def runs(self) -> list[tuple[str, str, str, str, tuple[str, str], str]]:
        """(classifier, encoding, map robot, query robot, pair, policy) of every evaluation run."""
        pols = (self.cfg.passive, "nnql")
        return [
            (clf, enc, mr, qr, p, pol)
            for clf in CLASSIFIERS
            for enc in ENCODINGS
            for mr in self.robots
            for qr in self.robots
            for p in self.cfg.pairs
            for pol in pols
        ]

    @staticmethod
    def run_name(clf: str, enc: str, mr: str, qr: str, pair: tuple[str, str], pol: str) -> str:
        """Name of one evaluation run's episodes."""
        return f"{clf}|{enc}|{mr}|{qr}|{pair_name(pair)}|{pol}"

    def evaluate(self) -> None:
        """Episodes of every run (one cached stage), with the main protocol's episode seeds."""
        cfg, runs = self.cfg, self.runs()
        self.pipe.header("robot episodes", f"{len(runs)} runs x {cfg.episodes_per_pair} episodes")
        parts = [digest_arrays(self.scores[self.eval_name(c, e, mr, qr, p)]) for c, e, mr, qr, p, _ in runs]
        parts += [k for _, k in sorted(self.planner_keys.items())]
        parts.append(source_digest(s3g.env, s3g.episodes, s3g.particle_filter, s3g.planner))
        proto = cfg.stage_key("seed", "episodes_per_pair", "env", "filter", "fixed_step_m", "pairs", "passive")
        key = digest_arrays(*[t.along_m for _, t in sorted(self.tables.items())], extra="|".join(parts) + proto)

        def build(out: Path) -> None:
            jobs = []
            for clf, enc, mr, qr, (m, t), pol in runs:
                seed = derive_seed(cfg.seed, "episodes", pair_name((m, t)), bits=32)
                policy = self.planners[(clf, enc, mr, m)] if pol == "nnql" else self.exp.policy(pol, "", "", 1, m, seed)
                sc = self.scores[self.eval_name(clf, enc, mr, qr, (m, t))]
                jobs.append((self.tables[(qr, t)], sc, self.tables[(mr, m)], cfg.to_dict(), policy, seed))
            work = len(jobs) * cfg.episodes_per_pair * (cfg.env.horizon + 1)
            done = parallel_map(_episodes_job, jobs, self.exp.workers(work))
            arrays = {}
            for run, st in self.pipe.bar(zip(runs, done, strict=True), "robot episodes", total=len(runs), unit="run"):
                name = self.run_name(*run).replace("|", "~")
                arrays[name + "~correct"], arrays[name + "~actions"] = st.correct, st.actions
                arrays[name + "~rewards"] = st.rewards
            with atomic_open(out / "episodes.npz") as fh:
                np.savez(fh, **arrays)

        path = self.pipe.stage("robot-episodes", key, build, meta={"runs": len(runs)})
        with np.load(path / "episodes.npz", allow_pickle=False) as z:
            for n in sorted({k.rsplit("~", 1)[0] for k in z.files}):
                self.episodes[n.replace("~", "|")] = s3g.episodes.EpisodeStats(
                    z[n + "~correct"], z[n + "~actions"], z[n + "~rewards"]
                )

    def run(self) -> CrossRobot:
        """All stages, in order."""
        self.build_graphs()
        self.train_models()
        self.compute_scores()
        self.train_planners()
        self.evaluate()
        return self


def run_cross_robot(exp: Experiment, world_json: Path, executor=None) -> CrossRobot:
    """Render the robots (cached) and run every cross-robot stage over the finished main ``exp``."""
    main = exp.src.root if exp.src.kind == "synthetic" else None
    root = render_robots(exp.cfg, exp.pipe, Path(world_json), executor, main_root=main)
    return CrossRobot(exp, root).run()
