"""The cross-robot results: ``results["cross_robot"]`` and ``table_robots.md``.

:func:`robots_results` summarises a finished :class:`experiments.run.cross_robot.CrossRobot`:
one cell per (encoding, classifier, map robot, query robot) with the VPR and VPR+VP top-1
(mean of pair means over the main protocol's season pairs, bootstrap CI), and one summary
row per (encoding, classifier): the mean over same-robot cells, over cross-robot cells, and
the drop between them. :func:`robots_markdown` renders them as ``table_robots.md``.
"""

from __future__ import annotations

import math

import numpy as np

from common.seeds import derive_seed
from experiments.run.protocol import pair_name, summarize_cell

__all__ = ["robots_results", "robots_markdown"]

_ROWS = {
    "gcn-map": "GCN (map robot's EX)",
    "gcn-pooled": "GCN (all robots' EX pooled)",
    "knn": "kNN",
    "nbnn": "NBNN",
}
_ENC = {"brs": "BRS (paper)", "brs-rig": "BRS-rig (rig-aware)"}


def robots_results(cr) -> dict:
    """The JSON-ready ``results["cross_robot"]`` of a finished ``CrossRobot`` run."""
    from experiments.run.cross_robot import CLASSIFIERS
    from experiments.run.robot_render import robot_rig
    from s3g.encodings import ENCODINGS

    cfg = cr.cfg
    rigs = {}
    for r in cr.robots:
        cam, k = cr.cameras[r]
        rigs[r] = {
            "camera": cam,
            "size": [k.width, k.height],
            "focal_px": round(k.fx, 4),
            "hfov_deg": round(k.hfov_deg, 3),
            "height_m": robot_rig(r, cfg.render_size).cameras[0].spec.mount_height,
            "pitch_deg": round(math.degrees(k.pitch), 3),
        }
    cells = []
    for enc in ENCODINGS:
        for clf in CLASSIFIERS:
            for mr in cr.robots:
                for qr in cr.robots:
                    cell = {"encoding": enc, "classifier": clf, "map_robot": mr, "query_robot": qr}
                    for mode, pol in (("vpr", cfg.passive), ("vpr_vp", "nnql")):
                        per_pair = {pair_name(p): cr.episodes[cr.run_name(clf, enc, mr, qr, p, pol)] for p in cfg.pairs}
                        seed = derive_seed(cfg.seed, "bootstrap", "robots", enc, clf, mr, qr, mode, bits=32)
                        cell[mode] = summarize_cell(per_pair, rng=np.random.default_rng(seed), cfg=cfg)
                    cells.append(cell)
    summary = []
    for enc in ENCODINGS:
        for clf in CLASSIFIERS:
            row = {"encoding": enc, "classifier": clf}
            mine = [c for c in cells if c["encoding"] == enc and c["classifier"] == clf]
            for mode in ("vpr", "vpr_vp"):
                same = [c[mode]["top1_pct"] for c in mine if c["map_robot"] == c["query_robot"]]
                cross = [c[mode]["top1_pct"] for c in mine if c["map_robot"] != c["query_robot"]]
                s = round(float(np.mean(same)), 3)
                x = round(float(np.mean(cross)), 3) if cross else None
                row[mode] = {
                    "same_robot_pct": s,
                    "cross_robot_pct": x,
                    "drop_pct": None if x is None else round(s - x, 3),
                }
            summary.append(row)
    return {
        "robots": list(cr.robots),
        "rigs": rigs,
        "encodings": list(ENCODINGS),
        "classifiers": list(CLASSIFIERS),
        "pairs": [list(p) for p in cfg.pairs],
        "passive": cfg.passive,
        "train_session": cfg.train_session,
        "episodes_per_pair": cfg.episodes_per_pair,
        "seeds": {"root": cfg.seed, **dict(sorted(cr.seeds.items()))},
        "cells": cells,
        "summary": summary,
    }


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{x:.1f}"


def robots_markdown(res: dict) -> str:
    """``table_robots.md`` of ``results["cross_robot"]``."""
    robots, pairs = res["robots"], [f"{m}->{t}" for m, t in res["pairs"]]
    cols = [(mr, qr) for mr in robots for qr in robots]
    lines = [
        "# Cross-robot table: a map of one robot, queried by another",
        "",
        f"Top-1 % as **VPR / VPR+VP** (passive {res['passive']} step / NNQL planner), mean over the season pairs "
        f"{', '.join(pairs)} ({res['episodes_per_pair']} episodes each). Column `A->B`: map robot A (the kNN/NBNN "
        f"database, the filter's route map, the planner's training domain), query robot B. Node encodings: BRS "
        "(image thirds, area in pixels) and BRS-rig (angles from the optical axis, area / f^2).",
        "",
        "| rig | camera | size | focal px | hFoV deg | height m | pitch deg |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in robots:
        g = res["rigs"][r]
        h = "track" if g["height_m"] is None else f"{g['height_m']:.2f}"
        lines.append(
            f"| {r} | {g['camera']} | {g['size'][0]}x{g['size'][1]} | {g['focal_px']:.1f} | {g['hfov_deg']:.1f} "
            f"| {h} | {g['pitch_deg']:.1f} |"
        )
    lines += ["", "| encoding | classifier | " + " | ".join(f"{a}->{b}" for a, b in cols) + " |"]
    lines.append("|---|---|" + "---|" * len(cols))
    by = {(c["encoding"], c["classifier"], c["map_robot"], c["query_robot"]): c for c in res["cells"]}
    for enc in res["encodings"]:
        for clf in res["classifiers"]:
            vals = [by[(enc, clf, a, b)] for a, b in cols]
            txt = [f"{_pct(v['vpr']['top1_pct'])} / {_pct(v['vpr_vp']['top1_pct'])}" for v in vals]
            lines.append(f"| {_ENC.get(enc, enc)} | {_ROWS.get(clf, clf)} | " + " | ".join(txt) + " |")
    lines += [
        "",
        "## Does a rig-aware vocabulary transfer better?",
        "",
        "Mean top-1 % over same-robot cells (`A->A`) and cross-robot cells (`A->B`, A != B), and the drop. The "
        "pooled GCN sees no map-robot images (the map robot gives only the filter's route and the planner's "
        "training domain), so its VPR depends on the query robot alone and its drop is 0 by construction: compare "
        "its cross-robot column with the per-robot GCN's.",
        "",
        "| encoding | classifier | VPR same | VPR cross | VPR drop | VPR+VP same | VPR+VP cross | VPR+VP drop |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in res["summary"]:
        v, p = row["vpr"], row["vpr_vp"]
        lines.append(
            f"| {_ENC.get(row['encoding'], row['encoding'])} | {_ROWS.get(row['classifier'], row['classifier'])} | "
            f"{_pct(v['same_robot_pct'])} | {_pct(v['cross_robot_pct'])} | {_pct(v['drop_pct'])} | "
            f"{_pct(p['same_robot_pct'])} | {_pct(p['cross_robot_pct'])} | {_pct(p['drop_pct'])} |"
        )
    return "\n".join(lines) + "\n"
