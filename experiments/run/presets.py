"""The experiment presets: field overrides over :class:`~experiments.run.config.ExperimentConfig`'s defaults."""

from __future__ import annotations

from typing import Any

__all__ = ["PRESETS"]

#: Field overrides of each preset over the dataclass defaults (sections as nested dicts).
PRESETS: dict[str, dict[str, Any]] = {
    "quick": {
        "world_preset": "tiny",
        "render_size": (64, 80),
        "grid": (4, 4),
        "train": {"epochs": 10, "patience": 5},
        "gcn": {"hidden_channels": 32},
        "episodes_per_pair": 20,
        "env": {"horizon": 5, "num_actions": 5},
        "fixed_step_m": 3,
        "filter": {"num_particles": 300},
        "nnql_episodes": 30,
        "planning_episodes": 20,
        "planning_train_episodes": 40,
        "planning_seeds": (0,),
        "planning_curve": (20, 40),
        "bootstrap": 200,
        "speed_frames": 20,
        "segment": {"epochs": 8},
        "segment_frames": 0,
    },
    "campus-small": {},
    "campus": {
        "world_preset": "campus",
        "render_size": (616, 808),
        "episodes_per_pair": 200,
        "nnql_episodes": 300,
    },
}
