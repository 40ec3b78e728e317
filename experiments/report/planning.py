"""``results.json["planning"]`` and ``planning.md``: planners beside passive steps and oracles.

The rule that picks the rows compared is fixed in advance: ``best_passive``, ``best_learned``
and ``best_oracle`` are the policies of each kind with the highest final-viewpoint top-1
(mean over pairs; a learned planner's figure is the mean over its training seeds; ties go
to the earlier name). ``delta_*_pct`` is best learned minus best passive, on the same
episodes, with a stratified paired bootstrap CI (:func:`experiments.run.stats.paired_bootstrap_ci`);
``gap_closed_final = (learned - passive) / (oracle - passive)`` at the final viewpoint
(``None`` when the oracle does not beat the passive baseline).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from common.seeds import derive_seed
from experiments.run.planning import LEARNED, PLANNING_CELL, planning_policies
from experiments.run.stats import paired_bootstrap_ci

__all__ = ["planning_results", "gap_closed", "learned_cell", "planning_markdown", "planning_table"]

_METRICS = {"all": lambda c: c.mean(axis=1), "final": lambda c: c[:, -1]}


def gap_closed(learned: float, passive: float, oracle: float) -> float | None:
    """Fraction of the passive-to-oracle gap a planner closes; None when the oracle is no better.

    Example:
        >>> gap_closed(90.0, 80.0, 100.0)
        0.5
    """
    return None if oracle <= passive else (learned - passive) / (oracle - passive)


def _scores(correct: dict[str, dict[str, np.ndarray]], name: str) -> list[np.ndarray]:
    """Per pair, the (E, T+1) float correctness of a policy (learned: mean over seeds)."""
    return [
        np.asarray(d[name], float).mean(axis=0) if d[name].ndim == 3 else d[name].astype(float)
        for d in correct.values()
    ]


def _pct(x: float) -> float:
    return round(100.0 * float(x), 3)


def planning_results(run, cfg) -> dict[str, Any]:
    """The ``planning`` key of ``results.json`` from a :class:`~experiments.run.planning.PlanningRun`.

    Args:
        run: the planning stage's outputs.
        cfg: the experiment config (bootstrap, ci_level, seeds, budgets).
    """
    kinds = planning_policies(cfg.env.num_actions)
    pairs = list(run.correct)
    n = int(next(iter(run.correct.values()))["random"].shape[0])
    mean = {
        k: {m: float(np.mean([f(c).mean() for c in _scores(run.correct, k)])) for m, f in _METRICS.items()}
        for k in kinds
    }

    def best(kind: str) -> str:
        names = [k for k, v in kinds.items() if v == kind]
        return max(names, key=lambda k: (mean[k]["final"], -names.index(k)))

    bp, bl, bo = best("passive"), best("learned"), best("oracle")

    def delta(name: str, metric: str) -> list[float]:
        f = _METRICS[metric]
        rng = np.random.default_rng(derive_seed(cfg.seed, "bootstrap", "planning", name, metric, bits=32))
        a = [f(c) for c in _scores(run.correct, name)]
        b = [f(c) for c in _scores(run.correct, bp)]
        lo, mu, hi = paired_bootstrap_ci(a, b, rng=rng, n_boot=cfg.bootstrap, level=cfg.ci_level)
        return [_pct(lo), _pct(mu), _pct(hi)]

    def gap(name: str) -> float | None:
        g = gap_closed(mean[name]["final"], mean[bp]["final"], mean[bo]["final"])
        return None if g is None else round(g, 4)

    policies = {}
    for k, kind in kinds.items():
        row: dict[str, Any] = {
            "kind": kind,
            "all_top1_pct": _pct(mean[k]["all"]),
            "final_top1_pct": _pct(mean[k]["final"]),
            "episodes": n * len(pairs),
            "episodes_per_pair": n,
            "per_pair_all_pct": {p: _pct(c.mean()) for p, c in zip(pairs, _scores(run.correct, k), strict=True)},
            "per_pair_final_pct": {
                p: _pct(c[:, -1].mean()) for p, c in zip(pairs, _scores(run.correct, k), strict=True)
            },
        }
        if k != bp:
            row.update(delta_all_pct=delta(k, "all"), delta_final_pct=delta(k, "final"), gap_closed_final=gap(k))
        if kind == "learned":
            per = [np.stack([d[k][s] for d in run.correct.values()]) for s in range(len(cfg.planning_seeds))]
            row["per_seed_all_pct"] = [_pct(np.mean([c.mean() for c in p])) for p in per]
            row["per_seed_final_pct"] = [_pct(np.mean([c[:, -1].mean() for c in p])) for p in per]
            row["seed_spread_final_pct"] = round(max(row["per_seed_final_pct"]) - min(row["per_seed_final_pct"]), 3)
            row["training_episodes"] = cfg.nnql_episodes if k == "nnql-paper" else cfg.planning_train_episodes
            row["observation"], row["reward"] = LEARNED[k]
        policies[k] = row
    meth, feat, merge, _ = PLANNING_CELL
    return {
        "cell": {"method": meth, "feature": feat, "merge": merge},
        "policies": policies,
        "best_passive": bp,
        "best_learned": bl,
        "best_oracle": bo,
        "delta_all_pct": delta(bl, "all"),
        "delta_final_pct": delta(bl, "final"),
        "gap_closed_final": gap(bl),
        "rule": "best_* = highest final-viewpoint top-1 of its kind (learned: mean over training seeds)",
        "ci_method": f"{int(100 * cfg.ci_level)} % paired bootstrap over episodes, stratified by pair "
        f"({cfg.bootstrap} resamples)",
        "pairs": pairs,
        "episode_seeds": run.episode_seeds,
        "training": {
            "seeds": run.train_seeds,
            "fitted_q_episodes": cfg.planning_train_episodes,
            "nnql_paper_episodes": cfg.nnql_episodes,
            "chosen_budget": cfg.planning_train_episodes,
        },
        "learning_curves": {
            "pair": run.curve_pair,
            "seed_index": 0,
            "eval_episodes": n,
            "planners": {
                k: [
                    {
                        "episodes": c["episodes"],
                        "all_top1_pct": _pct(c["top1_all"]),
                        "final_top1_pct": _pct(c["top1_final"]),
                    }
                    for c in v
                ]
                for k, v in run.curves.items()
            },
        },
    }


def learned_cell(run, name: str) -> dict[str, list[np.ndarray]]:
    """Per pair, the (E,) all-viewpoint episode scores and (T+1,) by-viewpoint rates of a planner."""
    sc = _scores(run.correct, name)
    return {"groups": [c.mean(axis=1) for c in sc], "by_viewpoint": [c.mean(axis=0) for c in sc]}


def _ci(d: list[float] | None) -> str:
    return "—" if d is None else f"{d[1]:+.1f} [{d[0]:+.1f}, {d[2]:+.1f}]"


def planning_markdown(pl: dict[str, Any]) -> str:
    """``planning.md``: one row per policy, Δ vs the best passive baseline with the paired CI."""
    c = pl["cell"]
    lines = [
        "# Viewpoint planning: passive steps, the paper's planner, learned planners, oracles",
        "",
        f"Cell: {c['method'].upper()}, {c['feature'].upper()}, {'merge' if c['merge'] else 'no merge'}; "
        f"pairs {', '.join(pl['pairs'])}; {next(iter(pl['policies'].values()))['episodes_per_pair']} paired "
        f"episodes per pair (same start frames and filter randomness for every policy). "
        f"Δ = policy − best passive (`{pl['best_passive']}`), in points, {pl['ci_method']}. Gap closed = "
        f"(policy − passive) / (`{pl['best_oracle']}` − passive), final viewpoint. Rule: {pl['rule']}. "
        f"Learned: trained on the map season, {len(pl['policies'][pl['best_learned']]['per_seed_final_pct'])} "
        f"training seed(s) each (figures are seed means); fitted Q {pl['training']['fitted_q_episodes']} "
        "episodes, nnql-paper "
        f"{pl['training']['nnql_paper_episodes']}.",
        "",
    ]
    lines += planning_table(pl)
    lc = pl["learning_curves"]
    lines += ["", f"Learning curves ({lc['pair']}, first seed; plots/planning_curves.png), final viewpoint %:", ""]
    for k, pts in lc["planners"].items():
        lines.append(f"- {k}: " + ", ".join(f"{p['episodes']} ep {p['final_top1_pct']:.1f}" for p in pts))
    lines.append("")
    return "\n".join(lines)


def planning_table(pl: dict[str, Any]) -> list[str]:
    """The Markdown table of ``planning.md``: one row per policy (also embedded in ``report.md``)."""
    lines = [
        "| Policy | Kind | All viewpoints % | Final viewpoint % | Δ all | Δ final | Gap closed (final) "
        "| Seed spread (final) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k, r in pl["policies"].items():
        g = r.get("gap_closed_final")
        spread = (
            f"{r['seed_spread_final_pct']:.1f} ({', '.join(f'{v:.1f}' for v in r['per_seed_final_pct'])})"
            if r["kind"] == "learned"
            else "—"
        )
        row = [
            f"{k} (paper's planner)" if k == "nnql-paper" else k,
            r["kind"],
            f"{r['all_top1_pct']:.1f}",
            f"{r['final_top1_pct']:.1f}",
            _ci(r.get("delta_all_pct")),
            _ci(r.get("delta_final_pct")),
            "—" if g is None else f"{100 * g:.0f} %",
            spread,
        ]
        lines.append("| " + " | ".join(row) + " |")
    return lines
