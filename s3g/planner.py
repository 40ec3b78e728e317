"""Viewpoint planners: nearest-neighbour Q-learning (NNQL) and two passive baselines.

NNQL keeps, per action ``a``, a memory of visited states ``x_j`` (RR vectors of
the filter's belief) with values ``q_j``. The Q-function is the mean value of the
``k = 4`` stored states nearest ``s`` under L2 for that action::

    Q(s, a) = mean_{j in kNN_a(s)} q_j        (q_init when nothing is stored for a)

A plain (unweighted) mean: RR states are discrete and often exactly repeated,
so distance weights would be dominated by zero-distance duplicates.

Learning (ε-greedy, discount γ = 0.9). After each episode its transitions are
replayed from the last to the first, so the final-viewpoint reward reaches the
first decision within one episode::

    y = r                                   at the final viewpoint
    y = γ max_a' Q(s', a')                  before it (r = 0 there)
    δ = y - Q(s, a)
    q_j <- q_j + α_j δ   for the k neighbours j of (s, a)
    store (s, a) with value Q(s, a) + α_new δ   if s is farther than ``novelty_radius``
                                                from every state stored for a and the
                                                memory holds fewer than ``capacity`` states

Learning rate (``alpha_schedule="visits"``, the default): ``α_j = max(α, 1 / n_j)``
with ``n_j`` the number of updates entry j has received, and ``α_new = 1`` (a new
entry starts at its first target). Each stored value is thus the running mean of
its targets until ``1 / n_j`` falls to ``α`` (0.05), then an exponential average
with rate ``α``. ``alpha_schedule="constant"`` uses ``α_j = α_new = α``.

``novelty_radius = 0.5`` quantises the state space: RR vectors with the same top
class and nearly the same top ranks share an entry (swapping ranks 2 and 3 moves
an RR vector by 0.24; a different top class by >= 0.71), so each value averages
many visits.

What limits the paper's NNQL here (measured in ``benchmarks/bench_planning.py``):
an RR vector encodes the belief's ranking, not its confidence nor the step index,
so L2 neighbours mix states of different value scales γ^(T-1-t), while the final
reward differs little between actions. Three options, all off by default (the
defaults are the paper's method):

- **Step index** (``step_state="index"``): one memory per decision index
  ``t = 0..horizon-1``, i.e. the state is (RR vector, t) with different steps
  never neighbours. Q is then finite-horizon, and the scale γ^(T-1-t) is the same
  for all of an entry's targets. :meth:`NNQL.learn` counts ``t`` from each
  ``reset``; :meth:`NNQL.predict` takes ``step=`` (the env's ``info["step"]``) or
  counts its own calls modulo ``horizon`` (right for :func:`s3g.episodes.evaluate`,
  which calls it once per decision of fixed-length episodes; see
  :meth:`NNQL.reset_episode`). The env's observation stays the RR vector.
- **Monte-Carlo targets** (``targets="mc"``): the target of ``(s_t, a_t)`` is the
  episode's discounted return ``γ^(T-1-t) r_T``, with no max over noisy
  neighbour estimates (whose upward bias favours actions leading to rarely
  visited states).
- **ε decay** (``epsilon_final``): ε falls linearly from ``epsilon`` to
  ``epsilon_final`` over a :meth:`NNQL.learn` call, so early episodes try every
  action in every neighbourhood and late ones refine the greedy policy.

Measured comparisons with the passive steps, the belief-feature planners and the
oracles: ``benchmarks/bench_planning.py`` (and ``benchmarks/bench_active.py``).

The nearest neighbours are exact (:class:`s3g.state_memory.StateMemory`): states are grouped by
their argmax class and groups are read in order of a lower bound on their distance, so a decision
reads a few hundred rows instead of all 100,000 (see benchmarks/bench_active.py).
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from common.files import atomic_open
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet
from s3g.errors import ModelError
from s3g.file_checks import loads_finite, reject_non_finite, reject_unknown
from s3g.state_memory import StateMemory

__all__ = ["NNQLConfig", "NNQL", "NNQL_PRESETS", "FixedStep", "RandomStep"]

_FORMAT = "s3g-nnql-2"
#: Older formats :meth:`NNQL.load` still reads (one memory, no ``step`` field).
_READS = ("s3g-nnql-1", _FORMAT)


@dataclass(frozen=True)
class NNQLConfig:
    """NNQL settings.

    Attributes:
        k: neighbours per Q estimate.
        gamma: discount per step.
        alpha: learning rate of the value updates; with ``alpha_schedule="visits"`` the
            floor of a per-entry rate ``max(alpha, 1 / (1 + visits))``, so that a stored
            value starts as the running mean of its targets and ends as an
            exponential average with rate ``alpha``.
        alpha_schedule: ``"visits"`` (default) or ``"constant"``.
        epsilon: exploration probability of :meth:`NNQL.act`.
        capacity: most states stored, over all actions.
        novelty_radius: L2 distance below which a state counts as already stored
            (keep it above float32 round-off of the expanded distance, ~1e-3).
        q_init: Q of an action with an empty memory.
        step_state: ``"none"`` (the state is the RR vector alone, as the paper) or
            ``"index"``: one memory per step index ``t`` of the episode, i.e. the
            state is (RR vector, t) with states of different steps infinitely far
            apart. See "Step index" in the module docstring.
        horizon: decisions per episode (the env's ``horizon``); used by
            ``step_state="index"``.
        targets: ``"td"`` (one-step bootstrapped targets ``r + γ max Q(s', ·)``) or
            ``"mc"`` (the episode's discounted return from ``s`` on).
        epsilon_final: None (constant ε) or the ε reached at the last episode of a
            :meth:`NNQL.learn` call, decayed linearly from ``epsilon``.
    """

    k: int = 4
    gamma: float = 0.9
    alpha: float = 0.05
    alpha_schedule: str = "visits"
    epsilon: float = 0.1
    capacity: int = 100_000
    novelty_radius: float = 0.5
    q_init: float = 0.0
    step_state: str = "none"
    horizon: int = 10
    targets: str = "td"
    epsilon_final: float | None = None

    def __post_init__(self) -> None:
        if self.step_state not in ("none", "index"):
            raise ValueError(f"NNQLConfig.step_state: expected 'none' or 'index', got {self.step_state!r}")
        if self.targets not in ("td", "mc"):
            raise ValueError(f"NNQLConfig.targets: expected 'td' or 'mc', got {self.targets!r}")
        if self.horizon < 1:
            raise ValueError(f"NNQLConfig.horizon: must be >= 1, got {self.horizon}")
        if self.epsilon_final is not None and not 0.0 <= self.epsilon_final <= 1.0:
            raise ValueError(f"NNQLConfig.epsilon_final: must be in [0, 1], got {self.epsilon_final}")
        if self.alpha_schedule not in ("visits", "constant"):
            raise ValueError(f"NNQLConfig.alpha_schedule: expected 'visits' or 'constant', got {self.alpha_schedule!r}")
        if self.k < 1 or self.capacity < 1:
            raise ValueError(f"NNQLConfig: k={self.k} and capacity={self.capacity} must be >= 1")
        if not (0.0 <= self.gamma <= 1.0 and 0.0 < self.alpha <= 1.0 and 0.0 <= self.epsilon <= 1.0):
            raise ValueError(
                f"NNQLConfig: need gamma, epsilon in [0, 1] and alpha in (0, 1], got "
                f"gamma={self.gamma}, alpha={self.alpha}, epsilon={self.epsilon}"
            )


#: Named NNQL settings. ``nnql-paper`` is the paper's planner exactly (RR-vector
#: state through the env's ``obs="rr"``, final-viewpoint reward, k = 4, γ = 0.9);
#: ``nnql-belief`` is meant for the env's ``obs="belief"`` state (belief features,
#: :mod:`s3g.belief`), with one memory per step index and Monte-Carlo targets.
NNQL_PRESETS: dict[str, NNQLConfig] = {
    "nnql-paper": NNQLConfig(k=4, gamma=0.9),
    "nnql-belief": NNQLConfig(
        k=4, gamma=0.9, step_state="index", targets="mc", epsilon=0.5, epsilon_final=0.0, novelty_radius=0.1
    ),
}


class NNQL:
    """Nearest-neighbour Q-learning planner; see the module docstring.

    Args:
        state_dim: D, the observation length (the number of place classes C).
        num_actions: A; action ``i`` means ``i + 1`` metres in the environment.
        config: settings.
    """

    def __init__(self, state_dim: int, num_actions: int = 10, config: NNQLConfig | None = None):
        self.state_dim = int(state_dim)
        self.num_actions = int(num_actions)
        self.config = config if config is not None else NNQLConfig()
        steps = self.config.horizon if self.config.step_state == "index" else 1
        self.memories = [StateMemory(self.state_dim, self.num_actions) for _ in range(steps)]
        self.epsilon = self.config.epsilon
        self._t = 0  # step index of the next predict() when the caller gives none

    @property
    def memory(self) -> StateMemory:
        """The memory of step 0 (the only one when ``step_state="none"``)."""
        return self.memories[0]

    def __len__(self) -> int:
        return sum(len(m) for m in self.memories)

    def _state(self, obs: np.ndarray) -> np.ndarray:
        state = np.asarray(obs, dtype=np.float32).reshape(-1)
        if state.shape[0] != self.state_dim:
            raise ValueError(f"NNQL: observation of length {state.shape[0]}, expected {self.state_dim}")
        return state

    def _mem(self, step: int | None) -> StateMemory:
        if len(self.memories) == 1:
            return self.memories[0]
        if step is None:
            step = self._t
        return self.memories[min(max(int(step), 0), len(self.memories) - 1)]

    def _q(self, state: np.ndarray, mem: StateMemory) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Q (A,), neighbour rows (A, k) (-1 padded) and squared distances (A, k) (inf padded)."""
        rows, d2 = mem.knn(state, self.config.k)
        valid = rows >= 0
        n = valid.sum(axis=1)
        total = np.where(valid, mem.q[np.maximum(rows, 0)], 0.0).sum(axis=1)
        q = np.where(n > 0, total / np.maximum(n, 1), self.config.q_init)
        return q, rows, d2

    def q_values(self, obs: np.ndarray, step: int | None = None) -> np.ndarray:
        """(A,) float64 Q(obs, a) for every action (at step index ``step``; see :meth:`predict`)."""
        return self._q(self._state(obs), self._mem(step))[0]

    def reset_episode(self) -> None:
        """Start counting decisions from step 0 again (only matters for ``step_state="index"``)."""
        self._t = 0

    def predict(self, obs: np.ndarray, step: int | None = None) -> int:
        """Greedy action: argmax Q, the smallest action on ties. Deterministic.

        Args:
            obs: (D,) RR vector.
            step: the decision's index in its episode (``info["step"]`` of the env),
                used when ``step_state="index"``. None there means "the next one": the
                planner counts its own calls modulo ``horizon``, which is right for
                fixed-length episodes started in step with it (as
                :func:`s3g.episodes.evaluate` runs them); see :meth:`reset_episode`.
        """
        a = int(np.argmax(self.q_values(obs, step)))
        if len(self.memories) > 1:
            self._t = ((self._t if step is None else int(step)) + 1) % len(self.memories)
        return a

    def act(self, obs: np.ndarray, rng: np.random.Generator, step: int | None = None) -> int:
        """ε-greedy action (ε = :attr:`epsilon`, which :meth:`learn` may decay)."""
        if rng.random() < self.epsilon:
            if len(self.memories) > 1:
                self._t = ((self._t if step is None else int(step)) + 1) % len(self.memories)
            return int(rng.integers(self.num_actions))
        return self.predict(obs, step)

    def update(self, obs: np.ndarray, action: int, target: float, step: int | None = None) -> float:
        """Move Q(obs, action) towards ``target`` (at step index ``step``); returns the TD error δ."""
        cfg = self.config
        state = self._state(obs)
        mem = self._mem(0 if step is None and len(self.memories) > 1 else step)
        q_all, rows, d2 = self._q(state, mem)
        q = float(q_all[action])
        delta = target - q
        nb = rows[action][rows[action] >= 0]
        if cfg.alpha_schedule == "visits":
            mem.visits[nb] += 1
            mem.q[nb] += np.maximum(cfg.alpha, 1.0 / mem.visits[nb]) * delta
        else:
            mem.q[nb] += cfg.alpha * delta
        nearest = float(d2[action, 0]) if nb.size else np.inf
        if nearest > cfg.novelty_radius**2 and len(self) < cfg.capacity:
            rate = 1.0 if cfg.alpha_schedule == "visits" else cfg.alpha
            mem.add(state, int(action), q + rate * delta)
        return delta

    def learn(
        self,
        env,
        total_episodes: int,
        rng: np.random.Generator | int,
        *,
        progress: bool = True,
    ) -> np.ndarray:
        """Train through a Gymnasium env (fixed-length episodes, reward at the end).

        The step index of a decision is counted here from each ``reset``, so the env
        needs no extra ``info``.

        Args:
            env: e.g. ``ActiveLocalizationEnv`` on the map (training) season.
            total_episodes: episodes to run.
            rng: ε-greedy randomness, and the seed of the env's first reset; an int
                is turned into ``np.random.default_rng(rng)``.
            progress: show a tqdm bar on stderr.

        Returns:
            (total_episodes,) float64 episode returns.
        """
        if not isinstance(rng, np.random.Generator):
            rng = np.random.default_rng(rng)
        cfg = self.config
        gamma = cfg.gamma
        eps_end = cfg.epsilon if cfg.epsilon_final is None else cfg.epsilon_final
        returns = np.zeros(total_episodes)
        bar = tqdm(range(total_episodes), desc="NNQL", unit="ep", disable=not progress, leave=False)
        for ep in bar:
            self.epsilon = cfg.epsilon + (eps_end - cfg.epsilon) * ep / max(total_episodes - 1, 1)
            obs, _ = env.reset(seed=int(rng.integers(2**31)) if ep == 0 else None)
            trace: list[tuple[np.ndarray, int, float, np.ndarray, bool]] = []
            done = False
            while not done:
                a = self.act(obs, rng, step=len(trace))
                nxt, r, terminated, truncated, _ = env.step(a)
                trace.append((obs, a, float(r), nxt, bool(terminated)))
                obs, done = nxt, terminated or truncated
                returns[ep] += r
            g = 0.0
            for t in range(len(trace) - 1, -1, -1):
                state, a, r, state2, term = trace[t]
                g = r + gamma * g
                if cfg.targets == "mc":
                    target = g
                else:
                    target = r if term else r + gamma * float(self.q_values(state2, t + 1).max())
                self.update(state, a, target, step=t)
            if progress and ep % 50 == 0:
                bar.set_postfix(ret=f"{returns[max(0, ep - 199) : ep + 1].mean():.3f}", mem=len(self))
        bar.close()
        self.epsilon = eps_end
        self._t = 0
        return returns

    def save(self, path: str | Path) -> Path:
        """Write the planner to ``path`` (.npz, format ``s3g-nnql-2``), atomically."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {
            "format": _FORMAT,
            "state_dim": self.state_dim,
            "num_actions": self.num_actions,
            "config": asdict(self.config),
        }
        ns = [len(m) for m in self.memories]
        arrays = {
            "meta": np.array(json.dumps(meta)),
            "x": np.concatenate([m.x[:n] for m, n in zip(self.memories, ns, strict=True)]),
            "action": np.concatenate([m.act[:n] for m, n in zip(self.memories, ns, strict=True)]),
            "q": np.concatenate([m.q[:n] for m, n in zip(self.memories, ns, strict=True)]),
            "visits": np.concatenate([m.visits[:n] for m, n in zip(self.memories, ns, strict=True)]),
            "step": np.repeat(np.arange(len(ns), dtype=np.int64), ns),
        }
        with atomic_open(path) as fh:
            np.savez(fh, **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> NNQL:
        """Read a planner written by :meth:`save` (formats ``s3g-nnql-1`` and ``-2``).

        Raises:
            ModelError: missing, truncated or foreign file, naming the path and what is wrong.
        """
        path = Path(path)
        if not path.is_file():
            raise ModelError(f"{path}: NNQL planner file not found")
        try:
            with np.load(path, allow_pickle=False) as z:
                reject_unknown(z.files, ("meta", "x", "action", "q", "visits", "step"), path)
                meta = loads_finite(str(z["meta"]))
                reject_unknown(meta, ("format", "state_dim", "num_actions", "config"), path, "meta.")
                if meta.get("format") not in _READS:
                    raise ModelError(f"{path}: format {meta.get('format')!r}, expected one of {_READS}")
                planner = cls(meta["state_dim"], meta["num_actions"], NNQLConfig(**meta["config"]))
                x, act, q, visits = z["x"], z["action"], z["q"], z["visits"]
                reject_non_finite({"x": x, "q": q, "visits": visits}, path, what="; the planner is corrupt")
                step = z["step"] if "step" in z.files else np.zeros(len(act), np.int64)
                if x.ndim != 2 or x.shape[1] != planner.state_dim:
                    raise ModelError(f"{path}: field x has shape {x.shape}, expected (n, {planner.state_dim})")
                if step.shape != act.shape or (step.size and not 0 <= step.min() <= step.max() < len(planner.memories)):
                    raise ModelError(
                        f"{path}: field step must hold {act.shape[0]} values in 0..{len(planner.memories) - 1}"
                    )
                for t, mem in enumerate(planner.memories):
                    sel = step == t
                    mem.set_all(x[sel], act[sel], q[sel], visits[sel])
        except ModelError:
            raise
        except (OSError, ValueError, KeyError, TypeError, AttributeError, EOFError, zipfile.BadZipFile) as exc:
            raise ModelError(f"{path}: not a valid NNQL planner file ({type(exc).__name__}: {exc})") from None
        return planner


class FixedStep:
    """Passive baseline: always move ``meters`` (1..10), i.e. action ``meters - 1``."""

    def __init__(self, meters: int = 5, num_actions: int = 10) -> None:
        if not 1 <= meters <= num_actions:
            raise ValueError(f"FixedStep: meters={meters} outside 1..{num_actions}")
        self.action = int(meters) - 1

    def predict(self, obs: np.ndarray) -> int:
        """The fixed action, whatever the observation."""
        return self.action


class RandomStep:
    """Passive baseline: a uniformly random step, drawn from ``rng``."""

    def __init__(self, rng: np.random.Generator, num_actions: int = 10) -> None:
        self.rng = rng
        self.num_actions = int(num_actions)

    def predict(self, obs: np.ndarray) -> int:
        """A random action in 0..num_actions-1."""
        return int(self.rng.integers(self.num_actions))
