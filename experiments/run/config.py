"""Experiment configuration: one frozen dataclass with defaults, presets, TOML/JSON loading.

The settings of the s3g stack are held as the s3g config objects themselves, one
section each, with the s3g field names: ``train`` (:class:`s3g.training.TrainConfig`),
``gcn`` (:class:`s3g.gcn.GCNConfig`), ``nnql`` (:class:`s3g.planner.NNQLConfig`),
``filter`` (:class:`s3g.particle_filter.FilterConfig`) and ``env``
(:class:`s3g.env.EnvConfig`). A config file sets them as nested tables
(``[nnql]`` / ``{"nnql": {...}}``), :meth:`ExperimentConfig.replace` as dotted keys
(``"nnql.k"``), nested dicts or whole objects.

Every run writes the full config (``ExperimentConfig.to_dict``, nested) into ``results.json``; its hash
(:meth:`ExperimentConfig.stage_key`) keys the stage caches. Counts stop at ``MAX_COUNT``.

Presets:
    - ``quick``: the ``tiny`` world at 64×80, few frames and episodes; the CI smoke run.
    - ``campus-small``: the demo default (``make demo``), rendered at 308×404 (the README gives its measured wall time).
    - ``campus``: the full NCLT-like run at the paper's 616×808.

Example:
    >>> cfg = ExperimentConfig.preset("quick")
    >>> cfg.world_preset, cfg.render_size, cfg.env.horizon
    ('tiny', (64, 80), 5)
    >>> ExperimentConfig.from_dict({"seed": 3, "nnql": {"k": 6}}).nnql.k, cfg.segment_dilation
    (6, (2, 2, 2, 4))
    >>> cfg.replace(**{"filter.num_particles": 50}).filter.num_particles
    50
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from experiments.run.config_types import ConfigError
from experiments.run.config_types import coerce_value as _coerce
from experiments.run.label_spec import parse_labels
from experiments.run.presets import PRESETS
from s3g.env import EnvConfig
from s3g.gcn import GCNConfig
from s3g.particle_filter import FilterConfig
from s3g.places import MAX_GRID_CELLS
from s3g.planner import NNQLConfig
from s3g.segment_train import SegTrainConfig
from s3g.segmenter import CONTEXT_DILATION
from s3g.training import TrainConfig

__all__ = ["ExperimentConfig", "ConfigError", "PRESETS", "SECTIONS", "load_config", "resolve_config", "MAX_COUNT"]
MAX_COUNT = 1_000_000  #: upper limit of every count (episodes per pair, NNQL episodes, kNN k, bootstrap, frames)


DEFAULT_PAIRS: tuple[tuple[str, str], ...] = (("WI", "SP"), ("SP", "SU"), ("SU", "AU"), ("AU", "WI"))

#: Config sections: field of :class:`ExperimentConfig` -> the s3g config class it holds.
SECTIONS: dict[str, type] = {
    "train": TrainConfig,
    "gcn": GCNConfig,
    "nnql": NNQLConfig,
    "filter": FilterConfig,
    "env": EnvConfig,
    "segment": SegTrainConfig,
}
#: Section fields the runner sets per model; a config cannot set them and ``to_dict`` leaves them out.
PER_MODEL: dict[str, tuple[str, ...]] = {"gcn": ("features", "edges", "num_classes")}


@dataclass(frozen=True)
class ExperimentConfig:
    """Everything that determines an experiment's results.

    Attributes:
        name: preset name this config came from (informational).
        seed: root seed; every stage derives its own through ``np.random.SeedSequence``.
        world_preset: ``worlds`` preset (``tiny``, ``campus-small``, ``campus``).
        render_size: (width, height) of rendered frames, pixels. Graph thresholds scale with W*H.
        render_step_m: spacing of frames along the route, metres.
        render_lod: level of detail in the renders (``s3g render --lod``); False renders every
            part at full detail.
        workers: render worker processes; 0 means one per CPU core.
        train_session: the season the GCN is trained on (once).
        sessions: all sessions used; must contain ``train_session`` and every pair's seasons.
        pairs: (map season, test season) pairs. The map season is the kNN/NBNN
            database and the NNQL training domain; the test season supplies the queries.
        grid: (nx, ny) place-class grid over the bounding box of the training poses.
        train: GCN optimizer and schedule (the s3g defaults: at most 200 epochs, patience 20).
        gcn: GCN model; ``num_layers``, ``hidden_channels``, ``num_bases`` apply to every
            trained model, the runner sets ``features``, ``edges``, ``num_classes`` per model.
        knn_k: neighbours voted in the kNN baseline.
        episodes_per_pair: query episodes per pair (N).
        env: episode settings: ``horizon`` actions per episode (viewpoints = horizon + 1,
            the start included), action set A = {1, ..., ``num_actions``} x ``step_m`` metres.
        filter: particle filter (``num_particles``, ``motion_noise_std`` metres, ``mode``, ...).
        passive: the passive VPR baseline's step policy, ``"random"`` or ``"fixed"``.
        fixed_step_m: step of the fixed-step baseline, metres.
        nnql_episodes: NNQL training episodes per (method, feature, merge, map season).
        nnql: NNQL hyper-parameters; the experiment explores and learns faster than the s3g
            defaults (``epsilon`` 0.2, ``alpha`` 0.2).
        planning_episodes: paired episodes per pair of the ``planning`` stage (headline cell).
        planning_train_episodes: training episodes of each fitted-Q planner there (the learning curves show
            the plateau; ``nnql-paper`` keeps ``nnql_episodes``).
        planning_seeds: training seeds of every learned planner there (results give each seed's figures).
        planning_curve: training budgets of the learning curves (first pair, first seed).
        bootstrap: bootstrap resamples for the confidence intervals.
        ci_level: confidence level of the intervals.
        speed_frames: frames timed for the ms-per-S2G figures.
        labels: label source of every session: ``gt``, ``learned``, ``segnoise:<severity>`` or
            ``user:<TorchScript file or module:function>`` (:mod:`experiments.run.labels`).
        segment: training of the ``learned`` source's segmenter (:class:`s3g.segment_train.SegTrainConfig`, less
            ``loss_sample`` 1 in ``to_dict``): 48 epochs of half-frame patches (80 % centred on a pixel of a class drawn
            uniformly, no zoom) for ``make demo``'s budget (``s3g segment train``: 30); ``bench_segment.py`` scores it.
        segment_frames: training frames of that segmenter, evenly spaced in time over the training session (0: all).
        segment_input: that segmenter's input: ``half`` (the default: half the render size, logits resized to the
            labels') or ``fold`` (the render size folded 2 x 2 into channels, logits at its size, the flip average:
            ``s3g segment train``'s net; with ``lovasz = 1``, ``lovasz_stride = 2``: ``bench_segment.py --recipe best``)
        segment_dilation: its :attr:`~s3g.segmenter.SegmenterConfig.dilation`; ``[1, 1, 1, 1]``: undilated, as before.
        segment_local_contrast: its :attr:`~s3g.segmenter.SegmenterConfig.local_contrast` (``to_dict`` omits ``false``).
        robots: rig names (``render.rigs.RIGS``) of the cross-robot protocol (:mod:`experiments.run.cross_robot`);
            empty (the default): no cross-robot part, and ``to_dict`` leaves the field out.
    """

    name: str = "campus-small"
    seed: int = 0
    world_preset: str = "campus-small"
    render_size: tuple[int, int] = (308, 404)
    render_step_m: float = 1.0
    render_lod: bool = True
    workers: int = 0
    train_session: str = "EX"
    sessions: tuple[str, ...] = ("EX", "WI", "SP", "SU", "AU")
    pairs: tuple[tuple[str, str], ...] = DEFAULT_PAIRS
    grid: tuple[int, int] = (10, 10)
    train: TrainConfig = TrainConfig()
    gcn: GCNConfig = GCNConfig()
    knn_k: int = 5
    episodes_per_pair: int = 100
    env: EnvConfig = EnvConfig()
    filter: FilterConfig = FilterConfig()
    passive: str = "random"
    fixed_step_m: int = 5
    nnql_episodes: int = 150
    nnql: NNQLConfig = NNQLConfig(epsilon=0.2, alpha=0.2)
    planning_episodes: int = 300
    planning_train_episodes: int = 400
    planning_seeds: tuple[int, ...] = (0, 1)
    planning_curve: tuple[int, ...] = (50, 100, 200, 400, 800)
    bootstrap: int = 1000
    ci_level: float = 0.95
    speed_frames: int = 100
    labels: str = "gt"
    segment: SegTrainConfig = SegTrainConfig(epochs=48)
    segment_frames: int = 120
    segment_input: str = "half"
    segment_dilation: tuple[int, ...] = CONTEXT_DILATION
    segment_local_contrast: bool = False
    robots: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for sec, cls in SECTIONS.items():
            if not isinstance(getattr(self, sec), cls):
                raise ConfigError(f"{sec}: expects a {cls.__name__}, got {getattr(self, sec)!r}")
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
        return cls.from_dict({"name": name, **PRESETS[name]}, source=f"preset {name!r}")

    # ------------------------------------------------------------ (de)serialise
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready nested dict of every field (tuples become lists; a section is a dict)."""
        d: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            val = getattr(self, f.name)
            if f.name in SECTIONS:
                skip = PER_MODEL.get(f.name, ())
                val = {k: v for k, v in dataclasses.asdict(val).items() if k not in skip}
            d[f.name] = val
        if not d["robots"]:  # no cross-robot part: the config (and results.json) of a run without one
            del d["robots"]
        for name, off in (("segment_input", "half"), ("segment_local_contrast", False)):  # likewise, as before them
            if d[name] == off:
                del d[name]
        d["segment"] = {k: v for k, v in d["segment"].items() if (k, v) != ("loss_sample", 1.0)}  # as before it
        return json.loads(json.dumps(d))

    @classmethod
    def from_dict(
        cls, d: dict[str, Any], *, source: str = "<dict>", base: ExperimentConfig | None = None
    ) -> ExperimentConfig:
        """Build a config from a (partial) dict over ``base`` (default: the dataclass defaults).

        A section is given as a dict of its fields (changing only those), as dotted keys
        (``"nnql.k": 6``) or as a whole s3g config object.

        Raises:
            ConfigError: an unknown field or a value of the wrong type or range, naming the
                source and the dotted field.
        """
        names = {f.name: f for f in dataclasses.fields(cls)}
        values = {k: (f.default if base is None else getattr(base, k)) for k, f in names.items()}
        changes: dict[str, Any] = {}
        for key, val in d.items():
            top, dot, rest = str(key).partition(".")
            if top not in names or (dot and top not in SECTIONS):
                raise ConfigError(f"{source}: {key}: unknown field; expected one of {sorted(names)}")
            if dot:
                changes.setdefault(top, {})
                if not isinstance(changes[top], dict):
                    raise ConfigError(f"{source}: {key}: {top} is also given whole")
                changes[top][rest] = val
            elif top in SECTIONS and isinstance(changes.get(top), dict) and isinstance(val, dict):
                changes[top].update(val)
            else:
                changes[top] = dict(val) if isinstance(val, dict) else val
        for key, val in changes.items():
            if key in SECTIONS:
                values[key] = _section(key, val, values[key], source)
            else:
                values[key] = _coerce(key, val, names[key].type, source)
        try:
            return cls(**values)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {exc}") from None

    def replace(self, **changes: Any) -> ExperimentConfig:
        """A copy with some fields changed (validated like :meth:`from_dict`).

        Example: ``cfg.replace(seed=1, **{"nnql.k": 6}, filter={"num_particles": 50})``.
        """
        return ExperimentConfig.from_dict(changes, source="override", base=self)

    def stage_key(self, *fields: str, **extra: Any) -> str:
        """Hex digest over the named fields (all when none) plus ``extra``: a stage's cache key.

        A field is a top-level name (a section name covers the whole section) or a dotted
        section field (``"nnql.k"``).

        Raises:
            ConfigError: an unknown field.
        """
        d = self.to_dict()
        picked = {}
        for name in fields or tuple(d):
            node: Any = d
            for part in name.split("."):
                if not isinstance(node, dict) or part not in node:
                    raise ConfigError(f"stage_key: {name}: unknown field")
                node = node[part]
            picked[name] = node
        blob = json.dumps({"cfg": picked, "extra": extra}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _section(sec: str, val: Any, current: Any, source: str) -> Any:
    """The section ``sec`` with ``val`` (a dict of fields, or a whole config object) applied."""
    cls = SECTIONS[sec]
    if isinstance(val, cls):
        return val
    if not isinstance(val, dict):
        raise ConfigError(f"{source}: {sec}: expects a table of {cls.__name__} fields, got {val!r}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    allowed = sorted(k for k in fields if k not in PER_MODEL.get(sec, ()))
    changed = {}
    for key, v in val.items():
        if key not in allowed:
            why = "set per model by the runner" if key in fields else "unknown field"
            raise ConfigError(f"{source}: {sec}.{key}: {why}; expected one of {allowed}")
        changed[key] = _coerce(f"{sec}.{key}", v, fields[key].type, source)
    try:
        return dataclasses.replace(current, **changed)
    except ValueError as exc:
        msg = str(exc)
        named = re.match(rf"{cls.__name__}\.(\w+)", msg)
        hits = [k for k in changed if re.search(rf"\b{k}\b", msg)]
        key = (
            named.group(1) if named else hits[0] if len(hits) == 1 else next(iter(changed)) if len(changed) == 1 else ""
        )
        where = f"{sec}.{key}" if key else sec
        shown = f" = {changed[key]!r}" if key in changed else ""
        raise ConfigError(f"{source}: {where}{shown}: {msg}") from None


def _validate(c: ExperimentConfig) -> None:
    def bad(field_: str, why: str) -> ConfigError:
        node: Any = c
        for part in field_.split("."):
            node = getattr(node, part)
        return ConfigError(f"{field_} = {node!r}: {why}")

    if c.train_session not in c.sessions:
        raise bad("train_session", f"not in sessions {list(c.sessions)}")
    for m, t in c.pairs:
        for s in (m, t):
            if s not in c.sessions:
                raise bad("pairs", f"season {s!r} not in sessions {list(c.sessions)}")
    if not c.pairs:
        raise bad("pairs", "at least one pair is required")
    if not 8 <= min(c.render_size) <= max(c.render_size) <= 8192:  # render.camera.MAX_IMAGE_SIDE
        raise bad("render_size", "each side must be in 8..8192 px")
    if min(c.grid) < 1 or c.grid[0] * c.grid[1] > MAX_GRID_CELLS:
        raise bad("grid", f"cells must be >= 1 and nx * ny <= {MAX_GRID_CELLS}")
    for k, lo in (
        ("episodes_per_pair", 1),
        ("knn_k", 1),
        ("bootstrap", 1),
        ("speed_frames", 1),
        ("nnql_episodes", 0),
        ("segment_frames", 0),
        ("planning_episodes", 1),
        ("planning_train_episodes", 1),
    ):
        if not lo <= getattr(c, k) <= MAX_COUNT:
            raise bad(k, f"must be in {lo}..{MAX_COUNT}")
    if (
        not c.planning_seeds
        or not c.planning_curve
        or not 1 <= min(c.planning_curve) <= max(c.planning_curve) <= MAX_COUNT
    ):
        raise bad(
            "planning_seeds" if not c.planning_seeds else "planning_curve", f"needs >= 1 entry, each in 1..{MAX_COUNT}"
        )
    if c.workers < 0:
        raise bad("workers", "must be >= 0")
    if c.render_step_m <= 0:
        raise bad("render_step_m", "must be > 0")
    if len(c.segment_dilation) != 4 or not all(1 <= v <= 16 for v in c.segment_dilation):
        raise bad("segment_dilation", "expected 4 integers in 1..16 (decoder blocks at 1/16, 1/8, 1/4, 1/2)")
    if c.segment_input not in ("half", "fold") or (c.segment_input == "fold" and max(c.render_size) > 4096):
        raise bad("segment_input", "expected 'half' or 'fold' ('fold': render_size sides up to 4096 px)")
    if c.passive not in ("random", "fixed"):
        raise bad("passive", "expected 'random' or 'fixed'")
    if not 1 <= c.fixed_step_m <= c.env.num_actions:
        raise bad("fixed_step_m", f"must be in 1..env.num_actions = {c.env.num_actions}")
    if not 0.0 < c.ci_level < 1.0:
        raise bad("ci_level", "must be in (0, 1)")
    parse_labels(c.labels)  # one line naming the field and the value
    if c.robots:
        from render.rigs import RIGS

        unknown = [r for r in c.robots if r not in RIGS]
        if unknown or len(set(c.robots)) != len(c.robots):
            raise bad("robots", f"unknown rig {unknown[0]!r}; known: {', '.join(RIGS)}" if unknown else "repeats a rig")
    if c.nnql.step_state == "index" and c.nnql.horizon != c.env.horizon:
        raise bad("nnql.horizon", f"must equal env.horizon = {c.env.horizon} with nnql.step_state = 'index'")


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
