"""Spawn-picklable workers for the default env's build-lock test (a uniquely named module)."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

__all__ = ["race_default_tables"]


def _fake_build(spec, cache: Path, map_session: str, test_session: str, progress: bool) -> Path:
    """A fast stand-in for the real build: counts its calls in ``cache/../calls`` and writes tiny tables."""
    from common.files import atomic_open

    with open(cache.parent / "calls", "a") as fh:  # one line per build, from any process
        fh.write(f"{os.getpid()}\n")
    time.sleep(0.5)  # long enough that the other worker arrives while this one builds
    tables = cache / "tables" / f"{map_session}-{test_session}.npz"
    s = np.arange(20.0)
    with atomic_open(tables) as fh:
        np.savez(
            fh,
            s=s,
            place=(s // 5).astype(np.int64),
            scores=np.eye(4, dtype=np.float32)[(s // 5).astype(int)],
            route_s=s,
            route_place=(s // 5).astype(np.int64),
            num_classes=np.int64(4),
        )
    return tables


def race_default_tables(cache: str, barrier, out: str) -> None:
    """Wait for the other worker at ``barrier``, then ask for the default tables; write their place count."""
    from experiments.run import default_env

    default_env._build_tables = _fake_build  # spawn: each child patches its own module
    barrier.wait()
    table, route = default_env.default_tables(
        "EX", "WI", spec=default_env.DefaultSpec(sessions=("EX", "WI")), cache_dir=cache, progress=False
    )
    Path(out).write_text(f"{route.num_classes} {len(table.along_m)}\n")
