"""Particle filter over along-track position with reciprocal-rank measurements.

Why along-track (1-D) particles: the robot drives a known route (the map
session's trajectory) and the planner's actions are "move ``a`` metres forward
along it", so the state that matters is one scalar, the distance travelled
along the map route. A 1-D state needs far fewer particles than (x, y) for the
same density (1,000 particles cover a 3 km route at 3 m spacing), the motion
model is exact up to odometry noise (no lateral drift to model), and the place
class of a hypothesis is a single lookup in the map's class-by-distance table.
The price is the assumption that a test session repeats the map route in the
same order, which holds for the synthetic sessions (one nominal route, per-day
drift) and approximately for NCLT sessions that follow the same loop.

Measurement update, as in the paper (``mode="additive"``), with ``w`` the
normalised weights, ``c(s_i)`` the place class at particle ``i``'s position and
``rr`` the reciprocal-rank vector of the current view::

    w_i <- w_i + rr[c(s_i)]          then   w <- w / sum(w)

The standard Bayesian update (``mode="bayes"``) uses class probabilities ``p``::

    w_i <- w_i * max(p[c(s_i)], floor)   then   w <- w / sum(w)

Because the additive increment (<= 1) dwarfs a normalised weight (~1/N), the
additive filter carries its history in the particle density, so it resamples
after every update by default (``resample_threshold=1.0``).

Example:
    >>> import numpy as np
    >>> route = RouteMap(along_m=np.arange(10.0), place=np.array([0] * 5 + [1] * 5), num_classes=2)
    >>> pf = ParticleFilter(route, FilterConfig(num_particles=100))
    >>> pf.reset(np.random.default_rng(0))
    >>> pf.update(np.array([0.5, 1.0], dtype=np.float32))
    >>> int(pf.top1())
    1
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["RouteMap", "FilterConfig", "ParticleFilter", "systematic_resample"]

_MODES = ("additive", "bayes")
_MAX_LUT = 1 << 22


@dataclass(frozen=True, eq=False)
class RouteMap:
    """The map route as the filter sees it: place class by along-track distance.

    Attributes:
        along_m: (M,) float64 along-track distance of each map frame, metres, non-decreasing.
        place: (M,) int64 place class of each map frame, in ``0..num_classes-1``.
        num_classes: C, the classifier's number of classes.
        resolution: grid step of the class lookup, metres (coarsened so that the
            table never exceeds 2**22 cells).

    The class at distance ``x`` is that of the map frame nearest the centre of the
    ``resolution``-wide cell holding ``x``, i.e. the nearest frame up to
    ``resolution / 2``. Distances outside the route take the end frames' classes.
    """

    along_m: np.ndarray
    place: np.ndarray
    num_classes: int
    resolution: float = 0.05
    _lut: np.ndarray = field(init=False, repr=False)
    _inv_res: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        along = np.ascontiguousarray(self.along_m, dtype=np.float64)
        place = np.ascontiguousarray(self.place, dtype=np.int64)
        if along.ndim != 1 or along.size == 0:
            raise ValueError(f"RouteMap.along_m: expected a non-empty (M,) array, got shape {along.shape}")
        if place.shape != along.shape:
            raise ValueError(f"RouteMap.place: shape {place.shape} does not match along_m {along.shape}")
        if not np.all(np.isfinite(along)) or np.any(np.diff(along) < 0):
            raise ValueError("RouteMap.along_m: must be finite and non-decreasing")
        if self.num_classes < 1 or place.min() < 0 or place.max() >= self.num_classes:
            raise ValueError(
                f"RouteMap.place: values must lie in 0..{self.num_classes - 1}, got {place.min()}..{place.max()}"
            )
        object.__setattr__(self, "along_m", along)
        object.__setattr__(self, "place", place)
        # Nearest-frame class sampled on a uniform grid: one multiply and one gather per
        # lookup instead of a binary search, which is slower on unsorted particles
        # (benchmarks/bench_active.py times the filter update).
        res = max(self.resolution, (along[-1] - along[0]) / _MAX_LUT)
        centres = along[0] + (np.arange(int(np.floor((along[-1] - along[0]) / res)) + 1) + 0.5) * res
        nearest = np.searchsorted(0.5 * (along[1:] + along[:-1]), centres)
        object.__setattr__(self, "_lut", place[nearest].astype(np.int64))
        object.__setattr__(self, "_inv_res", 1.0 / res)

    @property
    def length(self) -> float:
        """Route length ``s[-1] - s[0]``, metres."""
        return float(self.along_m[-1] - self.along_m[0])

    def cell_table(self) -> tuple[float, float, np.ndarray]:
        """``(origin, cells per metre, classes)`` of the lookup behind :meth:`place_at`: the class at ``x`` is
        ``classes[clip(int((x - origin) * cells per metre), 0, len - 1)]`` (the int truncating toward zero)."""
        return float(self.along_m[0]), self._inv_res, self._lut

    def place_at(self, x: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Place class (N,) int64 of the map frame nearest each distance in ``x`` (N,) metres."""
        scaled = np.array(x, dtype=np.float64)  # a copy: place_at_into overwrites its input
        return self.place_at_into(scaled, np.empty(scaled.shape, dtype=np.int64), out)

    def place_at_into(self, x: np.ndarray, cells: np.ndarray, out: np.ndarray | None) -> np.ndarray:
        """:meth:`place_at` with no temporary arrays, for hot loops over large ``x``.

        Args:
            x: float64 distances, metres; overwritten (it holds the scaled distances afterwards).
            cells: int64 scratch of ``x``'s shape.
            out: int64 array of ``x``'s shape that receives the place classes (None: a new one).
        """
        np.subtract(x, self.along_m[0], out=x)
        np.multiply(x, self._inv_res, out=x)
        np.copyto(cells, x, casting="unsafe")  # truncation toward zero
        return np.take(self._lut, cells, mode="clip", out=out)


@dataclass(frozen=True)
class FilterConfig:
    """Particle-filter settings.

    Attributes:
        num_particles: N.
        motion_noise_std: constant part of the odometry noise std, metres.
        motion_noise_frac: part of the noise std proportional to the commanded move.
            A move of ``a`` metres adds N(0, (std + frac * a)^2) per particle.
        mode: ``"additive"`` (the paper: ``w += RR``) or ``"bayes"`` (``w *= p``).
        resample_threshold: resample when ESS <= threshold * N; 1.0 resamples after
            every update, 0.0 never.
        prob_floor: lower bound on the likelihood in ``"bayes"`` mode, so that one
            confident wrong view cannot zero every particle.
    """

    num_particles: int = 1000
    motion_noise_std: float = 0.5
    motion_noise_frac: float = 0.1
    mode: str = "additive"
    resample_threshold: float = 1.0
    prob_floor: float = 1e-3

    def __post_init__(self) -> None:
        if self.num_particles < 1:
            raise ValueError(f"FilterConfig.num_particles: must be >= 1, got {self.num_particles}")
        if self.mode not in _MODES:
            raise ValueError(f"FilterConfig.mode: expected one of {_MODES}, got {self.mode!r}")
        if self.motion_noise_std < 0 or self.motion_noise_frac < 0:
            raise ValueError("FilterConfig.motion_noise_std/frac: must be >= 0")
        if not 0.0 <= self.resample_threshold <= 1.0:
            raise ValueError(f"FilterConfig.resample_threshold: must lie in [0, 1], got {self.resample_threshold}")


def systematic_resample(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Systematic resampling: indices (N,) int64 of the particles to keep.

    One uniform offset ``u ~ U[0, 1/N)`` places N evenly spaced pointers
    ``u + j/N`` on the cumulative weights, so particle ``i`` is drawn
    ``floor(N w_i)`` or ``ceil(N w_i)`` times, ``N w_i`` in expectation.

    Args:
        weights: (N,) non-negative weights summing to 1.
        rng: the only source of randomness.
    """
    n = weights.shape[0]
    cum = np.cumsum(weights)
    cum[-1] = 1.0  # guard against round-off leaving the last pointer past the end
    pointers = np.arange(n, dtype=np.float64) / n + rng.random() / n
    return np.searchsorted(cum, pointers, side="right")


class ParticleFilter:
    """Along-track particle filter; see the module docstring for the update rules.

    Attributes:
        route: the map route.
        config: the settings.
        x: (N,) float64 particle positions, metres along the route.
        w: (N,) float64 normalised weights.
        place: (N,) int64 place class at each particle, kept in step with ``x``.
    """

    def __init__(self, route: RouteMap, config: FilterConfig | None = None) -> None:
        self.route = route
        self.config = config if config is not None else FilterConfig()
        n = self.config.num_particles
        self.x = np.zeros(n, dtype=np.float64)
        self.w = np.full(n, 1.0 / n)
        self.place = np.zeros(n, dtype=np.int64)
        self._lo, self._hi = float(route.along_m[0]), float(route.along_m[-1])
        self._buf = np.empty(n, dtype=np.float64)
        self._cum = np.empty(n, dtype=np.float64)
        self._pointers = np.empty(n, dtype=np.float64)
        self._grid = np.arange(n, dtype=np.float64) / n
        self._place_buf = np.empty(n, dtype=np.int64)

    def reset(self, rng: np.random.Generator) -> None:
        """Global localisation: particles uniform over the route, equal weights."""
        n = self.config.num_particles
        self.x[:] = rng.uniform(self._lo, self._hi, size=n)
        self.w.fill(1.0 / n)
        self.route.place_at(self.x, out=self.place)

    def move(self, distance: float, rng: np.random.Generator) -> None:
        """Motion update: forward ``distance`` metres plus Gaussian odometry noise.

        Particles are clamped to the route's ends.
        """
        cfg = self.config
        sigma = cfg.motion_noise_std + cfg.motion_noise_frac * abs(distance)
        noise = rng.standard_normal(self.x.shape[0]) if sigma > 0 else None
        if noise is not None:
            np.multiply(noise, sigma, out=self._buf)
            self.x += self._buf
        self.x += distance
        np.clip(self.x, self._lo, self._hi, out=self.x)
        self.route.place_at(self.x, out=self.place)

    def update(self, measurement: np.ndarray) -> None:
        """Measurement update with one view.

        Args:
            measurement: (C,) float, the view's RR vector in ``"additive"`` mode or
                its class probabilities in ``"bayes"`` mode.
        """
        meas = np.asarray(measurement, dtype=np.float64)
        if meas.shape != (self.route.num_classes,):
            raise ValueError(
                f"ParticleFilter.update: measurement shape {meas.shape}, expected ({self.route.num_classes},)"
            )
        np.take(meas, self.place, out=self._buf)
        if self.config.mode == "additive":
            self.w += self._buf
        else:
            np.maximum(self._buf, self.config.prob_floor, out=self._buf)
            self.w *= self._buf
        total = self.w.sum()
        if not total > 0:  # all weights vanished: fall back to uniform
            self.w.fill(1.0 / self.w.shape[0])
        else:
            self.w /= total

    def ess(self) -> float:
        """Effective sample size ``1 / sum(w^2)``."""
        return float(1.0 / np.dot(self.w, self.w))

    def maybe_resample(self, rng: np.random.Generator) -> bool:
        """Resample when ESS <= threshold * N; returns whether it did."""
        thr = self.config.resample_threshold
        if thr <= 0.0:
            return False
        n = self.w.shape[0]
        if thr < 1.0 and self.ess() > thr * n:
            return False
        # Inline systematic_resample with a preallocated pointer grid (same draws).
        cum = np.cumsum(self.w, out=self._cum)
        cum[-1] = 1.0
        np.add(self._grid, rng.random() / n, out=self._pointers)
        idx = np.searchsorted(cum, self._pointers, side="right")
        np.take(self.x, idx, out=self._buf)
        self.x, self._buf = self._buf, self.x
        np.take(self.place, idx, out=self._place_buf)
        self.place, self._place_buf = self._place_buf, self.place
        self.w.fill(1.0 / n)
        return True

    def step(self, distance: float, measurement: np.ndarray, rng: np.random.Generator) -> None:
        """Move, measure, and resample if due."""
        self.move(distance, rng)
        self.update(measurement)
        self.maybe_resample(rng)

    def belief(self) -> np.ndarray:
        """(C,) float64 belief per place class: the summed weight of its particles."""
        return np.bincount(self.place, weights=self.w, minlength=self.route.num_classes)

    def top1(self) -> int:
        """The class with the highest belief (lowest index on ties)."""
        return int(np.argmax(self.belief()))
