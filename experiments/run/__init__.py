"""Running the cross-season protocol: config, stage cache, data source, runner, scoring and statistics.

Modules: ``config`` (:class:`ExperimentConfig`), ``pipeline`` (the content-keyed stage
cache and atomic writes), ``source`` (where sessions come from; the synthetic world's
render stage), ``experiment`` (the runner: graphs -> GCNs -> score tables -> planners ->
episodes), ``jobs`` (its worker-process jobs), ``protocol`` (sessions, pairs, seeds,
episodes, cells), ``scoring`` (baselines and timing), ``stats`` (confidence intervals),
``default_env`` (the gymnasium entry point of ``s3g.ENV_ID``).

Names are loaded on first use (PEP 562): the submodules pull in torch, matplotlib or
pybullet, and importing one light submodule must not import them all.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from experiments.run.config import ConfigError, ExperimentConfig, load_config, resolve_config
    from experiments.run.experiment import Experiment
    from experiments.run.pipeline import Pipeline
    from experiments.run.source import DataSource, render_world

__all__ = [
    "ExperimentConfig",
    "ConfigError",
    "load_config",
    "resolve_config",
    "Pipeline",
    "DataSource",
    "render_world",
    "Experiment",
]

_WHERE = {
    "ExperimentConfig": "experiments.run.config",
    "ConfigError": "experiments.run.config",
    "load_config": "experiments.run.config",
    "resolve_config": "experiments.run.config",
    "Pipeline": "experiments.run.pipeline",
    "DataSource": "experiments.run.source",
    "render_world": "experiments.run.source",
    "Experiment": "experiments.run.experiment",
}


def __getattr__(name: str):
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
