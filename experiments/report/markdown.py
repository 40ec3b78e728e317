"""``report.md``: the one-page summary of a run, rendered from the results dict alone."""

from __future__ import annotations

import numpy as np

from experiments.report.planning import planning_table
from experiments.report.tables import PAPER, labels_name

__all__ = ["report_markdown", "planning_lines"]


def _get(cells: list[dict], **kw) -> dict:
    return next(c for c in cells if all(c[k] == v for k, v in kw.items()))


def _yes(b: bool) -> str:
    return "**reproduces**" if b else "**does not reproduce**"


def report_markdown(res: dict, timings: dict, plots: dict[str, str], table_a: str) -> str:
    """The one-page summary, linking tables, plots, results and timings.

    Args:
        res: the results dict.
        timings: the timings dict (``timings.json``).
        plots: plot title -> file name (relative to the output folder).
        table_a: Table A Markdown, embedded.
    """
    d, cfg, proto = res["data"], res["config"], res["protocol"]
    ex = {e["claim"]: e for e in res["expectations"]}
    sess = ", ".join(
        f"{r}={v['session']} ({v['frames']} frames, {v['route_m']:.0f} m)" for r, v in d["sessions"].items()
    )
    lines = [
        "# S3G cross-season self-localization: results",
        "",
        f"Data: **{d['source']}** ({sess}); "
        f"{d['num_classes']} place classes ({cfg['grid'][0]}x{cfg['grid'][1]} grid "
        f"over the {proto['train_session']} poses). "
        f"Config preset `{cfg['name']}`, seed {cfg['seed']}; labels `{labels_name(res)}`.",
        f"Protocol: GCN trained once on {proto['train_session']}; pairs (map -> test) "
        f"{', '.join(f'{m}->{t}' for m, t in proto['pairs'])}; {proto['episodes_per_pair']} episodes per pair, "
        f"{proto['viewpoints_per_episode']} viewpoints each, top-1 at every viewpoint. "
        f"VPR = passive ({proto['passive_desc']}); "
        "VPR+VP = NNQL planner trained on the map season. See `docs/experiments.md`.",
        "",
        "Files: [results.json](results.json) (every number, config, seeds, versions), "
        "[timings.json](timings.json) (wall-clock figures), [table_a.md](table_a.md), [table_b.md](table_b.md).",
        "",
        "## Which of the paper's findings reproduce",
        "",
    ]
    for claim in ("GCN beats kNN, which beats NBNN", "BRS beats S", "VPR+VP beats VPR"):
        e = ex[claim]
        a, b = e["headline_values_pct"]
        verdict = (
            "**reproduces**"
            if e["all_hold"]
            else "**partly reproduces**"
            if e["holds_in"]
            else "**does not reproduce**"
        )
        lines.append(
            f"- {claim}: {verdict}: holds in {e['holds_in']} of {e['of']} Table A comparisons; "
            f"headline ({e['headline']}) {a:.1f} vs {b:.1f} -> {'holds' if e['headline_holds'] else 'fails'}."
        )
    head = _get(res["table_a"]["cells"], method="gcn", mode="vpr", feature="brs", merge=True)["top1_pct"]
    visited = np.mean([v["classes_visited"] for v in d["sessions"].values()])
    lines.append(
        f"- Difficulty check: GCN VPR (BRS, merge) reaches {head:.1f} % against a chance level of about "
        f"{100 / max(visited, 1):.1f} % ({visited:.0f} visited classes); "
        + (
            "near the ceiling: the seasons may be too easy for the effects to show."
            if head > 95
            else "near chance: the seasons may be too hard for the effects to show."
            if head < 3 * 100 / max(visited, 1)
            else "between chance and ceiling, so the comparisons above are informative."
        )
    )
    gs = res["graph_stats"]
    nm, mm = gs["no_merge"]["nodes_mean"], gs["merge"]["nodes_mean"]
    lines.append(
        f"- Region merging shrinks the S2G: {_yes(mm < nm)}: {nm:.2f} -> {mm:.2f} nodes per S2G "
        f"(paper {gs['paper']['nodes_no_merge']} -> {gs['paper']['nodes_merge']})."
    )
    sp = timings.get("per_s2g_ms", {})
    if sp:
        g0, g1 = sp["no_merge"]["gcn_brs_ms"], sp["merge"]["gcn_brs_ms"]
        lines.append(
            f"- Merging makes VPR faster: {_yes(g1 < g0)}: GCN {g0:.3f} -> {g1:.3f} ms per S2G at batch 1 "
            f"(paper 0.82 -> 0.16); graph building {sp['no_merge']['graph_build_ms']:.2f} -> "
            f"{sp['merge']['graph_build_ms']:.2f} ms at {sp['merge']['image_size']} px. Timings are noisy "
            "(shared CPUs)."
        )
    ea = res["edge_ablation"]
    a, b = ea["nodes_edges"]["vpr"]["top1_pct"], ea["nodes_only"]["vpr"]["top1_pct"]
    lines.append(
        f"- Edges complement nodes: {_yes(a > b)}: GCN BRS VPR {b:.1f} (nodes only) -> {a:.1f} (nodes+edges); "
        f"single view {ea['nodes_only']['single_view_top1_pct']:.1f} -> "
        f"{ea['nodes_edges']['single_view_top1_pct']:.1f}."
    )
    bm = res["bits_per_s2g"]["merge"]
    paper_bits = res["bits_per_s2g"]["paper"]
    lines.append(
        f"- Space: fixed-width {bm['fixed_nodes']:.1f} bits of nodes + {bm['fixed_edges']:.1f} of edge codes "
        f"+ {bm['fixed_topology']:.1f} of topology; entropy-coded {bm['entropy_total']:.1f} bits in all "
        f"({bm['container_bits']:.0f} with the container) per S2G with merging; paper "
        f"{paper_bits['nodes']} bits of nodes + {paper_bits['edges']} of edges."
    )
    if "planning" in res:
        lines += planning_lines(res)
    lines += [
        "",
        table_a.split("\n", 2)[2] if table_a.startswith("# ") else table_a,
        "",
        "Table B (node-feature ablation per pair): [table_b.md](table_b.md).",
        "",
        "## Plots",
        "",
    ]
    for title, name in plots.items():
        lines.append(f"- [{title}]({name})")
    lines += [
        "",
        "## Timings",
        "",
        f"Total {timings.get('total_s', float('nan')):.1f} s; stages: "
        + ", ".join(f"{k} {v:.1f} s" for k, v in timings.get("stages_s", {}).items())
        + (f"; cache hits: {len(timings.get('cache_hits', []))}" if timings.get("cache_hits") else ""),
        "",
    ]
    return "\n".join(lines)


def _verdict(d: list[float]) -> str:
    return "CI above zero" if d[0] > 0 else "CI below zero" if d[2] < 0 else "CI includes zero"


def planning_lines(res: dict) -> list[str]:
    """The planning result, one line per metric, beside the paper's VPR -> VPR+VP figures."""
    pl = res["planning"]
    pol, bl, bp, bo = pl["policies"], pl["best_learned"], pl["best_passive"], pl["best_oracle"]
    c = pl["cell"]
    cell = f"{c['method'].upper()}, {c['feature'].upper()}, {'merge' if c['merge'] else 'no merge'}"
    out = [
        "",
        f"## Viewpoint planning ({cell}; {pol[bl]['episodes_per_pair']} paired episodes per pair; "
        "[planning.md](planning.md))",
        "",
    ]
    for metric, name in (("all", "All viewpoints"), ("final", "Final viewpoint")):
        d = pl[f"delta_{metric}_pct"]
        g = pl["gap_closed_final"]
        gap = "" if metric == "all" else f"; gap to the oracle closed: {'n/a' if g is None else f'{100 * g:.0f} %'}"
        out.append(
            f"- {name}: best learned `{bl}` {pol[bl][f'{metric}_top1_pct']:.1f} % vs best passive `{bp}` "
            f"{pol[bp][f'{metric}_top1_pct']:.1f} %: Δ {d[1]:+.1f} points [{d[0]:+.1f}, {d[2]:+.1f}] "
            f"({_verdict(d)}){gap}; oracle `{bo}` {pol[bo][f'{metric}_top1_pct']:.1f} %."
        )
    pp = pol["nnql-paper"]
    vpr = PAPER["table_a"].get(("gcn", "vpr", "brs", True))
    vp = PAPER["table_a"].get(("gcn", "vpr+vp", "brs", True))
    out.append(
        f"- The paper's planner `nnql-paper` here: {pp['all_top1_pct']:.1f} % all, {pp['final_top1_pct']:.1f} % final"
        + (
            f" (Δ all {pp['delta_all_pct'][1]:+.1f}, Δ final {pp['delta_final_pct'][1]:+.1f} points)"
            if bp != "nnql-paper"
            else ""
        )
        + (
            f". Paper (NCLT, GCN BRS merge): VPR {vpr:.1f} -> VPR+VP {vp:.1f} % (all viewpoints)."
            if vpr and vp
            else "."
        )
    )
    out += ["", *planning_table(pl)]  # the same rows as planning.md
    return out
