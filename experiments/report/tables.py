"""Markdown Table A and Table B, with the paper's numbers side by side.

Both tables are rendered from the ``results.json`` dict alone, so they can be
regenerated from a finished run. The paper's numbers are in :data:`PAPER`, read from
``experiments/report/data/paper_figures.json`` (figures as printed in the paper's tables
and text, with the citation). A cell the paper left blank says ``blank in paper``; a cell
missing from that file says ``n/a (not retrieved)``. No number is invented.

Paper: "Highly Compressive Visual Self-localization Using Sequential Semantic
Scene Graph and Graph Convolutional Neural Network", arXiv:2109.04569.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = [
    "PAPER",
    "NOT_RETRIEVED",
    "BLANK_IN_PAPER",
    "format_cell",
    "table_a_markdown",
    "table_b_markdown",
    "paper_table_a",
    "labels_name",
]

NOT_RETRIEVED = "n/a (not retrieved)"
BLANK_IN_PAPER = "blank in paper"

PAPER_FILE = Path(__file__).with_name("data") / "paper_figures.json"


def _load_paper(path: Path) -> dict[str, Any]:
    raw = json.loads(path.read_text())
    table_b = {(r["pair"], r["feature"]): r["top1_pct"] for r in raw["table_b"]}
    # The paper's mean row is the mean of its four pairs (the mean of BRS equals its Table A cell).
    for f in {f for _, f in table_b}:
        vals = [v for (p, g), v in table_b.items() if g == f]
        if len(vals) == 4:
            table_b[("mean", f)] = round(sum(vals) / 4, 2)
    return {
        "citation": raw["citation"],
        "nodes_per_s2g": raw["nodes_per_s2g"],
        "ms_per_s2g": raw["ms_per_s2g"],
        "bits_per_s2g": raw["bits_per_s2g"],
        "table_a": {(r["method"], r["mode"], r["feature"], r["merge"]): r["top1_pct"] for r in raw["table_a"]},
        "table_b": table_b,
    }


#: The paper's figures: (method, mode, feature, merge) -> top-1 % for Table A, (pair, feature) for Table B.
PAPER: dict[str, Any] = _load_paper(PAPER_FILE)

METHODS = ("gcn", "knn", "nbnn")
METHOD_NAMES = {"gcn": "GCN", "knn": "kNN", "nbnn": "NBNN"}
MODES = ("vpr", "vpr+vp")
MODE_NAMES = {"vpr": "VPR", "vpr+vp": "VPR+VP"}
FEATURE_NAMES = {"s": "S", "brs": "BRS", "3hot": "3-hot", "grid": "predefined regions"}
#: Table A column order: (merge, feature).
COLUMNS = ((True, "s"), (True, "brs"), (False, "s"), (False, "brs"))


def paper_table_a(method: str, mode: str, feature: str, merge: bool) -> str:
    """The paper's Table A entry for a cell, as display text."""
    val = PAPER["table_a"].get((method, mode, feature, merge))
    if val is not None:
        return f"{val:.1f}"
    # The paper reports VPR+VP only for the GCN with BRS features and merging.
    if mode == "vpr+vp":
        return BLANK_IN_PAPER
    return NOT_RETRIEVED


def format_cell(cell: dict[str, Any] | None) -> str:
    """``"62.3 [58.1, 66.0]"`` from a cell with ``top1_pct`` and ``ci95_pct``."""
    if cell is None:
        return "not run"
    lo, hi = cell["ci95_pct"]
    return f"{cell['top1_pct']:.1f} [{lo:.1f}, {hi:.1f}]"


def labels_name(results: dict[str, Any]) -> str:
    """The label source of a results dict (``gt`` for results from before label sources)."""
    return results.get("labels", {}).get("labels", "gt")


def _find(cells: list[dict[str, Any]], **match: Any) -> dict[str, Any] | None:
    for c in cells:
        if all(c.get(k) == v for k, v in match.items()):
            return c
    return None


def table_a_markdown(results: dict[str, Any]) -> str:
    """Table A: top-1 % averaged over the pairs, 95 % CI, ours beside the paper's.

    Args:
        results: the ``results.json`` dict (needs ``table_a`` and ``protocol``).
    """
    cells = results["table_a"]["cells"]
    proto = results["protocol"]
    head = ["Method", "Mode"]
    for merge, feat in COLUMNS:
        col = f"{FEATURE_NAMES[feat]}, {'merge' if merge else 'no merge'}"
        head += [f"{col} (ours)", f"{col} (paper)"]
    lines = [
        "# Table A: top-1 accuracy (%) averaged over the season pairs",
        "",
        f"Pairs (map -> test): {', '.join(f'{m}->{t}' for m, t in proto['pairs'])}. "
        f"{proto['episodes_per_pair']} episodes per pair, {proto['viewpoints_per_episode']} viewpoints each; "
        f"top-1 at every viewpoint. Brackets: {proto['ci_method']}. Labels: `{labels_name(results)}`.",
        f"VPR = passive ({proto['passive_desc']}); VPR+VP = a viewpoint planner: nnql-paper is the paper's "
        "NNQL (RR state, final-viewpoint reward), the best learned planner is chosen in planning.md. "
        "All fuse the views with the same particle filter.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    paper_cells = [c for c in cells if not c.get("learned")]
    learned = [c for c in cells if c.get("learned")]
    for method in METHODS:
        for mode in MODES:
            row = [
                METHOD_NAMES[method],
                MODE_NAMES[mode] + (" (nnql-paper, the paper's planner)" if mode != "vpr" else ""),
            ]
            for merge, feat in COLUMNS:
                cell = _find(paper_cells, method=method, mode=mode, feature=feat, merge=merge)
                row += [format_cell(cell), paper_table_a(method, mode, feat, merge)]
            lines.append("| " + " | ".join(row) + " |")
        for name in dict.fromkeys(c["policy"] for c in learned if c["method"] == method):
            row = [METHOD_NAMES[method], f"VPR+VP ({name}, best learned planner)"]
            for merge, feat in COLUMNS:
                cell = _find(learned, method=method, policy=name, feature=feat, merge=merge)
                row += [format_cell(cell) if cell else "not run", BLANK_IN_PAPER]
            lines.append("| " + " | ".join(row) + " |")
    notes = [
        "",
        "Paper values: NCLT, mean over its four pairs (arXiv:2109.04569); "
        f"{BLANK_IN_PAPER} = the paper left the cell empty.",
    ]
    if learned:
        c = learned[0]
        notes.append(
            f"Best learned planner row: headline cell only ({METHOD_NAMES[c['method']]}, {c['feature'].upper()}, "
            f"{'merge' if c['merge'] else 'no merge'}), from the planning stage's {c['episodes_per_pair']} "
            "paired episodes per pair, seed mean (see planning.md); other cells are not run."
        )
    lines += [*notes, ""]
    return "\n".join(lines)


def table_b_markdown(results: dict[str, Any]) -> str:
    """Table B: per-pair ablation of node features (BRS 1-hot, predefined regions, 3-hot)."""
    tb = results["table_b"]
    feats = tb["features"]
    head = ["Pair (map -> test)"]
    for f in feats:
        head += [f"{FEATURE_NAMES[f]} (ours)", f"{FEATURE_NAMES[f]} (paper)"]
    lines = [
        "# Table B: node-feature ablation per season pair, top-1 accuracy (%)",
        "",
        f"{METHOD_NAMES[tb['method']]}, {MODE_NAMES[tb['mode']]}, "
        f"{'with' if tb['merge'] else 'without'} region merging; brackets: 95 % bootstrap CI over episodes; "
        f"labels: `{labels_name(results)}`.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for row in tb["rows"] + [tb["mean"]]:
        name = row["pair"]
        vals = [name if name == "mean" else name.replace("-", " -> ")]
        for f in feats:
            paper = PAPER["table_b"].get((name, f))
            vals += [format_cell(row["cells"].get(f)), NOT_RETRIEVED if paper is None else f"{paper:.1f}"]
        lines.append("| " + " | ".join(vals) + " |")
    lines.append("")
    return "\n".join(lines)
