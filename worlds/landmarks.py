"""Landmark-sparse stretches: parts of the route with no building near it (open fields, tree-lined roads).

The knob is three :class:`~worlds.config.WorldConfig` fields:

- ``landmark_gaps``: fraction in [0, 1] of the route's length made landmark-sparse
  (0 = today's worlds, unchanged to the byte);
- ``landmark_gap_length``: the length of one gap, metres (adjacent gaps merge into longer ones);
- ``landmark_clearance``: no building keeps any part of its footprint within this many
  metres of a gap's route points.

The route is cut into whole slots of ``landmark_gap_length`` metres; one permutation of the
slots (its own seed, ``("layout", "gaps")``, independent of the fraction) picks
the first ``round(landmark_gaps * slots)`` of them. Buildings are placed as without gaps and
those too close to a chosen slot are then removed with their entrance paths; their
footprints stay free ground (lawn), and every other object is unchanged. So the gaps of a
larger fraction contain those of a smaller one, and the buildings of a sparser world are a
subset of a denser one's (same seed).

Example:
    >>> import numpy as np
    >>> pts = np.stack([np.arange(0.0, 301.0), np.zeros(301)], axis=1)
    >>> gap_stretches(pts, 0.5, 60.0, np.random.default_rng(0))
    [(120.0, 180.0), (240.0, 300.0)]
"""

from __future__ import annotations

import numpy as np

from worlds.layout import Building

__all__ = ["gap_stretches", "building_distances", "clear_stretches", "landmark_free_fraction"]


def _along(points: np.ndarray) -> np.ndarray:
    p = np.asarray(points, np.float64)
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])


def gap_stretches(
    points: np.ndarray, fraction: float, gap_length: float, rng: np.random.Generator
) -> list[tuple[float, float]]:
    """The landmark-sparse stretches of a route, as merged (start, end) along-track intervals.

    Args:
        points: (N, 2) float route points, metres.
        fraction: share of the route's whole slots to clear, in [0, 1].
        gap_length: slot length, metres.
        rng: draws the slot permutation (one draw, whatever ``fraction``).

    Returns:
        Sorted, non-overlapping intervals, metres; empty for ``fraction == 0``.
    """
    total = float(_along(points)[-1])
    slots = int(total // gap_length)
    order = rng.permutation(slots) if slots else np.zeros(0, np.int64)
    k = min(slots, int(round(fraction * slots)))
    if fraction > 0 and slots:
        k = max(k, 1)  # any positive fraction makes at least one gap
    out: list[tuple[float, float]] = []
    for i in sorted(int(v) for v in order[:k]):
        a, b = i * gap_length, (i + 1) * gap_length
        if out and out[-1][1] == a:
            out[-1] = (out[-1][0], b)
        else:
            out.append((a, b))
    return out


def building_distances(buildings: tuple[Building, ...] | list[Building], points: np.ndarray) -> np.ndarray:
    """(B, N) float64 distance from each building's footprint to each point, metres (0 inside)."""
    p = np.asarray(points, np.float64).reshape(-1, 2)
    out = np.full((len(buildings), len(p)), np.inf)
    for i, b in enumerate(buildings):
        for cx, cy, ha, hb, yaw in b.rects:
            d = p - (cx, cy)
            c, s = np.cos(yaw), np.sin(yaw)
            u, v = np.abs(d[:, 0] * c + d[:, 1] * s), np.abs(-d[:, 0] * s + d[:, 1] * c)
            out[i] = np.minimum(out[i], np.hypot(np.maximum(u - ha, 0.0), np.maximum(v - hb, 0.0)))
    return out


def clear_stretches(
    buildings: tuple[Building, ...],
    points: np.ndarray,
    stretches: list[tuple[float, float]],
    clearance: float,
) -> np.ndarray:
    """(B,) bool: the buildings to keep, i.e. farther than ``clearance`` from every point of ``stretches``."""
    along = _along(points)
    inside = np.zeros(len(along), bool)
    for a, b in stretches:
        inside |= (along >= a) & (along <= b)
    if not inside.any() or not buildings:
        return np.ones(len(buildings), bool)
    return building_distances(buildings, np.asarray(points)[inside]).min(axis=1) > clearance


def landmark_free_fraction(buildings, points: np.ndarray, clearance: float) -> float:
    """Fraction of the route's points with no building footprint within ``clearance`` metres."""
    p = np.asarray(points, np.float64)
    if not len(buildings):
        return 1.0
    return float(np.mean(building_distances(buildings, p).min(axis=0) > clearance))
