"""Gymnasium environment ``s3g/ActiveLocalization-v0``: choose how far to move before the next view.

The protocol is that of :mod:`s3g.episodes`. One episode:

- ``reset``: a start frame is drawn, the particle filter is spread uniformly over
  the map route, and the start view is measured.
- ``step(a)``: the robot moves ``a + 1`` metres forward (``Discrete(10)`` -> 1..10 m),
  the filter moves its particles by the distance travelled plus noise, and the
  view nearest the new position is measured.
- After ``horizon = 10`` steps the episode terminates with reward
  ``obs[true_place]``: the RR value of the ground-truth class in the filter's
  belief at the final viewpoint (1 when the top-1 is right). Earlier rewards are 0.

Observation: the RR vector of the filter's belief, ``Box(0, 1, (C,), float32)``.
``info``: ``belief`` (C,) float64, ``top1`` int, ``true_place`` int,
``position`` float metres along the test route, ``frame`` int, ``step`` int.

All randomness (start frame, particles, odometry noise, resampling) comes from
``self.np_random``, so ``reset(seed=...)`` makes an episode exactly repeatable.

Build it from precomputed tables (``ActiveLocalizationEnv(table, route)`` or
``gymnasium.make("s3g/ActiveLocalization-v0", table=..., route=...)``), from a
dataset on disk (:func:`s3g.env_data.make_from_dataset`, or ``gymnasium.make`` with
``root=, map_session=, test_session=, model_dir=``), or with no arguments for the
embedded synthetic default (see :func:`register`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from s3g.episodes import ViewTable
from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap
from s3g.ranking import reciprocal_rank

__all__ = ["ENV_ID", "ENTRY_POINT", "EnvConfig", "ActiveLocalizationEnv", "register"]

ENV_ID = "s3g/ActiveLocalization-v0"
#: A string, so that ``import s3g`` never imports ``experiments`` (nor the simulator).
ENTRY_POINT = "experiments.run.default_env:make_env"


@dataclass(frozen=True)
class EnvConfig:
    """Episode settings of :class:`ActiveLocalizationEnv` (the filter's are a :class:`FilterConfig`).

    Attributes:
        horizon: moves per episode.
        num_actions: size of the action set; action ``i`` moves ``(i + 1) * step_m`` metres.
        step_m: metres per action unit.
    """

    horizon: int = 10
    num_actions: int = 10
    step_m: float = 1.0

    def __post_init__(self) -> None:
        for name in ("horizon", "num_actions"):
            if getattr(self, name) < 1:
                raise ValueError(f"EnvConfig.{name}: must be >= 1, got {getattr(self, name)}")
        if not self.step_m > 0:
            raise ValueError(f"EnvConfig.step_m: must be > 0, got {self.step_m}")


class ActiveLocalizationEnv(gym.Env):
    """Active self-localization on one (map session, test session) pair.

    Args:
        table: the test session's per-frame positions, true classes and classifier outputs.
        route: the map session's route, as the filter sees it.
        filter_config: particle-filter settings; its ``mode`` picks the measurement
            (``"additive"`` feeds RR vectors, ``"bayes"`` feeds probabilities).
        horizon: moves per episode (default ``config.horizon``).
        num_actions: size of the action set; action ``i`` moves ``(i + 1) * step_m`` metres
            (default ``config.num_actions``).
        step_m: metres per action unit (default ``config.step_m``).
        config: the episode settings at once (default :class:`EnvConfig`); ``horizon``,
            ``num_actions`` and ``step_m``, where given, override its fields.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        table: ViewTable,
        route: RouteMap,
        *,
        filter_config: FilterConfig | None = None,
        horizon: int | None = None,
        num_actions: int | None = None,
        step_m: float | None = None,
        config: EnvConfig | None = None,
    ) -> None:
        config = config if config is not None else EnvConfig()
        horizon = config.horizon if horizon is None else horizon
        num_actions = config.num_actions if num_actions is None else num_actions
        step_m = config.step_m if step_m is None else step_m
        if not isinstance(table, ViewTable) or not isinstance(route, RouteMap):
            raise TypeError("ActiveLocalizationEnv: expected a ViewTable and a RouteMap")
        if table.num_classes != route.num_classes:
            raise ValueError(
                f"ActiveLocalizationEnv: table has {table.num_classes} classes, "
                f"route has {route.num_classes}"
            )
        if horizon < 1 or num_actions < 1 or not step_m > 0:
            raise ValueError(
                f"ActiveLocalizationEnv: horizon={horizon}, num_actions={num_actions}, "
                f"step_m={step_m} must all be positive"
            )
        self.config = EnvConfig(int(horizon), int(num_actions), float(step_m))
        self.table = table
        self.route = route
        self.filter = ParticleFilter(route, filter_config)
        self.horizon = int(horizon)
        self.step_m = float(step_m)
        self._meas = table.rr if self.filter.config.mode == "additive" else table.scores
        c = table.num_classes
        self.observation_space = gym.spaces.Box(0.0, 1.0, shape=(c,), dtype=np.float32)
        self.action_space = gym.spaces.Discrete(int(num_actions))
        # Start frames leave room for horizon maximal moves (see s3g.episodes).
        reach = self.horizon * num_actions * self.step_m
        self._starts = np.flatnonzero(table.along_m <= table.along_m[-1] - reach)
        if self._starts.size == 0:
            self._starts = np.array([0])
        self._pos = 0.0
        self._frame = 0
        self._t = 0

    def _observe(self) -> tuple[np.ndarray, dict[str, Any]]:
        belief = self.filter.belief()
        obs = reciprocal_rank(belief)
        info = {
            "belief": belief,
            "top1": int(np.argmax(belief)),
            "true_place": int(self.table.place[self._frame]),
            "position": float(self._pos),
            "frame": int(self._frame),
            "step": int(self._t),
        }
        return obs, info

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; ``options={"start_frame": i}`` pins the start frame."""
        super().reset(seed=seed)
        rng = self.np_random
        if options and "start_frame" in options:
            start = int(options["start_frame"])
            if not 0 <= start < len(self.table):
                raise ValueError(f"reset: options['start_frame']={start} outside 0..{len(self.table) - 1}")
        else:
            start = int(self._starts[rng.integers(self._starts.size)])
        self._frame = start
        self._pos = float(self.table.along_m[start])
        self._t = 0
        self.filter.reset(rng)
        self.filter.update(self._meas[start])
        self.filter.maybe_resample(rng)
        return self._observe()

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Move ``action + 1`` units forward and measure the view there."""
        if not self.action_space.contains(action):
            raise ValueError(f"step: action {action!r} not in {self.action_space}")
        if self._t >= self.horizon:
            raise RuntimeError("step: episode is over; call reset()")
        rng = self.np_random
        target = min(self._pos + (int(action) + 1) * self.step_m, float(self.table.along_m[-1]))
        travelled = target - self._pos
        self._pos = target
        self._frame = self.table.nearest(target)
        self._t += 1
        self.filter.step(travelled, self._meas[self._frame], rng)
        obs, info = self._observe()
        terminated = self._t >= self.horizon
        reward = float(obs[info["true_place"]]) if terminated else 0.0
        return obs, reward, terminated, False, info


def register() -> None:
    """Register ``s3g/ActiveLocalization-v0`` with Gymnasium (idempotent).

    The entry point is :data:`ENTRY_POINT`, a string resolved only on
    ``gymnasium.make``. With no arguments it builds the embedded synthetic
    default; with ``table=`` and ``route=`` (plus any keyword of
    :class:`ActiveLocalizationEnv`) it builds this class from those tables; with
    ``root=, map_session=, test_session=, model_dir=`` it reads a dataset
    (:func:`s3g.env_data.make_from_dataset`).
    """
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point=ENTRY_POINT)
