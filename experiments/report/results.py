"""``results.json`` (schema-versioned, deterministic) and the one-page ``report.md``.

``results.json`` holds every number of a run with its config, seeds and software
versions, and nothing that varies between identical runs: wall-clock figures
(ms per S2G, stage times) go to ``timings.json``, which ``results.json`` names.
The same config and seed therefore give byte-identical ``results.json``. Its
schema is documented in ``docs/experiments.md``.
"""

from __future__ import annotations

import platform
from importlib import metadata
from typing import Any

import numpy as np

from common.seeds import derive_seed
from experiments.report.markdown import report_markdown
from experiments.report.planning import learned_cell, planning_results
from experiments.report.tables import PAPER
from experiments.run.experiment import GCN_SPECS, METHODS, TABLE_A_COMBOS, Experiment
from experiments.run.protocol import pair_name, summarize_cell
from s3g.classifier import topk_accuracy

__all__ = ["SCHEMA_VERSION", "build_results", "software_versions", "expectations", "report_markdown", "write_outputs"]

SCHEMA_VERSION = 1
_PASSIVE_DESC = {
    "random": "a uniformly random step of 1..{A} m per move",
    "fixed": "a fixed step of {F} m per move",
}


def software_versions() -> dict[str, str]:
    """Python and the versions of the packages the results depend on."""
    out = {"python": platform.python_version()}
    for pkg in (
        "numpy",
        "scipy",
        "torch",
        "opencv-python-headless",
        "gymnasium",
        "trimesh",
        "pybullet",
        "matplotlib",
        "s3g-testbed",
    ):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def _cell(exp: Experiment, meth: str, f: str, mg: bool, e: bool, pol: str, rng_key: tuple) -> dict:
    per_pair = {pair_name(p): exp.episode_stats(meth, f, mg, e, p, pol) for p in exp.cfg.pairs}
    rng = np.random.default_rng(derive_seed(exp.cfg.seed, "bootstrap", *rng_key, bits=32))
    return summarize_cell(per_pair, rng=rng, cfg=exp.cfg)


def _single_view(exp: Experiment) -> list[dict]:
    out = []
    for key in sorted(exp.scores):
        meth, f, mg, e, db, q = key.split("|")
        top1 = topk_accuracy(exp.scores[key], exp.tables[q].place, k=1)
        out.append(
            {
                "method": meth,
                "feature": f,
                "merge": mg == "1",
                "edges": e == "1",
                "db": db,
                "query": q,
                "top1_pct": round(100 * top1, 3),
            }
        )
    return out


def _confusion(exp: Experiment, single: list[dict]) -> dict:
    seasons = exp.seasons
    look = {(r["method"], r["feature"], r["merge"], r["edges"], r["db"], r["query"]): r["top1_pct"] for r in single}
    out: dict[str, Any] = {"sessions": seasons, "feature": "brs", "merge": True}
    for meth in ("knn", "nbnn"):
        out[meth] = [[look[(meth, "brs", True, False, db, q)] for q in seasons] for db in seasons]
    out["gcn"] = [look[("gcn", "brs", True, True, "-", q)] for q in seasons]
    return out


def build_results(exp: Experiment, *, graph_stats: dict, bit_stats: dict) -> dict[str, Any]:
    """The ``results.json`` dict of a finished :class:`Experiment`."""
    cfg = exp.cfg
    passive = cfg.passive
    table_a, fixed = [], []
    for meth in METHODS:
        for f, mg in TABLE_A_COMBOS:
            e = meth == "gcn"
            for mode, pol in (("vpr", passive), ("vpr+vp", "nnql")):
                cell = _cell(exp, meth, f, mg, e, pol, (meth, f, int(mg), pol))
                name = "nnql-paper" if pol == "nnql" else pol
                table_a.append(
                    {"method": meth, "mode": mode, "feature": f, "merge": mg, "edges": e, "policy": name, **cell}
                )
            other = "fixed" if passive == "random" else "random"
            fixed.append(
                {
                    "method": meth,
                    "feature": f,
                    "merge": mg,
                    "edges": e,
                    "policy": other,
                    **_cell(exp, meth, f, mg, e, other, (meth, f, int(mg), other)),
                }
            )
    planning = planning_results(exp.planning, cfg)
    table_a.append(_learned_table_a(exp, planning["best_learned"]))
    tb_specs = {"brs": ("brs", True, True), "grid": ("grid", True, False), "3hot": ("3hot", True, True)}
    rows, per_feat = [], {}
    for p in cfg.pairs:
        cells = {}
        for name, (f, mg, e) in tb_specs.items():
            st = exp.episode_stats("gcn", f, mg, e, p, passive)
            cells[name] = summarize_cell(
                {pair_name(p): st},
                cfg=cfg,
                rng=np.random.default_rng(derive_seed(cfg.seed, "bootstrap", "table_b", f, pair_name(p), bits=32)),
            )
            per_feat.setdefault(name, {})[pair_name(p)] = st
        rows.append({"pair": pair_name(p), "map": p[0], "test": p[1], "cells": cells})
    mean = {
        "pair": "mean",
        "cells": {
            name: summarize_cell(
                d,
                cfg=cfg,
                rng=np.random.default_rng(derive_seed(cfg.seed, "bootstrap", "table_b", name, "mean", bits=32)),
            )
            for name, d in per_feat.items()
        },
    }
    single = _single_view(exp)

    def sv_mean(f: str, mg: bool, e: bool) -> float:
        vals = [
            r["top1_pct"]
            for r in single
            if r["method"] == "gcn"
            and r["feature"] == f
            and r["merge"] == mg
            and r["edges"] == e
            and r["query"] in {t for _, t in cfg.pairs}
        ]
        return round(float(np.mean(vals)), 3)

    edge = {
        "method": "gcn",
        "feature": "brs",
        "merge": True,
        "mode": "vpr",
        "nodes_only": {
            "vpr": _cell(exp, "gcn", "brs", True, False, passive, ("edge", 0)),
            "single_view_top1_pct": sv_mean("brs", True, False),
        },
        "nodes_edges": {
            "vpr": _cell(exp, "gcn", "brs", True, True, passive, ("edge", 1)),
            "single_view_top1_pct": sv_mean("brs", True, True),
        },
    }
    res = {
        "schema_version": SCHEMA_VERSION,
        "kind": "s3g-experiment",
        "config": cfg.to_dict(),
        "labels": exp.labels_info,
        "seeds": _seeds(exp),
        "software": software_versions(),
        "data": _data(exp),
        "protocol": {
            "pairs": [list(p) for p in cfg.pairs],
            "train_session": cfg.train_session,
            "episodes_per_pair": cfg.episodes_per_pair,
            "viewpoints_per_episode": cfg.env.horizon + 1,
            "actions_m": [a * cfg.env.step_m if cfg.env.step_m != 1 else a for a in range(1, cfg.env.num_actions + 1)],
            "passive": passive,
            "passive_desc": _PASSIVE_DESC[passive].format(A=cfg.env.num_actions, F=cfg.fixed_step_m),
            "ci_method": f"{int(100 * cfg.ci_level)} % stratified bootstrap over episodes ({cfg.bootstrap} resamples)",
            "filter": {
                "particles": cfg.filter.num_particles,
                "motion_noise_m": cfg.filter.motion_noise_std,
                "update": "additive RR" if cfg.filter.mode == "additive" else cfg.filter.mode,
            },
            "gcn_models": [{"feature": f, "merge": m, "edges": e} for f, m, e in GCN_SPECS],
        },
        "models": exp.model_info,
        "single_view": single,
        "table_a": {"cells": table_a},
        "passive_other": {"cells": fixed},
        "table_b": {
            "method": "gcn",
            "mode": "vpr",
            "merge": True,
            "features": list(tb_specs),
            "rows": rows,
            "mean": mean,
        },
        "edge_ablation": edge,
        "planning": planning,
        "graph_stats": {
            **graph_stats,
            "paper": {
                "nodes_no_merge": PAPER["nodes_per_s2g"]["no_merge"],
                "nodes_merge": PAPER["nodes_per_s2g"]["merge"],
            },
        },
        "bits_per_s2g": {**bit_stats, "paper": dict(PAPER["bits_per_s2g"])},
        "season_confusion": _confusion(exp, single),
        "timings_file": "timings.json",
    }
    res["expectations"] = expectations(res)
    return res


def _learned_table_a(exp: Experiment, name: str) -> dict:
    """Table A's VPR+VP cell of the best learned planner: the planning stage's episodes, headline cell."""
    from experiments.run.planning import PLANNING_CELL
    from experiments.run.stats import bootstrap_ci, mean_of_pair_means, t_interval

    meth, f, mg, e = PLANNING_CELL
    cfg, lc = exp.cfg, learned_cell(exp.planning, name)
    rng = np.random.default_rng(derive_seed(cfg.seed, "bootstrap", meth, f, int(mg), name, bits=32))
    lo, hi = bootstrap_ci(lc["groups"], rng=rng, n_boot=cfg.bootstrap, level=cfg.ci_level)
    means = [float(g.mean()) for g in lc["groups"]]
    tlo, thi = t_interval(means, level=cfg.ci_level)
    return {
        "method": meth,
        "mode": "vpr+vp",
        "feature": f,
        "merge": mg,
        "edges": e,
        "policy": name,
        "learned": True,
        "episodes_per_pair": int(lc["groups"][0].size),
        "top1_pct": round(100 * mean_of_pair_means(lc["groups"]), 3),
        "ci95_pct": [round(100 * lo, 3), round(100 * hi, 3)],
        "t95_pct": [round(100 * max(tlo, 0.0), 3), round(100 * min(thi, 1.0), 3)],
        "per_pair_pct": {p: round(100 * m, 3) for p, m in zip(exp.planning.correct, means, strict=True)},
        "by_viewpoint_pct": [round(100 * float(v), 3) for v in np.mean(lc["by_viewpoint"], axis=0)],
    }


def _seeds(exp: Experiment) -> dict:
    cfg = exp.cfg
    return {
        "root": cfg.seed,
        "gcn": {k: v["seed"] for k, v in sorted(exp.model_info.items())},
        "episodes": {pair_name(p): derive_seed(cfg.seed, "episodes", pair_name(p), bits=32) for p in cfg.pairs},
        "nnql": {
            f"{m}|{f}|{int(mg)}|{season}": derive_seed(cfg.seed, "nnql", m, f, int(mg), season, bits=32)
            for (m, f, mg, season) in sorted(exp.planners)
        },
        "derivation": "np.random.SeedSequence(root, spawn_key=crc32 of each factor name)",
        **({"world": exp.src.meta.get("world_seed")} if "world_seed" in exp.src.meta else {}),
    }


def _data(exp: Experiment) -> dict:
    sessions = {}
    for r in exp.seasons:
        t = exp.tables[r]
        sessions[r] = {
            "session": exp.src.sessions[r],
            "frames": len(t),
            "route_m": round(float(t.along_m[-1]), 3),
            "classes_visited": int(np.unique(t.place).size),
        }
    return {
        "source": exp.src.kind,
        "meta": exp.src.meta,
        "sessions": sessions,
        "num_classes": exp.grid.num_classes,
        "grid": exp.grid.to_dict(),
    }


def _get(cells: list[dict], **kw) -> dict:
    return next(c for c in cells if all(c[k] == v for k, v in kw.items()) and not c.get("learned"))


def expectations(res: dict) -> list[dict]:
    """The issue's expected effects, computed from the results (never assumed)."""
    cells = res["table_a"]["cells"]
    out = []
    combos = [(f, mg) for f, mg in TABLE_A_COMBOS]

    def entry(claim: str, checks: list[tuple[str, float, float]], headline: str) -> dict:
        held = [(name, a, b) for name, a, b in checks if a > b]
        head = next(c for c in checks if c[0] == headline)
        return {
            "claim": claim,
            "holds_in": len(held),
            "of": len(checks),
            "headline": headline,
            "headline_holds": head[1] > head[2],
            "headline_values_pct": [head[1], head[2]],
            "all_hold": len(held) == len(checks),
        }

    chk = []
    for mode in ("vpr", "vpr+vp"):
        for f, mg in combos:
            g, k, n = (_get(cells, method=m, mode=mode, feature=f, merge=mg)["top1_pct"] for m in METHODS)
            chk.append((f"{mode} {f} {'merge' if mg else 'no-merge'}: GCN>kNN", g, k))
            chk.append((f"{mode} {f} {'merge' if mg else 'no-merge'}: kNN>NBNN", k, n))
    out.append(entry("GCN beats kNN, which beats NBNN", chk, "vpr brs merge: GCN>kNN"))
    chk = []
    for m in METHODS:
        for mode in ("vpr", "vpr+vp"):
            for mg in (True, False):
                b = _get(cells, method=m, mode=mode, feature="brs", merge=mg)["top1_pct"]
                s = _get(cells, method=m, mode=mode, feature="s", merge=mg)["top1_pct"]
                chk.append((f"{m} {mode} {'merge' if mg else 'no-merge'}: BRS>S", b, s))
    out.append(entry("BRS beats S", chk, "gcn vpr merge: BRS>S"))
    chk = []
    for m in METHODS:
        for f, mg in combos:
            a = _get(cells, method=m, mode="vpr+vp", feature=f, merge=mg)["top1_pct"]
            p = _get(cells, method=m, mode="vpr", feature=f, merge=mg)["top1_pct"]
            chk.append((f"{m} {f} {'merge' if mg else 'no-merge'}: VPR+VP>VPR", a, p))
    out.append(entry("VPR+VP beats VPR", chk, "gcn brs merge: VPR+VP>VPR"))
    return out


def write_outputs(
    exp: Experiment, out_dir, pipe, *, extra_plots: dict[str, str] | None = None, extra_results: dict | None = None
) -> dict:
    """Compute the extra figures and write every output of a finished run into ``out_dir``.

    Writes ``results.json``, ``timings.json``, ``table_a.md``, ``table_b.md``, ``planning.md``,
    ``plots/*.png`` and ``report.md``, each atomically. Returns the results dict.

    Args:
        exp: the finished experiment.
        out_dir: output folder (created).
        pipe: its pipeline (stage timings and cache hits go into ``timings.json``).
        extra_plots: more plot title -> relative file name already written (e.g. the world map).
        extra_results: more top-level results (``cross_robot`` also writes ``table_robots.md``).
    """
    from pathlib import Path

    from common.files import atomic_write_json, atomic_write_text
    from experiments.report import figures, plots
    from experiments.report.planning import planning_markdown
    from experiments.report.tables import table_a_markdown, table_b_markdown

    out = Path(out_dir)
    (out / "plots").mkdir(parents=True, exist_ok=True)
    pipe.header("report", f"results, tables, plots -> {out}")
    res = build_results(exp, graph_stats=figures.graph_stats(exp), bit_stats=figures.bit_stats(exp))
    res.update(extra_results or {})
    if "cross_robot" in res:
        from experiments.report.robots import robots_markdown

        atomic_write_text(out / "table_robots.md", robots_markdown(res["cross_robot"]))
    speed = figures.speed_figures(exp, n=exp.cfg.speed_frames)
    ta, tb = table_a_markdown(res), table_b_markdown(res)
    atomic_write_text(out / "planning.md", planning_markdown(res["planning"]))
    atomic_write_json(out / "results.json", res)
    atomic_write_text(out / "table_a.md", ta)
    atomic_write_text(out / "table_b.md", tb)
    made = dict(extra_plots or {})
    made["Session routes over the place grid"] = plots.plot_routes(exp, out / "plots" / "routes.png")
    made["Top-1 vs viewpoint index, VPR vs VPR+VP"] = plots.plot_top1_vs_viewpoint(
        res, out / "plots" / "top1_vs_viewpoint.png"
    )
    made["S2G overlays per season"] = plots.plot_overlays(exp, out / "plots" / "s2g_overlays.png")
    made["Before/after views of planned moves"] = plots.plot_planned_moves(exp, out / "plots" / "planned_moves.png")
    made["Planner learning curves"] = plots.plot_planning_curves(res, out / "plots" / "planning_curves.png")
    made["Confusion between seasons"] = plots.plot_confusion(res, out / "plots" / "season_confusion.png")
    rel = {k: str(Path(v).relative_to(out)) for k, v in made.items()}
    timings = {
        "note": "wall-clock figures; they vary between runs and are kept out of results.json",
        "per_s2g_ms": speed,
        "paper_per_s2g_ms": {"no_merge": PAPER["ms_per_s2g"]["no_merge"], "merge": PAPER["ms_per_s2g"]["merge"]},
        "stages_s": {k: round(v, 3) for k, v in pipe.timings.items()},
        "cache_hits": pipe.cache_hits,
        "total_s": round(pipe.elapsed(), 3),
    }
    atomic_write_json(out / "timings.json", timings)
    atomic_write_text(out / "report.md", report_markdown(res, timings, rel, ta))
    return res
