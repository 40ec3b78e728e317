"""Build the active-localization env from a dataset on disk (synthetic or real NCLT).

Given an NCLT-layout dataset root, a map session, a test session and a model
folder written by :func:`s3g.training.save_model` (GCN, kNN or NBNN), this:

1. builds (or loads from cache) the scene graphs of both sessions with the
   model's ``merge`` setting (:func:`s3g.graph_dataset.build_graph_dataset`);
2. labels every frame with the model's place grid (the ground truth);
3. runs the classifier once over the test session's frames;
4. measures along-track positions as the path length of each session's poses
   (:func:`s3g.episodes.along_track`).

Only the test session's views are classified: the map session contributes its
route (positions and place classes) to the particle filter. To train a planner
on the map season, pass the map session as both ``map_session`` and
``test_session``.

Example (not run here: needs a dataset and a model)::

    env = gymnasium.make("s3g/ActiveLocalization-v0", root="NCLT", labels_root="LABELS",
                         map_session="2012-01-22", test_session="2012-03-31", model_dir="model")
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from s3g.env import ActiveLocalizationEnv
from s3g.episodes import ViewTable, along_track
from s3g.particle_filter import RouteMap

__all__ = ["tables_from_dataset", "make_from_dataset"]


def _scores(classifier, items, batch: int = 512) -> np.ndarray:
    parts = [classifier.predict_scores(list(items[a : a + batch])) for a in range(0, len(items), batch)]
    if not parts:
        return np.zeros((0, classifier.num_classes), dtype=np.float32)
    return np.concatenate(parts).astype(np.float32)


def tables_from_dataset(
    root: str | Path,
    map_session: str,
    test_session: str,
    model_dir: str | Path,
    *,
    labels_root: str | Path | None = None,
    cache_dir: str | Path | None = None,
    progress: bool = True,
) -> tuple[ViewTable, RouteMap]:
    """The test session's :class:`ViewTable` and the map session's :class:`RouteMap`.

    Raises:
        DatasetError: a missing session, ground truth or label folder, naming it.
        ModelError: a missing or corrupt model folder.
    """
    # Imported here: they pull in torch, which `import s3g` (and the env) does not need.
    from s3g.graph_dataset import build_graph_dataset
    from s3g.training import load_model

    classifier, grid, cfg = load_model(model_dir)
    merge = cfg.get("merge", True)
    kw: dict[str, Any] = {"merge": merge, "labels_root": labels_root, "cache_dir": cache_dir, "progress": progress}
    test = build_graph_dataset(root, test_session, **kw)
    route_ds = test if map_session == test_session else build_graph_dataset(root, map_session, **kw)
    scores = _scores(classifier, test.items)
    table = ViewTable(along_track(test.poses[:, :2]), test.labels(grid), scores)
    route = RouteMap(along_track(route_ds.poses[:, :2]), route_ds.labels(grid), grid.num_classes)
    return table, route


def make_from_dataset(
    root: str | Path,
    map_session: str,
    test_session: str,
    model_dir: str | Path,
    *,
    labels_root: str | Path | None = None,
    cache_dir: str | Path | None = None,
    progress: bool = True,
    **env_kwargs: Any,
) -> ActiveLocalizationEnv:
    """:class:`ActiveLocalizationEnv` of one (map, test) session pair on disk.

    ``env_kwargs`` go to the env (``filter_config``, ``config``, ``horizon``, ``num_actions``, ``step_m``).
    """
    table, route = tables_from_dataset(
        root,
        map_session,
        test_session,
        model_dir,
        labels_root=labels_root,
        cache_dir=cache_dir,
        progress=progress,
    )
    return ActiveLocalizationEnv(table, route, **env_kwargs)
