"""The env's belief observation, every-viewpoint reward, is_success and rgb_array render."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import s3g  # noqa: F401  (registers the env ids)
from s3g.env import BELIEF_ENV_ID, ENV_ID, ActiveLocalizationEnv
from s3g.env_render import RENDER_SHAPE
from s3g.episodes import ViewTable, evaluate, learning_curve
from s3g.particle_filter import FilterConfig, RouteMap
from s3g.planner import NNQL, NNQL_PRESETS, FixedStep, NNQLConfig


def _tables(length=400, seg=25, noise=1.0, seed=0):
    s = np.arange(float(length))
    place = (s // seg).astype(np.int64)
    c = int(place.max()) + 1
    rng = np.random.default_rng(seed)
    logits = 1.5 * np.eye(c)[place] + rng.normal(0.0, noise, size=(s.size, c))
    probs = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
    return ViewTable(s[::2] + 0.3, place[::2], probs[::2].astype(np.float32)), RouteMap(s, place, c)


def _env(**kw):
    table, route = _tables()
    return ActiveLocalizationEnv(table, route, filter_config=FilterConfig(num_particles=300), **kw)


def test_belief_obs_shape_bounds_and_check_env_with_render():
    env = _env(obs="belief", render_mode="rgb_array")
    assert env.observation_space.shape == (15,)
    check_env(env)  # calls render() too
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs) and obs[-1] == 1.0  # all steps left
    for t in range(10):
        obs, *_, info = env.step(9)
        assert env.observation_space.contains(obs)
        assert obs[-1] == pytest.approx((9 - t) / 10)
    img = env.render()
    assert img.shape == RENDER_SHAPE and img.dtype == np.uint8
    assert (img[:, :, 0] == 255).any() and (img == 255).all(axis=2).any()  # red marker and white histogram
    assert _env().render() is None


def test_is_success_and_rewards():
    env_f, env_e = _env(), _env(reward="every")
    for seed in range(5):
        _, info = env_f.reset(seed=seed)
        env_e.reset(seed=seed)
        assert info["is_success"] is False
        total = 0.0
        rr_true = []
        for _ in range(10):
            obs, r, term, _, info = env_f.step(4)
            _, r_e, _, _, info_e = env_e.step(4)
            rr_true.append(obs[info["true_place"]])
            total += r_e
            assert info["is_success"] == (term and info["top1"] == info["true_place"])
        assert r == pytest.approx(rr_true[-1])
        assert total == pytest.approx(np.mean(rr_true))  # paired: the same episode in both envs


def test_registered_belief_id_and_threshold():
    table, route = _tables()
    assert gym.spec(ENV_ID).reward_threshold is not None
    made = gym.make(BELIEF_ENV_ID, table=table, route=route)
    obs, _ = made.reset(seed=1)
    assert obs.shape == (15,) and made.spec.reward_threshold == gym.spec(ENV_ID).reward_threshold
    with pytest.raises(ValueError, match="obs='x'"):
        _env(obs="x")
    with pytest.raises(ValueError, match="render_mode"):
        _env(render_mode="human")


def test_obs_mode_does_not_change_the_episode():
    a = evaluate(_env(), FixedStep(3), 8, seed=2)
    b = evaluate(_env(obs="belief"), FixedStep(3), 8, seed=2)
    np.testing.assert_array_equal(a.correct, b.correct)


def test_belief_rollouts_deterministic():
    def roll(seed):
        env = _env(obs="belief")
        obs, _ = env.reset(seed=seed)
        out = [obs.tobytes()]
        for a in (3, 9, 0, 5):
            out.append(env.step(a)[0].tobytes())
        return out

    assert roll(4) == roll(4) and roll(4) != roll(5)


def test_presets_and_nnql_on_belief_state():
    assert NNQL_PRESETS["nnql-paper"] == NNQLConfig()  # the paper's planner is the default
    env = _env(obs="belief")
    agent = NNQL(15, 10, NNQL_PRESETS["nnql-belief"])
    agent.learn(env, 20, np.random.default_rng(0), progress=False)
    assert len(agent.memories) == 10 and len(agent) > 0


def test_learning_curve_matches_evaluate():
    env = _env()
    curve = learning_curve(lambda n: FixedStep(n), env, [2, 7], 6, seed=1)
    assert [c["episodes"] for c in curve] == [2, 7]
    st = evaluate(env, FixedStep(7), 6, seed=1)
    assert curve[1]["top1_all"] == st.top1 and curve[1]["top1_final"] == st.top1_per_viewpoint[-1]
