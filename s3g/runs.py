"""4-connected regions of equal category, found on horizontal pixel runs.

A *run* is a maximal horizontal segment of one row holding one trainId. Two runs
of the same category are 4-connected when they are neighbours in one row or
overlap in adjacent rows, so the regions (4-connected components of equal
category) are the connected components of a graph on runs. Areas, centroids,
first pixels and region adjacency (with shared-boundary lengths) all follow from
per-run sums, without ever building a per-pixel label image.

Finding vertically overlapping run pairs: if runs ``a`` (row y) and ``b`` (row
y+1) overlap, the overlap starts at ``max(x0_a, x0_b)``, a column where one of
them starts. So looking straight down from every run start and straight up from
every run start finds every overlapping pair; a pair whose runs start in the
same column is found from both sides and kept once.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from s3g.labels import TRAIN_ID_TO_CATEGORY, VOID, check_train_id_values

__all__ = ["Regions", "label_regions", "absorb_small"]

_CAT_LUT = np.full(256, VOID, dtype=np.uint8)
for _tid, _cat in TRAIN_ID_TO_CATEGORY.items():
    _CAT_LUT[_tid] = _cat


@dataclass(frozen=True, eq=False)
class Regions:
    """Regions of a label image (void regions included), with their adjacency.

    Shapes:
        - category: (K,) uint8, 0..6 or 255 (void)
        - area: (K,) int64, pixels
        - sum_x, sum_y: (K,) float64, sums of pixel column / row indices (exact integers)
        - first: (K,) int64, row-major index of the region's first pixel
        - pairs: (2, P) int64, region pairs that share at least one 4-neighbouring
          pixel pair; unordered, possibly repeated
        - pair_len: (P,) int64, number of 4-neighbouring pixel pairs behind each
          entry of ``pairs``; summed over repeats it is the shared boundary length
    """

    category: np.ndarray
    area: np.ndarray
    sum_x: np.ndarray
    sum_y: np.ndarray
    first: np.ndarray
    pairs: np.ndarray
    pair_len: np.ndarray


def label_regions(train_ids: np.ndarray) -> Regions:
    """Regions of an (H, W) uint8 trainId image, H, W > 0; not modified.

    Raises:
        LabelError: a value that is not a trainId (checked on the run values,
            which hold every value of the image, at a fraction of a pixel pass).
    """
    h, w = train_ids.shape
    flat = np.ascontiguousarray(train_ids).ravel()
    n = flat.size
    change = np.empty(n, dtype=bool)
    change[0] = True
    np.not_equal(flat[1:], flat[:-1], out=change[1:])
    change[::w] = True  # runs never cross rows
    starts = np.flatnonzero(change)
    num_runs = starts.size
    length = np.diff(starts, append=n)
    y = starts // w
    x0 = starts - y * w
    tid = flat[starts]
    check_train_id_values(tid)
    cat = _CAT_LUT[tid]

    # Neighbours in a row: consecutive runs of the same row.
    k = np.flatnonzero(y[1:] == y[:-1])
    h_a, h_b = k, k + 1
    # Vertical overlaps: look down from run starts of rows 0..H-2, up from rows 1..H-1.
    down = np.flatnonzero(y < h - 1)
    below = np.searchsorted(starts, starts[down] + w, side="right") - 1
    up = np.flatnonzero(y > 0)
    above = np.searchsorted(starts, starts[up] - w, side="right") - 1
    fresh = starts[above] != starts[up] - w  # same-column starts were found looking down
    v_a = np.concatenate([down, above[fresh]])
    v_b = np.concatenate([below, up[fresh]])
    v_len = np.minimum(x0[v_a] + length[v_a], x0[v_b] + length[v_b]) - np.maximum(x0[v_a], x0[v_b])

    a = np.concatenate([h_a, v_a])
    b = np.concatenate([h_b, v_b])
    pair_len = np.concatenate([np.ones(h_a.size, dtype=np.int64), v_len])
    same = cat[a] == cat[b]
    links = coo_matrix((np.ones(int(same.sum()), dtype=np.int8), (a[same], b[same])), shape=(num_runs, num_runs))
    num_regions, region = connected_components(links, directed=False)

    area = np.bincount(region, weights=length, minlength=num_regions).astype(np.int64)
    sum_x = np.bincount(region, weights=length * (2 * x0 + length - 1) // 2, minlength=num_regions)
    sum_y = np.bincount(region, weights=length * y, minlength=num_regions)
    first_run = np.full(num_regions, num_runs, dtype=np.int64)
    np.minimum.at(first_run, region, np.arange(num_runs))
    diff = ~same
    return Regions(
        category=cat[first_run],
        area=area,
        sum_x=sum_x,
        sum_y=sum_y,
        first=starts[first_run].astype(np.int64),
        pairs=np.stack([region[a[diff]], region[b[diff]]]).astype(np.int64),
        pair_len=pair_len[diff].astype(np.int64),
    )


def absorb_small(regions: Regions, keep: np.ndarray, threshold: float) -> Regions:
    """Merge each kept region with area < ``threshold`` into a 4-adjacent kept region.

    Regions not in ``keep`` (void, noise) are void here: they neither absorb nor
    count as boundary. Small regions are processed smallest first (ties: lower
    first-pixel index first), each by its area at that moment. A small region goes
    into the neighbour with which it shares the longest boundary (ties: larger
    neighbour area, then lower first-pixel index) and takes that neighbour's
    category. Its other neighbours of that same category now touch the merged
    region and fuse with it too, so the result is again the set of 4-connected
    components of equal category of the relabelled image. A small region with no
    kept neighbour becomes void. A merged region still below ``threshold`` is
    queued again.

    Args:
        regions: output of :func:`label_regions`.
        keep: (K,) bool, regions surviving noise removal.
        threshold: area in pixels (already scaled).

    Returns:
        The surviving regions, all non-void and at least ``threshold`` in area
        unless they had nothing to merge with and were large enough.
    """
    area = regions.area.astype(np.int64).tolist()
    sum_x = regions.sum_x.tolist()
    sum_y = regions.sum_y.tolist()
    first = regions.first.tolist()
    category = regions.category.tolist()
    alive = keep.astype(bool).tolist()
    nbr: dict[int, dict[int, int]] = {int(r): {} for r in np.flatnonzero(keep)}
    a, b = regions.pairs
    ok = keep[a] & keep[b] & (a != b)
    lo, hi = np.minimum(a[ok], b[ok]), np.maximum(a[ok], b[ok])
    packed, inverse = np.unique(lo * len(area) + hi, return_inverse=True)
    total = np.bincount(inverse.ravel(), weights=regions.pair_len[ok], minlength=packed.size)
    for key, ln in zip(packed.tolist(), total.astype(np.int64).tolist(), strict=True):
        p, q = divmod(key, len(area))
        nbr[p][q] = ln
        nbr[q][p] = ln

    def fuse(dst: int, src: int) -> None:
        area[dst] += area[src]
        sum_x[dst] += sum_x[src]
        sum_y[dst] += sum_y[src]
        first[dst] = min(first[dst], first[src])
        for m, ln in nbr.pop(src).items():
            del nbr[m][src]
            if m != dst:
                nbr[dst][m] = nbr[dst].get(m, 0) + ln
                nbr[m][dst] = nbr[m].get(dst, 0) + ln
        alive[src] = False

    heap = [(area[r], first[r], r) for r in nbr if area[r] < threshold]
    heapq.heapify(heap)
    while heap:
        ar, _, r = heapq.heappop(heap)
        if not alive[r] or ar != area[r]:
            continue  # stale entry: absorbed, or grew and was queued again
        if not nbr[r]:
            for m in list(nbr.pop(r)):
                del nbr[m][r]
            alive[r] = False
            continue
        dst = max(nbr[r], key=lambda m: (nbr[r][m], area[m], -first[m]))
        same = [m for m in nbr[r] if m != dst and category[m] == category[dst]]
        fuse(dst, r)
        for m in same:
            fuse(dst, m)
        if area[dst] < threshold:
            heapq.heappush(heap, (area[dst], first[dst], dst))

    live = np.flatnonzero(np.array(alive, dtype=bool))
    pa = [(p, q, ln) for p in live.tolist() for q, ln in nbr[p].items() if p < q]
    pairs = np.array([[p for p, _, _ in pa], [q for _, q, _ in pa]], dtype=np.int64).reshape(2, -1)
    # Re-index the live regions 0..L-1.
    index = np.full(len(area), -1, dtype=np.int64)
    index[live] = np.arange(live.size)
    return Regions(
        category=np.asarray(category, dtype=np.uint8)[live],
        area=np.asarray(area, dtype=np.int64)[live],
        sum_x=np.asarray(sum_x, dtype=np.float64)[live],
        sum_y=np.asarray(sum_y, dtype=np.float64)[live],
        first=np.asarray(first, dtype=np.int64)[live],
        pairs=index[pairs],
        pair_len=np.array([ln for _, _, ln in pa], dtype=np.int64),
    )
