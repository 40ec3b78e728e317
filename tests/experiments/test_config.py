"""ExperimentConfig: nested s3g sections, file loading, overrides, errors and stage keys."""

from __future__ import annotations

import json

import pytest

from experiments.run.config import ConfigError, ExperimentConfig, load_config, resolve_config
from s3g.env import EnvConfig
from s3g.gcn import GCNConfig
from s3g.particle_filter import FilterConfig
from s3g.planner import NNQLConfig
from s3g.training import TrainConfig

# The s3g objects the runner built by hand from the old flat fields (gcn_epochs, nnql_lr,
# n_particles, steps_per_episode, ...) before the config held them; printed from that code.
_NNQL = NNQLConfig(k=4, gamma=0.9, alpha=0.2, epsilon=0.2)
_BEFORE = {
    "quick": (
        TrainConfig(epochs=10, batch_size=64, lr=0.005, patience=5),
        (2, 32),
        _NNQL,
        FilterConfig(num_particles=300, motion_noise_std=0.5, mode="additive"),
        (5, 5),
    ),
    "campus-small": (
        TrainConfig(epochs=200, batch_size=64, lr=0.005, patience=20),
        (2, 64),
        _NNQL,
        FilterConfig(num_particles=1000, motion_noise_std=0.5, mode="additive"),
        (10, 10),
    ),
    "campus": (
        TrainConfig(epochs=200, batch_size=64, lr=0.005, patience=20),
        (2, 64),
        _NNQL,
        FilterConfig(num_particles=1000, motion_noise_std=0.5, mode="additive"),
        (10, 10),
    ),
}


@pytest.mark.parametrize("name", sorted(_BEFORE))
def test_presets_hold_the_same_s3g_objects_as_before(name):
    train, (layers, hidden), nnql, filt, (horizon, actions) = _BEFORE[name]
    cfg = ExperimentConfig.preset(name)
    assert cfg.train == train and cfg.nnql == nnql and cfg.filter == filt
    assert cfg.gcn == GCNConfig(num_layers=layers, hidden_channels=hidden)  # features/edges/classes: per model
    assert cfg.env == EnvConfig(horizon=horizon, num_actions=actions, step_m=1.0)
    # the experiment's NNQL defaults differ from the s3g ones on purpose
    assert (NNQLConfig().epsilon, NNQLConfig().alpha) == (0.1, 0.05) and (cfg.nnql.epsilon, cfg.nnql.alpha) == (
        0.2,
        0.2,
    )


def test_nested_toml_and_json_load(tmp_path):
    toml = tmp_path / "c.toml"
    toml.write_text(
        'preset = "quick"\nseed = 2\n[nnql]\nk = 6\nepsilon = 0.3\n[filter]\nmode = "bayes"\n'
        "[env]\nhorizon = 4\n[train]\nlr = 0.01\n[gcn]\nnum_bases = 2\n"
    )
    c = load_config(toml)
    assert (c.seed, c.world_preset, c.nnql.k, c.nnql.epsilon, c.nnql.alpha) == (2, "tiny", 6, 0.3, 0.2)
    assert c.filter == FilterConfig(num_particles=300, mode="bayes")
    assert c.env == EnvConfig(horizon=4, num_actions=5) and c.train == TrainConfig(epochs=10, patience=5, lr=0.01)
    assert c.gcn.num_bases == 2 and c.gcn.hidden_channels == 32
    js = tmp_path / "c.json"
    js.write_text(json.dumps({"nnql": {"gamma": 0.5, "epsilon_final": None}, "env": {"step_m": 2}}))
    d = resolve_config("campus-small", js, seed=9)
    assert (d.seed, d.nnql.gamma, d.nnql.k, d.env.step_m) == (9, 0.5, 4, 2.0)
    # the nested dict round-trips, so results.json's config rebuilds the same config
    assert ExperimentConfig.from_dict(c.to_dict()) == c
    assert set(c.to_dict()["gcn"]) == {"num_layers", "hidden_channels", "num_bases"}


def test_overrides_accept_dotted_keys_dicts_and_objects():
    q = ExperimentConfig.preset("quick")
    a = q.replace(**{"nnql.k": 7, "filter.num_particles": 50})
    b = q.replace(nnql={"k": 7}, filter={"num_particles": 50})
    assert a == b and a.nnql.k == 7 and a.nnql.epsilon == 0.2 and a.filter.num_particles == 50
    assert q.replace(nnql=NNQLConfig(k=2)).nnql == NNQLConfig(k=2)
    assert resolve_config("quick", None, **{"env.horizon": 3, "seed": None}).env.horizon == 3


@pytest.mark.parametrize(
    "text, match",
    [
        ("[nnql]\nlr = 0.2\n", r"c\.toml: nnql\.lr: unknown field; expected one of \[.*'alpha'"),
        ("[filter]\nparticles = 3\n", r"c\.toml: filter\.particles: unknown field"),
        ("[gcn]\nfeatures = 's'\n", r"c\.toml: gcn\.features: set per model by the runner"),
        ("[knn_k]\nk = 3\n", r"c\.toml: knn_k: expects int"),
        ("nnql = 3\n", r"c\.toml: nnql: expects a table of NNQLConfig fields"),
        ("[nnql]\nk = true\n", r"c\.toml: nnql\.k: expects int, got True"),
        ("[nnql]\nk = 2.5\n", r"nnql\.k: expects int"),
        ("[train]\nlr = nan\n", r"c\.toml: train\.lr: expects float, got nan"),
        ("[filter]\nmotion_noise_std = inf\n", r"filter\.motion_noise_std: expects float, got inf"),
        ("[nnql]\nalpha = 1.5\n", r"c\.toml: nnql\.alpha = 1\.5: NNQLConfig"),
        ("[env]\nnum_actions = 0\n", r"c\.toml: env\.num_actions = 0: EnvConfig\.num_actions: must be >= 1"),
        ("[filter]\nmode = 'x'\n", r"c\.toml: filter\.mode = 'x'"),
        ("[env]\nnum_actions = 4\n[nnql]\nstep_state = 'index'\n", r"nnql\.horizon = 10: must equal env\.horizon"),
        ("fixed_step_m = 6\n", r"c\.toml: fixed_step_m = 6: must be in 1\.\.env\.num_actions = 5"),
    ],
)
def test_bad_nested_config_is_one_line_naming_file_and_dotted_key(tmp_path, text, match):
    p = tmp_path / "c.toml"
    p.write_text('preset = "quick"\n' + text)
    with pytest.raises(ConfigError, match=match) as err:
        load_config(p)
    assert "\n" not in str(err.value)


def test_old_flat_names_are_rejected():
    with pytest.raises(ConfigError, match="nnql_lr: unknown field"):
        ExperimentConfig.from_dict({"nnql_lr": 0.2})
    with pytest.raises(ConfigError, match=r"nnql\.lr: unknown field"):
        ExperimentConfig().replace(**{"nnql.lr": 0.2})


def test_stage_key_over_sections():
    q = ExperimentConfig.preset("quick")
    k6 = q.replace(**{"nnql.k": 6})
    assert q.stage_key("nnql") != k6.stage_key("nnql") and q.stage_key("nnql.k") != k6.stage_key("nnql.k")
    assert q.stage_key("train", "gcn") == k6.stage_key("train", "gcn")
    assert q.stage_key("nnql.gamma") == k6.stage_key("nnql.gamma")
    assert q.stage_key() != k6.stage_key()
    assert q.stage_key("env", "filter") != q.replace(**{"filter.mode": "bayes"}).stage_key("env", "filter")
    with pytest.raises(ConfigError, match=r"nnql\.lr"):
        q.stage_key("nnql.lr")
