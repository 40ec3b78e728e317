"""The active-localization query protocol: per-frame tables and the episode runner.

An episode on a query session (the protocol of the paper):

1. It starts at a random viewpoint of the query session: a frame drawn uniformly
   among those from which ``horizon * max_step`` metres of route remain, so the
   10 moves of up to 10 m never run off the route's end. Only a session shorter
   than that starts at its first frame, and the robot then stops at the end
   (moves are clamped and the filter is told the distance actually travelled).
2. Each of ``horizon = 10`` steps takes an action ``a`` in ``{1, ..., 10}`` metres forward.
3. The view at a viewpoint is the frame whose along-track position is nearest.
4. Each view goes classifier -> RR -> filter. The classifier ran once per frame
   beforehand; its outputs are the rows of :class:`ViewTable`.
5. Top-1 is evaluated at every viewpoint: the start (after the first
   measurement) and after each of the 10 moves, i.e. ``horizon + 1`` values.

The episode logic itself lives in :class:`s3g.env.ActiveLocalizationEnv`; this
module holds the tables and :func:`evaluate`, which runs any policy through it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from s3g.ranking import reciprocal_rank

__all__ = ["ViewTable", "Policy", "EpisodeStats", "along_track", "evaluate", "learning_curve"]


def along_track(xy: np.ndarray) -> np.ndarray:
    """Cumulative distance travelled along a trajectory.

    Args:
        xy: (N, 2) float positions, metres, in time order.

    Returns:
        (N,) float64 metres, starting at 0.
    """
    xy = np.asarray(xy, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] < 2:
        raise ValueError(f"along_track: expected (N, 2) positions, got shape {xy.shape}")
    step = np.hypot(*np.diff(xy[:, :2], axis=0).T) if len(xy) > 1 else np.zeros(0)
    return np.concatenate([[0.0], np.cumsum(step)])


@dataclass(frozen=True, eq=False)
class ViewTable:
    """One query session, precomputed per frame so that episodes never run a classifier.

    Attributes:
        along_m: (N,) float64 along-track position of each frame, metres, non-decreasing.
        place: (N,) int64 ground-truth place class of each frame.
        scores: (N, C) float32 classifier class probabilities (or any scores, higher
            is more likely; the ``"bayes"`` filter mode needs probabilities).
        rr: (N, C) float32 reciprocal-rank vectors of ``scores``, derived.
    """

    along_m: np.ndarray
    place: np.ndarray
    scores: np.ndarray
    rr: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        along = np.ascontiguousarray(self.along_m, dtype=np.float64)
        place = np.ascontiguousarray(self.place, dtype=np.int64)
        scores = np.ascontiguousarray(self.scores, dtype=np.float32)
        if along.ndim != 1 or along.size == 0:
            raise ValueError(f"ViewTable.along_m: expected a non-empty (N,) array, got shape {along.shape}")
        if place.shape != along.shape:
            raise ValueError(f"ViewTable.place: shape {place.shape} does not match along_m {along.shape}")
        if scores.ndim != 2 or scores.shape[0] != along.size:
            raise ValueError(f"ViewTable.scores: expected ({along.size}, C), got shape {scores.shape}")
        if not np.all(np.isfinite(along)) or np.any(np.diff(along) < 0):
            raise ValueError("ViewTable.along_m: must be finite and non-decreasing")
        if place.min() < 0 or place.max() >= scores.shape[1]:
            raise ValueError(
                f"ViewTable.place: values must lie in 0..{scores.shape[1] - 1}, got {place.min()}..{place.max()}"
            )
        object.__setattr__(self, "along_m", along)
        object.__setattr__(self, "place", place)
        object.__setattr__(self, "scores", scores)
        object.__setattr__(self, "rr", reciprocal_rank(scores))

    def __len__(self) -> int:
        return int(self.along_m.size)

    @property
    def num_classes(self) -> int:
        """C."""
        return int(self.scores.shape[1])

    def nearest(self, x: float) -> int:
        """Index of the frame whose along-track position is nearest ``x`` metres."""
        j = int(np.searchsorted(self.along_m, x))
        if j <= 0:
            return 0
        if j >= self.along_m.size:
            return self.along_m.size - 1
        return j if self.along_m[j] - x < x - self.along_m[j - 1] else j - 1


class Policy(Protocol):
    """Anything that maps an observation (C,) float32 to an action index in 0..9."""

    def predict(self, obs: np.ndarray) -> int:  # pragma: no cover - protocol
        ...


@dataclass(frozen=True)
class EpisodeStats:
    """Results of :func:`evaluate`.

    Attributes:
        correct: (E, T+1) bool, top-1 correct at each viewpoint of each episode.
        actions: (E, T) int64 action indices taken (metres = index + 1).
        rewards: (E,) float64 final rewards.
    """

    correct: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray

    @property
    def top1(self) -> float:
        """Top-1 accuracy over every viewpoint of every episode, in [0, 1]."""
        return float(self.correct.mean())

    @property
    def top1_per_viewpoint(self) -> np.ndarray:
        """(T+1,) float64 top-1 accuracy by viewpoint index."""
        return self.correct.mean(axis=0)


def evaluate(env, policy: Policy, num_episodes: int, seed: int) -> EpisodeStats:
    """Run ``num_episodes`` episodes of ``policy`` in ``env`` (an ActiveLocalizationEnv).

    Episode ``e`` is reset with the ``e``-th seed of ``SeedSequence(seed)``, so its
    start frame and initial particles are the same for every policy (a paired
    comparison), whatever randomness earlier episodes consumed.
    """
    seeds = np.random.SeedSequence(seed).generate_state(max(num_episodes, 1))
    correct, actions, rewards = [], [], []
    for ep in range(num_episodes):
        obs, info = env.reset(seed=int(seeds[ep]))
        hits = [info["top1"] == info["true_place"]]
        acts: list[int] = []
        reward, done = 0.0, False
        while not done:
            a = int(policy.predict(obs))
            obs, reward, terminated, truncated, info = env.step(a)
            hits.append(info["top1"] == info["true_place"])
            acts.append(a)
            done = terminated or truncated
        correct.append(hits)
        actions.append(acts)
        rewards.append(reward)
    return EpisodeStats(np.array(correct, dtype=bool), np.array(actions, dtype=np.int64), np.array(rewards))


def learning_curve(
    train: Callable[[int], Policy], env, budgets: Sequence[int], num_episodes: int, seed: int
) -> list[dict[str, float]]:
    """Evaluation top-1 of a planner trained from scratch on each training budget.

    Args:
        train: ``train(episodes) -> policy``, a planner trained on that many
            training episodes (with its own fixed seed, so budgets differ only in size).
        env: the evaluation env.
        budgets: training episode counts, e.g. ``[50, 100, 200, 400, 800]``.
        num_episodes: evaluation episodes per budget, paired across budgets (same ``seed``).
        seed: evaluation seed (see :func:`evaluate`).

    Returns:
        One dict per budget: ``episodes``, ``top1_all`` (over all viewpoints) and
        ``top1_final`` (at the final viewpoint), fractions in [0, 1].
    """
    out = []
    for n in budgets:
        stats = evaluate(env, train(int(n)), num_episodes, seed)
        out.append({"episodes": int(n), "top1_all": stats.top1, "top1_final": float(stats.top1_per_viewpoint[-1])})
    return out
