"""Fitted Q iteration on belief features: a finite-horizon planner that trains in seconds.

The state is the belief-feature vector of :func:`s3g.belief.belief_features`
(the env's ``obs="belief"``); its last entry, steps left / horizon, gives the
step index ``t``. Q is linear in action-dependent features, one weight vector
per step index (finite horizon, so no bootstrapping across a discount)::

    Q_t(s, a) = w_t · ψ(s, a)
    ψ(s, a)   = [onehot(a), poly2(m_a, a / (A-1), top, margin, entropy, spread)]

``m_a`` is the predicted largest class mass after action ``a`` and ``poly2``
every monomial of degree 1 and 2 (no constant: the one-hot holds it). Sharing
``w_t`` across actions lets every transition train every action.

Training (:meth:`FittedQ.fit`) is backward induction on a batch of transitions,
each ``w_t`` a ridge regression (``λ = ridge``)::

    y_t = r_t + γ max_a' Q_{t+1}(s_{t+1}, a')      (Q_horizon = 0)

:meth:`FittedQ.learn` collects ``rounds`` batches through the env, the first
with uniformly random actions and later ones ε-greedy on the current fit, and
refits on all of them. Rewards are the env's (``reward="final"`` or ``"every"``).
Everything is numpy and deterministic given ``rng``.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import asdict, dataclass

import numpy as np

from s3g.belief import num_belief_features
from s3g.errors import ModelError

__all__ = ["FittedQConfig", "FittedQ", "Transitions", "collect"]

_FORMAT = "s3g-fittedq-1"


@dataclass(frozen=True)
class FittedQConfig:
    """Fitted-Q settings.

    Attributes:
        horizon: decisions per episode (the env's ``horizon``).
        gamma: discount per step (1 = undiscounted finite horizon).
        ridge: λ of the ridge regressions. Strong on purpose: the planner trains on
            the map season and runs on another, and a strong λ keeps Q close to the
            per-action means (benchmarks/bench_planning.py compares values).
        rounds: data-collection rounds of :meth:`FittedQ.learn`.
        epsilon: exploration of rounds after the first (the first is random).
        features: ``"poly2"`` (ψ as in the module docstring) or ``"linear"`` (the
            one-hot and the six variables, no products: fewer weights, less
            overfitting to the training season).
    """

    horizon: int = 10
    gamma: float = 1.0
    ridge: float = 30.0
    rounds: int = 2
    epsilon: float = 0.3
    features: str = "poly2"

    def __post_init__(self) -> None:
        if self.features not in ("poly2", "linear"):
            raise ValueError(f"FittedQConfig.features: expected 'poly2' or 'linear', got {self.features!r}")
        if self.horizon < 1 or self.rounds < 1:
            raise ValueError(f"FittedQConfig: horizon={self.horizon} and rounds={self.rounds} must be >= 1")
        if not (0.0 <= self.gamma <= 1.0 and 0.0 <= self.epsilon <= 1.0 and self.ridge > 0):
            raise ValueError(
                f"FittedQConfig: need gamma, epsilon in [0, 1] and ridge > 0, got "
                f"gamma={self.gamma}, epsilon={self.epsilon}, ridge={self.ridge}"
            )


@dataclass(frozen=True)
class Transitions:
    """A batch of transitions ``(s_t, a_t, r_t, s_{t+1})``.

    Attributes:
        obs: (M, F) float32 states before the action.
        action: (M,) int64.
        reward: (M,) float64.
        next_obs: (M, F) float32 states after it.
        step: (M,) int64 step index ``t`` of the decision.
    """

    obs: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    next_obs: np.ndarray
    step: np.ndarray

    @staticmethod
    def concat(parts: list[Transitions]) -> Transitions:
        """One batch holding every transition of ``parts``, in order."""
        return Transitions(
            *(np.concatenate([getattr(p, f) for p in parts]) for f in ("obs", "action", "reward", "next_obs", "step"))
        )


def collect(env, policy, num_episodes: int, rng: np.random.Generator, epsilon: float = 1.0) -> Transitions:
    """Run ε-greedy episodes of ``policy`` (None: uniformly random) and record the transitions.

    Episode seeds and exploration come from ``rng`` only.
    """
    n = int(env.action_space.n)
    obs_l, act_l, rew_l, nxt_l, step_l = [], [], [], [], []
    for _ in range(num_episodes):
        obs, info = env.reset(seed=int(rng.integers(2**31)))
        done, t = False, 0
        while not done:
            explore = policy is None or rng.random() < epsilon
            a = int(rng.integers(n)) if explore else int(policy.predict(obs))
            nxt, r, term, trunc, info = env.step(a)
            obs_l.append(obs), act_l.append(a), rew_l.append(r), nxt_l.append(nxt), step_l.append(t)
            obs, done, t = nxt, term or trunc, t + 1
    f = env.observation_space.shape[0]
    return Transitions(
        np.asarray(obs_l, np.float32).reshape(-1, f),
        np.asarray(act_l, np.int64),
        np.asarray(rew_l, np.float64),
        np.asarray(nxt_l, np.float32).reshape(-1, f),
        np.asarray(step_l, np.int64),
    )


class FittedQ:
    """Linear finite-horizon Q on belief features; see the module docstring.

    Args:
        num_actions: A; the state must be :func:`s3g.belief.belief_features` of A actions.
        config: settings.
    """

    def __init__(self, num_actions: int = 10, config: FittedQConfig | None = None) -> None:
        self.num_actions = int(num_actions)
        self.config = config if config is not None else FittedQConfig()
        self.state_dim = num_belief_features(self.num_actions)
        self.weights = np.zeros((self.config.horizon, self.psi_dim))

    @property
    def psi_dim(self) -> int:
        """Length of ψ(s, a)."""
        return self.num_actions + 6 + (21 if self.config.features == "poly2" else 0)

    def psi(self, obs: np.ndarray) -> np.ndarray:
        """(M, A, psi_dim) float64 features ψ(s, a) of states (M, F) (or (F,)), every action."""
        s = np.asarray(obs, dtype=np.float64).reshape(-1, self.state_dim)
        m, a_n = s.shape[0], self.num_actions
        glob = np.broadcast_to(s[:, None, a_n : a_n + 4], (m, a_n, 4))
        a_frac = np.broadcast_to((np.arange(a_n) / max(a_n - 1, 1))[None, :, None], (m, a_n, 1))
        z = np.concatenate([s[:, :a_n, None], a_frac, glob], axis=2)  # (M, A, 6)
        onehot = np.broadcast_to(np.eye(a_n)[None], (m, a_n, a_n))
        if self.config.features == "linear":
            return np.concatenate([onehot, z], axis=2)
        iu, ju = np.triu_indices(6)
        return np.concatenate([onehot, z, z[:, :, iu] * z[:, :, ju]], axis=2)

    def step_of(self, obs: np.ndarray) -> np.ndarray:
        """(M,) int64 step index read from the states' steps-left entry."""
        s = np.asarray(obs, dtype=np.float64).reshape(-1, self.state_dim)
        h = self.config.horizon
        return np.clip(np.rint(h * (1.0 - s[:, -1])), 0, h).astype(np.int64)

    def q_values(self, obs: np.ndarray, step: int | None = None) -> np.ndarray:
        """(A,) float64 Q(obs, a) at step ``step`` (default: read from ``obs``); 0 at the horizon."""
        t = int(self.step_of(obs)[0]) if step is None else int(step)
        if t >= self.config.horizon:
            return np.zeros(self.num_actions)
        return self.psi(obs)[0] @ self.weights[t]

    def predict(self, obs: np.ndarray, step: int | None = None) -> int:
        """Greedy action (smallest on ties). Deterministic."""
        return int(np.argmax(self.q_values(obs, step)))

    def fit(self, data: Transitions) -> FittedQ:
        """Backward induction over step indices on ``data``; replaces the weights."""
        cfg = self.config
        if data.obs.shape[1] != self.state_dim:
            raise ValueError(f"FittedQ.fit: states of length {data.obs.shape[1]}, expected {self.state_dim}")
        w = np.zeros_like(self.weights)
        for t in range(cfg.horizon - 1, -1, -1):
            sel = data.step == t
            if not sel.any():
                continue
            y = data.reward[sel].copy()
            nxt = data.next_obs[sel]
            if t + 1 < cfg.horizon:
                y += cfg.gamma * (self.psi(nxt) @ w[t + 1]).max(axis=1)
            x = self.psi(data.obs[sel])[np.arange(sel.sum()), data.action[sel]]
            gram = x.T @ x + cfg.ridge * np.eye(x.shape[1])
            w[t] = np.linalg.solve(gram, x.T @ y)
        self.weights = w
        return self

    def learn(self, env, total_episodes: int, rng: np.random.Generator | int) -> Transitions:
        """Collect ``total_episodes`` episodes in ``config.rounds`` rounds and fit; returns the data.

        Args:
            env: an env with ``obs="belief"`` and this planner's ``num_actions``/``horizon``.
            total_episodes: episodes over all rounds (split as evenly as possible).
            rng: the only randomness (an int seeds ``np.random.default_rng``).
        """
        if not isinstance(rng, np.random.Generator):
            rng = np.random.default_rng(rng)
        if env.observation_space.shape != (self.state_dim,):
            raise ValueError(
                f"FittedQ.learn: env observation shape {env.observation_space.shape}, expected "
                f"({self.state_dim},); build the env with obs='belief'"
            )
        rounds = self.config.rounds
        sizes = [total_episodes // rounds + (i < total_episodes % rounds) for i in range(rounds)]
        parts: list[Transitions] = []
        for i, n in enumerate(sizes):
            if n == 0:
                continue
            parts.append(collect(env, None if i == 0 else self, n, rng, 1.0 if i == 0 else self.config.epsilon))
            self.fit(Transitions.concat(parts))
        return Transitions.concat(parts)

    def to_bytes(self) -> bytes:
        """The planner as ``.npz`` bytes (format ``s3g-fittedq-1``); write them atomically."""
        meta = {"format": _FORMAT, "num_actions": self.num_actions, "config": asdict(self.config)}
        buf = io.BytesIO()
        np.savez(buf, meta=np.array(json.dumps(meta)), weights=self.weights)
        return buf.getvalue()

    @classmethod
    def from_bytes(cls, data: bytes, name: str = "<bytes>") -> FittedQ:
        """Read :meth:`to_bytes` output.

        Raises:
            ModelError: truncated or foreign data, naming ``name`` and what is wrong.
        """
        try:
            with np.load(io.BytesIO(data), allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                if meta.get("format") != _FORMAT:
                    raise ModelError(f"{name}: format {meta.get('format')!r}, expected {_FORMAT!r}")
                planner = cls(meta["num_actions"], FittedQConfig(**meta["config"]))
                w = z["weights"]
        except ModelError:
            raise
        except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile) as exc:
            raise ModelError(f"{name}: not a valid fitted-Q planner ({type(exc).__name__}: {exc})") from None
        if w.shape != planner.weights.shape:
            raise ModelError(f"{name}: field weights has shape {w.shape}, expected {planner.weights.shape}")
        planner.weights = w.astype(np.float64)
        return planner
