"""The stress curves' policies beyond the runner's: fixed 10 m steps and fitted Q on belief features.

The runner (:class:`experiments.run.experiment.Experiment`) evaluates the passive random step
(``VPR``) and the paper's NNQL planner (``VPR+VP``). Every stress level adds, on the same
episodes (the runner's episode seed per pair, so every comparison is paired):

- ``VPR fixed-10``: a fixed 10 m step (:class:`s3g.planner.FixedStep`, capped at the action set);
- ``VPR+VP belief``: :class:`s3g.fitted_q.FittedQ` (its default :class:`~s3g.fitted_q.FittedQConfig`
  at the env's horizon) on the env's belief features (``obs="belief"``), trained like NNQL on
  the map session's own route with the map session's training scores.

:func:`vp_gains` gives each planner's gain over the random step: the paired difference of
per-episode top-1 with its stratified bootstrap CI (:func:`experiments.run.stats.bootstrap_ci`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from common.seeds import derive_seed
from experiments.run.protocol import pair_name
from experiments.run.stats import bootstrap_ci
from s3g.env import ActiveLocalizationEnv
from s3g.episodes import EpisodeStats, ViewTable, evaluate
from s3g.fitted_q import FittedQ, FittedQConfig
from s3g.particle_filter import RouteMap
from s3g.planner import FixedStep

__all__ = ["EXTRA_POLICIES", "PLANNERS", "extra_stats", "vp_gains"]

#: (policy name, label) computed here.
EXTRA_POLICIES = (("fixed-10", "VPR fixed-10"), ("fq-belief", "VPR+VP belief"))
#: Learned planners whose VP gain a stress report shows: (label, name in the report).
PLANNERS = (("VPR+VP", "nnql-paper"), ("VPR+VP belief", "fq-belief"))


def _env(test, scores: np.ndarray, route, ecfg, obs: str) -> ActiveLocalizationEnv:
    table = ViewTable(test.along_m, test.place, scores)
    rmap = RouteMap(route.along_m, route.place, scores.shape[1])
    return ActiveLocalizationEnv(table, rmap, filter_config=ecfg.filter, config=ecfg.env, obs=obs)


def extra_stats(exp, ecfg, cfg, meth: str) -> dict[str, dict[str, EpisodeStats]]:
    """``{policy: {pair name: EpisodeStats}}`` of :data:`EXTRA_POLICIES` for one method.

    Args:
        exp: a finished :class:`~experiments.stress.sweep.StressExperiment`.
        ecfg: its experiment config (pairs with the ``<test>q`` query roles).
        cfg: the :class:`~experiments.stress.levels.StressConfig` (features, merge, ``fq_episodes``).
        meth: ``gcn``, ``knn`` or ``nbnn``.
    """
    edges = meth == "gcn"
    n_act = ecfg.env.num_actions
    out: dict[str, dict[str, EpisodeStats]] = {p: {} for p, _ in EXTRA_POLICIES}
    planners: dict[str, FittedQ] = {}
    for m, t in ecfg.pairs:
        seed = derive_seed(ecfg.seed, "episodes", pair_name((m, t)), bits=32)  # the runner's: paired episodes
        sc = exp.eval_scores(meth, cfg.feature, cfg.merge, edges, m, t)
        rr, belief = (_env(exp.tables[t], sc, exp.tables[m], ecfg, o) for o in ("rr", "belief"))
        n = ecfg.episodes_per_pair
        out["fixed-10"][pair_name((m, t))] = evaluate(rr, FixedStep(min(10, n_act), n_act), n, seed)
        if m not in planners:
            train = _env(
                exp.tables[m], exp.train_scores(meth, cfg.feature, cfg.merge, edges, m), exp.tables[m], ecfg, "belief"
            )
            fq = FittedQ(n_act, dataclasses.replace(FittedQConfig(), horizon=ecfg.env.horizon))
            fq.learn(
                train, cfg.fq_episodes, np.random.default_rng(derive_seed(ecfg.seed, "fq-belief", meth, m, bits=32))
            )
            planners[m] = fq
        out["fq-belief"][pair_name((m, t))] = evaluate(belief, planners[m], n, seed)
    return out


def vp_gains(stats: dict[str, dict[str, EpisodeStats]], *, rng: np.random.Generator, n_boot: int) -> dict[str, list]:
    """Per planner label of :data:`PLANNERS`: ``[lo, mean, hi]`` top-1 points over the random step.

    Args:
        stats: ``{label: {pair name: EpisodeStats}}`` with ``"VPR"`` and the planners' labels.
        rng: bootstrap resampling.
        n_boot: bootstrap replicates.
    """
    out = {}
    for label, _ in PLANNERS:
        diffs = [
            stats[label][p].correct.mean(axis=1) - stats["VPR"][p].correct.mean(axis=1) for p in sorted(stats["VPR"])
        ]
        lo, hi = bootstrap_ci(diffs, rng=rng, n_boot=n_boot)
        out[label] = [100 * lo, 100 * float(np.mean([d.mean() for d in diffs])), 100 * hi]
    return out
