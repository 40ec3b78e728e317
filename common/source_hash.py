"""One hash of modules' source text, for cache keys: edited code never reuses stale entries.

Example:
    >>> import json
    >>> source_digest(json) == source_digest("json") != source_digest(json, salt="v2")
    True
"""

from __future__ import annotations

import hashlib
import importlib
import inspect
from types import ModuleType

__all__ = ["source_digest"]


def source_digest(*modules: ModuleType | str, salt: str = "") -> str:
    """16 hex digits of SHA-256 over ``salt`` then each module's source text, in order.

    Args:
        modules: module objects or dotted names (imported when needed).
        salt: text hashed first, e.g. a cache format version.

    A module whose source cannot be read (frozen or compiled only) contributes its
    name instead, so the key still changes when the module list does.
    """
    h = hashlib.sha256(salt.encode())
    for m in modules:
        try:
            mod = importlib.import_module(m) if isinstance(m, str) else m
            h.update(inspect.getsource(mod).encode())
        except (ImportError, OSError, TypeError):
            h.update((m if isinstance(m, str) else m.__name__).encode())
    return h.hexdigest()[:16]
