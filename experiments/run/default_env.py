"""Factory behind the ``s3g/ActiveLocalization-v0`` entry point, and the embedded default.

``s3g`` registers the environment with the string entry point
``"experiments.run.default_env:make_env"`` so that ``import s3g`` never imports the
simulator side. :func:`make_env`:

- with ``table=`` and ``route=`` builds :class:`s3g.env.ActiveLocalizationEnv`
  from those precomputed tables (s3g only);
- with ``root=``, ``map_session=``, ``test_session=`` and ``model_dir=`` (plus
  optional ``labels_root``, ``cache_dir``, ``progress``) builds it from a dataset
  on disk, synthetic or real NCLT (:func:`s3g.env_data.make_from_dataset`; s3g only);
- with neither builds the **embedded default** (:func:`default_tables`): a small
  synthetic campus (``worlds`` preset ``campus-small`` with a 300 m route, seed 0),
  its EX, WI and SP sessions rendered at 64×80 every 2 m, a BRS GCN trained on EX, and the
  (map WI, test SP) pair. Everything is cached under ``$S3G_CACHE`` (default
  ``~/.cache/s3g``) in ``default-env/<hash of DefaultSpec>/`` and reused;
  ``map_session=``/``test_session=`` pick another pair among the rendered
  sessions (the same session twice gives the planner's training env).
  A cold build holds an exclusive ``fcntl.flock`` on ``<cache>.lock`` beside the
  cache folder, so that the workers of a ``gymnasium.vector.AsyncVectorEnv`` build
  the data once: the first builds, the others wait and then read its tables.

``s3g.env.BELIEF_ENV_ID`` (``obs="belief"``) has the same entry point and the same three
argument sets.

Example:
    >>> import numpy as np, gymnasium
    >>> import s3g
    >>> from s3g.episodes import ViewTable
    >>> from s3g.particle_filter import RouteMap
    >>> s = np.arange(200.0); place = (s // 50).astype(np.int64)
    >>> table = ViewTable(s, place, np.eye(4, dtype=np.float32)[place])
    >>> env = gymnasium.make("s3g/ActiveLocalization-v0", table=table, route=RouteMap(s, place, 4))
    >>> env.observation_space.shape
    (4,)
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import zipfile
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from common.files import atomic_dir, atomic_open, atomic_write_text
from s3g.env import ActiveLocalizationEnv
from s3g.episodes import ViewTable
from s3g.particle_filter import RouteMap

__all__ = ["DefaultSpec", "default_cache_dir", "default_tables", "make_env"]

_DATASET_ARGS = ("root", "map_session", "test_session", "model_dir")
_FORMAT = 1
_MARKER = ".complete"


@dataclass(frozen=True)
class DefaultSpec:
    """What the embedded default is made of (its hash names the cache folder).

    Attributes:
        world_preset: ``worlds`` preset.
        route_length: the preset's route, shortened to this many metres so that a
            cold build (rendering three sessions) stays near a minute on 2 cores.
        seed: world root seed; also seeds GCN training.
        size: (width, height) of the rendered label images, pixels.
        step_m: frame spacing along the route, metres.
        sessions: rendered sessions.
        train_session: the GCN's training session.
        val_session: the session whose frames decide early stopping. Held-out blocks
            of the training route would be places never trained on (one traversal,
            20 m cells), so validation uses another day instead.
        epochs: maximum GCN epochs (early stopping may end sooner).
    """

    world_preset: str = "campus-small"
    route_length: float = 300.0
    seed: int = 0
    size: tuple[int, int] = (64, 80)
    step_m: float = 2.0
    sessions: tuple[str, ...] = ("EX", "WI", "SP")
    train_session: str = "EX"
    val_session: str = "WI"
    epochs: int = 60

    def key(self) -> str:
        """16 hex digits of SHA-256 over the spec, the cache format and the world generator version."""
        from worlds import GENERATOR_VERSION

        text = json.dumps({"format": _FORMAT, "generator": GENERATOR_VERSION, **asdict(self)}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def default_cache_dir(spec: DefaultSpec = DefaultSpec()) -> Path:
    """``$S3G_CACHE/default-env/<spec key>`` (``$S3G_CACHE`` defaults to ``~/.cache/s3g``)."""
    base = Path(os.environ.get("S3G_CACHE", Path.home() / ".cache" / "s3g"))
    return base / "default-env" / spec.key()


def _done(path: Path) -> bool:
    return (path / _MARKER).is_file()


def _atomic_dir(final: Path, build) -> Path:
    """Build a folder in a temporary sibling, mark it complete, then rename it into place."""
    if _done(final):
        return final
    return atomic_dir(final, build, lambda tmp: atomic_write_text(tmp / _MARKER, "ok\n"))


def _build_world(spec: DefaultSpec, out: Path) -> None:
    from dataclasses import replace

    from worlds import WorldConfig, generate_world, save_world

    config = replace(WorldConfig.preset(spec.world_preset), route_length=spec.route_length)
    save_world(generate_world(config, spec.seed), out / "world.json")


def _build_data(spec: DefaultSpec, world: Path, out: Path, progress: bool) -> None:
    from render import CameraSpec, render_dataset
    from render.camera import NCLT_CAM5_FOCAL_HALF

    w, h = spec.size
    camera = CameraSpec(width=w, height=h, focal_px=NCLT_CAM5_FOCAL_HALF * h / 808)  # NCLT's field of view
    render_dataset(
        world / "world.json", list(spec.sessions), out, camera=camera, step=spec.step_m, workers=1, progress=progress
    )  # in-process: safe without a __main__ guard


def _build_model(spec: DefaultSpec, data: Path, graphs: Path, out: Path, progress: bool) -> None:
    import torch

    from s3g.gcn import GCNConfig
    from s3g.graph_dataset import build_graph_dataset
    from s3g.places import PlaceGrid
    from s3g.training import TrainConfig, save_model, train_gcn

    ds = build_graph_dataset(data, spec.train_session, cache_dir=graphs, progress=progress)
    val = build_graph_dataset(data, spec.val_session, cache_dir=graphs, progress=progress)
    grid = PlaceGrid.from_poses(ds.poses[:, :2])
    mc = GCNConfig(features="brs", num_classes=grid.num_classes)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # small batches: more threads only contend (benchmarks/bench_vpr.py --threads N)
    try:
        res = train_gcn(
            ds.items,
            ds.labels(grid),
            mc,
            TrainConfig(epochs=spec.epochs),
            seed=spec.seed,
            val_items=val.items,
            val_labels=val.labels(grid),
            progress=progress,
        )
    finally:
        torch.set_num_threads(threads)
    save_model(out, res.classifier, grid, {"merge": True, "seed": spec.seed, "default_env": asdict(spec)})


_TABLE_KEYS = frozenset({"s", "place", "scores", "route_s", "route_place", "num_classes"})


def _read_tables(path: Path) -> tuple[ViewTable, RouteMap] | None:
    """The cached tables at ``path``, or None (deleting the file) when missing or damaged.

    Damaged: unreadable, an unknown or missing array, or a NaN or infinite along-track distance or score.
    """
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            if set(z.files) != _TABLE_KEYS or not all(np.isfinite(z[k]).all() for k in ("s", "scores", "route_s")):
                raise ValueError("unknown fields or non-finite values")
            return (
                ViewTable(z["s"], z["place"], z["scores"]),
                RouteMap(z["route_s"], z["route_place"], int(z["num_classes"])),
            )
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        path.unlink(missing_ok=True)  # a damaged cache entry is rebuilt, not fatal
        return None


@contextlib.contextmanager
def _build_lock(cache: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``<cache>.lock`` (beside ``cache``) while building it.

    ``flock`` locks are released by the kernel when the holder dies, so a killed
    build never leaves the others waiting; the lock file itself stays (empty).
    """
    lock = cache.with_name(cache.name + ".lock")
    lock.parent.mkdir(parents=True, exist_ok=True)
    with open(lock, "a+b") as fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)


def _build_tables(spec: DefaultSpec, cache: Path, map_session: str, test_session: str, progress: bool) -> Path:
    """Build what is missing of world, data and model under ``cache``, then the pair's tables file."""
    from s3g.env_data import tables_from_dataset

    world = _atomic_dir(cache / "world", lambda out: _build_world(spec, out))
    data = cache / "data"
    if not _done(data):  # render_dataset resumes its own partial work
        _build_data(spec, world, data, progress)
        atomic_write_text(data / _MARKER, "ok\n")
    model = _atomic_dir(cache / "model", lambda out: _build_model(spec, data, cache / "graphs", out, progress))
    table, route = tables_from_dataset(
        data, map_session, test_session, model, cache_dir=cache / "graphs", progress=progress
    )
    tables = cache / "tables" / f"{map_session}-{test_session}.npz"
    with atomic_open(tables) as fh:
        np.savez(
            fh,
            s=table.along_m,
            place=table.place,
            scores=table.scores,
            route_s=route.along_m,
            route_place=route.place,
            num_classes=np.int64(route.num_classes),
        )
    return tables


def default_tables(
    map_session: str = "WI",
    test_session: str = "SP",
    *,
    spec: DefaultSpec = DefaultSpec(),
    cache_dir: str | Path | None = None,
    progress: bool = True,
) -> tuple[ViewTable, RouteMap]:
    """The embedded default's (test ViewTable, map RouteMap), building what is not cached.

    A build runs under the cache's file lock (see the module docstring): concurrent
    callers build once and all return the same tables.

    Raises:
        ValueError: a session that the spec does not render.
    """
    for name in (map_session, test_session):
        if name not in spec.sessions:
            raise ValueError(f"s3g/ActiveLocalization-v0: session {name!r} not in the default's {spec.sessions}")
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir(spec)
    tables = cache / "tables" / f"{map_session}-{test_session}.npz"
    found = _read_tables(tables)
    if found is not None:
        return found
    with _build_lock(cache):
        found = _read_tables(tables)  # another process may have built it while this one waited
        if found is None:
            found = _read_tables(_build_tables(spec, cache, map_session, test_session, progress))
    if found is None:
        raise OSError(f"{tables}: the tables just built cannot be read")
    return found


def make_env(**kwargs: Any) -> ActiveLocalizationEnv:
    """Build the environment; see the module docstring for the argument sets.

    Keywords of :class:`~s3g.env.ActiveLocalizationEnv` (``filter_config``, ``config``,
    ``horizon``, ``num_actions``, ``step_m``) pass through in every case.

    Raises:
        ValueError: an incomplete argument set, naming what is missing.
    """
    if "table" in kwargs or "route" in kwargs:
        missing = [k for k in ("table", "route") if k not in kwargs]
        if missing:
            raise ValueError(f"s3g/ActiveLocalization-v0: argument {missing[0]!r} is missing")
        return ActiveLocalizationEnv(**kwargs)
    if "root" in kwargs or "model_dir" in kwargs:
        from s3g.env_data import make_from_dataset

        missing = [k for k in _DATASET_ARGS if k not in kwargs]
        if missing:
            raise ValueError(f"s3g/ActiveLocalization-v0: argument {missing[0]!r} is missing")
        return make_from_dataset(**kwargs)
    own = {k: kwargs.pop(k) for k in ("map_session", "test_session", "cache_dir", "progress", "spec") if k in kwargs}
    table, route = default_tables(**own)
    return ActiveLocalizationEnv(table, route, **kwargs)
