"""The nominal robot route: a walk over the street graph driven along the centrelines.

The walk prefers streets not yet driven, reaches the nearest undriven street by a
shortest path when stuck (these are the revisits), loops around the turning
circle of every dead end it enters, and, if ``route_closed``, returns to its
start. The polyline is smoothed at corners and resampled every metre.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from worlds.config import WorldConfig
from worlds.layout import Node, Road
from worlds.records import Ints, Points
from worlds.streets import road_length

__all__ = ["Route", "generate_route", "resample"]


@dataclass(frozen=True)
class Route:
    """The nominal route: ``points`` every metre along it (x, y), and the streets it drives."""

    points: Points
    roads: Ints
    _nonneg: ClassVar = frozenset()

    @property
    def length(self) -> float:
        """Total length, metres."""
        p = np.asarray(self.points)
        return float(np.hypot(*np.diff(p, axis=0).T).sum())


def resample(pts: np.ndarray, along_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions (N, 2) and unit tangents (N, 2) at along-track distances ``along_m`` (metres) along ``pts``."""
    seg = np.diff(pts, axis=0)
    ll = np.hypot(seg[:, 0], seg[:, 1])
    keep = ll > 1e-9
    seg, ll = seg[keep], ll[keep]
    starts = pts[:-1][keep]
    cum = np.concatenate([[0.0], np.cumsum(ll)])
    k = np.clip(np.searchsorted(cum, along_m, side="right") - 1, 0, len(ll) - 1)
    t = seg[k] / ll[k, None]
    return starts[k] + t * (np.clip(along_m, 0, cum[-1]) - cum[k])[:, None], t


def _adjacency(nodes, roads):
    adj: dict[int, list[tuple[int, int]]] = {i: [] for i in range(len(nodes))}
    for ri, r in enumerate(roads):
        adj[r.start].append((ri, r.end))
        adj[r.end].append((ri, r.start))
    return adj


def _dijkstra(adj, lengths, src: int) -> tuple[dict[int, float], dict[int, tuple[int, int]]]:
    """Distances and predecessors (road, previous node) from ``src``."""
    dist, prev, done = {src: 0.0}, {}, set()
    while True:
        cand = [(d, n) for n, d in dist.items() if n not in done]
        if not cand:
            return dist, prev
        d, n = min(cand)
        done.add(n)
        for ri, m in adj[n]:
            nd = d + lengths[ri]
            if nd < dist.get(m, np.inf) - 1e-9:
                dist[m], prev[m] = nd, (ri, n)


def _path_to(prev, src: int, goal: int) -> list[tuple[int, int]]:
    path, n = [], goal
    while n != src:
        ri, p = prev[n]
        path.append((ri, n))
        n = p
    return path[::-1]


def _no_uturn_path(adj, lengths, cur: int, prev_road: int, goals: set[int]) -> list[tuple[int, int]]:
    """Shortest path from ``cur`` to the nearest of ``goals`` whose first street is not ``prev_road``.

    Falls back to turning back on ``prev_road`` only when no other street leaves ``cur``.
    """
    best: tuple[float, list] | None = None
    first_steps = [(ri, m) for ri, m in adj[cur] if ri != prev_road] or adj[cur]
    for ri, m in first_steps:
        dist, prev = _dijkstra(adj, lengths, m)
        reach = [(dist[g], g) for g in goals if g in dist]
        if not reach:
            continue
        d, g = min(reach)
        if best is None or lengths[ri] + d < best[0]:
            best = (lengths[ri] + d, [(ri, m)] + _path_to(prev, m, g))
    return [] if best is None else best[1]


def generate_route(
    nodes: tuple[Node, ...], roads: tuple[Road, ...], config: WorldConfig, rng: np.random.Generator
) -> Route:
    """Walk the street graph until ``config.route_length`` metres are driven (then close the loop).

    Among undriven streets the walk takes the one leading farthest from where it has
    been, so that a route shorter than the network still spreads over the campus.
    """
    adj = _adjacency(nodes, roads)
    lengths = [road_length(r) for r in roads]
    loop_len = {i: 2 * np.pi * max(n.turn_radius - roads[0].width / 2 + 0.5, 2.0) for i, n in enumerate(nodes)}
    ring = [i for i, n in enumerate(nodes) if n.kind == "junction" and len(adj[i]) >= 2]
    start = ring[int(rng.integers(len(ring)))]
    visited: set[int] = set()
    seen_nodes = [start]
    steps: list[tuple[int, int]] = []  # (road, node arrived at)
    cur, prev_road, total = start, -1, 0.0
    xy = np.array([(n.x, n.y) for n in nodes])

    def add(ri: int, m: int) -> None:
        nonlocal cur, prev_road, total
        steps.append((ri, m))
        visited.add(ri)
        seen_nodes.append(m)
        total += lengths[ri] + (loop_len[m] if nodes[m].kind == "dead_end" else 0.0)
        cur, prev_road = m, ri

    while total < config.route_length:
        if nodes[cur].kind == "dead_end":
            add(prev_road, roads[prev_road].start if roads[prev_road].end == cur else roads[prev_road].end)
            continue
        fresh = [(ri, m) for ri, m in adj[cur] if ri not in visited]
        if fresh:
            seen = xy[seen_nodes]
            score = [np.min(np.hypot(*(seen - xy[m]).T)) + rng.uniform(0, 15.0) for _, m in fresh]
            add(*fresh[int(np.argmax(score))])
            continue
        goals = {n for n in adj if any(ri not in visited for ri, _ in adj[n])}
        path = _no_uturn_path(adj, lengths, cur, prev_road, goals) if goals else []
        if path:
            for ri, m in path:
                add(ri, m)
        else:  # everything driven: keep going without U-turns
            opts = [(ri, m) for ri, m in adj[cur] if ri != prev_road] or adj[cur]
            add(*opts[int(rng.integers(len(opts)))])
    if config.route_closed and cur != start:
        for ri, m in _no_uturn_path(adj, lengths, cur, prev_road, {start}):
            add(ri, m)

    raw = _raw_polyline(nodes, roads, start, steps)
    dense = _smooth(raw)
    total_len = float(np.hypot(*np.diff(dense, axis=0).T).sum())
    if not config.route_closed:
        total_len = min(total_len, config.route_length)
    along_m = np.arange(0.0, np.floor(total_len) + 1e-9, 1.0)
    xy, _ = resample(dense, along_m)
    return Route(tuple((round(float(a), 3), round(float(b), 3)) for a, b in xy), tuple(ri for ri, _ in steps))


def _raw_polyline(nodes, roads, start, steps) -> np.ndarray:
    out = [np.array([[nodes[start].x, nodes[start].y]])]
    cur = start
    for ri, m in steps:
        pts = np.asarray(roads[ri].points)
        if roads[ri].start != cur:
            pts = pts[::-1]
        if nodes[m].kind == "dead_end":
            c = pts[-1]
            d = pts[-1] - pts[-2]
            d /= np.hypot(*d)
            r = max(nodes[m].turn_radius - roads[ri].width / 2 + 0.5, 2.0)
            a0 = np.arctan2(-d[1], -d[0])
            ang = a0 + np.linspace(0, 2 * np.pi, 33)
            circle = c + r * np.stack([np.cos(ang), np.sin(ang)], axis=1)
            pts = np.vstack([pts[:-1], circle])
        out.append(pts[1:])
        cur = m
    return np.vstack(out)


def _smooth(raw: np.ndarray, spacing: float = 0.5, window: float = 7.0) -> np.ndarray:
    seg = np.hypot(*np.diff(raw, axis=0).T)
    total = seg.sum()
    dense, _ = resample(raw, np.arange(0.0, total + 1e-9, spacing))
    k = int(window / spacing) | 1
    pad = k // 2
    padded = np.vstack([np.repeat(dense[:1], pad, 0), dense, np.repeat(dense[-1:], pad, 0)])
    kernel = np.ones(k) / k
    return np.stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(2)], axis=1)
