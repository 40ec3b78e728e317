"""Factor-keyed seeds: every stochastic stage draws from its own child of the root seed.

A factor key is a tuple of names and integers such as ``("layout", "buildings")``
or ``("session", "WI", "drift")``. It becomes the ``spawn_key`` of a
:class:`numpy.random.SeedSequence` under the root seed (a name through CRC-32 of
its UTF-8 bytes, an integer as itself), so the seed of one factor never depends
on which other factors exist or how much they draw.

Example:
    >>> a = factor_rng(0, "layout").integers(1 << 30)
    >>> bool(a == factor_rng(0, "layout").integers(1 << 30)), bool(a == factor_rng(0, "season").integers(1 << 30))
    (True, False)
    >>> derive_seed(0, "episodes", "WI-SP", bits=32) == int(factor_seed(0, "episodes", "WI-SP").generate_state(1)[0])
    True
"""

from __future__ import annotations

import zlib
from typing import Literal

import numpy as np

__all__ = ["factor_key", "factor_seed", "factor_rng", "derive_seed"]


def factor_key(keys: tuple) -> tuple[int, ...]:
    """The ``spawn_key`` of factor ``keys``: CRC-32 of each name, integers as they are.

    Raises:
        TypeError: a key that is neither a str nor an integer.
    """
    out = []
    for k in keys:
        if isinstance(k, str):
            out.append(zlib.crc32(k.encode()))
        elif isinstance(k, (int, np.integer)):
            out.append(int(k))
        else:
            raise TypeError(f"seed factor key: expected str or int, got {type(k).__name__} {k!r}")
    return tuple(out)


def factor_seed(root: int, *keys: str | int) -> np.random.SeedSequence:
    """The SeedSequence of factor ``keys`` under the non-negative integer ``root``.

    Raises:
        ValueError: ``root`` is negative.
        TypeError: ``root`` is not an integer, or a key is neither a str nor an integer.
    """
    if isinstance(root, bool) or not isinstance(root, (int, np.integer)):
        raise TypeError(f"root seed: expected a non-negative integer, got {root!r}")
    if int(root) < 0:
        raise ValueError(f"root seed: expected a non-negative integer, got {root!r}")
    return np.random.SeedSequence(entropy=int(root), spawn_key=factor_key(keys))


def factor_rng(root: int, *keys: str | int) -> np.random.Generator:
    """A fresh Generator for factor ``keys`` under ``root``."""
    return np.random.default_rng(factor_seed(root, *keys))


def derive_seed(root: int, *keys: str | int, bits: Literal[32, 63] = 63) -> int:
    """An integer seed for factor ``keys``, to store in a spec or results and reseed from later.

    Both widths come from the same :func:`factor_seed` state words ``w0, w1``
    (uint32): ``bits=32`` gives ``w0``; ``bits=63`` gives ``(w0 << 31) ^ w1``. The
    two widths exist because stored specs (worlds: 63) and results (experiments: 32)
    already hold them; new code should pick one and keep it.
    """
    if bits == 32:
        return int(factor_seed(root, *keys).generate_state(1, np.uint32)[0])
    if bits == 63:
        hi, lo = factor_seed(root, *keys).generate_state(2, np.uint32)
        return (int(hi) << 31) ^ int(lo)
    raise ValueError(f"derive_seed: bits must be 32 or 63, got {bits!r}")
