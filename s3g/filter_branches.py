"""Every candidate move of a particle filter at once: the states :meth:`ParticleFilter.step` would leave.

A look-ahead planner (the oracles of :mod:`s3g.oracles`) asks, from one filter state and
one random stream, "what would the filter look like after each of these A moves?". Stepping
a copy A times costs A motion, measurement and resampling updates of N particles, each a
dozen small numpy calls. :func:`branch` does all A in one pass of (A, N) arrays, bit for bit
the same, because every branch starts from the same stream:

- the odometry noise is one ``standard_normal(N)`` draw, scaled by each branch's own
  ``sigma = std + frac * |distance|``;
- the resampling offset is one ``random()`` draw after it, so all branches share the
  pointer grid ``j/N + u/N``;
- sums, cumulative sums and ESS run row by row through the same 1-D reductions as
  :meth:`ParticleFilter.update` and :meth:`ParticleFilter.maybe_resample`.

Resampled branches are kept as the particles before resampling plus how often the pointers
draw each one, so a branch's belief costs one count, and its particles are gathered only
when :meth:`Branches.state` asks (a beam keeps few of its children). Where branches would
draw differently (some move with zero noise, or a pointer lands past the last particle),
:func:`branch` steps each branch from a restored copy instead.

Example:
    >>> import numpy as np
    >>> from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap
    >>> route = RouteMap(np.arange(20.0), np.array([0] * 10 + [1] * 10), 2)
    >>> pf = ParticleFilter(route, FilterConfig(num_particles=50))
    >>> rng = np.random.default_rng(0)
    >>> pf.reset(rng)
    >>> br = branch(pf, np.array([1.0, 5.0]), np.array([[1.0, 0.1], [0.1, 1.0]]), rng)
    >>> br.belief(0).shape, round(float(br.belief(1).sum()), 6)
    ((2,), 1.0)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from s3g.particle_filter import ParticleFilter

__all__ = ["Branches", "branch"]


@functools.lru_cache(maxsize=8)
def _unit_sums(n: int) -> np.ndarray:
    """(N + 1,) float64: ``[k]`` is ``k`` weights ``1/N`` added one by one from 0, as bincount adds them."""
    out = np.concatenate(([0.0], np.cumsum(np.full(n, 1.0 / n))))
    out.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class Branches:
    """The filter states that :func:`branch` found, one row per branch.

    Attributes:
        x: (A, N) float64 particle positions, metres along the route (before resampling).
        w: (A, N) float64 normalised weights (before resampling).
        place: (A, N) int64 place class at each particle (before resampling).
        draws: A entries, each None (not resampled) or (N,) int64: how many of the N
            resampled particles are copies of each particle.
        rng_states: A bit-generator states (``rng.bit_generator.state``), the stream after each branch.
        num_classes: C, the route's number of place classes.
    """

    x: np.ndarray
    w: np.ndarray
    place: np.ndarray
    draws: list[np.ndarray | None]
    rng_states: list[dict]
    num_classes: int

    def belief(self, row: int) -> np.ndarray:
        """(C,) float64 belief of branch ``row``, bit for bit what :meth:`ParticleFilter.belief` gives there."""
        m = self.draws[row]
        if m is None:
            return np.bincount(self.place[row], weights=self.w[row], minlength=self.num_classes)
        # After resampling every weight is 1/N, and bincount adds a class's weights one by one,
        # so the class's belief is the sum of (its particle count) copies of 1/N.
        counts = np.bincount(self.place[row], weights=m, minlength=self.num_classes)
        return _unit_sums(m.size)[counts.astype(np.int64)]

    def state(self, row: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x, w, place)`` of branch ``row``: new (N,) arrays, as :meth:`ParticleFilter.step` leaves them."""
        m = self.draws[row]
        if m is None:
            return self.x[row].copy(), self.w[row].copy(), self.place[row].copy()
        idx = np.repeat(np.arange(m.size), m)
        return self.x[row][idx], np.full(m.size, 1.0 / m.size), self.place[row][idx]


def branch(pf: ParticleFilter, distances: np.ndarray, measurements: np.ndarray, rng: np.random.Generator) -> Branches:
    """What :meth:`ParticleFilter.step` would leave for each of A moves; neither ``pf`` nor ``rng`` changes.

    Row ``a`` is bit for bit the state after ``pf.step(distances[a], measurements[a], rng)`` from
    the current state and random stream (see the module docstring).

    Args:
        pf: the filter (read only).
        distances: (A,) float, metres moved in each branch.
        measurements: (A, C) float, the view measured after each move (as :meth:`ParticleFilter.update` takes it).
        rng: the stream :meth:`ParticleFilter.step` would draw from; left where it was.
    """
    d = np.asarray(distances, dtype=np.float64).reshape(-1)
    meas = np.asarray(measurements, dtype=np.float64)
    route, cfg, n = pf.route, pf.config, pf.x.shape[0]
    c = route.num_classes
    if meas.shape != (d.size, c):
        raise ValueError(f"branch: measurements shape {meas.shape}, expected ({d.size}, {c})")
    sigma = cfg.motion_noise_std + cfg.motion_noise_frac * np.abs(d)
    noisy = sigma > 0
    if noisy.any() and not noisy.all():  # some branches draw no noise: their streams part ways
        return _branch_each(pf, d, meas, rng)
    start = rng.bit_generator.state
    x = np.empty((d.size, n))
    if noisy.all():
        np.multiply(rng.standard_normal(n)[None, :], sigma[:, None], out=x)
        x += pf.x[None, :]
    else:
        x[:] = pf.x[None, :]
    x += d[:, None]
    np.clip(x, float(route.along_m[0]), float(route.along_m[-1]), out=x)
    place = route.place_at(x.reshape(-1)).reshape(x.shape)
    gain = np.take(meas.reshape(-1), place + (np.arange(d.size) * c)[:, None])
    w = pf.w[None, :] + gain if cfg.mode == "additive" else pf.w[None, :] * np.maximum(gain, cfg.prob_floor)
    for row in w:
        total = row.sum()
        if not total > 0:
            row.fill(1.0 / n)
        else:
            row /= total
    thr = cfg.resample_threshold
    due = [thr > 0.0 and (thr >= 1.0 or float(1.0 / np.dot(row, row)) <= thr * n) for row in w]
    moved = rng.bit_generator.state
    states, draws = [moved] * d.size, [None] * d.size
    if any(due):
        pointers = pf._grid + rng.random() / n  # maybe_resample's pointers
        resampled = rng.bit_generator.state
        rng.bit_generator.state = start
        if pointers[-1] >= 1.0:  # past the last particle: let step() meet it as it would
            return _branch_each(pf, d, meas, rng)
        rows = np.flatnonzero(due)
        cum = np.cumsum(w[rows], axis=1)
        cum[:, -1] = 1.0
        # Pointer j draws particle i when cum[i-1] <= pointer j < cum[i] (maybe_resample's
        # searchsorted), so particle i is drawn k[i] - k[i-1] times.
        m = np.diff(_pointer_counts(cum, pointers), axis=1, prepend=0)
        for r, a in enumerate(rows):
            draws[a], states[a] = m[r], resampled
    rng.bit_generator.state = start
    return Branches(x, w, place, draws, states, c)


def _branch_each(pf: ParticleFilter, d: np.ndarray, meas: np.ndarray, rng: np.random.Generator) -> Branches:
    """:func:`branch` by stepping each branch from a restored state (for branches that draw differently)."""
    saved = (pf.x.copy(), pf.w.copy(), pf.place.copy(), rng.bit_generator.state)
    xs, ws, places, states = [], [], [], []
    try:
        for dist, m in zip(d, meas, strict=True):
            pf.x[:], pf.w[:], pf.place[:] = saved[:3]
            rng.bit_generator.state = saved[3]
            pf.step(float(dist), m, rng)
            xs.append(pf.x.copy())
            ws.append(pf.w.copy())
            places.append(pf.place.copy())
            states.append(rng.bit_generator.state)
    finally:
        pf.x[:], pf.w[:], pf.place[:] = saved[:3]
        rng.bit_generator.state = saved[3]
    return Branches(np.stack(xs), np.stack(ws), np.stack(places), [None] * d.size, states, pf.route.num_classes)


def _pointer_counts(cum: np.ndarray, pointers: np.ndarray) -> np.ndarray:
    """``k[..., i] = #{j : pointers[j] < cum[..., i]}`` for sorted ``pointers``, exactly.

    The same integers as ``np.searchsorted(pointers, cum, side="left")``, without a binary search
    per element on the systematic-resampling grid: a guess from the grid's spacing ``1/N``,
    corrected against the pointers themselves until ``pointers[k - 1] < cum <= pointers[k]``
    holds everywhere (the search itself where a few corrections do not settle it).
    """
    n = pointers.shape[0]
    ext = np.concatenate(([-np.inf], pointers, [np.inf]))
    guess = np.ceil((cum - pointers[0]) * n)
    np.clip(guess, 0, n, out=guess)
    k = guess.astype(np.int64)
    for _ in range(4):
        high = ext[k] >= cum
        low = ext[k + 1] < cum
        if not (high.any() or low.any()):
            return k
        k -= high
        k += low
    return np.searchsorted(pointers, cum, side="left")
