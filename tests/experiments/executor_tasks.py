"""Picklable task functions for the executor tests (a uniquely named module, so workers can import it)."""

from __future__ import annotations

import hashlib
import os
import signal
from pathlib import Path


def digest(task: int) -> str:
    """A deterministic, order-independent result: SHA-256 of the task's decimal text."""
    return hashlib.sha256(str(task).encode()).hexdigest()


def fail_on_three(task: int) -> int:
    """Raises a ValueError naming the task for task 3; the identity otherwise."""
    if task == 3:
        raise ValueError(f"task {task}: refused")
    return task


def count_then_fail(task: tuple[str, int]) -> int:
    """Appends one line per attempt to ``folder/attempts``, then raises on task 0."""
    folder, i = task
    with open(Path(folder) / f"attempts-{i}", "a") as fh:
        fh.write("x\n")
    if i == 0:
        raise ValueError("task 0: refused")
    return i


def die_once(task: tuple[str, int, bool]) -> tuple[int, int]:
    """Kills its own process (SIGKILL) on the first attempt of a marked task; returns (task, pid) after.

    ``task`` is ``(folder, index, kill)``; the marker file ``folder/killed-<index>`` records the first attempt.
    """
    folder, i, kill = task
    marker = Path(folder) / f"killed-{i}"
    if kill and not marker.exists():
        # Written whole or not at all: when one worker dies the pool kills the others, and a
        # kill between open() and write() would leave an empty marker for the rerun to find.
        part = marker.with_name(f"{marker.name}.{os.getpid()}.part")
        part.write_text(str(os.getpid()))
        os.replace(part, marker)
        os.kill(os.getpid(), signal.SIGKILL)
    return i, os.getpid()


def always_die(task: int) -> int:
    """Kills its own process every time."""
    os.kill(os.getpid(), signal.SIGKILL)
    return task


def environ(keys: tuple[str, ...]) -> dict[str, str | None]:
    """The worker's values of the environment variables ``keys``."""
    return {k: os.environ.get(k) for k in keys}
