"""The cross-season evaluation protocol, over precomputed per-frame tables.

Protocol (documented in ``docs/experiments.md``):

- The GCN is trained once, on the training session (EX), and reused everywhere.
- Pairs are (map season, test season): (WI, SP), (SP, SU), (SU, AU), (AU, WI).
  The map season is the kNN/NBNN reference database, the particle filter's map
  route, and the NNQL planner's training domain; the test season supplies the
  query episodes.
- Each pair runs N episodes (``episodes_per_pair``). An episode starts at a random
  test-season frame, takes ``env.horizon`` moves of 1..``env.num_actions`` metres,
  fuses every view with the particle filter, and scores top-1 at every viewpoint
  (start included). An episode's score is its top-1 rate over its viewpoints.
- VPR (passive) moves by the configured passive policy (random step by default);
  VPR+VP moves by the NNQL planner trained on the map season. Both share the
  filter and, per pair, the same episode seed, hence the same start frames.
- A cell's value is the mean over pairs of the pair's mean episode score, with a
  stratified bootstrap 95 % CI (:mod:`experiments.run.stats`).

Everything expensive (classifiers) ran before: a view is a row lookup here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from experiments.run.config import ExperimentConfig
from experiments.run.stats import bootstrap_ci, mean_of_pair_means, t_interval
from s3g.env import ActiveLocalizationEnv
from s3g.episodes import EpisodeStats, ViewTable, along_track, evaluate
from s3g.particle_filter import RouteMap

__all__ = [
    "SessionTable",
    "session_table",
    "make_env",
    "run_episodes",
    "summarize_cell",
    "pair_name",
]


def pair_name(pair: tuple[str, str]) -> str:
    """``"WI-SP"`` for ``("WI", "SP")``."""
    return f"{pair[0]}-{pair[1]}"


@dataclass(frozen=True, eq=False)
class SessionTable:
    """Ground truth of one session, one row per frame (time order).

    Attributes:
        name: season code (``EX``, ``WI``, ...).
        utime: (N,) int64 frame times, microseconds.
        xy: (N, 2) float64 positions, metres.
        along_m: (N,) float64 along-track distance travelled, metres (from ``xy``).
        place: (N,) int64 place class under the training grid.
    """

    name: str
    utime: np.ndarray
    xy: np.ndarray
    along_m: np.ndarray
    place: np.ndarray

    def __len__(self) -> int:
        return int(self.along_m.size)


def session_table(name: str, utime: np.ndarray, xy: np.ndarray, place: np.ndarray) -> SessionTable:
    """Build a :class:`SessionTable`; ``along_m`` is the cumulative path length of ``xy``."""
    xy = np.asarray(xy, dtype=np.float64)[:, :2]
    return SessionTable(name, np.asarray(utime, np.int64), xy, along_track(xy), np.asarray(place, np.int64))


def make_env(
    test: SessionTable,
    test_scores: np.ndarray,
    route: SessionTable,
    cfg: ExperimentConfig,
    *,
    obs: str = "rr",
    reward: str = "final",
) -> ActiveLocalizationEnv:
    """The active-localization env of one pair.

    Args:
        test: the query session.
        test_scores: (N_test, C) float32 classifier scores of the query frames.
        route: the map session, whose route the filter tracks.
        cfg: experiment config (its ``env`` and ``filter`` sections).
        obs: the env's observation, ``"rr"`` (the paper) or ``"belief"`` (belief features).
        reward: ``"final"`` (the paper) or ``"every"`` viewpoint.
    """
    c = test_scores.shape[1]
    table = ViewTable(test.along_m, test.place, test_scores)
    rmap = RouteMap(route.along_m, route.place, c)
    return ActiveLocalizationEnv(table, rmap, filter_config=cfg.filter, config=cfg.env, obs=obs, reward=reward)


def run_episodes(env: ActiveLocalizationEnv, policy, n: int, seed: int) -> EpisodeStats:
    """N episodes of ``policy`` in ``env`` from ``seed`` (see :func:`s3g.episodes.evaluate`)."""
    return evaluate(env, policy, n, seed)


def summarize_cell(per_pair: dict[str, EpisodeStats], *, rng: np.random.Generator, cfg: ExperimentConfig) -> dict:
    """A table cell: mean-of-pair-means top-1 % with a bootstrap CI and a t-interval over pairs.

    Returns:
        JSON-ready ``{"top1_pct", "ci95_pct", "t95_pct", "per_pair_pct", "by_viewpoint_pct"}``;
        ``by_viewpoint_pct`` is the (T+1,) top-1 % by viewpoint index, averaged over pairs.
    """
    names = list(per_pair)
    groups = [per_pair[p].correct.mean(axis=1) for p in names]
    mean = mean_of_pair_means(groups)
    lo, hi = bootstrap_ci(groups, rng=rng, n_boot=cfg.bootstrap, level=cfg.ci_level)
    pair_means = [float(g.mean()) for g in groups]
    tlo, thi = t_interval(pair_means, level=cfg.ci_level)
    by_vp = np.mean([per_pair[p].top1_per_viewpoint for p in names], axis=0)
    return {
        "top1_pct": _pct(mean),
        "ci95_pct": [_pct(lo), _pct(hi)],
        "t95_pct": [_pct(max(tlo, 0.0)), _pct(min(thi, 1.0))],
        "per_pair_pct": {p: _pct(m) for p, m in zip(names, pair_means, strict=True)},
        "by_viewpoint_pct": [_pct(v) for v in by_vp],
    }


def _pct(x: float) -> float:
    return round(100.0 * float(x), 3)
