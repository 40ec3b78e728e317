"""The small experiment config that the stress-suite tests run on (32x40 renders, a few episodes)."""

SMALL = {
    "preset": "quick",
    "render_size": [32, 40],
    "render_step_m": 4.0,
    "train": {"epochs": 2},
    "gcn": {"hidden_channels": 16},
    "episodes_per_pair": 6,
    "env": {"horizon": 3},
    "nnql_episodes": 4,
    "bootstrap": 50,
    "filter": {"num_particles": 100},
    "speed_frames": 5,
    "sessions": ["EX", "SU", "AU"],
    "pairs": [["SU", "AU"]],
}
