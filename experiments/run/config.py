"""Experiment configuration: one frozen dataclass with defaults, presets, TOML/JSON loading.

Every run writes the full config (``ExperimentConfig.to_dict``) into
``results.json``; the config's hash (:meth:`ExperimentConfig.stage_key`) keys the
stage caches, so a changed setting never reuses a stale cache entry.

Presets:
    - ``quick``: the ``tiny`` world at 64×80, few frames and episodes; the CI smoke run (≤ 2 min).
    - ``campus-small``: the demo default (``make demo``), rendered at 308×404 to fit 10 min on 2 cores.
    - ``campus``: the full NCLT-like run at the paper's 616×808.

Example:
    >>> cfg = ExperimentConfig.preset("quick")
    >>> cfg.world_preset, cfg.render_size
    ('tiny', (64, 80))
    >>> ExperimentConfig.from_dict({"seed": 3}).seed
    3
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["ExperimentConfig", "ConfigError", "PRESETS", "load_config"]


class ConfigError(ValueError):
    """A config file or value is invalid; the message names the file, field and value."""


DEFAULT_PAIRS: tuple[tuple[str, str], ...] = (("WI", "SP"), ("SP", "SU"), ("SU", "AU"), ("AU", "WI"))


@dataclass(frozen=True)
class ExperimentConfig:
    """Everything that determines an experiment's results.

    Attributes:
        name: preset name this config came from (informational).
        seed: root seed; every stage derives its own through ``np.random.SeedSequence``.
        world_preset: ``worlds`` preset (``tiny``, ``campus-small``, ``campus``).
        render_size: (width, height) of rendered frames, pixels. Graph thresholds scale with W*H.
        render_step_m: spacing of frames along the route, metres.
        workers: render worker processes; 0 means one per CPU core.
        train_session: the season the GCN is trained on (once).
        sessions: all sessions used; must contain ``train_session`` and every pair's seasons.
        pairs: (map season, test season) pairs. The map season is the kNN/NBNN
            database and the NNQL training domain; the test season supplies the queries.
        grid: (nx, ny) place-class grid over the bounding box of the training poses.
        gcn_layers, gcn_hidden, gcn_epochs, gcn_lr, gcn_patience, gcn_batch: GCN training (the
            defaults are those of ``s3g.training.TrainConfig``: at most 200 epochs, patience 20).
        knn_k: neighbours voted in the kNN baseline.
        episodes_per_pair: query episodes per pair (N).
        steps_per_episode: actions per episode (viewpoints = steps + 1, the start included).
        n_actions: action set A = {1, ..., n_actions} metres forward.
        n_particles: particle-filter size.
        motion_noise_m: std of the filter's motion noise, metres.
        passive: the passive VPR baseline's step policy, ``"random"`` or ``"fixed"``.
        fixed_step_m: step of the fixed-step baseline, metres.
        nnql_episodes: NNQL training episodes per (method, feature, merge, map season).
        nnql_k, nnql_gamma, nnql_epsilon, nnql_lr: NNQL hyper-parameters.
        bootstrap: bootstrap resamples for the confidence intervals.
        ci_level: confidence level of the intervals.
        speed_frames: frames timed for the ms-per-S2G figures.
    """

    name: str = "campus-small"
    seed: int = 0
    world_preset: str = "campus-small"
    render_size: tuple[int, int] = (308, 404)
    render_step_m: float = 1.0
    workers: int = 0
    train_session: str = "EX"
    sessions: tuple[str, ...] = ("EX", "WI", "SP", "SU", "AU")
    pairs: tuple[tuple[str, str], ...] = DEFAULT_PAIRS
    grid: tuple[int, int] = (10, 10)
    gcn_layers: int = 2
    gcn_hidden: int = 64
    gcn_epochs: int = 200
    gcn_lr: float = 0.005
    gcn_patience: int = 20
    gcn_batch: int = 64
    knn_k: int = 5
    episodes_per_pair: int = 100
    steps_per_episode: int = 10
    n_actions: int = 10
    n_particles: int = 1000
    motion_noise_m: float = 0.5
    passive: str = "random"
    fixed_step_m: int = 5
    nnql_episodes: int = 150
    nnql_k: int = 4
    nnql_gamma: float = 0.9
    nnql_epsilon: float = 0.2
    nnql_lr: float = 0.2
    bootstrap: int = 1000
    ci_level: float = 0.95
    speed_frames: int = 100

    def __post_init__(self) -> None:
        _validate(self)

    # ------------------------------------------------------------------ presets
    @classmethod
    def preset(cls, name: str) -> ExperimentConfig:
        """The named preset (``quick``, ``campus-small``, ``campus``).

        Raises:
            ConfigError: unknown preset name.
        """
        if name not in PRESETS:
            raise ConfigError(f"unknown preset {name!r}; expected one of {sorted(PRESETS)}")
        return cls.from_dict({"name": name, **PRESETS[name]})

    # ------------------------------------------------------------ (de)serialise
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of every field (tuples become lists)."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if not f.name.startswith("_")}
        return json.loads(json.dumps(d))

    @classmethod
    def from_dict(cls, d: dict[str, Any], *, source: str = "<dict>", base: ExperimentConfig | None = None) -> ExperimentConfig:
        """Build a config from a (partial) dict over ``base`` (default: the dataclass defaults).

        Raises:
            ConfigError: an unknown field or a value of the wrong type, naming both.
        """
        names = {f.name: f for f in dataclasses.fields(cls) if not f.name.startswith("_")}
        values = {} if base is None else {k: getattr(base, k) for k in names}
        for key, val in d.items():
            if key not in names:
                raise ConfigError(f"{source}: unknown config field {key!r}")
            values[key] = _coerce(key, val, names[key].type, source)
        return cls(**values)

    def replace(self, **changes: Any) -> ExperimentConfig:
        """A copy with some fields changed (validated like :meth:`from_dict`)."""
        return ExperimentConfig.from_dict(changes, source="override", base=self)

    def stage_key(self, *fields: str, **extra: Any) -> str:
        """Hex digest over the named fields (all when none) plus ``extra``: a stage's cache key."""
        d = self.to_dict()
        picked = {k: d[k] for k in (fields or d)}
        blob = json.dumps({"cfg": picked, "extra": extra}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _coerce(key: str, val: Any, typ: Any, source: str) -> Any:
    typ = str(typ)
    try:
        if typ == "bool":
            if not isinstance(val, bool):
                raise TypeError
            return val
        if typ == "int":
            if isinstance(val, bool) or not float(val).is_integer():
                raise TypeError
            return int(val)
        if typ == "float":
            if isinstance(val, bool):
                raise TypeError
            return float(val)
        if typ == "str":
            if not isinstance(val, str):
                raise TypeError
            return val
        if typ == "tuple[int, int]":
            out = tuple(int(v) for v in val)
            if len(out) != 2:
                raise TypeError
            return out
        if typ == "tuple[str, ...]":
            if isinstance(val, str):
                val = [v for v in val.split(",") if v]
            return tuple(str(v) for v in val)
        if typ == "tuple[tuple[str, str], ...]":
            out = tuple(tuple(str(x) for x in p) for p in val)
            if any(len(p) != 2 for p in out):
                raise TypeError
            return out
    except (TypeError, ValueError):
        raise ConfigError(f"{source}: field {key!r} expects {typ}, got {val!r}") from None
    return val


def _validate(c: ExperimentConfig) -> None:
    def bad(field_: str, why: str) -> ConfigError:
        return ConfigError(f"config field {field_!r} = {getattr(c, field_)!r}: {why}")

    if c.train_session not in c.sessions:
        raise bad("train_session", f"not in sessions {list(c.sessions)}")
    for m, t in c.pairs:
        for s in (m, t):
            if s not in c.sessions:
                raise bad("pairs", f"season {s!r} not in sessions {list(c.sessions)}")
    if not c.pairs:
        raise bad("pairs", "at least one pair is required")
    if min(c.render_size) < 8:
        raise bad("render_size", "each side must be >= 8 px")
    if min(c.grid) < 1:
        raise bad("grid", "cells must be >= 1")
    for k in ("episodes_per_pair", "steps_per_episode", "n_actions", "n_particles", "gcn_layers",
              "gcn_hidden", "gcn_epochs", "gcn_batch", "knn_k", "nnql_k", "bootstrap", "speed_frames"):
        if getattr(c, k) < 1:
            raise bad(k, "must be >= 1")
    for k in ("workers", "nnql_episodes", "gcn_patience"):
        if getattr(c, k) < 0:
            raise bad(k, "must be >= 0")
    if c.render_step_m <= 0:
        raise bad("render_step_m", "must be > 0")
    if c.passive not in ("random", "fixed"):
        raise bad("passive", "expected 'random' or 'fixed'")
    if not 1 <= c.fixed_step_m <= c.n_actions:
        raise bad("fixed_step_m", f"must be in 1..{c.n_actions}")
    if not 0.0 < c.ci_level < 1.0:
        raise bad("ci_level", "must be in (0, 1)")
    if not 0.0 <= c.nnql_epsilon <= 1.0:
        raise bad("nnql_epsilon", "must be in [0, 1]")


#: Field overrides of each preset over the dataclass defaults.
PRESETS: dict[str, dict[str, Any]] = {
    "quick": {
        "world_preset": "tiny",
        "render_size": (64, 80),
        "grid": (4, 4),
        "gcn_epochs": 10,
        "gcn_patience": 5,
        "gcn_hidden": 32,
        "episodes_per_pair": 20,
        "steps_per_episode": 5,
        "n_actions": 5,
        "fixed_step_m": 3,
        "n_particles": 300,
        "nnql_episodes": 30,
        "bootstrap": 200,
        "speed_frames": 20,
    },
    "campus-small": {},
    "campus": {
        "world_preset": "campus",
        "render_size": (616, 808),
        "episodes_per_pair": 200,
        "nnql_episodes": 300,
    },
}


def load_config(path: str | Path, *, base: ExperimentConfig | None = None) -> ExperimentConfig:
    """Load a TOML (``.toml``) or JSON config file over ``base`` (default: dataclass defaults).

    A ``preset = "NAME"`` key selects the base preset first.

    Raises:
        ConfigError: unreadable or malformed file, unknown field, bad value.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read config ({exc.strerror})") from None
    try:
        if path.suffix.lower() == ".toml":
            import tomllib

            data = tomllib.loads(text)
        else:
            data = json.loads(text)
    except ModuleNotFoundError:
        raise ConfigError(f"{path}: TOML configs need Python >= 3.11; use JSON") from None
    except ValueError as exc:
        raise ConfigError(f"{path}: malformed config ({exc})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: config must be a table/object, got {type(data).__name__}")
    if "preset" in data:
        data = dict(data)
        base = ExperimentConfig.preset(str(data.pop("preset")))
    return ExperimentConfig.from_dict(data, source=str(path), base=base)


def resolve_config(preset: str, config_path: str | Path | None = None, **overrides: Any) -> ExperimentConfig:
    """The config of a command line: a preset, then a config file over it, then non-None overrides.

    Raises:
        ConfigError: unknown preset, bad file, unknown field or bad value.
    """
    cfg = ExperimentConfig.preset(preset)
    if config_path is not None:
        cfg = load_config(config_path, base=cfg)
    changes = {k: v for k, v in overrides.items() if v is not None}
    return cfg.replace(**changes) if changes else cfg
