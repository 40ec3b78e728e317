"""Checks shared by the loaders of model and cache files: unknown fields and non-finite numbers.

A file that a newer or foreign writer produced, or that someone edited, must fail at
load with an error naming the file and the field, not be half-understood.

Example:
    >>> loads_finite('{"a": 1.5}')
    {'a': 1.5}
    >>> loads_finite('{"a": NaN}')
    Traceback (most recent call last):
    ...
    ValueError: non-finite number NaN
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from s3g.errors import ModelError

__all__ = ["loads_finite", "reject_unknown", "reject_non_finite"]


def _no_constant(name: str) -> float:
    raise ValueError(f"non-finite number {name}")


def _finite_float(text: str) -> float:
    v = float(text)
    if not np.isfinite(v):  # a literal too large for a float (1e999) parses as infinity
        raise ValueError(f"non-finite number {text}")
    return v


def loads_finite(text: str) -> Any:
    """``json.loads`` that refuses NaN, Infinity and numbers that overflow to infinity.

    Raises:
        ValueError: (``json.JSONDecodeError`` for bad syntax) the text is not finite JSON.
    """
    return json.loads(text, parse_constant=_no_constant, parse_float=_finite_float)


def reject_unknown(
    keys: Iterable[str], known: Iterable[str], path: str | Path, prefix: str = "", error: type = ModelError
) -> None:
    """Raise ``error`` naming ``path`` and the first key (sorted) of ``keys`` not in ``known``."""
    unknown = sorted(set(keys) - set(known))
    if unknown:
        raise error(f"{path}: {prefix}{unknown[0]}: unknown field")


def reject_non_finite(arrays: Mapping[str, Any], path: str | Path, error: type = ModelError, what: str = "") -> None:
    """Raise ``error`` naming ``path`` and the first float array (numpy or torch) holding NaN or infinity.

    Args:
        arrays: name -> numpy array or torch tensor; integer arrays are skipped.
        path: the file, for the message.
        error: the exception class.
        what: appended to the message (what the user should do).
    """
    for name, a in arrays.items():
        if hasattr(a, "is_floating_point"):  # a torch tensor; torch itself is not imported here
            bad = (a.is_floating_point() or a.is_complex()) and not bool(a.isfinite().all())
        else:
            a = np.asarray(a)
            bad = a.dtype.kind in "fc" and not bool(np.isfinite(a).all())
        if bad:
            raise error(f"{path}: {name}: NaN or infinite values{what}")
