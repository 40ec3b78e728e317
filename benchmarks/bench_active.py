"""Speed of the particle filter, the env and NNQL decisions; NNQL vs passive steps on a toy route.

Run: ``.venv/bin/python benchmarks/bench_active.py [--classes 100] [--episodes 2000]``

On a cached experiment run instead of the toy route (no timings; policies only)::

    .venv/bin/python benchmarks/bench_active.py --real DATA --graph-cache CACHE/graphs \
        --scores CACHE/scores/KEY/scores.npz --train-key 'gcn~brs~1~1~-~WI' \
        --eval-key 'gcn~brs~1~1~-~SP' --map WI --test SP

``DATA`` is the rendered dataset (the folder with ``manifest.json``); the score
keys are the experiment runner's ``method~feature~merge~edges~db~query`` names
(training queries: the map session; evaluation queries: the test session).

Targets (issue 5): <= 50 µs per filter update with 1,000 particles; <= 1 ms per
NNQL decision with 100,000 stored states. Also printed: NNQL training time with the kNN
shortcut against without it (the same stored states). Timings are medians of repeated runs
on one thread; on a shared machine they are noisy.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

from s3g.belief import belief_features  # noqa: E402
from s3g.env import ActiveLocalizationEnv  # noqa: E402
from s3g.episodes import ViewTable, evaluate  # noqa: E402
from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap  # noqa: E402
from s3g.planner import NNQL, FixedStep, NNQLConfig, RandomStep  # noqa: E402

#: NNQL settings compared: the paper's state with the runner's former rate and ε,
#: and the step-index state with Monte-Carlo targets and a decaying ε.
NNQL_VARIANTS = {
    "NNQL paper": NNQLConfig(alpha=0.2, epsilon=0.2),
    "NNQL step+MC": NNQLConfig(alpha=0.05, epsilon=0.5, epsilon_final=0.0, step_state="index", targets="mc"),
}
from s3g.ranking import reciprocal_rank  # noqa: E402


def _us(fn, n: int, repeats: int = 5) -> float:
    fn()
    best = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best.append((time.perf_counter() - t0) / n * 1e6)
    return float(np.median(best))


def toy_tables(classes: int, seg: float = 15.0, noise: float = 1.0, seed: int = 0, offset: float = 0.0):
    """A route of ``classes`` segments; correlated classifier errors over 8 m stretches."""
    rng = np.random.default_rng(seed)
    s = np.arange(0.0, classes * seg, 0.5)
    place = np.minimum((s // seg).astype(np.int64), classes - 1)
    # Errors constant over 8 m: one view and its close neighbours agree, far views don't.
    block = (s // 8.0).astype(np.int64)
    bias = rng.normal(0.0, noise, size=(block.max() + 1, classes))[block]
    logits = 2.0 * np.eye(classes)[place] + bias + rng.normal(0.0, 0.3, size=bias.shape)
    probs = np.exp(logits - logits.max(1, keepdims=True))
    probs /= probs.sum(1, keepdims=True)
    return ViewTable(s + offset, place, probs.astype(np.float32)), RouteMap(s, place, classes)


def bench_filter(classes: int) -> None:
    table, route = toy_tables(classes)
    rng = np.random.default_rng(0)
    pf = ParticleFilter(route, FilterConfig(num_particles=1000))
    pf.reset(rng)
    rr = table.rr[len(table) // 2]
    print(f"particle filter, N=1000, C={classes}, route {route.length:.0f} m:")
    print(f"  measurement update (w += RR, normalise)  {_us(lambda: pf.update(rr), 5000):7.1f} µs")
    print(f"  motion update (move + noise + classes)   {_us(lambda: pf.move(0.0, rng), 5000):7.1f} µs")
    print(f"  systematic resampling                    {_us(lambda: pf.maybe_resample(rng), 5000):7.1f} µs")
    print(f"  full step (move, update, resample)       {_us(lambda: pf.step(0.0, rr, rng), 5000):7.1f} µs")
    print(f"  belief + RR of belief                    {_us(lambda: reciprocal_rank(pf.belief()), 5000):7.1f} µs")
    feats = lambda: belief_features(pf, 0, 10, 10)  # noqa: E731
    print(f"  belief features (10 actions' class mass) {_us(feats, 3000):7.1f} µs")
    env = ActiveLocalizationEnv(table, route)
    env.reset(seed=0)

    def env_step():
        if env._t >= env.horizon:
            env.reset()
        env.step(4)

    print(f"  env.step                                 {_us(env_step, 3000):7.1f} µs")


def filter_states(classes: int, count: int, seed: int) -> np.ndarray:
    """(count, C) RR observations from env rollouts with random steps: realistic NNQL states."""
    table, route = toy_tables(classes, seed=seed)
    env = ActiveLocalizationEnv(table, route)
    rng = np.random.default_rng(seed)
    out = [env.reset(seed=seed)[0]]
    while len(out) < count:
        obs, _, done, _, _ = env.step(int(rng.integers(10)))
        out.append(obs)
        if done:
            out.append(env.reset()[0])
    return np.array(out[:count])


def bench_nnql(classes: int, states: int) -> None:
    rng = np.random.default_rng(1)
    t0 = time.perf_counter()
    x = filter_states(classes, states + 200, seed=2)
    print(
        f"NNQL decision, C={classes}, {states:,} stored states from filter rollouts "
        f"({time.perf_counter() - t0:.0f} s to collect), random actions and values:"
    )
    agent = NNQL(classes, 10)
    agent.memory.set_all(x[:states], rng.integers(10, size=states), rng.random(states))
    queries = x[states:]
    it = iter(np.tile(queries, (100, 1)))
    print(f"  predict (exact grouped kNN, k=4)         {_us(lambda: agent.predict(next(it)), 200):7.1f} µs")
    it = iter(np.tile(queries, (100, 1)))
    t = _us(lambda: agent.memory.knn_brute(next(it), 4), 50, repeats=3)
    print(f"  same by brute force (one float32 gemv)   {t:7.1f} µs")
    tree = cKDTree(x[: states // 10])
    qit = iter(np.tile(queries, (100, 1)))
    t = _us(lambda: tree.query(next(qit), k=4), 50, repeats=3)
    print(f"  scipy cKDTree, one action ({states // 10:,} states) {t:7.1f} µs  (x10 actions = {10 * t / 1000:.1f} ms)")


def bench_nnql_training(classes: int, episodes: int = 150, repeats: int = 3) -> None:
    """NNQL training (the paper preset, the demo's 150 episodes) with the kNN shortcut and without, interleaved.

    Without it, :meth:`s3g.state_memory.StateMemory.knn` reads its groups until the brute-force fallback
    (``shortcut=False``); the stored states must come out the same.
    """
    from s3g.planner import NNQL_PRESETS
    from s3g.state_memory import StateMemory

    map_table, route = toy_tables(classes)
    knn = StateMemory.knn
    times: dict[bool, list[float]] = {True: [], False: []}
    same = True
    try:
        for rep in range(repeats):
            mems = []
            for shortcut in (True, False):
                StateMemory.knn = lambda self, st, k, _s=shortcut: knn(self, st, k, shortcut=_s)
                agent = NNQL(classes, 10, NNQL_PRESETS["nnql-paper"])
                t0 = time.perf_counter()
                agent.learn(
                    ActiveLocalizationEnv(map_table, route), episodes, np.random.default_rng(rep), progress=False
                )
                times[shortcut].append(time.perf_counter() - t0)
                mems.append(agent.memory)
            a, b = mems
            same &= a.n == b.n and all(
                np.array_equal(getattr(a, f)[: a.n], getattr(b, f)[: b.n]) for f in "x q act".split()
            )
    finally:
        StateMemory.knn = knn
    on, off = np.median(times[True]), np.median(times[False])
    print(
        f"NNQL training, C={classes}, {episodes} episodes (paper preset): {on:.2f} s with the kNN shortcut, "
        f"{off:.2f} s without: {off / on:.2f} times; same stored states: {same}"
    )


def compare_policies(train_env, test_env, classes: int, episodes: int, seed: int, n_eval: int = 1000) -> None:
    """Train every :data:`NNQL_VARIANTS` entry on ``train_env``; evaluate them and the passive steps."""
    rows = [("Random", RandomStep(np.random.default_rng(seed)))] + [(f"Fixed {m} m", FixedStep(m)) for m in (1, 5, 10)]
    for name, cfg in NNQL_VARIANTS.items():
        agent = NNQL(classes, 10, cfg)
        t0 = time.perf_counter()
        agent.learn(train_env, episodes, np.random.default_rng(seed), progress=True)
        print(f"{name}: {episodes} training episodes in {time.perf_counter() - t0:.1f} s, {len(agent):,} states")
        rows.append((name, agent))
    print(f"policy on the test table, {n_eval} episodes: top-1 over all 11 viewpoints / at the last / mean reward")
    for name, pol in rows:
        st = evaluate(test_env, pol, n_eval, seed=seed + 100)
        print(f"  {name:13s} {100 * st.top1:5.1f} %  {100 * st.top1_per_viewpoint[-1]:5.1f} %  {st.rewards.mean():.3f}")


def bench_policies(classes: int, episodes: int, seed: int) -> None:
    map_table, route = toy_tables(classes, seed=seed)
    test_table, _ = toy_tables(classes, seed=seed + 1, offset=0.2)
    compare_policies(
        ActiveLocalizationEnv(map_table, route),
        ActiveLocalizationEnv(test_table, route),
        classes,
        episodes,
        seed,
        n_eval=300,
    )


def bench_real(args) -> None:
    """NNQL variants vs passive steps on one season pair of a cached experiment run."""
    from s3g.episodes import along_track
    from s3g.graph_dataset import build_graph_dataset
    from s3g.places import PlaceGrid

    kw = {"merge": True, "cache_dir": args.graph_cache, "progress": False}
    ds = {r: build_graph_dataset(args.real, r, **kw) for r in {args.ex, args.map, args.test}}
    grid = PlaceGrid.from_poses(ds[args.ex].poses[:, :2], nx=10, ny=10)
    s = {r: along_track(d.poses[:, :2]) for r, d in ds.items()}
    place = {r: d.labels(grid) for r, d in ds.items()}
    with np.load(args.scores, allow_pickle=False) as z:
        train_sc, eval_sc = z[args.train_key], z[args.eval_key]
    c = train_sc.shape[1]
    fc = FilterConfig(num_particles=1000, motion_noise_std=0.5, mode="additive")
    route = RouteMap(s[args.map], place[args.map], c)
    train_env = ActiveLocalizationEnv(ViewTable(s[args.map], place[args.map], train_sc), route, filter_config=fc)
    test_env = ActiveLocalizationEnv(ViewTable(s[args.test], place[args.test], eval_sc), route, filter_config=fc)
    print(f"{args.map} -> {args.test}: train on {args.train_key}, evaluate on {args.eval_key}")
    compare_policies(train_env, test_env, c, args.episodes, args.seed)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--classes", type=int, default=100)
    p.add_argument("--states", type=int, default=100_000)
    p.add_argument("--episodes", type=int, default=2000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--real", help="rendered dataset folder (with manifest.json): policies on real tables only")
    p.add_argument("--graph-cache", help="scene-graph cache folder of that run")
    p.add_argument("--scores", help="the run's scores.npz")
    p.add_argument("--train-key", default="gcn~brs~1~1~-~WI")
    p.add_argument("--eval-key", default="gcn~brs~1~1~-~SP")
    p.add_argument("--ex", default="EX", help="session whose poses define the place grid")
    p.add_argument("--map", default="WI")
    p.add_argument("--test", default="SP")
    args = p.parse_args()
    if args.real:
        import torch

        torch.set_num_threads(1)
        bench_real(args)
        return
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{os.cpu_count()} CPUs, 1-minute load average {load:.1f} (timings scale with it)")
    bench_filter(args.classes)
    bench_nnql(args.classes, args.states)
    bench_nnql(64, args.states)
    bench_nnql_training(args.classes)
    bench_policies(args.classes, args.episodes, args.seed)


if __name__ == "__main__":
    main()
