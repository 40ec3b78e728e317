"""Outputs of a stress sweep: ``stress_<suite>.csv``, ``stress_<suite>.png`` and ``stress.md``.

``stress.md`` holds one section per suite run into the same folder (sections are
rebuilt from every ``stress_<suite>.json`` there), with the measured level of each
sweep level, top-1 with its 95 % bootstrap interval, and the *breaking level*:
where a curve first falls below half of its clean (first-level) top-1, linearly
interpolated between the two levels that bracket the crossing.

Example:
    >>> breaking_level([0.0, 0.5, 1.0], [80.0, 60.0, 20.0])
    0.75
    >>> breaking_level([0.0, 1.0], [80.0, 70.0]) is None
    True
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from common.files import atomic_write_bytes, atomic_write_text  # noqa: E402
from experiments.stress.levels import SUITES  # noqa: E402

__all__ = ["write_outputs", "breaking_level", "MEASURES"]

_METHOD = {"gcn": "GCN", "knn": "kNN", "nbnn": "NBNN"}
_COLOUR = {"gcn": "tab:blue", "knn": "tab:orange", "nbnn": "tab:green"}
_STYLE = {"VPR": "--", "VPR fixed-10": ":", "VPR+VP": "-", "VPR+VP belief": "-."}
#: Planner label -> its name in the VP-gain table and plot.
_PLANNER = {"VPR+VP": "nnql-paper", "VPR+VP belief": "fq-belief"}
#: Measured columns per suite, with their display format.
MEASURES = {
    "occlusion": (("occlusion_ratio", "{:.1%} hidden"),),
    "drift": (
        ("lateral_m", "{:.1f} m"),
        ("heading_deg", "{:.0f}°"),
        ("height_m", "{:+.2f} m"),
        ("pitch_deg", "{:+.1f}°"),
    ),
    "segnoise": (("pixel_error", "{:.1%} px wrong"),),
    "landmarks": (("landmark_free", "{:.0%} free"), ("buildings", "{:.0f} bldg"), ("occlusion_ratio", "{:.0%} hidden")),
    "appearance": (
        ("appearance_shift", "shift {:.2f}"),
        ("seg_miou", "mIoU {:.2f}"),
        ("seg_category_miou", "cat. {:.2f}"),
    ),
}


def breaking_level(levels: list[float], top1: list[float]) -> float | None:
    """First level where ``top1`` drops below half its value at ``levels[0]`` (interpolated), or None."""
    if not levels:
        return None
    half = top1[0] / 2.0
    for i in range(1, len(levels)):
        if top1[i] < half:
            a, b = top1[i - 1], top1[i]
            f = (a - half) / (a - b) if a != b else 1.0
            return float(levels[i - 1] + f * (levels[i] - levels[i - 1]))
    return None


def _curves(rows: list[dict]) -> dict[tuple[str, str], list[dict]]:
    out: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        if r["level"] is not None:
            out.setdefault((r["method"], r["policy"]), []).append(r)
    return {k: sorted(v, key=lambda r: r["level"]) for k, v in out.items()}


def _csv(res: dict) -> str:
    keys = [k for k, _ in MEASURES[res["suite"]]]
    head = ["suite", "level", "label", *keys, "method", "policy", "top1_pct", "ci_lo_pct", "ci_hi_pct"]
    head += ["gain_lo_pct", "gain_pct", "gain_hi_pct"]
    lines = [",".join(head)]
    for r in res["rows"]:
        vals = [r["suite"], "" if r["level"] is None else f"{r['level']:g}", r["label"]]
        vals += [f"{r[k]:.6g}" for k in keys] + [r["method"], r["policy"]]
        vals += [f"{r[k]:.3f}" for k in ("top1_pct", "ci_lo_pct", "ci_hi_pct")]
        vals += [f"{v:.3f}" for v in r["gain_pct"]] if "gain_pct" in r else ["", "", ""]
        lines.append(",".join(vals))
    return "\n".join(lines) + "\n"


def _measured(res: dict, r: dict) -> str:
    return ", ".join(fmt.format(r[k]) for k, fmt in MEASURES[res["suite"]])


def _plot(res: dict) -> bytes:
    """One column per method: top-1 vs level (each policy with its 95 % CI band), and below it VP gain vs level."""
    curves = _curves(res["rows"])
    methods = [m for m in _METHOD if any(k[0] == m for k in curves)]
    fig, axes = plt.subplots(
        2, max(1, len(methods)), figsize=(3.3 * max(1, len(methods)), 6.4), sharey="row", squeeze=False
    )
    first = next(iter(curves.values()), [])
    ticks = [r["level"] for r in first]
    ms = MEASURES[res["suite"]]
    # Tick labels: the level, then each measure on its own line (a lone one split at its space).
    labels = [
        f"{r['level']:g}\n"
        + "\n".join(fmt.format(r[k]).replace(" ", "\n", 1) if len(ms) == 1 else fmt.format(r[k]) for k, fmt in ms)
        for r in first
    ]
    for ax, meth in zip(axes[0], methods, strict=False):
        for pol in _STYLE:
            rs = curves.get((meth, pol))
            if not rs:
                continue
            x = [r["level"] for r in rs]
            ax.plot(x, [r["top1_pct"] for r in rs], _STYLE[pol], color=_COLOUR[meth], marker="o", ms=3, label=pol)
            ax.fill_between(
                x,
                [r["ci_lo_pct"] for r in rs],
                [r["ci_hi_pct"] for r in rs],
                color=_COLOUR[meth],
                alpha=0.25 if pol == "VPR+VP" else 0.12,
                linewidth=0,
            )
        if res["suite"] == "appearance":  # the segmenter's mIoU on the queries, on the same 0-100 axis
            x = [r["level"] for r in first]
            ax.plot(x, [100 * r["seg_miou"] for r in first], "k:", marker="s", ms=3, label="segmenter mIoU (%)")
        ax.set_title(_METHOD[meth], fontsize=9)
        ax.set_xticks(ticks)
        ax.set_xticklabels(labels, fontsize=6)
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="lower left", handlelength=3.5)
    for ax, meth in zip(axes[1], methods, strict=False):
        for pol, name in _PLANNER.items():
            rs = [r for r in curves.get((meth, pol), []) if "gain_pct" in r]
            if not rs:
                continue
            x = [r["level"] for r in rs]
            ax.plot(x, [r["gain_pct"][1] for r in rs], _STYLE[pol], color=_COLOUR[meth], marker="o", ms=3, label=name)
            ax.fill_between(
                x, [r["gain_pct"][0] for r in rs], [r["gain_pct"][2] for r in rs], color=_COLOUR[meth], alpha=0.15
            )
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xticks(ticks)
        ax.set_xticklabels([f"{t:g}" for t in ticks], fontsize=6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper left", handlelength=3.5)
    axes[0][0].set_ylabel("top-1 (%), 95 % CI band")
    axes[1][0].set_ylabel("VP gain vs random (points)")
    pairs = ", ".join(p[0] + "→" + p[1][:-1] for p in res["experiment"]["pairs"])
    fig.suptitle(f"Stress: {res['suite']} level (measured below each tick); pairs {pairs}", fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _section(res: dict) -> str:
    st, curves = res["stress"], _curves(res["rows"])
    lines = [f"## {res['suite']}", ""]
    lines.append(
        f"Pairs (map → stressed query): {', '.join(m + ' → ' + t for m, t in st['pairs'])}; "
        f"curves for {st['feature'].upper()} features, merge={st['merge']}; "
        f"world `{res['experiment']['world_preset']}`, {res['experiment']['episodes_per_pair']} episodes "
        f"per pair. VPR = passive random step, VPR fixed-10 = fixed 10 m step, VPR+VP = the paper's NNQL "
        "planner (nnql-paper), VPR+VP belief = fitted Q on belief features (fq-belief); all fuse views with the "
        "particle filter. Plot: `stress_" + res["suite"] + ".png`, data: `stress_" + res["suite"] + ".csv`."
    )
    if res["suite"] == "landmarks":
        lines.append("\nEvery session (training, map, query) is rendered in the sparser world of each level.")
    if res["suite"] == "appearance":
        lines.append(
            "\nGeometry, route and ground-truth labels are fixed; only the query's look shifts. Every session is "
            "labelled by the learned segmenter trained on the clean training session; mIoU: its labels against "
            "the ground truth on the queries (19 trainIds; cat. = 7 categories)."
        )
    lines.append(
        f"\nLabels: `{res.get('labels', 'gt')}`. Common level 0: {res.get('common_level0', 'level 0 is clean.')}"
    )
    lines += [
        "",
        "| level | measured | " + " | ".join(f"{_METHOD[m]} {p}" for m, p in sorted(curves)) + " |",
        "|---|---|" + "---|" * len(curves),
    ]
    by_label: dict[str, dict] = {}
    for r in res["rows"]:
        by_label.setdefault(r["label"], {})[(r["method"], r["policy"])] = r
    for label, cells in by_label.items():
        any_r = next(iter(cells.values()))
        vals = [
            f"{cells[k]['top1_pct']:.1f} [{cells[k]['ci_lo_pct']:.1f}, {cells[k]['ci_hi_pct']:.1f}]"
            if k in cells
            else "–"
            for k in sorted(curves)
        ]
        lines.append(f"| {label} | {_measured(res, any_r)} | " + " | ".join(vals) + " |")
    gains = sorted(k for k in curves if k[1] in _PLANNER and all("gain_pct" in r for r in curves[k]))
    if gains:
        lines += [
            "",
            "VP gain: top-1 points over the random step on the same episodes, with the 95 % paired bootstrap CI:",
            "",
            "| level | measured | " + " | ".join(f"{_METHOD[m]} {_PLANNER[p]}" for m, p in gains) + " |",
            "|---|---|" + "---|" * len(gains),
        ]
        for i, r0 in enumerate(curves[gains[0]]):
            vals = []
            for k in gains:
                lo, mid, hi = curves[k][i]["gain_pct"]
                vals.append(f"{mid:+.1f} [{lo:+.1f}, {hi:+.1f}]")
            lines.append(f"| {r0['label']} | {_measured(res, r0)} | " + " | ".join(vals) + " |")
    lines += ["", "Breaking level (top-1 below half of its value at the first level, interpolated):", ""]
    for (meth, pol), rs in sorted(curves.items()):
        lv = breaking_level([r["level"] for r in rs], [r["top1_pct"] for r in rs])
        clean = rs[0]["top1_pct"]
        txt = f"{lv:.2f}" if lv is not None else f"not reached up to level {rs[-1]['level']:g}"
        lines.append(f"- {_METHOD[meth]} {pol}: clean {clean:.1f} % → {txt}")
    if res.get("agreement"):
        lines += [
            "",
            f"Segmenter `{st['segmenter']}` against the ground truth (about 100 frames per session):",
            "",
            "| session | season | pixel acc. | mIoU |",
            "|---|---|---|---|",
        ]
        for s, a in sorted(res["agreement"].items()):
            lines.append(f"| {s} | {a['season']} | {100 * a['pixel_acc']:.1f} % | {100 * a['miou']:.1f} % |")
    return "\n".join(lines) + "\n"


def write_outputs(res: dict, out: str | Path) -> None:
    """Write ``stress_<suite>.csv`` / ``.png`` and rebuild ``stress.md`` from every suite's JSON in ``out``."""
    out = Path(out)
    suite = res["suite"]
    atomic_write_text(out / f"stress_{suite}.csv", _csv(res))
    atomic_write_bytes(out / f"stress_{suite}.png", _plot(res))
    parts = [
        "# Stress sweeps",
        "",
        "Each suite turns one cause of failure into a measured knob and sweeps it; "
        "level 0 is one clean run that every suite shares (each section says how its own origin differs). "
        "Numbers are top-1 % (mean over pairs of episode scores) with 95 % bootstrap CIs.",
        "",
    ]
    for name in SUITES:
        p = out / f"stress_{name}.json"
        if p.is_file():
            parts.append(_section(json.loads(p.read_text())))
    atomic_write_text(out / "stress.md", "\n".join(parts))
