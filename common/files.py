"""Atomic file and folder writes: a killed run leaves the old file or the new one, never half.

Every write goes to a temporary sibling named ``.<name>.<random>.tmp`` in the
target's folder, is flushed and ``fsync``-ed (unless the caller passes ``fsync=False``),
then renamed over the target with ``os.replace``. On any exception the temporary file is removed and the target is
left as it was. New files get the usual permissions (``0o666`` less the umask,
0644 under umask 022), as :func:`open` would give them.

Example:
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory()
    >>> p = pathlib.Path(tmp.name) / "a" / "x.json"
    >>> _ = atomic_write_json(p, {"b": 1, "a": [1.5]})
    >>> p.read_text()
    '{\\n  "a": [\\n    1.5\\n  ],\\n  "b": 1\\n}\\n'
    >>> tmp.cleanup()
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

__all__ = [
    "TMP_SUFFIX",
    "atomic_open",
    "atomic_write_bytes",
    "atomic_write_text",
    "atomic_write_json",
    "atomic_dir",
    "is_temp_name",
    "sweep_temp_files",
]

TMP_SUFFIX = ".tmp"


def is_temp_name(name: str) -> bool:
    """Whether ``name`` is a temporary name made by this module (``.<name>.<random>.tmp``)."""
    return name.startswith(".") and name.endswith(TMP_SUFFIX) and name.count(".") >= 3


def _named_error(err: OSError, path: Path, what: str) -> OSError:
    """``err`` again (same subclass via errno) with a message that names ``path``."""
    msg = f"{what} {path}: {err.strerror or err}"
    return OSError(err.errno, msg) if err.errno is not None else OSError(msg)


def _make_temp(final: Path, make: Callable[[Path], Any]) -> tuple[Path, Any]:
    """Create a fresh temporary sibling of ``final`` with ``make`` (which must fail if it exists)."""
    while True:
        tmp = final.with_name(f".{final.name}.{secrets.token_hex(4)}{TMP_SUFFIX}")
        try:
            return tmp, make(tmp)
        except FileExistsError:  # a name clash with another writer: draw again
            continue


@contextlib.contextmanager
def atomic_open(path: str | Path, *, fsync: bool = True) -> Iterator[IO[bytes]]:
    """A binary file handle whose content replaces ``path`` when the ``with`` block ends cleanly.

    Missing parent folders are created. For writers that stream (``np.savez``).

    Args:
        path: the target file.
        fsync: flush the data to the device before the rename. The rename alone
            already makes the write atomic for a killed process; ``fsync`` adds
            durability across a power loss. Rendered frames pass False: they are
            many, small, and checked on resume, so a lost one is re-rendered.

    Raises:
        OSError: the folder cannot be created or written, or the rename fails; the
            message names ``path`` (the subclass, e.g. PermissionError, is kept).
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
        tmp, fd = _make_temp(path, lambda p: os.open(p, flags, 0o666))  # the umask applies, as with open()
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            if fsync:
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as err:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
        raise _named_error(err, path, "atomic write of") from err
    except BaseException:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
        raise


def atomic_write_bytes(path: str | Path, data: bytes, *, fsync: bool = True) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_open`); returns the path."""
    with atomic_open(path, fsync=fsync) as fh:
        fh.write(data)
    return Path(path)


def atomic_write_text(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically in ``encoding``; returns the path."""
    return atomic_write_bytes(path, text.encode(encoding))


def atomic_write_json(path: str | Path, obj: Any) -> Path:
    """Atomic, canonical JSON: sorted keys, 2-space indent, trailing newline, no NaN; returns the path.

    Raises:
        ValueError: ``obj`` holds NaN or infinity.
    """
    return atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True, allow_nan=False) + "\n")


def atomic_dir(final: str | Path, build: Callable[[Path], Any], finish: Callable[[Path], Any] | None = None) -> Path:
    """Build a folder in a temporary sibling, then rename it over ``final``; returns ``final``.

    Args:
        final: the folder to produce; an existing one (e.g. unfinished) is replaced.
        build: called with the empty temporary folder to fill.
        finish: called with the filled folder last, e.g. to write a completion marker.

    Raises:
        OSError: the folder cannot be made or renamed, naming ``final``. Whatever
            ``build`` raises propagates; the temporary folder is removed either way.
    """
    final = Path(final)
    tmp = None
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        tmp, _ = _make_temp(final, lambda p: os.mkdir(p, 0o777))
        build(tmp)
        if finish is not None:
            finish(tmp)
        if final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)
    except OSError as err:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        raise _named_error(err, final, "atomic build of folder") from err
    except BaseException:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final


def sweep_temp_files(folder: str | Path) -> int:
    """Delete temporary files left under ``folder`` by killed writers; returns how many."""
    n = 0
    if Path(folder).is_dir():
        for p in Path(folder).rglob(f".*{TMP_SUFFIX}"):
            if p.is_file() and is_temp_name(p.name):
                p.unlink(missing_ok=True)
                n += 1
    return n
