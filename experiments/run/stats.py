"""Confidence intervals for top-1 rates averaged over season pairs.

A Table A cell is the mean over the pairs of each pair's mean episode score,
where an episode's score is its top-1 rate over all of its viewpoints. Two
intervals are offered:

- :func:`bootstrap_ci` (the one shown in the tables): a stratified percentile
  bootstrap that resamples episodes with replacement *within* each pair and
  recomputes the mean of pair means. It measures the episode-sampling
  uncertainty of that fixed set of pairs.
- :func:`t_interval`: Student's t over the pair means (n - 1 degrees of
  freedom). With 4 pairs it is wide; it also covers between-pair variation.

Example:
    >>> import numpy as np
    >>> mean_of_pair_means([np.array([1.0, 0.0]), np.array([1.0, 1.0, 1.0, 1.0])])
    0.75
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import stats as _st

__all__ = ["mean_of_pair_means", "bootstrap_ci", "paired_bootstrap_ci", "t_interval"]


def _check(groups: Sequence[np.ndarray]) -> list[np.ndarray]:
    out = [np.asarray(g, dtype=np.float64).ravel() for g in groups]
    if not out or any(g.size == 0 for g in out):
        raise ValueError("confidence interval: every pair needs at least one episode")
    return out


def mean_of_pair_means(groups: Sequence[np.ndarray]) -> float:
    """Mean over groups of each group's mean.

    Args:
        groups: per pair, (E_p,) float episode scores in [0, 1].
    """
    return float(np.mean([g.mean() for g in _check(groups)]))


def bootstrap_ci(
    groups: Sequence[np.ndarray], *, rng: np.random.Generator, n_boot: int = 1000, level: float = 0.95
) -> tuple[float, float]:
    """Stratified percentile-bootstrap interval of :func:`mean_of_pair_means`.

    Args:
        groups: per pair, (E_p,) float episode scores.
        rng: source of the resampling indices.
        n_boot: number of bootstrap replicates.
        level: confidence level, e.g. 0.95.

    Returns:
        ``(lo, hi)``, the ``(1-level)/2`` and ``(1+level)/2`` quantiles of the replicates.
    """
    groups = _check(groups)
    reps = np.zeros(n_boot, dtype=np.float64)
    for g in groups:
        idx = rng.integers(0, g.size, size=(n_boot, g.size))
        reps += g[idx].mean(axis=1)
    reps /= len(groups)
    lo, hi = np.quantile(reps, [(1.0 - level) / 2.0, (1.0 + level) / 2.0])
    return float(lo), float(hi)


def paired_bootstrap_ci(
    a: Sequence[np.ndarray],
    b: Sequence[np.ndarray],
    *,
    rng: np.random.Generator,
    n_boot: int = 1000,
    level: float = 0.95,
) -> tuple[float, float, float]:
    """Stratified paired bootstrap of the mean-of-pair-means difference ``a - b``.

    Episode ``i`` of pair ``p`` was run under both policies (same start frame and filter
    randomness), so a replicate resamples episode indices within each pair and takes
    both policies' scores at those indices: the bootstrap of the per-episode differences.

    Args:
        a: per pair, (E_p,) float episode scores of the first policy.
        b: per pair, (E_p,) float episode scores of the second, on the same episodes.
        rng: source of the resampling indices.
        n_boot: number of bootstrap replicates.
        level: confidence level.

    Returns:
        ``(lo, mean, hi)``: the interval bounds and the observed mean difference.

    Raises:
        ValueError: different numbers of pairs or of episodes in a pair.
    """
    a, b = _check(a), _check(b)
    if len(a) != len(b) or any(x.size != y.size for x, y in zip(a, b, strict=False)):
        raise ValueError("paired bootstrap: both policies need the same pairs and episodes")
    diffs = [x - y for x, y in zip(a, b, strict=True)]
    lo, hi = bootstrap_ci(diffs, rng=rng, n_boot=n_boot, level=level)
    return lo, mean_of_pair_means(diffs), hi


def t_interval(values: Sequence[float], *, level: float = 0.95) -> tuple[float, float]:
    """Student-t interval of the mean of ``values`` (n - 1 dof); a point when n < 2."""
    v = np.asarray(values, dtype=np.float64).ravel()
    if v.size == 0:
        raise ValueError("t_interval: no values")
    m = float(v.mean())
    if v.size < 2:
        return m, m
    half = float(_st.t.ppf((1.0 + level) / 2.0, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size))
    return m - half, m + half
