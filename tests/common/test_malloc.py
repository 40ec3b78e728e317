"""common.malloc: glibc's thresholds set here and handed to workers; the user's settings win."""

import os
import platform
import subprocess
import sys

import pytest

from common.malloc import ENV_VARS

glibc = pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc's mallopt")
_TUNABLES = ("MALLOC_TOP_PAD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "GLIBC_TUNABLES")

# Six 3 MiB arrays (below numpy's 4 MiB huge-page hint) made and freed together, 40 times over: with
# glibc's defaults the freed top of the heap (18 MiB, past its trim threshold of twice the largest
# freed block) goes back to the kernel each time and comes back as fresh pages; kept, it is reused.
_CHURN = """
import resource, sys
import numpy as np
from common.malloc import keep_freed_memory
if sys.argv[1] == "kept":
    assert keep_freed_memory()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(40):
    arrays = [np.ones(3 << 17) for _ in range(6)]
    del arrays
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def _clean_env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k not in _TUNABLES}


def _faults(mode: str) -> int:
    run = subprocess.run([sys.executable, "-c", _CHURN, mode], env=_clean_env(), capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return int(run.stdout.split()[-1])


@glibc
def test_freed_arrays_stay_mapped():
    default, kept = _faults("glibc"), _faults("kept")
    # About 39 rounds of 6 x 768 fresh 4 KiB pages with glibc's defaults; kept, the first round's only.
    assert default > 30 * 6 * 768, default
    assert kept < default / 10, (kept, default)


@glibc
def test_workers_inherit_the_settings_and_a_users_setting_wins():
    probe = (
        "import os; from common.malloc import keep_freed_memory; ok = keep_freed_memory(); "
        "import subprocess, sys; "
        "child = subprocess.run([sys.executable, '-c', 'import os; print(os.environ.get(\"MALLOC_MMAP_THRESHOLD_\"), "
        'os.environ.get("MALLOC_TRIM_THRESHOLD_"))\'], capture_output=True, text=True).stdout.split(); '
        "print(ok, *child)"
    )

    def run(extra: dict[str, str]) -> list[str]:
        out = subprocess.run(
            [sys.executable, "-c", probe], env={**_clean_env(), **extra}, capture_output=True, text=True
        )
        assert out.returncode == 0, out.stderr
        return out.stdout.split()

    assert run({}) == ["True", str(ENV_VARS["MALLOC_MMAP_THRESHOLD_"]), str(ENV_VARS["MALLOC_TRIM_THRESHOLD_"])]
    # A user's (or a parent's) tunable: nothing is set, nothing exported.
    assert run({"MALLOC_TRIM_THRESHOLD_": "65536"}) == ["False", "None", "65536"]
    assert run({"GLIBC_TUNABLES": "glibc.malloc.arena_max=2"}) == ["False", "None", "None"]


@glibc
def test_the_s3g_command_sets_them_before_it_parses():
    probe = (
        "import os\nfrom experiments.cli.app import main\ntry:\n    main(['no-such-command'])\n"
        "except SystemExit:\n    pass\nprint(os.environ.get('MALLOC_MMAP_THRESHOLD_'))"
    )
    out = subprocess.run([sys.executable, "-c", probe], env=_clean_env(), capture_output=True, text=True)
    assert out.stdout.split()[-1] == str(ENV_VARS["MALLOC_MMAP_THRESHOLD_"]), out.stderr
