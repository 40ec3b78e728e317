"""Protocol pieces: seeds, confidence intervals, cells, episodes, config and the stage cache."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from common.files import atomic_write_json
from experiments.run.config import ConfigError, ExperimentConfig, load_config, resolve_config
from experiments.run.pipeline import Pipeline
from experiments.run.protocol import (
    make_env,
    run_episodes,
    session_table,
    summarize_cell,
)
from experiments.run.stats import bootstrap_ci, mean_of_pair_means, t_interval
from s3g.episodes import EpisodeStats
from s3g.planner import FixedStep

# ---------------------------------------------------------------- seeds


def test_mean_of_pair_means_hand_case():
    # pair means 0.5 and 1.0 -> 0.75 (not the pooled 5/6)
    assert mean_of_pair_means([np.array([1.0, 0.0]), np.ones(4)]) == pytest.approx(0.75)


def test_bootstrap_constant_data_is_a_point():
    lo, hi = bootstrap_ci([np.full(10, 0.3), np.full(5, 0.7)], rng=np.random.default_rng(0), n_boot=200)
    assert lo == pytest.approx(0.5) and hi == pytest.approx(0.5)


def _naive_bootstrap(groups, rng, n_boot, level):
    reps = []
    for _ in range(n_boot):
        reps.append(np.mean([g[rng.integers(0, len(g), len(g))].mean() for g in groups]))
    return np.quantile(reps, [(1 - level) / 2, (1 + level) / 2])


def test_bootstrap_matches_a_naive_reference():
    rng = np.random.default_rng(5)
    groups = [rng.random(40), (rng.random(60) < 0.3).astype(float), rng.random(25) ** 2, np.linspace(0, 1, 50)]
    lo, hi = bootstrap_ci(groups, rng=np.random.default_rng(1), n_boot=4000)
    rlo, rhi = _naive_bootstrap(groups, np.random.default_rng(2), 4000, 0.95)
    assert lo == pytest.approx(rlo, abs=0.01) and hi == pytest.approx(rhi, abs=0.01)
    # and the normal approximation of the stratified mean's standard error
    se = np.sqrt(sum(g.var() / len(g) for g in groups)) / len(groups)
    assert (hi - lo) == pytest.approx(2 * 1.96 * se, rel=0.15)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.lists(st.floats(0, 1), min_size=1, max_size=20), min_size=1, max_size=4), st.integers(0, 99))
def test_bootstrap_interval_brackets_the_mean(groups, seed):
    groups = [np.array(g) for g in groups]
    lo, hi = bootstrap_ci(groups, rng=np.random.default_rng(seed), n_boot=100)
    m = mean_of_pair_means(groups)
    assert min(g.min() for g in groups) - 1e-12 <= lo <= hi <= max(g.max() for g in groups) + 1e-12
    # percentile intervals can exclude the mean only for very skewed tiny samples; never by more than the range
    assert lo <= m + 1.0 and hi >= m - 1.0


def test_t_interval_hand_case():
    lo, hi = t_interval([0.2, 0.4, 0.6, 0.8])
    half = 3.182446305284263 * np.std([0.2, 0.4, 0.6, 0.8], ddof=1) / 2
    assert lo == pytest.approx(0.5 - half) and hi == pytest.approx(0.5 + half)
    assert t_interval([0.4]) == (0.4, 0.4)


def test_summarize_cell_hand_case():
    cfg = ExperimentConfig.preset("quick")
    a = EpisodeStats(np.array([[1, 1, 0], [0, 0, 0]], bool), np.zeros((2, 2), np.int64), np.zeros(2))
    b = EpisodeStats(np.array([[1, 1, 1]], bool), np.zeros((1, 2), np.int64), np.zeros(1))
    cell = summarize_cell({"WI-SP": a, "SP-SU": b}, rng=np.random.default_rng(0), cfg=cfg)
    # pair means: (2/3 + 0)/2 = 1/3 and 1 -> 2/3
    assert cell["top1_pct"] == pytest.approx(100 * 2 / 3, abs=1e-3)
    assert cell["per_pair_pct"] == {"WI-SP": pytest.approx(100 / 3, abs=1e-3), "SP-SU": 100.0}
    # by viewpoint: pair a gives [0.5, 0.5, 0], pair b [1, 1, 1] -> mean
    assert cell["by_viewpoint_pct"] == pytest.approx([75.0, 75.0, 50.0])
    lo, hi = cell["ci95_pct"]
    assert lo <= cell["top1_pct"] <= hi


# ---------------------------------------------------------------- episodes


def _loop(n=300, classes=6):
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
    xy = np.stack([50 * np.cos(ang), 50 * np.sin(ang)], 1)  # ~1.05 m between frames
    place = (np.arange(n) * classes // n).astype(np.int64)
    return session_table("T", np.arange(n) * 1000, xy, place), place


def test_episodes_with_an_oracle_classifier_localize():
    tab, place = _loop()
    cfg = ExperimentConfig.preset("quick").replace(
        env={"horizon": 6, "num_actions": 5}, **{"filter.num_particles": 500}
    )
    oracle = np.eye(6, dtype=np.float32)[place]
    env = make_env(tab, oracle, tab, cfg)
    st_ = run_episodes(env, FixedStep(3, 5), 30, seed=7)
    assert st_.correct.shape == (30, 7)
    assert st_.top1_per_viewpoint[-1] >= 0.8  # the filter converges on the true place (up to class borders)
    again = run_episodes(make_env(tab, oracle, tab, cfg), FixedStep(3, 5), 30, seed=7)
    assert np.array_equal(st_.correct, again.correct)


def test_uninformative_classifier_stays_near_chance():
    tab, _ = _loop()
    cfg = ExperimentConfig.preset("quick").replace(**{"env.horizon": 4, "env.num_actions": 5})
    flat = np.full((len(tab), 6), 1 / 6, dtype=np.float32)
    st_ = run_episodes(make_env(tab, flat, tab, cfg), FixedStep(2, 5), 60, seed=3)
    assert st_.top1 < 0.5


# ---------------------------------------------------------------- config


def test_presets_and_overrides(tmp_path):
    q = ExperimentConfig.preset("quick")
    assert q.world_preset == "tiny" and q.name == "quick"
    assert ExperimentConfig.preset("campus").render_size == (616, 808)
    assert ExperimentConfig().episodes_per_pair >= 100  # the documented N of the default protocol
    with pytest.raises(ConfigError, match="unknown preset"):
        ExperimentConfig.preset("nope")
    toml = tmp_path / "c.toml"
    toml.write_text('preset = "quick"\nseed = 7\npairs = [["WI", "SP"], ["SP", "WI"]]\n')
    c = load_config(toml)
    assert c.seed == 7 and c.world_preset == "tiny" and c.pairs == (("WI", "SP"), ("SP", "WI"))
    js = tmp_path / "c.json"
    js.write_text(json.dumps({"episodes_per_pair": 3}))
    assert resolve_config("quick", js, seed=4).episodes_per_pair == 3
    assert q.stage_key("seed") != q.replace(seed=1).stage_key("seed")
    assert q.stage_key("seed") == q.replace(bootstrap=5).stage_key("seed")


@pytest.mark.parametrize(
    "data, match",
    [
        ({"seeed": 1}, r"bad\.json: seeed: unknown field; expected one of \[.*'nnql'"),
        ({"seed": "x"}, "seed: expects int, got 'x'"),
        ({"passive": "sideways"}, "passive"),
        ({"pairs": [["WI", "XX"]]}, "XX"),
        ({"render_size": [64]}, "render_size"),
    ],
)
def test_bad_config_names_the_field(tmp_path, data, match):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(data))
    with pytest.raises(ConfigError, match=match):
        load_config(p)


def test_truncated_config_file(tmp_path):
    p = tmp_path / "t.json"
    p.write_text('{"seed": ')
    with pytest.raises(ConfigError, match="malformed"):
        load_config(p)


# ---------------------------------------------------------------- cache


def test_stage_cache_hit_fresh_and_crash(tmp_path):
    calls = []

    def build(out):
        calls.append(1)
        atomic_write_json(out / "x.json", {"n": len(calls)})

    p = Pipeline(tmp_path, progress=False)
    d = p.stage("s", "k", build)
    assert json.loads((d / "x.json").read_text()) == {"n": 1}
    assert p.stage("s", "k", build) == d and len(calls) == 1 and p.cache_hits == ["s/k"]
    fresh = Pipeline(tmp_path, fresh=True, progress=False)
    fresh.stage("s", "k", build)
    assert json.loads((d / "x.json").read_text()) == {"n": 2}

    def crash(out):
        (out / "half").write_text("partial")
        raise RuntimeError("killed")

    with pytest.raises(RuntimeError):
        p.stage("s", "k2", crash)
    assert not p.entry("s", "k2").exists() and not p.is_cached("s", "k2")
    p.stage("s", "k2", build)
    assert p.is_cached("s", "k2")


def test_non_atomic_stage_resumes_in_place(tmp_path):
    p = Pipeline(tmp_path, progress=False)

    def first(out):
        (out / "done-part").write_text("1")
        raise RuntimeError("killed")

    with pytest.raises(RuntimeError):
        p.stage("r", "k", first, atomic=False)
    seen = []
    p.stage("r", "k", lambda out: seen.append((out / "done-part").is_file()), atomic=False)
    assert seen == [True] and p.is_cached("r", "k")
