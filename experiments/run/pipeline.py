"""Stage runner: on-disk caching keyed by config hash, and the progress display.

Each stage of an experiment (world, render, graphs, models, score tables, planners,
evaluation) stores its output under ``CACHE/<stage>/<key>/`` where ``key`` hashes
every setting the stage depends on (see :meth:`ExperimentConfig.stage_key`). A
finished entry holds a ``.complete`` marker written last; an entry without it is
unfinished and is rebuilt (or, for resumable stages such as rendering, resumed).

Atomic stages build into a temporary sibling folder that is renamed into place
only when complete, so a killed run never leaves a half entry that looks done.
``fresh=True`` ignores and replaces existing entries.

Example:
    >>> import tempfile, pathlib
    >>> tmp = tempfile.TemporaryDirectory()
    >>> p = Pipeline(pathlib.Path(tmp.name), progress=False)
    >>> d = p.stage("demo", "k1", lambda out: (out / "x.txt").write_text("hi"))
    >>> (d / "x.txt").read_text(), p.stage("demo", "k1", lambda out: 1 / 0) == d
    ('hi', True)
    >>> tmp.cleanup()
"""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any, TypeVar

from common.files import atomic_dir, atomic_write_json
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet

__all__ = ["Pipeline"]

T = TypeVar("T")
_MARKER = ".complete"


class Pipeline:
    """Runs named stages with an on-disk cache and reports progress on stderr.

    Args:
        cache_root: folder holding every stage's entries.
        fresh: ignore (and replace) cached entries.
        progress: show stage headers and tqdm bars on stderr.
        total_stages: number of stage headers expected, for the ``[k/n]`` display.

    Attributes:
        timings: stage name -> seconds spent (0 for a cache hit), wall clock.
        cache_hits: stage names served from the cache.
    """

    def __init__(self, cache_root: str | Path, *, fresh: bool = False, progress: bool = True, total_stages: int = 0):
        self.cache_root = Path(cache_root)
        self.fresh = fresh
        self.progress = progress
        self.total_stages = total_stages
        self.timings: dict[str, float] = {}
        self.cache_hits: list[str] = []
        self._n = 0
        self._t0 = time.perf_counter()

    # ----------------------------------------------------------------- display
    def header(self, name: str, detail: str = "") -> None:
        """Print ``[k/n] name: detail`` and the elapsed time so far."""
        self._n += 1
        if self.progress:
            total = f"/{self.total_stages}" if self.total_stages else ""
            el = time.perf_counter() - self._t0
            print(
                f"[{self._n}{total}] {name}{': ' + detail if detail else ''}  (elapsed {el:.0f} s)",
                file=sys.stderr,
                flush=True,
            )

    def bar(self, items: Iterable[T], desc: str, total: int | None = None, unit: str = "it") -> Iterator[T]:
        """Iterate with a tqdm bar (rate and ETA) when progress is on."""
        return iter(
            tqdm(
                items,
                desc=desc,
                total=total,
                unit=unit,
                disable=not self.progress,
                file=sys.stderr,
                leave=False,
                dynamic_ncols=True,
            )
        )

    # ------------------------------------------------------------------ caching
    def entry(self, stage: str, key: str) -> Path:
        """Folder of one cache entry (may not exist yet)."""
        return self.cache_root / stage / key

    def is_cached(self, stage: str, key: str) -> bool:
        """Whether a complete entry exists and ``fresh`` is off."""
        return not self.fresh and (self.entry(stage, key) / _MARKER).is_file()

    def stage(
        self,
        stage: str,
        key: str,
        build: Callable[[Path], Any],
        *,
        atomic: bool = True,
        meta: dict | None = None,
    ) -> Path:
        """Return the entry folder for ``(stage, key)``, building it when needed.

        Args:
            stage: stage name (a folder under the cache root).
            key: hash of the stage's inputs.
            build: called with the folder to fill. For ``atomic`` stages it is a
                temporary folder renamed into place afterwards; otherwise it is
                the final folder (for builders that resume their own partial work).
            atomic: see ``build``.
            meta: JSON-ready description stored in the marker (for humans).
        """
        final = self.entry(stage, key)
        label = f"{stage}/{key}"
        if self.is_cached(stage, key):
            self.cache_hits.append(label)
            self.timings.setdefault(stage, 0.0)
            return final
        t = time.perf_counter()
        if self.fresh and final.exists():
            shutil.rmtree(final)
        if atomic:  # replaces an unfinished entry from a killed run
            atomic_dir(final, build, lambda tmp: _write_marker(tmp, meta))
        else:
            final.mkdir(parents=True, exist_ok=True)
            build(final)
            _write_marker(final, meta)
        self.timings[stage] = self.timings.get(stage, 0.0) + time.perf_counter() - t
        return final

    def add_time(self, stage: str, seconds: float) -> None:
        """Account work done for ``stage`` outside :meth:`stage` (e.g. in worker processes)."""
        self.timings[stage] = self.timings.get(stage, 0.0) + seconds

    def elapsed(self) -> float:
        """Seconds since this pipeline was created."""
        return time.perf_counter() - self._t0


def _write_marker(folder: Path, meta: dict | None) -> None:
    atomic_write_json(folder / _MARKER, {"meta": meta or {}})
