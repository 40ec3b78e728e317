"""PNG figures of a run (matplotlib, Agg backend), each written atomically.

- ``routes.png``: every session's trajectory with the place grid (the world's
  top-down ``map.png`` is added separately by ``s3g demo`` when available);
- ``top1_vs_viewpoint.png``: top-1 against viewpoint index, VPR vs VPR+VP, per method;
- ``s2g_overlays.png``: the S2G of the same place in each season (the paper's S2G figure);
- ``planned_moves.png``: before/after views of moves the NNQL planner chose;
- ``season_confusion.png``: single-view top-1 for every (database season, query season);
- ``planning_curves.png``: the learned planners' top-1 against training episodes, passive and oracle lines.
"""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import cv2  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from common.files import atomic_write_bytes  # noqa: E402
from common.seeds import derive_seed  # noqa: E402
from experiments.report.overlay import draw_overlay  # noqa: E402
from experiments.run.protocol import make_env  # noqa: E402
from s3g.datasets import load_session  # noqa: E402
from s3g.label_io import read_label_png  # noqa: E402

__all__ = [
    "plot_routes",
    "plot_top1_vs_viewpoint",
    "plot_overlays",
    "plot_planned_moves",
    "plot_confusion",
    "plot_planning_curves",
    "save_figure",
]

_METHOD = {"gcn": "GCN", "knn": "kNN", "nbnn": "NBNN"}


def save_figure(fig, path: str | Path) -> Path:
    """Render a figure to PNG in memory, write it atomically, close it."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())


def plot_routes(exp, path: Path) -> Path:
    """Each session's ground-truth trajectory in its own colour, over the place grid."""
    fig, ax = plt.subplots(figsize=(6, 6))
    g = exp.grid
    for x in np.linspace(g.x_min, g.x_max, g.nx + 1):
        ax.plot([g.y_min, g.y_max], [x, x], color="0.85", lw=0.6, zorder=0)
    for y in np.linspace(g.y_min, g.y_max, g.ny + 1):
        ax.plot([y, y], [g.x_min, g.x_max], color="0.85", lw=0.6, zorder=0)
    for season in exp.seasons:
        t = exp.tables[season]
        ax.plot(t.xy[:, 1], t.xy[:, 0], lw=1.2, label=f"{season} ({exp.src.sessions[season]})")
    ax.set_xlabel("y (east), m")
    ax.set_ylabel("x (north), m")
    ax.set_aspect("equal")
    ax.set_title(f"Session routes over the {g.nx}x{g.ny} place grid")
    ax.legend(fontsize=7, loc="best")
    return save_figure(fig, path)


def plot_top1_vs_viewpoint(res: dict, path: Path, feature: str = "brs", merge: bool = True) -> Path:
    """Top-1 % by viewpoint index, VPR vs VPR+VP, one panel per method."""
    cells = res["table_a"]["cells"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), sharey=True)
    for ax, meth in zip(axes, ("gcn", "knn", "nbnn"), strict=True):
        for mode, style in (("vpr", "o--"), ("vpr+vp", "s-")):
            c = next(
                c
                for c in cells
                if c["method"] == meth and c["mode"] == mode and c["feature"] == feature and c["merge"] == merge
            )
            ax.plot(
                np.arange(len(c["by_viewpoint_pct"])),
                c["by_viewpoint_pct"],
                style,
                label=f"{'VPR+VP' if mode == 'vpr+vp' else 'VPR'} (mean {c['top1_pct']:.1f})",
            )
        ax.set_title(f"{_METHOD[meth]}, {feature.upper()}, {'merge' if merge else 'no merge'}")
        ax.set_xlabel("viewpoint index")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("top-1 %")
    return save_figure(fig, path)


def _rgb_image(path: Path | None, shape: tuple[int, int]) -> np.ndarray | None:
    if path is None or not Path(path).is_file():
        return None
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        return None
    return cv2.resize(cv2.cvtColor(img, cv2.COLOR_BGR2RGB), (shape[1], shape[0]), interpolation=cv2.INTER_AREA)


_FRAMES: dict[tuple, tuple] = {}


def _frames(exp, season: str):
    key = (str(exp.src.root), str(exp.src.labels_root), exp.src.sessions[season])
    if key not in _FRAMES:  # listing a real NCLT session is slow; the plots ask repeatedly
        if len(_FRAMES) > 16:
            _FRAMES.clear()
        _FRAMES[key] = load_session(exp.src.root, exp.src.sessions[season], labels_root=exp.src.labels_root).frames
    return _FRAMES[key]


def plot_overlays(exp, path: Path, places: int = 2) -> Path:
    """S2Gs (with merging) of the same along-track places in every session."""
    ref = exp.tables[exp.cfg.train_session]
    spots = [ref.along_m[-1] * (k + 1) / (places + 1) for k in range(places)]
    fig, axes = plt.subplots(places, len(exp.seasons), figsize=(2.2 * len(exp.seasons), 2.9 * places), squeeze=False)
    for r, s in enumerate(spots):
        for c, season in enumerate(exp.seasons):
            t = exp.tables[season]
            i = int(np.argmin(np.abs(t.along_m - s)))
            item = exp.datasets[(season, True)].items[i]
            ids = read_label_png(_frames(exp, season)[i].label_path)
            ax = axes[r, c]
            ax.imshow(draw_overlay(ids, item.graph))
            ax.set_title(f"{season} at {t.along_m[i]:.0f} m\n{item.graph.num_nodes} nodes", fontsize=8)
            ax.axis("off")
    fig.suptitle("S2G of the same places across seasons (with region merging)", fontsize=10)
    return save_figure(fig, path)


def plot_planned_moves(exp, path: Path, examples: int = 3, feature: str = "brs") -> Path:
    """Before/after views of NNQL moves (GCN, first pair), preferring moves that fixed the top-1."""
    cfg = exp.cfg
    m, t = cfg.pairs[0]
    env = make_env(exp.tables[t], exp.eval_scores("gcn", feature, True, True, m, t), exp.tables[m], cfg)
    planner = exp.planners[("gcn", feature, True, m)]
    seed = derive_seed(cfg.seed, "planned-moves", m, t, bits=32)
    moves = []
    for ep in range(max(20, examples * 5)):
        obs, info = env.reset(seed=seed if ep == 0 else None)
        done = False
        while not done:
            a = planner.predict(obs)
            before = info
            obs, _, term, trunc, info = env.step(a)
            moves.append(
                (before["top1"] != before["true_place"] and info["top1"] == info["true_place"], a + 1, before, info)
            )
            done = term or trunc
    moves.sort(key=lambda mv: not mv[0])  # stable: fixing moves first, then in episode order
    frames = _frames(exp, t)
    rows = moves[:examples]
    fig, axes = plt.subplots(len(rows), 2, figsize=(5.2, 3.2 * len(rows)), squeeze=False)
    for r, (_, metres, b, a) in enumerate(rows):
        for c, (inf, when) in enumerate(((b, "before"), (a, f"after moving {metres} m"))):
            f = frames[inf["frame"]]
            ids = read_label_png(f.label_path)
            img = _rgb_image(f.image_path, ids.shape)
            if img is None:
                img = draw_overlay(ids, exp.datasets[(t, True)].items[inf["frame"]].graph)
            ok = "right" if inf["top1"] == inf["true_place"] else "wrong"
            axes[r, c].imshow(img)
            axes[r, c].set_title(f"{when}\ntop-1 {inf['top1']} vs true {inf['true_place']} ({ok})", fontsize=8)
            axes[r, c].axis("off")
    fig.suptitle(f"NNQL moves, GCN {feature.upper()}, map {m} -> test {t}", fontsize=10)
    return save_figure(fig, path)


def plot_confusion(res: dict, path: Path) -> Path:
    """Single-view top-1 % for every (database, query) season: kNN and NBNN matrices, GCN row."""
    sc = res["season_confusion"]
    seasons = sc["sessions"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), gridspec_kw={"width_ratios": [1, 1, 1]})
    for ax, meth in zip(axes[:2], ("knn", "nbnn"), strict=True):
        mat = np.array(sc[meth])
        im = ax.imshow(mat, vmin=0, vmax=100, cmap="viridis")
        for i in range(len(seasons)):
            for j in range(len(seasons)):
                ax.text(
                    j, i, f"{mat[i, j]:.0f}", ha="center", va="center", color="w" if mat[i, j] < 60 else "k", fontsize=8
                )
        ax.set_xticks(range(len(seasons)), seasons)
        ax.set_yticks(range(len(seasons)), seasons)
        ax.set_xlabel("query season")
        ax.set_ylabel("database (map) season")
        ax.set_title(f"{_METHOD[meth]} single-view top-1 %")
    fig.colorbar(im, ax=axes[1], fraction=0.046, pad=0.04)
    axes[2].bar(seasons, sc["gcn"], color="tab:blue")
    axes[2].set_ylim(0, 100)
    axes[2].set_title(f"GCN (trained on {res['protocol']['train_session']}) single-view top-1 %")
    axes[2].set_xlabel("query season")
    for i, v in enumerate(sc["gcn"]):
        axes[2].text(i, v + 1, f"{v:.0f}", ha="center", fontsize=8)
    return save_figure(fig, path)


def plot_planning_curves(res: dict, path: Path) -> Path:
    """Learned planners' top-1 (all viewpoints, final viewpoint) vs training episodes, one panel per metric.

    Horizontal lines: the best passive baseline and the best oracle on the same pair and episodes;
    the vertical line marks the fitted-Q training budget of the planning stage.
    """
    pl = res["planning"]
    lc = pl["learning_curves"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, metric in zip(axes, ("all", "final"), strict=True):
        for name, pts in lc["planners"].items():
            ax.plot([p["episodes"] for p in pts], [p[f"{metric}_top1_pct"] for p in pts], "o-", label=name)
        for key, style in (("best_passive", ":"), ("best_oracle", "--")):
            ref = pl["policies"][pl[key]][f"per_pair_{metric}_pct"][lc["pair"]]
            ax.axhline(ref, ls=style, color="0.4", lw=1, label=pl[key])
        ax.axvline(pl["training"]["chosen_budget"], color="0.75", lw=0.8)
        budgets = [p["episodes"] for p in next(iter(lc["planners"].values()))]
        ax.set_xscale("log")
        ax.set_xticks(budgets, [str(b) for b in budgets])
        ax.minorticks_off()
        ax.set_xlabel("training episodes")
        ax.set_title(f"{'all viewpoints' if metric == 'all' else 'final viewpoint'}, {lc['pair']}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("top-1 %")
    return save_figure(fig, path)
