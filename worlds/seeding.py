"""Root-seed validation for :mod:`worlds`; factor seeds themselves come from :mod:`common.seeds`.

Example:
    >>> check_seed(3)
    3
"""

from __future__ import annotations

import numpy as np

from worlds.errors import WorldError

__all__ = ["check_seed"]


def check_seed(seed: object, field: str = "seed") -> int:
    """Return ``seed`` as an int if it is a non-negative integer, else raise WorldError."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or int(seed) < 0:
        raise WorldError(f"{field}: expected a non-negative integer, got {seed!r}")
    return int(seed)
