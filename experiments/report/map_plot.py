"""Top-down campus map: ground, buildings, trees, poles and each session's route.

Drawn like the trajectory figure of the paper: north up, east to the right, one
colour per session with a legend. Matplotlib with the Agg backend; the PNG is
written atomically.
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from common.files import atomic_write_bytes  # noqa: E402

__all__ = ["plot_world_map", "SESSION_COLOURS"]

#: Route colour per default session name (others cycle through the tab10 palette).
SESSION_COLOURS = {"EX": "#7f7f7f", "WI": "#1f77b4", "SP": "#2ca02c", "SU": "#d62728", "AU": "#ff7f0e"}
_GROUND_RGB = {0: (0.55, 0.55, 0.57), 1: (0.86, 0.85, 0.82), 9: (0.80, 0.88, 0.72)}


def _rect_corners(cx, cy, ha, hb, yaw) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    loc = np.array([[-ha, -hb], [ha, -hb], [ha, hb], [-ha, hb]])
    return loc @ np.array([[c, s], [-s, c]]) + (cx, cy)


def plot_world_map(
    world, path: str | Path, tracks: Mapping[str, object] | None = None, title: str | None = None, dpi: int = 150
) -> Path:
    """Draw ``world`` from above with ``tracks`` (session name -> Track-like with ``xy``) and save a PNG.

    Args:
        world: a :class:`worlds.World`.
        path: output PNG path (written atomically).
        tracks: routes to draw; each value needs ``xy`` (N, 2) world metres. None draws
            only the nominal route.
        title: figure title; defaults to the preset name and seed.
        dpi: resolution.

    Returns:
        The written path.
    """
    from worlds.ground import ground_layers

    cfg = world.config
    sx, sy = cfg.size_x, cfg.size_y
    tid, _ = ground_layers(world)
    img = np.zeros(tid.shape + (3,))
    for k, rgb in _GROUND_RGB.items():
        img[tid == k] = rgb
    fig, ax = plt.subplots(figsize=(8.0, 8.0 * sx / sy + 0.6))
    # Rows are x (north, up), columns y (west): show y increasing to the left, so east is right.
    ax.imshow(img, origin="lower", extent=(0, sy, 0, sx), interpolation="nearest")
    ax.set_xlim(sy, 0)
    ax.set_ylim(0, sx)
    lay = world.layout
    polys = [Polygon(_rect_corners(*r)[:, ::-1], closed=True) for b in lay.buildings for r in b.rects]
    ax.add_collection(PatchCollection(polys, facecolor="#6b6b70", edgecolor="#3a3a3e", linewidth=0.4, zorder=2))
    for kind, colour in (("deciduous", "#3f8f2f"), ("evergreen", "#1d5a2a")):
        t = np.array([(tr.x, tr.y, tr.crown_radius) for tr in lay.trees if tr.kind == kind]).reshape(-1, 3)
        if len(t):
            ax.scatter(
                t[:, 1],
                t[:, 0],
                s=(t[:, 2] * 2 * 0.8 * 72 * 8 / sy) ** 2,
                c=colour,
                alpha=0.75,
                linewidths=0,
                zorder=3,
                label=f"{kind} tree",
            )
    for w in lay.walls + lay.fences:
        p = np.asarray(w.points)
        ax.plot(p[:, 1], p[:, 0], color="#8b5a2b" if w.kind == "wall" else "#555555", lw=0.8, zorder=3)
    poles = np.array([(p.x, p.y) for p in lay.poles]).reshape(-1, 2)
    if len(poles):
        ax.scatter(poles[:, 1], poles[:, 0], s=2, c="k", zorder=4, label="pole")
    if tracks is None:
        r = np.asarray(world.route.points)
        ax.plot(r[:, 1], r[:, 0], color="#d62728", lw=1.2, zorder=5, label="nominal route")
    else:
        cycle = plt.get_cmap("tab10")
        for i, (name, tr) in enumerate(tracks.items()):
            xy = np.asarray(tr.xy)
            ax.plot(
                xy[:, 1],
                xy[:, 0],
                lw=1.0,
                alpha=0.85,
                zorder=5 + i * 0.01,
                color=SESSION_COLOURS.get(name, cycle(i % 10)),
                label=f"{name} route",
            )
        r0 = np.asarray(world.route.points[0])
        ax.plot(r0[1], r0[0], "k*", ms=9, zorder=6, label="start")
    ax.set_xlabel("y  (m, towards west ←)")
    ax.set_ylabel("x  (m, north ↑)")
    ax.set_title(title or f"{cfg.name}, seed {world.seed}")
    leg = ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    for h in leg.legend_handles:
        if hasattr(h, "set_sizes"):
            h.set_sizes([30.0])
    ax.set_aspect("equal")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())
