"""Reciprocal-rank (RR) vectors: the common currency of the filter and the planner.

``RR[c] = 1 / rank(c)`` where rank 1 is the highest-scoring class. Ties are
broken by class index (lower index ranks first), so the result is deterministic.

Example:
    >>> import numpy as np
    >>> reciprocal_rank(np.array([0.1, 0.7, 0.2])).tolist()
    [0.3333333432674408, 1.0, 0.5]
"""

from __future__ import annotations

import numpy as np

__all__ = ["reciprocal_rank"]


def reciprocal_rank(scores: np.ndarray) -> np.ndarray:
    """RR vector(s) of class scores (higher = more likely).

    Args:
        scores: (C,) or (B, C) float scores or probabilities.

    Returns:
        Same shape, float32, values in {1, 1/2, ..., 1/C}.
    """
    scores = np.asarray(scores)
    if scores.ndim not in (1, 2):
        raise ValueError(f"reciprocal_rank: expected (C,) or (B, C) scores, got shape {scores.shape}")
    order = np.argsort(-scores, axis=-1, kind="stable")
    ranks = np.empty_like(order)
    idx = np.arange(1, scores.shape[-1] + 1)
    if order.ndim == 1:  # one view per filter step: a scatter, without put_along_axis's index grids
        ranks[order] = idx
    else:
        np.put_along_axis(ranks, order, np.broadcast_to(idx, order.shape), axis=-1)
    return (1.0 / ranks).astype(np.float32)
