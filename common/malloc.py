"""Keep freed heap memory mapped in the testbed's processes (glibc's mmap and trim thresholds).

By default glibc maps every block above ``M_MMAP_THRESHOLD`` (128 KiB, raised to the largest
block freed so far) afresh for each allocation, and hands the top of its heap back to the
kernel whenever more than ``M_TRIM_THRESHOLD`` (twice that) lies free there. Code that
allocates and frees arrays of megabytes in a loop (a segmenter's activations and logits,
particle clouds times actions) then touches new pages on every pass, and each first touch is a
page fault. On the project's virtual machines, where a fault is dear, faults were the larger
part of labelling a session (``benchmarks/bench_segment.py --malloc glibc`` measures the frame
rate and the faults per frame without this).

:func:`keep_freed_memory` serves blocks up to :data:`MMAP_THRESHOLD_BYTES` from the heap and
keeps up to :data:`TRIM_THRESHOLD_BYTES` of freed memory mapped at its top, so that such loops
reuse their pages. It also exports glibc's environment variables for both, so that worker
processes started afterwards begin with them. A setting the user made (any ``MALLOC_*``
tunable in the environment, or ``GLIBC_TUNABLES``) is left alone, as is any C library but
glibc. The cost is resident memory: up to the trim threshold more per process, on top of what
the process has freed. (``M_TOP_PAD`` alone is no substitute: setting it also freezes the mmap
threshold at 128 KiB, and torch's training then maps most of its tensors afresh.)
"""

from __future__ import annotations

import ctypes
import os
import platform

__all__ = ["MMAP_THRESHOLD_BYTES", "TRIM_THRESHOLD_BYTES", "ENV_VARS", "keep_freed_memory"]

#: Largest block served from the heap (glibc's documented maximum on 64-bit systems), bytes.
MMAP_THRESHOLD_BYTES = 32 << 20
#: Free memory at the heap's top that stays mapped, bytes.
TRIM_THRESHOLD_BYTES = 512 << 20
#: The environment variables glibc reads at a process's start-up for the same settings.
ENV_VARS = {"MALLOC_MMAP_THRESHOLD_": MMAP_THRESHOLD_BYTES, "MALLOC_TRIM_THRESHOLD_": TRIM_THRESHOLD_BYTES}
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # <malloc.h>
_USER_TUNABLES = ("MALLOC_TOP_PAD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "GLIBC_TUNABLES")


def keep_freed_memory() -> bool:
    """Set glibc's mmap and trim thresholds (see the module docstring) here and in processes started later.

    Call it before the process's first large allocation: blocks mapped before it are unmapped
    when freed, as before.

    Returns:
        Whether this call set them: False on a C library other than glibc, or where the
        environment already holds a malloc tunable (the user's, or a parent process's, which
        glibc applied when this process started).
    """
    if any(name in os.environ for name in _USER_TUNABLES) or platform.libc_ver()[0] != "glibc":
        return False
    try:
        mallopt = ctypes.CDLL("libc.so.6").mallopt
    except (OSError, AttributeError):
        return False
    if not (
        mallopt(_M_MMAP_THRESHOLD, ctypes.c_int(MMAP_THRESHOLD_BYTES))
        and mallopt(_M_TRIM_THRESHOLD, ctypes.c_int(TRIM_THRESHOLD_BYTES))
    ):
        return False
    os.environ.update({name: str(value) for name, value in ENV_VARS.items()})
    return True
