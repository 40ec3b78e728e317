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

Observation (``obs="rr"``, the paper): the RR vector of the filter's belief,
``Box(0, 1, (C,), float32)``. With ``obs="belief"``: the belief features of
:func:`s3g.belief.belief_features`, ``Box(0, 1, (A + 5,), float32)`` (predicted
class mass per action, confidence, entropy, spread, steps left), computed
without ground truth. ``reward="every"`` pays ``RR[true class] / horizon`` after
every move instead (its episode return is the mean over the ``horizon`` moved-to
viewpoints). ``info``: ``belief`` (C,) float64, ``top1`` int, ``true_place`` int,
``position`` float metres along the test route, ``frame`` int, ``step`` int, and
``is_success`` (top-1 right at the final viewpoint; False before it), ``rr_true``
(the RR value of the true class in the belief; 1 when the top-1 is right).
``render_mode="rgb_array"``: :meth:`ActiveLocalizationEnv.render` draws the route
strip (place classes), the particle histogram, the true position and the belief.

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

from s3g.belief import belief_features, num_belief_features
from s3g.env_render import render_strip
from s3g.episodes import ViewTable
from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap
from s3g.ranking import reciprocal_rank

__all__ = [
    "ENV_ID",
    "BELIEF_ENV_ID",
    "ENTRY_POINT",
    "EnvConfig",
    "OBS_MODES",
    "REWARD_MODES",
    "REWARD_THRESHOLD",
    "ActiveLocalizationEnv",
    "register",
]

ENV_ID = "s3g/ActiveLocalization-v0"
#: The same env with ``obs="belief"`` (belief features instead of the RR vector).
BELIEF_ENV_ID = "s3g/ActiveLocalizationBelief-v0"
OBS_MODES = ("rr", "belief")
REWARD_MODES = ("final", "every")
#: ``spec.reward_threshold``: a mean return (RR of the true class, 1 = right) taken
#: as "solved"; a convention for gymnasium tooling, not a measured figure.
REWARD_THRESHOLD = 0.9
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
    """Active self-localization on one (map session, query session) pair.

    Args:
        table: the query session's per-frame positions, true classes and classifier outputs.
        route: the map session's route, as the filter sees it.
        filter_config: particle-filter settings; its ``mode`` picks the measurement
            (``"additive"`` feeds RR vectors, ``"bayes"`` feeds probabilities).
        horizon: moves per episode (default ``config.horizon``).
        num_actions: size of the action set; action ``i`` moves ``(i + 1) * step_m`` metres
            (default ``config.num_actions``).
        step_m: metres per action unit (default ``config.step_m``).
        config: the episode settings at once (default :class:`EnvConfig`); ``horizon``,
            ``num_actions`` and ``step_m``, where given, override its fields.
        obs: ``"rr"`` (the paper's RR vector) or ``"belief"`` (belief features).
        reward: ``"final"`` (the paper: RR of the true class at the final viewpoint)
            or ``"every"`` (``RR[true class] / horizon`` after every move).
        render_mode: None or ``"rgb_array"``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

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
        obs: str = "rr",
        reward: str = "final",
        render_mode: str | None = None,
    ) -> None:
        config = config if config is not None else EnvConfig()
        horizon = config.horizon if horizon is None else horizon
        num_actions = config.num_actions if num_actions is None else num_actions
        step_m = config.step_m if step_m is None else step_m
        if obs not in OBS_MODES or reward not in REWARD_MODES:
            raise ValueError(
                f"ActiveLocalizationEnv: obs={obs!r} must be one of {OBS_MODES}, "
                f"reward={reward!r} one of {REWARD_MODES}"
            )
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"ActiveLocalizationEnv: render_mode={render_mode!r}, expected None or 'rgb_array'")
        self.obs_mode, self.reward_mode, self.render_mode = obs, reward, render_mode
        if not isinstance(table, ViewTable) or not isinstance(route, RouteMap):
            raise TypeError("ActiveLocalizationEnv: expected a ViewTable and a RouteMap")
        if table.num_classes != route.num_classes:
            raise ValueError(
                f"ActiveLocalizationEnv: table has {table.num_classes} classes, route has {route.num_classes}"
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
        dim = c if obs == "rr" else num_belief_features(num_actions)
        self.observation_space = gym.spaces.Box(0.0, 1.0, shape=(dim,), dtype=np.float32)
        self.action_space = gym.spaces.Discrete(int(num_actions))
        # Start frames leave room for horizon maximal moves (see s3g.episodes).
        reach = self.horizon * num_actions * self.step_m
        self._starts = np.flatnonzero(table.along_m <= table.along_m[-1] - reach)
        if self._starts.size == 0:
            self._starts = np.array([0])
        self._pos = 0.0
        self._frame = 0
        self._t = 0
        self._started = False  # no episode until reset(): the particles are not initialised

    def _observe(self) -> tuple[np.ndarray, dict[str, Any]]:
        belief = self.filter.belief()
        rr = reciprocal_rank(belief)
        if self.obs_mode == "rr":
            obs = rr
        else:
            n = int(self.action_space.n)
            obs = belief_features(self.filter, self._t, self.horizon, n, self.step_m)
        true_place = int(self.table.place[self._frame])
        info = {
            "belief": belief,
            "top1": int(np.argmax(belief)),
            "true_place": true_place,
            "position": float(self._pos),
            "frame": int(self._frame),
            "step": int(self._t),
            "is_success": bool(self._t >= self.horizon and int(np.argmax(belief)) == true_place),
            "rr_true": float(rr[true_place]),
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
        self._started = True
        self.filter.reset(rng)
        self.filter.update(self._meas[start])
        self.filter.maybe_resample(rng)
        return self._observe()

    def _advance(self, action) -> None:
        """The state change of :meth:`step`: move, then the filter's motion, measurement and resampling."""
        if not self._started:
            raise RuntimeError("step: no episode yet; call reset() before step()")
        # A plain int in range is the common case; anything else goes through the space's own check.
        if not (type(action) is int and 0 <= action < self.action_space.n) and not self.action_space.contains(action):
            raise ValueError(f"step: action {action!r} not in {self.action_space}")
        if self._t >= self.horizon:
            raise RuntimeError("step: episode is over; call reset()")
        target, travelled, frame = self.move_target(int(action))
        self._pos, self._frame = target, frame
        self._t += 1
        self.filter.step(travelled, self._meas[frame], self.np_random)

    def move_target(self, action: int) -> tuple[float, float, int]:
        """Where action ``action`` takes the robot from here: ``(position, metres travelled, frame there)``.

        The position is along the test route, metres, stopped at its end; the frame is the nearest
        one there, whose view the filter measures.
        """
        target = min(self._pos + (action + 1) * self.step_m, float(self.table.along_m[-1]))
        return target, target - self._pos, self.table.nearest(target)

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Move ``action + 1`` units forward and measure the view there."""
        self._advance(action)
        obs, info = self._observe()
        terminated = self._t >= self.horizon
        if self.reward_mode == "every":
            reward = info["rr_true"] / self.horizon
        else:
            reward = info["rr_true"] if terminated else 0.0
        return obs, reward, terminated, False, info

    def render(self) -> np.ndarray | None:
        """``render_mode="rgb_array"``: (H, W, 3) uint8 image of the episode's state.

        Rows, top to bottom: the map route's place classes as colour bands, the
        particle histogram along the route (white) with the true position (red line),
        and the class belief as a bar chart (the true class's bar in red).
        """
        if self.render_mode != "rgb_array":
            return None
        return render_strip(
            self.route, self.filter, self._pos, self.filter.belief(), int(self.table.place[self._frame])
        )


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
        gym.register(id=ENV_ID, entry_point=ENTRY_POINT, reward_threshold=REWARD_THRESHOLD)
    if BELIEF_ENV_ID not in gym.registry:
        gym.register(
            id=BELIEF_ENV_ID, entry_point=ENTRY_POINT, reward_threshold=REWARD_THRESHOLD, kwargs={"obs": "belief"}
        )
