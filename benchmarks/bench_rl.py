"""A real RL client: stable-baselines3 PPO on the belief observation vs random and fixed-10 m steps.

Needs the optional extra ``[rl]`` (``pip install -e '.[rl]'``)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_rl.py [--steps 20000] [--episodes 1000] [--seed 0]

The env is ``s3g/ActiveLocalizationBelief-v0`` on the embedded default data
(:mod:`experiments.run.default_env`; built and cached on first use). PPO trains on
the map session's own route (``map_session=test_session=--map``), as the other
planners do, and every policy is then evaluated on the same ``--episodes`` episodes
of the (``--map``, ``--test``) pair (:func:`s3g.episodes.evaluate`: the same start
frame and filter randomness per episode index). Printed per policy: the mean episode
reward (the env's reward, RR of the true class at the final viewpoint) and top-1 at the
final viewpoint, each with a 95 % percentile-bootstrap CI; then PPO minus each baseline,
per episode, with the paired-bootstrap 95 % CI of that difference.
Without stable-baselines3 it prints one line and exits with status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

from experiments.run.stats import bootstrap_ci  # noqa: E402
from s3g.env import BELIEF_ENV_ID  # noqa: E402
from s3g.episodes import evaluate  # noqa: E402
from s3g.planner import FixedStep, RandomStep  # noqa: E402


class SB3Policy:
    """An SB3 model as an :func:`s3g.episodes.evaluate` policy (deterministic actions)."""

    def __init__(self, model) -> None:
        self.model = model

    def predict(self, obs: np.ndarray) -> int:
        action, _ = self.model.predict(obs, deterministic=True)
        return int(action)


def _ci(values: np.ndarray, seed: int) -> tuple[float, float]:
    """95 % bootstrap CI of the mean of ``values`` (episodes resampled with replacement)."""
    return bootstrap_ci([values], rng=np.random.default_rng(seed), n_boot=2000)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20_000, help="PPO training steps")
    p.add_argument("--episodes", type=int, default=1000, help="paired evaluation episodes")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--map", default="WI", help="map session (PPO trains on its own route)")
    p.add_argument("--test", default="SP", help="query session")
    args = p.parse_args()
    try:
        from stable_baselines3 import PPO
    except ImportError:
        print("bench_rl: stable-baselines3 is not installed (pip install -e '.[rl]')", file=sys.stderr)
        return 2
    import torch

    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    t0 = time.perf_counter()
    train_env = gym.make(BELIEF_ENV_ID, map_session=args.map, test_session=args.map)
    test_env = gym.make(BELIEF_ENV_ID, map_session=args.map, test_session=args.test).unwrapped
    n = int(test_env.action_space.n)
    print(
        f"env {BELIEF_ENV_ID} {args.map}->{args.test}: obs {test_env.observation_space.shape}, {n} actions, "
        f"horizon {test_env.horizon}; ready in {time.perf_counter() - t0:.0f} s",
        flush=True,
    )
    t0 = time.perf_counter()
    model = PPO("MlpPolicy", train_env, seed=args.seed, verbose=0, device="cpu")
    model.learn(total_timesteps=args.steps)
    print(f"PPO trained for {args.steps} steps on {args.map}->{args.map} in {time.perf_counter() - t0:.0f} s")
    policies = {
        "ppo": SB3Policy(model),
        "random": RandomStep(np.random.default_rng(args.seed + 1000), n),
        "fixed-10": FixedStep(10, n),
    }
    t0 = time.perf_counter()
    stats = {k: evaluate(test_env, pol, args.episodes, seed=args.seed) for k, pol in policies.items()}
    print(f"{args.episodes} paired episodes per policy in {time.perf_counter() - t0:.0f} s")
    metrics = {"reward": lambda s: s.rewards.astype(float), "final top-1": lambda s: s.correct[:, -1].astype(float)}
    print(f"{'policy':10s} {'reward [95% CI]':>24s} {'final top-1 % [95% CI]':>26s}")
    for k, s in stats.items():
        r, c = metrics["reward"](s), 100 * metrics["final top-1"](s)
        (rl, rh), (cl, ch) = _ci(r, 1), _ci(c, 2)
        print(f"{k:10s} {r.mean():7.4f} [{rl:.4f}, {rh:.4f}] {c.mean():9.1f} [{cl:5.1f}, {ch:5.1f}]")
    for base in ("random", "fixed-10"):
        for name, f in metrics.items():
            d = f(stats["ppo"]) - f(stats[base])
            scale = 100 if name != "reward" else 1
            lo, hi = _ci(scale * d, 3)
            verdict = "above zero" if lo > 0 else ("below zero" if hi < 0 else "includes zero")
            print(f"ppo - {base:8s} {name:11s}: {scale * d.mean():+.4f} [{lo:+.4f}, {hi:+.4f}] (paired; CI {verdict})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
