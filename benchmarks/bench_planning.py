"""Viewpoint planners vs passive steps vs oracles, on the same paired episodes.

Run on a finished demo's cache (campus-small: GCN, BRS, merge; 4 pairs)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_planning.py --demo /path/to/demo_run \\
        [--episodes 300] [--train-episodes 600] [--seeds 0 1] [--curve] [--out planning.json]

or on a toy route with no arguments. Every policy runs the same episodes (same
start frame and filter randomness per episode index, :func:`s3g.episodes.evaluate`).
Learned planners train on the map season (map table on its own route) with each
seed of ``--seeds``; their per-episode scores are averaged over seeds before the
paired statistics. Printed per policy: top-1 over all ``horizon + 1`` viewpoints
and at the final one, the 95 % stratified paired-bootstrap CI of the difference
from the best passive baseline (per metric), and the gap closed at the final
viewpoint, ``(policy - passive) / (oracle - passive)`` with the greedy oracle.
``mass-rule`` is the heuristic :class:`s3g.belief.MassRule` (no learning). ``--curve``
adds the learning curve of ``fq-every`` on the first pair.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from experiments.run.stats import bootstrap_ci  # noqa: E402
from s3g.belief import MassRule  # noqa: E402
from s3g.env import ActiveLocalizationEnv  # noqa: E402
from s3g.episodes import ViewTable, evaluate, learning_curve  # noqa: E402
from s3g.fitted_q import FittedQ, FittedQConfig  # noqa: E402
from s3g.oracles import BeamOracle, GreedyOracle  # noqa: E402
from s3g.particle_filter import FilterConfig, RouteMap  # noqa: E402
from s3g.planner import NNQL, NNQL_PRESETS, FixedStep, RandomStep  # noqa: E402

PAIRS = (("WI", "SP"), ("SP", "SU"), ("SU", "AU"), ("AU", "WI"))
PASSIVE = ("random", "fixed-5m", "fixed-10m")
#: Learned planners: name -> (env obs, env reward, trainer(env, episodes, seed) -> policy).
LEARNED = {
    "nnql-paper": ("rr", "final", lambda env, n, seed: _nnql(env, "nnql-paper", n, seed)),
    "nnql-belief": ("belief", "final", lambda env, n, seed: _nnql(env, "nnql-belief", n, seed)),
    "fq-final": ("belief", "final", lambda env, n, seed: _fq(env, n, seed)),
    "fq-every": ("belief", "every", lambda env, n, seed: _fq(env, n, seed)),
}
FQ_CONFIG = FittedQConfig()
CURVE_BUDGETS = (50, 100, 200, 400, 800, 1600)


def _nnql(env, preset: str, episodes: int, seed: int) -> NNQL:
    agent = NNQL(env.observation_space.shape[0], int(env.action_space.n), NNQL_PRESETS[preset])
    agent.learn(env, episodes, np.random.default_rng(seed), progress=False)
    return agent


def _fq(env, episodes: int, seed: int) -> FittedQ:
    agent = FittedQ(int(env.action_space.n), FQ_CONFIG)
    agent.learn(env, episodes, np.random.default_rng(seed))
    return agent


def demo_tables(demo: str) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """season -> (along_m, place, GCN BRS merge scores) from a demo run's cache folder."""
    from s3g.episodes import along_track
    from s3g.graph_dataset import build_graph_dataset
    from s3g.places import PlaceGrid

    data = glob.glob(os.path.join(demo, "cache", "render", "*", "data"))[0]
    scores = glob.glob(os.path.join(demo, "cache", "scores", "*", "scores.npz"))[0]
    kw = {"merge": True, "cache_dir": os.path.join(demo, "cache", "graphs"), "progress": False}
    ds = {r: build_graph_dataset(data, r, **kw) for r in ("EX", "WI", "SP", "SU", "AU")}
    grid = PlaceGrid.from_poses(ds["EX"].poses[:, :2], nx=10, ny=10)
    with np.load(scores, allow_pickle=False) as z:
        return {r: (along_track(d.poses[:, :2]), d.labels(grid), z[f"gcn~brs~1~1~-~{r}"]) for r, d in ds.items()}


def toy_tables() -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Four toy seasons on one route of 40 classes (see benchmarks/bench_active.py)."""
    from bench_active import toy_tables as toy

    out = {}
    for i, r in enumerate(("WI", "SP", "SU", "AU")):
        t, _ = toy(40, seed=i, offset=0.2 * i)
        out[r] = (t.along_m, t.place, t.scores)
    return out


def make_env(tables, map_season: str, query: str, obs: str = "rr", reward: str = "final") -> ActiveLocalizationEnv:
    """The demo's env: 1,000 particles, motion noise 0.5 m, additive RR, horizon 10, 10 actions."""
    s, place, sc = tables[map_season]
    qs, qplace, qsc = tables[query]
    fc = FilterConfig(num_particles=1000, motion_noise_std=0.5, mode="additive")
    return ActiveLocalizationEnv(
        ViewTable(qs, qplace, qsc),
        RouteMap(s, place, sc.shape[1]),
        filter_config=fc,
        horizon=10,
        num_actions=10,
        obs=obs,
        reward=reward,
    )


def run(tables, pairs, episodes: int, train_episodes: int, seeds: list[int], beam: int) -> dict:
    """Per policy and pair: (E, 11) bool correctness (learned: averaged over seeds, float)."""
    res: dict[str, list[np.ndarray]] = {}
    timing: dict[str, float] = {}
    for p, (m, q) in enumerate(pairs):
        ev = {o: make_env(tables, m, q, obs=o) for o in ("rr", "belief")}
        pols = {
            "random": RandomStep(np.random.default_rng(1000 + p)),
            "fixed-5m": FixedStep(5),
            "fixed-10m": FixedStep(10),
            "oracle-greedy": GreedyOracle(ev["rr"]),
            f"oracle-beam{beam}": BeamOracle(ev["rr"], beam),
        }
        for name, pol in pols.items():
            res.setdefault(name, []).append(evaluate(ev["rr"], pol, episodes, seed=p).correct.astype(float))
        res.setdefault("mass-rule", []).append(
            evaluate(ev["belief"], MassRule(), episodes, seed=p).correct.astype(float)
        )
        for name, (obs, reward, trainer) in LEARNED.items():
            per_seed = []
            for sd in seeds:
                t0 = time.perf_counter()
                agent = trainer(make_env(tables, m, m, obs=obs, reward=reward), train_episodes, sd)
                timing[name] = timing.get(name, 0.0) + time.perf_counter() - t0
                per_seed.append(evaluate(ev[obs], agent, episodes, seed=p).correct.astype(float))
            res.setdefault(name, []).append(np.mean(per_seed, axis=0))
            res.setdefault(f"{name}@seeds", []).append(
                np.array([c.mean() for c in per_seed] + [c[:, -1].mean() for c in per_seed])
            )
        print(f"pair {m}->{q} done", flush=True)
    return {"correct": res, "train_s": timing}


def summarize(res: dict, n_boot: int = 2000) -> dict:
    """Table rows: means, paired CIs of the difference from the best passive, gap closed."""
    cor = {k: v for k, v in res["correct"].items() if not k.endswith("@seeds")}
    metric = {"all": lambda c: c.mean(axis=1), "final": lambda c: c[:, -1]}
    mean = {k: {mk: float(np.mean([f(c).mean() for c in v])) for mk, f in metric.items()} for k, v in cor.items()}
    best = {mk: max(PASSIVE, key=lambda k: mean[k][mk]) for mk in metric}
    rows = {}
    for k, v in cor.items():
        row = {"top1_all": mean[k]["all"], "top1_final": mean[k]["final"]}
        for mk, f in metric.items():
            diffs = [f(c) - f(b) for c, b in zip(v, cor[best[mk]], strict=True)]
            row[f"diff_{mk}"] = float(np.mean([d.mean() for d in diffs]))
            row[f"ci_{mk}"] = bootstrap_ci(diffs, rng=np.random.default_rng(0), n_boot=n_boot)
        pas, orc = mean[best["final"]]["final"], mean["oracle-greedy"]["final"]
        row["gap_closed_final"] = (row["top1_final"] - pas) / (orc - pas) if orc > pas else float("nan")
        pas_a, orc_a = mean[best["all"]]["all"], mean["oracle-greedy"]["all"]
        row["gap_closed_all"] = (row["top1_all"] - pas_a) / (orc_a - pas_a) if orc_a > pas_a else float("nan")
        if f"{k}@seeds" in res["correct"]:
            per = np.mean(res["correct"][f"{k}@seeds"], axis=0)
            half = per.size // 2
            row["per_seed_all"], row["per_seed_final"] = per[:half].tolist(), per[half:].tolist()
        rows[k] = row
    return {"best_passive": best, "rows": rows}


def print_table(args, summ: dict, res: dict, seconds: float) -> None:
    """The table of :func:`summarize`, percentages."""
    print(
        f"{args.episodes} paired episodes x {len(PAIRS)} pairs, {args.train_episodes} training episodes, "
        f"seeds {args.seeds}; best passive: {summ['best_passive']}; {seconds:.0f} s"
    )
    print(
        f"{'policy':15s} {'all':>6s} {'final':>6s}  {'Δall [95% CI]':>22s}  "
        f"{'Δfinal [95% CI]':>22s}  gap(final) gap(all)"
    )
    for k, r in summ["rows"].items():
        ca, cf = r["ci_all"], r["ci_final"]
        print(
            f"{k:15s} {100 * r['top1_all']:6.1f} {100 * r['top1_final']:6.1f}  "
            f"{100 * r['diff_all']:+5.1f} [{100 * ca[0]:+5.1f},{100 * ca[1]:+5.1f}]  "
            f"{100 * r['diff_final']:+5.1f} [{100 * cf[0]:+5.1f},{100 * cf[1]:+5.1f}]  "
            f"{100 * r['gap_closed_final']:6.0f} % {100 * r['gap_closed_all']:6.0f} %"
        )
    print(
        "training seconds per policy (all map seasons and seeds):", {k: round(v, 1) for k, v in res["train_s"].items()}
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--demo", help="a demo run folder (with cache/render, cache/graphs, cache/scores); default: toy route"
    )
    p.add_argument("--episodes", type=int, default=300)
    p.add_argument("--train-episodes", type=int, default=600)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    p.add_argument("--beam", type=int, default=4)
    p.add_argument("--curve", action="store_true", help="learning curves of fq-final and fq-every on the first pair")
    p.add_argument("--curve-only", action="store_true", help="only the learning curves (implies --curve)")
    p.add_argument("--out", help="write the summary (and curve) as JSON here")
    args = p.parse_args()
    tables = demo_tables(args.demo) if args.demo else toy_tables()
    t0 = time.perf_counter()
    summ: dict = {}
    args.curve = args.curve or args.curve_only
    if not args.curve_only:
        res = run(tables, PAIRS, args.episodes, args.train_episodes, args.seeds, args.beam)
        summ = summarize(res)
        print_table(args, summ, res, time.perf_counter() - t0)
    if args.curve:
        m, q = PAIRS[0]
        for name in ("fq-final", "fq-every"):
            _, reward, trainer = LEARNED[name]
            curves = [
                learning_curve(
                    lambda n, sd=sd, tr=trainer, rw=reward: tr(make_env(tables, m, m, "belief", rw), n, sd),
                    make_env(tables, m, q, "belief"),
                    CURVE_BUDGETS,
                    args.episodes,
                    seed=0,
                )
                for sd in args.seeds
            ]
            curve = [
                {
                    "episodes": c[0]["episodes"],
                    **{k: float(np.mean([x[k] for x in c])) for k in ("top1_all", "top1_final")},
                }
                for c in zip(*curves, strict=True)
            ]
            print(
                f"learning curve {name} {m}->{q} (mean of seeds {args.seeds}): episodes, all %, final %:",
                [(c["episodes"], round(100 * c["top1_all"], 1), round(100 * c["top1_final"], 1)) for c in curve],
            )
            summ[f"curve_{name}"] = curve
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(summ, fh, indent=1)


if __name__ == "__main__":
    main()
