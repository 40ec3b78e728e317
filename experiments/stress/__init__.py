"""Stress suites: occlusion, viewpoint drift, segmentation noise and landmark sparsity, each swept over levels.

Modules: ``levels`` (suites, :class:`StressConfig`, named levels, the stressors of a
level), ``sweep`` (:func:`run_stress`), ``data`` (the stressed query sessions and their
cache), ``sessions`` (occluders and drifted renders), ``segnoise`` (label-noise model),
``segmenter`` (a user's segmenter), ``landmarks`` (the landmarks suite's sparser-world
sessions), ``planners`` (the fixed 10 m and fitted-Q belief policies, VP gain), ``report``
(CSV, PNG and ``stress.md``).

Names are loaded on first use (PEP 562): the submodules pull in torch, matplotlib or
pybullet, and importing one light submodule must not import them all.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from experiments.stress.levels import SUITES, StressConfig, StressError, parse_levels
    from experiments.stress.sweep import run_stress

__all__ = ["SUITES", "StressConfig", "StressError", "parse_levels", "run_stress"]

_WHERE = {
    "SUITES": "experiments.stress.levels",
    "StressConfig": "experiments.stress.levels",
    "StressError": "experiments.stress.levels",
    "parse_levels": "experiments.stress.levels",
    "run_stress": "experiments.stress.sweep",
}


def __getattr__(name: str):
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
