"""The env's ``rgb_array`` picture: route strip, particle histogram, true position, belief bars.

Drawn with numpy only, so the env renders without a display or a plotting library.
"""

from __future__ import annotations

import numpy as np

from s3g.particle_filter import ParticleFilter, RouteMap

__all__ = ["RENDER_SHAPE", "class_colours", "render_strip"]

#: (H, W, 3) of :func:`render_strip`'s image.
RENDER_SHAPE = (160, 640, 3)
_BAND, _HIST, _BARS = 24, 80, 48  # rows of the three panels (plus 4-pixel gaps)


def class_colours(num_classes: int) -> np.ndarray:
    """(C, 3) uint8 distinct-ish colours per place class, the same for every call."""
    hue = (np.arange(num_classes) * 0.618033988749895) % 1.0
    # HSV with s = 0.6, v = 0.85 -> RGB, vectorised.
    h6 = hue * 6.0
    k = np.stack([(5.0 + h6) % 6.0, (3.0 + h6) % 6.0, (1.0 + h6) % 6.0], axis=1)
    rgb = 0.85 - 0.85 * 0.6 * np.clip(np.minimum(k, 4.0 - k), 0.0, 1.0)
    return (255.0 * rgb).astype(np.uint8)


def render_strip(
    route: RouteMap, pf: ParticleFilter, position: float, belief: np.ndarray, true_place: int
) -> np.ndarray:
    """Draw one state of an episode.

    Args:
        route: the map route (its classes colour the top band).
        pf: the filter (particles and weights; read only).
        position: the robot's true along-track position, metres.
        belief: (C,) class belief.
        true_place: the true class, whose belief bar is drawn red.

    Returns:
        :data:`RENDER_SHAPE` uint8 RGB image.
    """
    h, w, _ = RENDER_SHAPE
    img = np.zeros(RENDER_SHAPE, dtype=np.uint8)
    lo, length = float(route.along_m[0]), max(route.length, 1e-9)
    cols = lo + (np.arange(w) + 0.5) * length / w
    colours = class_colours(route.num_classes)
    img[:_BAND] = colours[route.place_at(cols)][None]
    # Particle histogram: weighted counts per column, scaled to the panel's height.
    top = _BAND + 4
    col = np.clip(((pf.x - lo) / length * w).astype(np.int64), 0, w - 1)
    hist = np.bincount(col, weights=pf.w, minlength=w)
    heights = np.round(_HIST * hist / max(hist.max(), 1e-12)).astype(np.int64)
    rows = np.arange(_HIST)[:, None]
    img[top : top + _HIST][rows >= _HIST - heights[None, :]] = 255
    x_true = int(np.clip((position - lo) / length * w, 0, w - 1))
    img[: top + _HIST, max(x_true - 1, 0) : x_true + 2] = (255, 0, 0)
    # Belief bars, one per class.
    top2 = top + _HIST + 4
    c = belief.size
    bar_w = w / c
    b = np.asarray(belief, dtype=np.float64)
    heights = np.round(_BARS * b / max(b.max(), 1e-12)).astype(np.int64)
    for j in range(c):
        if heights[j] == 0:
            continue
        x0, x1 = int(j * bar_w), max(int((j + 1) * bar_w) - 1, int(j * bar_w) + 1)
        colour = (255, 0, 0) if j == true_place else colours[j]
        img[top2 + _BARS - heights[j] : top2 + _BARS, x0:x1] = colour
    return img
