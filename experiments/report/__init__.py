"""What a run writes: ``results.json``, Markdown tables, ``report.md``, plots and figures.

Modules: ``results`` (the results schema, expectations and ``report.md``; writes every
output), ``tables`` (Tables A/B in Markdown and the paper's figures), ``plots`` and
``figures`` (PNG plots and the figure data), ``map_plot`` (a world's map), ``overlay``
(a scene graph drawn over its label image).

Names are loaded on first use (PEP 562): the submodules pull in torch, matplotlib or
pybullet, and importing one light submodule must not import them all.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from experiments.report.map_plot import plot_world_map
    from experiments.report.markdown import report_markdown
    from experiments.report.overlay import draw_overlay
    from experiments.report.results import build_results, write_outputs

__all__ = ["build_results", "report_markdown", "write_outputs", "plot_world_map", "draw_overlay"]

_WHERE = {
    "build_results": "experiments.report.results",
    "report_markdown": "experiments.report.markdown",
    "write_outputs": "experiments.report.results",
    "plot_world_map": "experiments.report.map_plot",
    "draw_overlay": "experiments.report.overlay",
}


def __getattr__(name: str):
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
