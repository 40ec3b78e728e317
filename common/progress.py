"""The one progress bar helper: tqdm, sparse when stderr is not a terminal, silent when quiet.

Every bar of the project is made by :func:`progress_bar`. On a terminal it is a
normal tqdm bar; when stderr is a file or a pipe (a log, CI) it prints one line
every :data:`LOG_INTERVAL_S` seconds at most; after :func:`set_quiet` (``s3g --quiet``)
it prints nothing.

Example:
    >>> set_quiet(True); list(progress_bar(range(3))); set_quiet(False)
    [0, 1, 2]
"""

from __future__ import annotations

import sys

from tqdm import tqdm

__all__ = ["progress_bar", "set_quiet", "is_quiet", "LOG_INTERVAL_S"]

LOG_INTERVAL_S = 5.0  #: seconds between updates when stderr is not a terminal
_QUIET = [False]


def set_quiet(quiet: bool) -> None:
    """Silence (True) or restore (False) every progress bar of this process."""
    _QUIET[0] = bool(quiet)


def is_quiet() -> bool:
    """Whether :func:`set_quiet` silenced the bars."""
    return _QUIET[0]


def progress_bar(iterable=None, *, disable: bool = False, **kwargs) -> tqdm:
    """A tqdm bar on stderr; arguments as tqdm's. Disabled when ``disable`` or quiet."""
    file = kwargs.pop("file", sys.stderr)
    tty = bool(getattr(file, "isatty", lambda: False)())
    if not tty:
        kwargs.setdefault("mininterval", LOG_INTERVAL_S)
        kwargs.setdefault("maxinterval", max(LOG_INTERVAL_S, kwargs["mininterval"]))
        kwargs.pop("dynamic_ncols", None)
        kwargs.setdefault("ncols", 100)
    return tqdm(iterable, disable=bool(disable) or is_quiet(), file=file, **kwargs)
