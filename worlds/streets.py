"""Street network: a jittered grid with dropped links, curved and diagonal streets and dead ends.

The outer ring is always kept, so the network has at least one loop; interior
links are dropped only while every junction keeps two streets and the graph stays
connected. Dead ends leave the ring outwards and end in a turning circle.
"""

from __future__ import annotations

import numpy as np

from worlds.config import WorldConfig
from worlds.layout import Node, Road

__all__ = ["generate_streets", "road_polyline", "road_length"]


def road_polyline(road: Road) -> np.ndarray:
    """(K, 2) float64 centreline points of a road."""
    return np.asarray(road.points, dtype=np.float64)


def road_length(road: Road) -> float:
    """Centreline length of a road, metres."""
    p = road_polyline(road)
    return float(np.hypot(*np.diff(p, axis=0).T).sum())


def _connected(n: int, edges: set[tuple[int, int]]) -> bool:
    adj: dict[int, list[int]] = {i: [] for i in range(n)}
    for a, b in edges:
        adj[a].append(b)
        adj[b].append(a)
    seen, stack = {0}, [0]
    while stack:
        for m in adj[stack.pop()]:
            if m not in seen:
                seen.add(m)
                stack.append(m)
    return len(seen) == n


def _r3(v: float) -> float:
    return round(float(v), 3)


def generate_streets(config: WorldConfig, rng: np.random.Generator) -> tuple[tuple[Node, ...], tuple[Road, ...]]:
    """Generate the street graph.

    Args:
        config: world parameters (size, border, block size, widths, fractions).
        rng: the layout's street generator.

    Returns:
        (nodes, roads): roads reference nodes by index; centrelines in metres.
    """
    nx = max(2, int(round((config.size_x - 2 * config.border) / config.block_size)) + 1)
    ny = max(2, int(round((config.size_y - 2 * config.border) / config.block_size)) + 1)
    gx = np.linspace(config.border, config.size_x - config.border, nx)
    gy = np.linspace(config.border, config.size_y - config.border, ny)
    pos = np.zeros((nx, ny, 2))
    for i in range(nx):
        for j in range(ny):
            jit = rng.normal(0.0, config.node_jitter, 2).clip(-2 * config.node_jitter, 2 * config.node_jitter)
            # Ring nodes slide only along the ring, so the ring stays a clean loop at the border.
            if i in (0, nx - 1):
                jit[0] = 0.0
            if j in (0, ny - 1):
                jit[1] = 0.0
            pos[i, j] = (gx[i] + jit[0], gy[j] + jit[1])
    idx = {(i, j): i * ny + j for i in range(nx) for j in range(ny)}
    nodes_xy = [pos[i, j] for i in range(nx) for j in range(ny)]

    def on_ring(a: tuple[int, int], b: tuple[int, int]) -> bool:
        return (a[0] == b[0] and a[0] in (0, nx - 1)) or (a[1] == b[1] and a[1] in (0, ny - 1))

    grid_edges = [((i, j), (i + 1, j)) for i in range(nx - 1) for j in range(ny)]
    grid_edges += [((i, j), (i, j + 1)) for i in range(nx) for j in range(ny - 1)]
    edges = {(idx[a], idx[b]) for a, b in grid_edges}
    ring = {(idx[a], idx[b]) for a, b in grid_edges if on_ring(a, b)}
    # Central avenue: the middle grid line in x is a main road.
    mid = nx // 2
    main = set(ring) | {(idx[a], idx[b]) for a, b in grid_edges if a[0] == b[0] == mid}

    interior = sorted(edges - ring)
    order = rng.permutation(len(interior))
    n_drop = int(round(config.edge_drop_fraction * len(interior)))
    for k in order:
        if n_drop <= 0:
            break
        e = interior[k]
        deg = {n: sum(1 for f in edges if n in f) for n in e}
        if e in main or min(deg.values()) <= 2 or not _connected(len(nodes_xy), edges - {e}):
            continue
        edges.discard(e)
        n_drop -= 1

    # Diagonals across blocks whose four sides all exist.
    blocks = [(i, j) for i in range(nx - 1) for j in range(ny - 1)]
    full = [
        b
        for b in blocks
        if all(
            e in edges
            for e in (
                (idx[b], idx[(b[0] + 1, b[1])]),
                (idx[b], idx[(b[0], b[1] + 1)]),
                (idx[(b[0] + 1, b[1])], idx[(b[0] + 1, b[1] + 1)]),
                (idx[(b[0], b[1] + 1)], idx[(b[0] + 1, b[1] + 1)]),
            )
        )
    ]
    diag_blocks: set[tuple[int, int]] = set()
    for k in rng.permutation(len(full))[: config.diagonal_count]:
        diag_blocks.add(full[k])
    diag_edges = []
    for i, j in sorted(diag_blocks):
        if rng.random() < 0.5:
            diag_edges.append((idx[(i, j)], idx[(i + 1, j + 1)]))
        else:
            diag_edges.append((idx[(i + 1, j)], idx[(i, j + 1)]))

    def touches_diag_block(a: int, b: int) -> bool:
        ia, ib = divmod(a, ny), divmod(b, ny)
        for bi, bj in diag_blocks:
            corners = {(bi, bj), (bi + 1, bj), (bi, bj + 1), (bi + 1, bj + 1)}
            if ia in corners and ib in corners:
                return True
        return False

    roads: list[Road] = []
    for a, b in sorted(edges):
        pa, pb = nodes_xy[a], nodes_xy[b]
        width = config.main_road_width if (a, b) in main else config.road_width
        kind = "main" if (a, b) in main else "minor"
        pts = np.array([pa, pb])
        if (a, b) not in ring and not touches_diag_block(a, b) and rng.random() < config.curve_fraction:
            d = pb - pa
            n = np.array([-d[1], d[0]]) / np.hypot(*d)
            ctrl = (pa + pb) / 2 + n * rng.choice([-1.0, 1.0]) * rng.uniform(0.08, 0.14) * np.hypot(*d)
            t = np.linspace(0.0, 1.0, 17)[:, None]
            pts = (1 - t) ** 2 * pa + 2 * (1 - t) * t * ctrl + t**2 * pb
        roads.append(_road(a, b, pts, width, config.sidewalk_width, kind))
    for a, b in diag_edges:
        roads.append(
            _road(a, b, np.array([nodes_xy[a], nodes_xy[b]]), config.road_width, config.sidewalk_width, "minor")
        )

    # Dead ends: outward stubs from ring nodes, ending in a turning circle.
    nodes = [Node(_r3(p[0]), _r3(p[1]), "junction") for p in nodes_xy]
    turn_r = config.road_width / 2 + 2.0
    stub_len = config.border - turn_r - config.sidewalk_width - 3.0
    cands = []
    for (i, j), n in sorted(idx.items()):
        for cond, d in ((i == 0, (-1, 0)), (i == nx - 1, (1, 0)), (j == 0, (0, -1)), (j == ny - 1, (0, 1))):
            corner = (i in (0, nx - 1)) and (j in (0, ny - 1))
            if cond and (not corner or nx * ny <= 4):
                cands.append((n, np.array(d, dtype=float)))
    if stub_len >= 6.0 and cands:
        picked: list[int] = []
        for k in rng.permutation(len(cands)):
            if len(picked) >= config.dead_end_count:
                break
            n, d = cands[k]
            if n in picked:
                continue
            picked.append(n)
            end = nodes_xy[n] + d * stub_len
            nodes.append(Node(_r3(end[0]), _r3(end[1]), "dead_end", _r3(turn_r)))
            roads.append(
                _road(
                    n,
                    len(nodes) - 1,
                    np.array([nodes_xy[n], end]),
                    config.road_width,
                    config.sidewalk_width,
                    "dead_end",
                )
            )
    return tuple(nodes), tuple(roads)


def _road(a: int, b: int, pts: np.ndarray, width: float, sw: float, kind: str) -> Road:
    return Road(a, b, tuple((_r3(x), _r3(y)) for x, y in pts), _r3(width), _r3(sw), kind)
