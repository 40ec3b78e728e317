"""The one place that imports pybullet, with its start-up banner silenced.

pybullet's C extension prints ``pybullet build time: ...`` on import, straight to
file descriptor 1 (so ``sys.stdout`` redirection does not catch it). Every error
of ``s3g render`` would then read as two lines, and every worker adds one more.
Here the import runs with fds 1 and 2 pointed at ``/dev/null``; set
``S3G_VERBOSE=1`` (or pass ``s3g --verbose``) to let it through.

Example:
    >>> from render.bullet import pb
    >>> callable(pb.connect)
    True
"""

from __future__ import annotations

import os
import sys

__all__ = ["pb", "verbose", "VERBOSE_ENV"]

#: Environment variable that lets third-party start-up output through ("1" = verbose).
VERBOSE_ENV = "S3G_VERBOSE"


def verbose() -> bool:
    """Whether the user asked for third-party output (``S3G_VERBOSE`` set and not 0)."""
    return os.environ.get(VERBOSE_ENV, "") not in ("", "0")


def _import_quietly():
    if verbose() or "pybullet" in sys.modules:
        import pybullet

        return pybullet
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        import pybullet
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)
    return pybullet


pb = _import_quietly()
