"""Keep freed heap memory mapped in the testbed's processes (glibc's ``M_TOP_PAD``).

glibc hands the top of its heap back to the kernel whenever more than ``M_TRIM_THRESHOLD``
(128 KiB, growing with the largest freed block) lies free there, and maps blocks above
``M_MMAP_THRESHOLD`` afresh for each allocation. Code that allocates and frees arrays of
megabytes in a loop (a segmenter's logits at the label size, particle clouds times actions)
then touches new pages on every pass, and each first touch is a page fault: on the project's
virtual machines, where a fault is dear, they were the larger part of labelling a session
(``benchmarks/bench_segment.py --malloc`` measures the frame rate and the faults both ways).

:func:`keep_freed_memory` sets ``M_TOP_PAD``, the free space glibc keeps at the heap's top when
it trims: up to that much freed memory stays mapped and is reused without faults. Unlike
``M_TRIM_THRESHOLD`` or ``M_MMAP_THRESHOLD`` it leaves glibc's adaptive thresholds on. It also
exports ``MALLOC_TOP_PAD_``, so that worker processes started afterwards begin with it. A
setting the user made (any ``MALLOC_*`` tunable in the environment) is left alone, as is any C
library but glibc. The cost is resident memory: up to the pad more per process, on top of what
the process has freed.
"""

from __future__ import annotations

import ctypes
import os
import platform

__all__ = ["TOP_PAD_BYTES", "ENV_VAR", "keep_freed_memory"]

#: Free memory kept mapped at the heap's top, bytes.
TOP_PAD_BYTES = 256 << 20
#: The environment variable glibc reads at a process's start-up for the same setting.
ENV_VAR = "MALLOC_TOP_PAD_"
_M_TOP_PAD = -2  # <malloc.h>
_USER_TUNABLES = ("MALLOC_TOP_PAD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "GLIBC_TUNABLES")


def keep_freed_memory(top_pad: int = TOP_PAD_BYTES) -> bool:
    """Set glibc's ``M_TOP_PAD`` to ``top_pad`` bytes here and in processes started later.

    Returns:
        Whether this call set it: False on a C library other than glibc, or where the
        environment already holds a malloc tunable (the user's, or a parent process's pad,
        which glibc applied when this process started).
    """
    if top_pad < 0:
        raise ValueError(f"keep_freed_memory: top_pad must be >= 0 bytes, got {top_pad}")
    if any(name in os.environ for name in _USER_TUNABLES) or platform.libc_ver()[0] != "glibc":
        return False
    try:
        ok = ctypes.CDLL("libc.so.6").mallopt(_M_TOP_PAD, ctypes.c_int(int(top_pad)))
    except (OSError, AttributeError):
        return False
    if not ok:
        return False
    os.environ[ENV_VAR] = str(int(top_pad))
    return True
