"""Experiments: the CLI, cross-season runs, plots and tables. Composes worlds, render and s3g.

Subpackages: ``cli`` (the ``s3g`` command, one module per subcommand), ``run`` (config,
stage cache, protocol and runner), ``report`` (results, tables, plots), ``stress``
(occlusion, drift and segmentation-noise sweeps); ``executors`` runs tasks on local
processes or Dask.
"""

__all__: list[str] = []
