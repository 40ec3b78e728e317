"""Oracle planners that know the true position: upper bounds for reports, never deployable.

Both look ahead through the env itself: from the env's state (robot position,
particle filter, ``np_random``'s bit-generator state) they expand every candidate
action at once with :func:`s3g.filter_branches.branch`, which gives
bit for bit the state :meth:`~s3g.env.ActiveLocalizationEnv.step` would leave. The
look-ahead therefore sees exactly the odometry noise and resampling draws the real
step will use, and the true class of each candidate viewpoint: it is the exact
filter update, not a model of it.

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

from s3g.filter_branches import branch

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


class _Branch:
    """The env's state after one action of :func:`_children`; its particles are gathered on restore."""

    def __init__(self, branches, row: int, pos: float, frame: int, t: int) -> None:
        self.branches, self.row, self.pos, self.frame, self.t = branches, row, pos, frame, t

    def restore(self, env) -> None:
        """Put ``env`` into this state."""
        pf = env.filter
        pf.x[:], pf.w[:], pf.place[:] = self.branches.state(self.row)
        env.np_random.bit_generator.state = self.branches.rng_states[self.row]
        env._pos, env._frame, env._t = self.pos, self.frame, self.t


def _children(env) -> list[tuple[tuple[bool, float], _Branch]]:
    """Every action from the env's current state, in action order: ``((top-1 right, belief in the true
    class), the state after it)``, each as :meth:`~s3g.env.ActiveLocalizationEnv.step` would leave it.
    The env itself does not change."""
    if not env._started:
        raise RuntimeError("step: no episode yet; call reset() before step()")
    if env._t >= env.horizon:
        raise RuntimeError("step: episode is over; call reset()")
    moves = [env.move_target(a) for a in range(int(env.action_space.n))]
    frames = [f for _, _, f in moves]
    br = branch(env.filter, np.array([d for _, d, _ in moves]), env._meas[frames], env.np_random)
    out = []
    for a, (pos, _, frame) in enumerate(moves):
        belief = br.belief(a)
        true_place = int(env.table.place[frame])
        key = (bool(int(np.argmax(belief)) == true_place), float(belief[true_place]))
        out.append((key, _Branch(br, a, pos, frame, env._t + 1)))
    return out


class GreedyOracle:
    """One-step look-ahead through the exact filter update; see the module docstring.

    Args:
        env: the (unwrapped) :class:`~s3g.env.ActiveLocalizationEnv` being evaluated.
    """

    def __init__(self, env) -> None:
        self.env = getattr(env, "unwrapped", env)

    def predict(self, obs: np.ndarray) -> int:
        """Best next action for the env's current state (smallest action on ties)."""
        best, best_key = 0, (-1.0, -1.0)
        for a, (key, _) in enumerate(_children(self.env)):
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
        # A node: (key, actions so far, hits so far, the state after them).
        beam: list[tuple[tuple[float, float], list[int], int, EnvSnapshot | _Branch]] = [((0.0, 0.0), [], 0, root)]
        for _ in range(env.horizon - env._t):
            children = []
            for _, acts, hits, snap in beam:
                snap.restore(env)
                for a, ((correct, p_true), child) in enumerate(_children(env)):
                    h = hits + int(correct)
                    key = (float(h) if self.objective == "every" else float(correct), p_true)
                    children.append((key, acts + [a], h, child))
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
