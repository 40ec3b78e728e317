"""Config value coercion: a TOML/JSON value to the type of an ``ExperimentConfig`` field."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["ConfigError", "coerce_value"]


class ConfigError(ValueError):
    """A config file or value is invalid; the message names the file, field and value."""


def coerce_value(key: str, val: Any, typ: Any, source: str) -> Any:
    """``val`` as the field type ``typ`` (the annotation text), for config field ``key`` of ``source``.

    Raises:
        ConfigError: ``val`` does not fit the type, or the type is not loadable from a config.
    """
    typ = str(typ)
    if typ.endswith(" | None"):
        if val is None:
            return None
        typ = typ[: -len(" | None")]
    try:
        if typ == "bool":
            if not isinstance(val, bool):
                raise TypeError
            return val
        if typ == "int":
            if isinstance(val, bool) or not float(val).is_integer():
                raise TypeError
            return int(val)
        if typ == "float":
            if isinstance(val, bool) or not math.isfinite(float(val)):
                raise TypeError
            return float(val)
        if typ == "str":
            if not isinstance(val, str):
                raise TypeError
            return val
        if typ == "tuple[int, int]":
            out = tuple(coerce_value(key, v, "int", source) for v in val)
            if len(out) != 2:
                raise TypeError
            return out
        if typ == "tuple[int, ...]":
            return tuple(coerce_value(key, v, "int", source) for v in ([val] if isinstance(val, int) else val))
        if typ == "tuple[str, ...]":
            if isinstance(val, str):
                val = [v for v in val.split(",") if v]
            return tuple(str(v) for v in val)
        if typ == "tuple[tuple[str, str], ...]":
            out = tuple(tuple(str(x) for x in p) for p in val)
            if any(len(p) != 2 for p in out):
                raise TypeError
            return out
    except (TypeError, ValueError, ConfigError):
        raise ConfigError(f"{source}: {key}: expects {typ}, got {val!r}") from None
    raise ConfigError(f"{source}: {key}: field type {typ} is not loadable from a config")
