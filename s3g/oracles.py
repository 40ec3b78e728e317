"""Oracle planners that know the true position: upper bounds for reports, never deployable.

Both look ahead through the env itself: they snapshot the env's state (robot
position, particle filter, ``np_random``'s bit-generator state), run
:meth:`~s3g.env.ActiveLocalizationEnv.step` for candidate actions, and restore
the snapshot. The look-ahead therefore sees exactly the odometry noise and
resampling draws the real step will use, and the true class of each candidate
viewpoint: it is the exact filter update, not a model of it.

- :class:`GreedyOracle`: one step ahead; picks the action whose next viewpoint
  is classified right (then the largest belief in the true class).
- :class:`BeamOracle`: the whole remaining horizon by beam search (width ``B``),
  planned at step 0 and then followed (the look-ahead is exact, so the plan's
  outcome is realised as planned). ``objective="final"`` ranks leaves by
  correctness at the final viewpoint, ``"every"`` by hits summed over the
  viewpoints; ties by the true class's belief.

Both implement ``predict(obs)`` and so run through :func:`s3g.episodes.evaluate`
like any policy; they read the env they were built with, not ``obs``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EnvSnapshot", "GreedyOracle", "BeamOracle"]

_OBJECTIVES = ("final", "every")


class EnvSnapshot:
    """Everything :meth:`ActiveLocalizationEnv.step` reads or changes, copied."""

    def __init__(self, env) -> None:
        pf = env.filter
        self.x, self.w, self.place = pf.x.copy(), pf.w.copy(), pf.place.copy()
        self.rng_state = env.np_random.bit_generator.state
        self.pos, self.frame, self.t = env._pos, env._frame, env._t

    def restore(self, env) -> None:
        """Put ``env`` back into the snapshotted state."""
        pf = env.filter
        pf.x[:], pf.w[:], pf.place[:] = self.x, self.w, self.place
        env.np_random.bit_generator.state = self.rng_state
        env._pos, env._frame, env._t = self.pos, self.frame, self.t


def _outcome(env, action: int) -> tuple[bool, float]:
    """Step ``env`` (its state exactly as :meth:`~s3g.env.ActiveLocalizationEnv.step` leaves it, no observation
    computed) and score the new viewpoint: whether it is classified right, and the true class's belief."""
    return env.lookahead(int(action))


class GreedyOracle:
    """One-step look-ahead through the exact filter update; see the module docstring.

    Args:
        env: the (unwrapped) :class:`~s3g.env.ActiveLocalizationEnv` being evaluated.
    """

    def __init__(self, env) -> None:
        self.env = getattr(env, "unwrapped", env)

    def predict(self, obs: np.ndarray) -> int:
        """Best next action for the env's current state (smallest action on ties)."""
        env = self.env
        snap = EnvSnapshot(env)
        best, best_key = 0, (-1.0, -1.0)
        for a in range(int(env.action_space.n)):
            key = _outcome(env, a)
            snap.restore(env)
            if key > best_key:
                best, best_key = a, key
        return best


class BeamOracle:
    """Beam search over the remaining horizon; see the module docstring.

    Args:
        env: the (unwrapped) :class:`~s3g.env.ActiveLocalizationEnv` being evaluated.
        beam_width: B, nodes kept per depth.
        objective: ``"final"`` or ``"every"``.
    """

    def __init__(self, env, beam_width: int = 4, objective: str = "final") -> None:
        if beam_width < 1:
            raise ValueError(f"BeamOracle: beam_width={beam_width} must be >= 1")
        if objective not in _OBJECTIVES:
            raise ValueError(f"BeamOracle: objective={objective!r}, expected one of {_OBJECTIVES}")
        self.env = getattr(env, "unwrapped", env)
        self.beam_width = int(beam_width)
        self.objective = objective
        self._plan: list[int] = []
        self._plan_t = -1

    def plan(self) -> list[int]:
        """Actions for the rest of the episode from the env's current state."""
        env = self.env
        root = EnvSnapshot(env)
        # A node: (key, actions so far, hits so far, snapshot after them).
        beam: list[tuple[tuple[float, float], list[int], int, EnvSnapshot]] = [((0.0, 0.0), [], 0, root)]
        for _ in range(env.horizon - env._t):
            children = []
            for _, acts, hits, snap in beam:
                for a in range(int(env.action_space.n)):
                    snap.restore(env)
                    correct, p_true = _outcome(env, a)
                    h = hits + int(correct)
                    key = (float(h) if self.objective == "every" else float(correct), p_true)
                    children.append((key, acts + [a], h, EnvSnapshot(env)))
            # Stable sort on the key, descending: ties keep the smaller actions first.
            children.sort(key=lambda node: node[0], reverse=True)
            beam = children[: self.beam_width]
        root.restore(env)
        return beam[0][1]

    def predict(self, obs: np.ndarray) -> int:
        """The next action of the plan, made at the episode's first decision."""
        t = self.env._t
        if t == 0 or t != self._plan_t or not self._plan:
            self._plan = self.plan()
        self._plan_t = t + 1
        return self._plan.pop(0)
