"""Strict experiment and stress configs: unknown keys at every level and non-finite numbers are named errors."""

import pytest

from experiments.run.config import ConfigError, load_config
from experiments.stress.levels import StressConfig, StressError


@pytest.mark.parametrize(
    "name, text, field",
    [
        ("top.toml", "seeed = 1\n", "seeed: unknown field"),
        ("nnql.toml", "[nnql]\nk = 4\nkay = 3\n", "nnql.kay: unknown field"),
        ("filter.toml", "[filter]\nnum_particle = 10\n", "filter.num_particle: unknown field"),
        ("env.toml", "[env]\nstep = 1.0\n", "env.step: unknown field"),
        ("train.toml", "[train]\nepoch = 3\n", "train.epoch: unknown field"),
        ("gcn.toml", "[gcn]\nhidden = 8\n", "gcn.hidden: unknown field"),
        ("section.toml", "[plots]\ndpi = 3\n", "plots: unknown field"),
        ("dotted.toml", '"nnql.kay" = 3\n', "nnql.kay: unknown field"),
        ("inf.toml", "[nnql]\ngamma = inf\n", "nnql.gamma: expects float, got inf"),
        ("nan.toml", "[filter]\nmotion_noise_std = nan\n", "filter.motion_noise_std: expects float, got nan"),
        ("top_inf.toml", "render_step_m = -inf\n", "render_step_m: expects float, got -inf"),
        ("big.json", '{"nnql": {"alpha": 1e999}}', "nnql.alpha: expects float, got inf"),
        ("nan.json", '{"ci_level": NaN}', "ci_level: expects float, got nan"),
    ],
)
def test_experiment_config_strict(tmp_path, name, text, field):
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_config(p)
    msg = str(exc.value)
    assert msg.startswith(str(p)) and field in msg and "\n" not in msg


def test_clean_config_still_loads(tmp_path):
    p = tmp_path / "ok.toml"
    p.write_text("seed = 3\n[nnql]\ngamma = 0.5\n[filter]\nnum_particles = 50\n")
    cfg = load_config(p)
    assert (cfg.seed, cfg.nnql.gamma, cfg.filter.num_particles) == (3, 0.5, 50)


@pytest.mark.parametrize(
    "field, value",
    [
        ("occ_density", float("inf")),
        ("occ_gap_far", float("inf")),
        ("occ_density", float("nan")),
        ("drift_lateral", float("nan")),
        ("drift_heading_deg", float("inf")),
        ("lead_gap_far", float("inf")),
        ("drift_pitch_deg", "5"),
        ("workers", 1.5),
    ],
)
def test_stress_config_rejects_non_finite(field, value):
    with pytest.raises(StressError, match=rf"^{field}: expected"):
        StressConfig(suite="drift", **{field: value})


def test_stress_config_finite_values_pass():
    cfg = StressConfig(suite="drift", drift_lateral=1.5, occ_density=0, workers=2)
    assert cfg.drift_lateral == 1.5 and cfg.occ_density == 0
