"""Belief features of a particle filter, computed without ground truth.

The paper's planner state, the RR vector of the belief, shows the belief's
ranking only: not how concentrated the particle cloud is, nor whether it sits
next to a place-class boundary, which is what decides whether the next move
ends in one class. These pure functions read a :class:`~s3g.particle_filter.ParticleFilter`
(they never change it, and draw no random numbers) and give what a planner needs:

- :func:`predicted_class_mass`: per action, the largest place-class mass after
  the motion-only update, i.e. particles moved forward by the action's distance
  with the odometry noise integrated by 3-point Gauss-Hermite quadrature
  (offsets ``0, ±sqrt(3) σ`` with weights ``2/3, 1/6, 1/6``), their classes read
  on the route map;
- :func:`belief_entropy` (nats, of the class belief) and :func:`belief_spread_m`
  (weighted standard deviation of the particles' ``along_m``, metres);
- :func:`belief_features`: the planner state, all of it in ``[0, 1]``::

      [pred_mass(a=0..A-1), top mass, top - second mass,
       entropy / log C, spread / (spread + 10 m), steps left / horizon]

Example:
    >>> import numpy as np
    >>> from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap
    >>> route = RouteMap(np.arange(20.0), np.array([0] * 10 + [1] * 10), 2)
    >>> pf = ParticleFilter(route, FilterConfig(num_particles=2, motion_noise_std=0.0, motion_noise_frac=0.0))
    >>> pf.x[:] = [2.0, 8.0]; pf.place[:] = route.place_at(pf.x)
    >>> predicted_class_mass(pf, np.array([1.0, 3.0])).round(12).tolist()
    [1.0, 0.5]
"""

from __future__ import annotations

import numpy as np
from numba import njit

from s3g.particle_filter import ParticleFilter

__all__ = [
    "SPREAD_SCALE_M",
    "num_belief_features",
    "predicted_class_mass",
    "belief_entropy",
    "belief_spread_m",
    "belief_features",
    "MassRule",
]

#: Spread (metres) mapped to 0.5 by :func:`belief_features`.
SPREAD_SCALE_M = 10.0
_GH_NODES = np.array([0.0, -np.sqrt(3.0), np.sqrt(3.0)])
_GH_WEIGHTS = np.array([2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0])


def num_belief_features(num_actions: int) -> int:
    """Length of :func:`belief_features`' vector for ``num_actions`` actions."""
    return int(num_actions) + 5


def predicted_class_mass(pf: ParticleFilter, distances_m: np.ndarray) -> np.ndarray:
    """Largest place-class mass after moving every particle forward, per distance.

    Args:
        pf: the filter (read only).
        distances_m: (A,) float, metres moved by each candidate action.

    Returns:
        (A,) float64 in ``[1/C, 1]``: ``max_c sum_i w_i P(class at x_i + d + noise = c)``,
        the noise ``N(0, (std + frac d)^2)`` of the filter's config integrated by
        quadrature, positions clamped to the route as :meth:`ParticleFilter.move` does.
    """
    d = np.asarray(distances_m, dtype=np.float64).reshape(-1)
    cfg, route = pf.config, pf.route
    sigma = cfg.motion_noise_std + cfg.motion_noise_frac * np.abs(d)
    shift = d[:, None] + sigma[:, None] * _GH_NODES[None, :]
    origin, inv_res, lut = route.cell_table()
    x, w = np.ascontiguousarray(pf.x, dtype=np.float64), np.ascontiguousarray(pf.w, dtype=np.float64)
    ends = (float(route.along_m[0]), float(route.along_m[-1]), origin, inv_res)
    return _max_class_mass(x, w, float(pf.w.sum()), shift, _GH_WEIGHTS, *ends, lut, route.num_classes)


@njit(cache=True, nogil=True)
def _max_class_mass(x, w, w_sum, shift, node_w, lo, hi, origin, inv_res, lut, c):  # pragma: no cover - compiled
    """Per row ``a`` of ``shift`` (A, K): the largest ``sum over k, i of node_w[k] w[i] / w_sum`` of one class,
    the class of ``x[i] + shift[a, k]`` clamped to ``[lo, hi]`` read in ``lut`` (:meth:`RouteMap.cell_table`).

    One pass over actions, nodes and particles in that order, each product and sum the float operations of the
    array form it replaced (a bincount over the flattened (A, K, N) weights): the same bytes, 2.1-2.4 times faster.
    """
    a_n, k_n = shift.shape
    top = lut.size - 1
    weight = np.empty((k_n, x.size))
    for k in range(k_n):
        for i in range(x.size):
            weight[k, i] = node_w[k] * w[i] / w_sum
    mass = np.zeros(c)
    out = np.empty(a_n)
    for a in range(a_n):
        mass[:] = 0.0
        for k in range(k_n):
            s = shift[a, k]
            for i in range(x.size):
                pos = min(max(x[i] + s, lo), hi)
                mass[lut[min(max(int((pos - origin) * inv_res), 0), top)]] += weight[k, i]
        out[a] = mass.max()
    return out


def belief_entropy(belief: np.ndarray) -> float:
    """Shannon entropy (nats) of a class belief (C,) summing to 1; 0 for a point mass."""
    p = np.asarray(belief, dtype=np.float64)
    p = p[p > 0]
    return float(-(p * np.log(p)).sum())


def belief_spread_m(pf: ParticleFilter) -> float:
    """Weighted standard deviation of the particles' along-track positions, metres."""
    w = pf.w / pf.w.sum()
    mean = float(np.dot(w, pf.x))
    return float(np.sqrt(max(np.dot(w, (pf.x - mean) ** 2), 0.0)))


def belief_features(pf: ParticleFilter, step: int, horizon: int, num_actions: int, step_m: float = 1.0) -> np.ndarray:
    """The belief-feature state; see the module docstring for its layout.

    Args:
        pf: the filter after the current view's update (read only).
        step: decisions already taken in the episode, ``0..horizon``.
        horizon: decisions per episode.
        num_actions: A; action ``a`` moves ``(a + 1) * step_m`` metres.
        step_m: metres per action unit.

    Returns:
        (A + 5,) float32, every entry in ``[0, 1]``.
    """
    if not 0 <= step <= horizon:
        raise ValueError(f"belief_features: step={step} outside 0..{horizon}")
    belief = pf.belief()
    top2 = np.sort(belief)[-2:] if belief.size > 1 else np.array([0.0, belief[0]])
    c = belief.size
    spread = belief_spread_m(pf)
    feats = np.concatenate(
        [
            predicted_class_mass(pf, (np.arange(num_actions) + 1.0) * step_m),
            [
                top2[-1],
                top2[-1] - top2[0],
                belief_entropy(belief) / np.log(c) if c > 1 else 0.0,
                spread / (spread + SPREAD_SCALE_M),
                (horizon - step) / horizon,
            ],
        ]
    )
    return np.clip(feats, 0.0, 1.0).astype(np.float32)


class MassRule:
    """Heuristic planner on belief features (no learning, no ground truth).

    The longest step until the last decision, then the action with the largest
    predicted class mass (:func:`predicted_class_mass`), so that the final
    viewpoint lands where the particle cloud falls into one place class.

    Args:
        num_actions: A (the state is :func:`belief_features` of A actions).
        horizon: decisions per episode.
    """

    def __init__(self, num_actions: int = 10, horizon: int = 10) -> None:
        self.num_actions, self.horizon = int(num_actions), int(horizon)

    def predict(self, obs: np.ndarray) -> int:
        """Action for a belief-feature state (the last entry gives the steps left)."""
        s = np.asarray(obs, dtype=np.float64).reshape(-1)
        if s.size != num_belief_features(self.num_actions):
            raise ValueError(f"MassRule: state of length {s.size}, expected {num_belief_features(self.num_actions)}")
        steps_left = int(round(self.horizon * s[-1]))
        return int(np.argmax(s[: self.num_actions])) if steps_left <= 1 else self.num_actions - 1
