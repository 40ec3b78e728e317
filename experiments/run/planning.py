"""The ``planning`` stage: viewpoint planners against passive steps and oracles on paired episodes.

On the headline cell (:data:`PLANNING_CELL`: GCN, BRS nodes, region merging) and every
pair, each policy of :func:`planning_policies` runs ``cfg.planning_episodes`` episodes
from the pair's Table A episode seed, so episode ``e`` has the same start frame and filter
randomness under every policy (:func:`s3g.episodes.evaluate`):

- passive: ``random`` (uniform step), ``fixed-5`` and ``fixed-10`` (``fixed-A`` where the
  action set is smaller); they see nothing;
- learned, trained on the map season (map-season queries on its own route) with each seed of
  ``cfg.planning_seeds``: ``nnql-paper`` (the paper's NNQL: RR state, final-viewpoint
  reward, the experiment's ``nnql`` config and ``nnql_episodes``), ``fq-final`` and
  ``fq-every`` (fitted Q on the belief features of :mod:`s3g.belief`, final-viewpoint vs
  every-viewpoint reward, ``cfg.planning_train_episodes``); they see no ground truth;
- oracles that know the true position: ``oracle-greedy`` (best next move through the exact
  filter) and ``oracle-beam`` (beam search over the whole horizon, width :data:`BEAM_WIDTH`).

Learning curves (:func:`_curve_job`) train each learned planner at the budgets of
``cfg.planning_curve`` on the first pair with the first seed. Pair and curve jobs run in
worker processes (:func:`experiments.run.jobs.parallel_map`); the stage is cached like the
others. :mod:`experiments.report.planning` turns the arrays into ``results.json["planning"]``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import s3g.belief
import s3g.env
import s3g.episodes
import s3g.filter_branches
import s3g.fitted_q
import s3g.oracles
import s3g.particle_filter
import s3g.planner
from common.seeds import derive_seed
from common.source_hash import source_digest
from experiments.run.config import ExperimentConfig
from experiments.run.jobs import parallel_map
from experiments.run.protocol import make_env, pair_name
from experiments.run.scoring import digest_arrays
from s3g.episodes import evaluate, learning_curve
from s3g.fitted_q import FittedQ, FittedQConfig
from s3g.oracles import BeamOracle, GreedyOracle
from s3g.planner import NNQL, FixedStep, RandomStep

__all__ = ["PLANNING_CELL", "LEARNED", "BEAM_WIDTH", "PlanningRun", "planning_policies", "run_planning"]

#: (method, feature, merge, edges) of the planning cell.
PLANNING_CELL = ("gcn", "brs", True, True)
#: Learned planners: name -> (env observation, env reward).
LEARNED = {"nnql-paper": ("rr", "final"), "fq-final": ("belief", "final"), "fq-every": ("belief", "every")}
BEAM_WIDTH = 4


def planning_policies(num_actions: int) -> dict[str, str]:
    """Policy name -> kind (``passive``, ``learned``, ``oracle``), in report order."""
    fixed = sorted({m for m in (5, 10) if m <= num_actions} | {min(10, num_actions)})
    out = {"random": "passive", **{f"fixed-{m}": "passive" for m in fixed}}
    out.update({name: "learned" for name in LEARNED})
    out.update({"oracle-greedy": "oracle", "oracle-beam": "oracle"})
    return out


@dataclass(frozen=True)
class PlanningRun:
    """The planning stage's outputs.

    Attributes:
        correct: pair name -> policy name -> top-1 correct at each viewpoint: (E, T+1) bool,
            learned planners (S, E, T+1) bool, one slice per training seed.
        curves: learned planner -> one dict per budget (``episodes``, ``top1_all``, ``top1_final``).
        curve_pair: the pair the curves were measured on.
        train_seeds: learned planner -> map season -> its training seeds.
        episode_seeds: pair name -> the evaluation seed.
    """

    correct: dict[str, dict[str, np.ndarray]]
    curves: dict[str, list[dict]]
    curve_pair: str
    train_seeds: dict[str, dict[str, list[int]]]
    episode_seeds: dict[str, int]


def _train(name: str, env, cfg: ExperimentConfig, episodes: int, seed: int):
    n = int(env.action_space.n)
    if name == "nnql-paper":
        agent = NNQL(env.observation_space.shape[0], n, cfg.nnql)
        agent.learn(env, episodes, np.random.default_rng(seed), progress=False)
        return agent
    agent = FittedQ(n, FittedQConfig(horizon=cfg.env.horizon))
    agent.learn(env, episodes, np.random.default_rng(seed))
    return agent


def _budget(name: str, cfg: ExperimentConfig) -> int:
    return cfg.nnql_episodes if name == "nnql-paper" else cfg.planning_train_episodes


def _pair_job(args: tuple) -> dict[str, np.ndarray]:
    """Every policy on one pair (a worker-process job)."""
    test, scores, route, route_scores, cfg_dict, seed, seeds = args
    cfg = ExperimentConfig.from_dict(cfg_dict)
    n, a = cfg.planning_episodes, cfg.env.num_actions
    envs = {o: make_env(test, scores, route, cfg, obs=o) for o in ("rr", "belief")}
    fixed = {name: FixedStep(int(name.split("-")[1]), a) for name in planning_policies(a) if name.startswith("fixed-")}
    out: dict[str, np.ndarray] = {}
    for name, pol in {
        "random": RandomStep(np.random.default_rng(derive_seed(seed, "random-step", bits=32)), a),
        **fixed,
        "oracle-greedy": GreedyOracle(envs["rr"]),
        "oracle-beam": BeamOracle(envs["rr"], BEAM_WIDTH),
    }.items():
        out[name] = evaluate(envs["rr"], pol, n, seed).correct
    for name, (obs, reward) in LEARNED.items():
        per = []
        for s in seeds[name]:
            agent = _train(
                name, make_env(route, route_scores, route, cfg, obs=obs, reward=reward), cfg, _budget(name, cfg), s
            )
            per.append(evaluate(envs[obs], agent, n, seed).correct)
        out[name] = np.stack(per)
    return out


def _curve_job(args: tuple) -> list[dict]:
    """Learning curve of one learned planner on one pair (a worker-process job)."""
    name, test, scores, route, route_scores, cfg_dict, seed, train_seed = args
    cfg = ExperimentConfig.from_dict(cfg_dict)
    obs, reward = LEARNED[name]

    def train(n: int):
        return _train(name, make_env(route, route_scores, route, cfg, obs=obs, reward=reward), cfg, n, train_seed)

    env = make_env(test, scores, route, cfg, obs=obs)
    return learning_curve(train, env, cfg.planning_curve, cfg.planning_episodes, seed)


def run_planning(exp) -> PlanningRun:
    """The planning stage of a :class:`~experiments.run.experiment.Experiment` (cached)."""
    cfg, pipe = exp.cfg, exp.pipe
    meth, f, mg, e = PLANNING_CELL
    pairs = list(cfg.pairs)
    names = [pair_name(p) for p in pairs]
    pipe.header(
        "planning",
        f"{len(planning_policies(cfg.env.num_actions))} policies x {len(pairs)} pairs x {cfg.planning_episodes} "
        f"episodes, {len(cfg.planning_seeds)} training seeds, curves at {list(cfg.planning_curve)}",
    )
    ep_seeds = {pair_name(p): derive_seed(cfg.seed, "episodes", pair_name(p), bits=32) for p in pairs}
    maps = sorted({m for m, _ in pairs})
    train_seeds = {
        name: {m: [derive_seed(cfg.seed, "planning", name, m, s, bits=32) for s in cfg.planning_seeds] for m in maps}
        for name in LEARNED
    }

    def inputs(p):
        m, t = p
        return (
            exp.tables[t],
            exp.eval_scores(meth, f, mg, e, m, t),
            exp.tables[m],
            exp.train_scores(meth, f, mg, e, m),
        )

    arrays = [a for p in pairs for a in (*inputs(p)[1::2], exp.tables[p[0]].along_m, exp.tables[p[1]].along_m)]
    arrays += [exp.tables[r].place for r in sorted({s for p in pairs for s in p})]
    proto = cfg.stage_key(
        "seed",
        "pairs",
        "env",
        "filter",
        "nnql",
        "nnql_episodes",
        "planning_episodes",
        "planning_train_episodes",
        "planning_seeds",
        "planning_curve",
    )
    src = source_digest(
        s3g.belief,
        s3g.env,
        s3g.episodes,
        s3g.filter_branches,
        s3g.fitted_q,
        s3g.oracles,
        s3g.particle_filter,
        s3g.planner,
    )
    key = digest_arrays(*arrays, extra=proto + src + json.dumps(PLANNING_CELL) + f"beam={BEAM_WIDTH}")
    cd = cfg.to_dict()
    curve_pair = pairs[0]

    def build(out: Path) -> None:
        jobs = [
            (_pair_job, (*inputs(p), cd, ep_seeds[pair_name(p)], {k: v[p[0]] for k, v in train_seeds.items()}))
            for p in pairs
        ]
        jobs += [
            (_curve_job, (name, *inputs(curve_pair), cd, ep_seeds[pair_name(curve_pair)], v[curve_pair[0]][0]))
            for name, v in train_seeds.items()
        ]
        work = len(pairs) * cfg.planning_episodes * (cfg.env.horizon + 1) * 20
        done = list(pipe.bar(parallel_map(_dispatch, jobs, exp.workers(work)), "planning", len(jobs), "job"))
        blob = {}
        for n, res in zip(names, done[: len(pairs)], strict=True):
            blob.update({f"{n}~{k}": v for k, v in res.items()})
        with open(out / "planning.npz", "wb") as fh:
            np.savez(fh, **blob)
        curves = dict(zip(LEARNED, done[len(pairs) :], strict=True))
        (out / "curves.json").write_text(json.dumps(curves, sort_keys=True))

    path = pipe.stage("planning", key, build, meta={"pairs": names})
    correct: dict[str, dict[str, np.ndarray]] = {n: {} for n in names}
    with np.load(path / "planning.npz", allow_pickle=False) as z:
        for k in z.files:
            n, pol = k.split("~")
            correct[n][pol] = z[k]
    order = list(planning_policies(cfg.env.num_actions))
    correct = {n: {pol: d[pol] for pol in order} for n, d in correct.items()}
    curves = json.loads((path / "curves.json").read_text())
    return PlanningRun(correct, curves, pair_name(curve_pair), train_seeds, ep_seeds)


def _dispatch(job: tuple):
    fn, args = job
    return fn(args)
