"""The active-localization env: Gymnasium conformance, protocol and determinism."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import s3g
from s3g.env import ActiveLocalizationEnv
from s3g.episodes import ViewTable, along_track, evaluate
from s3g.particle_filter import FilterConfig, RouteMap
from s3g.planner import FixedStep, RandomStep


def _tables(length=400, seg=25, noise=1.0, seed=0):
    s = np.arange(float(length))
    place = (s // seg).astype(np.int64)
    c = int(place.max()) + 1
    rng = np.random.default_rng(seed)
    logits = 1.5 * np.eye(c)[place] + rng.normal(0.0, noise, size=(s.size, c))
    probs = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
    # The test session is sampled at different positions than the map.
    test_s = s[::2] + 0.3
    return ViewTable(test_s, place[::2], probs[::2].astype(np.float32)), RouteMap(s, place, c)


@pytest.fixture(scope="module")
def env():
    table, route = _tables()
    return ActiveLocalizationEnv(table, route, filter_config=FilterConfig(num_particles=300))


def test_check_env_explicit_tables(env):
    check_env(env, skip_render_check=True)


def test_registered_and_made_with_tables():
    assert s3g.ENV_ID in gym.registry
    table, route = _tables()
    made = gym.make(s3g.ENV_ID, table=table, route=route)
    obs, info = made.reset(seed=3)
    assert made.observation_space.contains(obs)
    assert isinstance(made.unwrapped, ActiveLocalizationEnv)
    check_env(made.unwrapped, skip_render_check=True)


def test_episode_protocol(env):
    obs, info = env.reset(seed=1)
    assert obs.dtype == np.float32 and obs.shape == (env.table.num_classes,)
    assert set(info) >= {"belief", "top1", "true_place", "position", "frame", "step"}
    np.testing.assert_allclose(info["belief"].sum(), 1.0)
    np.testing.assert_allclose(np.sort(obs)[::-1], 1.0 / np.arange(1, obs.size + 1), rtol=1e-6)
    start = info["position"]
    assert start <= env.table.along_m[-1] - 100.0  # room for ten 10 m moves
    moves = [9, 0, 4, 9, 2, 9, 9, 1, 5, 3]
    for i, a in enumerate(moves):
        obs, reward, terminated, truncated, info = env.step(a)
        assert not truncated
        assert info["step"] == i + 1
        assert info["frame"] == env.table.nearest(info["position"])
        assert info["true_place"] == env.table.place[info["frame"]]
        if i < 9:
            assert reward == 0.0 and not terminated
    assert terminated
    assert info["position"] == pytest.approx(start + sum(moves) + len(moves))
    assert reward == pytest.approx(obs[info["true_place"]]) and reward > 0
    with pytest.raises(RuntimeError):
        env.step(0)
    with pytest.raises(ValueError):
        env.reset()
        env.step(10)


def _rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    out = [obs.tobytes(), info["belief"].tobytes(), info["frame"]]
    for a in actions:
        obs, r, *_, info = env.step(a)
        out += [obs.tobytes(), info["belief"].tobytes(), info["frame"], r]
    return out


def test_deterministic_under_seed():
    table, route = _tables()
    acts = [3, 7, 1, 9, 0, 5, 5, 2, 8, 6]
    a = _rollout(ActiveLocalizationEnv(table, route), 11, acts)
    b = _rollout(ActiveLocalizationEnv(table, route), 11, acts)
    c = _rollout(ActiveLocalizationEnv(table, route), 12, acts)
    assert a == b
    assert a != c


def test_short_route_clamps_at_the_end():
    table, route = _tables(length=60, seg=20)
    env = ActiveLocalizationEnv(table, route)
    obs, info = env.reset(seed=0)
    assert info["frame"] == 0
    for _ in range(10):
        obs, r, term, _, info = env.step(9)
    assert info["position"] == pytest.approx(table.along_m[-1]) and term


def test_start_frame_option_and_bad_value(env):
    _, info = env.reset(seed=0, options={"start_frame": 5})
    assert info["frame"] == 5 and info["position"] == env.table.along_m[5]
    with pytest.raises(ValueError, match="start_frame"):
        env.reset(options={"start_frame": 10_000})


def test_filter_fuses_views_better_than_one(env):
    stats = evaluate(env, FixedStep(5), num_episodes=40, seed=0)
    assert stats.correct.shape == (40, 11) and stats.actions.shape == (40, 10)
    per_vp = stats.top1_per_viewpoint
    assert per_vp[-3:].mean() > per_vp[0] + 0.2
    assert 0.0 <= stats.top1 <= 1.0 and np.all(stats.rewards > 0)


def test_evaluate_is_repeatable(env):
    a = evaluate(env, FixedStep(2), 10, seed=4)
    b = evaluate(env, FixedStep(2), 10, seed=4)
    np.testing.assert_array_equal(a.correct, b.correct)
    r = evaluate(env, RandomStep(np.random.default_rng(0)), 10, seed=4)
    assert len(set(r.actions.ravel().tolist())) > 3
    # Paired episodes: the start view (viewpoint 0) is the same whatever the policy.
    np.testing.assert_array_equal(r.correct[:, 0], a.correct[:, 0])
    c = evaluate(env, FixedStep(2), 10, seed=5)
    assert not np.array_equal(c.correct, a.correct)


def test_bayes_mode_feeds_probabilities():
    table, route = _tables()
    env = ActiveLocalizationEnv(table, route, filter_config=FilterConfig(mode="bayes"))
    check_env(env, skip_render_check=True)


def test_mismatched_tables_raise():
    table, _ = _tables()
    _, route = _tables(length=100)
    with pytest.raises(ValueError, match="classes"):
        ActiveLocalizationEnv(table, route)


def test_along_track():
    xy = np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]])
    np.testing.assert_allclose(along_track(xy), [0.0, 5.0, 6.0])
    t = ViewTable(np.array([0.0, 1.0, 3.0]), np.array([0, 0, 1]), np.eye(2)[[0, 0, 1]])
    assert [t.nearest(x) for x in (-1.0, 0.4, 0.6, 2.1, 9.0)] == [0, 0, 1, 2, 2]


def _write_session(root, name, frames, seed):
    """A straight 2-metre-spaced route past place-specific 'buildings'; NCLT layout."""
    import cv2

    rng = np.random.default_rng(seed)
    lab_dir = root / "labels" / name / "lb3" / "Cam5"
    lab_dir.mkdir(parents=True)
    rows = []
    for i in range(frames):
        x = 2.0 * i + rng.normal(0, 0.1)
        img = np.full((40, 32), 10, np.uint8)
        img[24:] = 0
        prng = np.random.default_rng(int(x // 12))  # a place's fixed look
        h1, h2 = prng.integers(4, 20, size=2)
        img[24 - h1 : 24, :10] = 2
        img[24 - h2 : 24, 22:] = 8 if prng.random() < 0.5 else 2
        img[10:24, int(prng.integers(11, 20))] = 5
        utime = 1_000_000 * (i + 1)
        cv2.imwrite(str(lab_dir / f"{utime}.png"), img)
        rows.append(f"{utime},{x:.3f},{0.1 * i:.3f},0,0,0,0")
    gt = root / "ground_truth"
    gt.mkdir(exist_ok=True)
    (gt / f"groundtruth_{name}.csv").write_text("\n".join(rows) + "\n")


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    from s3g.baselines import KNNClassifier
    from s3g.graph_dataset import build_graph_dataset
    from s3g.places import PlaceGrid
    from s3g.training import save_model

    root = tmp_path_factory.mktemp("ds")
    _write_session(root, "MAP", 90, seed=0)
    _write_session(root, "TEST", 90, seed=1)
    ds = build_graph_dataset(root, "MAP", progress=False, cache_dir=root / "cache")
    grid = PlaceGrid.from_poses(ds.poses[:, :2], nx=6, ny=1)
    clf = KNNClassifier.fit(ds.items, ds.labels(grid), grid.num_classes, k=3)
    save_model(root / "model", clf, grid, {"merge": True})
    return root


def test_env_from_dataset_on_disk(dataset):
    from s3g.env_data import tables_from_dataset

    kw = dict(
        root=dataset,
        map_session="MAP",
        test_session="TEST",
        model_dir=dataset / "model",
        cache_dir=dataset / "cache",
        progress=False,
    )
    table, route = tables_from_dataset(**kw)
    assert len(table) == 90 and route.num_classes == 6 and table.num_classes == 6
    assert table.along_m[0] == 0.0 and 170 < table.along_m[-1] < 185  # path length of the poses
    assert set(np.unique(table.place).tolist()) == set(range(6))
    env = gym.make(s3g.ENV_ID, **kw)
    check_env(env.unwrapped, skip_render_check=True)
    stats = evaluate(env.unwrapped, FixedStep(6), 10, seed=0)
    assert stats.correct.shape == (10, 11)


def test_dataset_arguments_incomplete_or_bad(dataset):
    with pytest.raises(ValueError, match="model_dir"):
        gym.make(s3g.ENV_ID, root=dataset, map_session="MAP", test_session="TEST")
    with pytest.raises(s3g.DatasetError, match="NOPE"):
        gym.make(
            s3g.ENV_ID,
            root=dataset,
            map_session="NOPE",
            test_session="TEST",
            model_dir=dataset / "model",
            cache_dir=dataset / "cache",
            progress=False,
        )
    with pytest.raises(s3g.ModelError):
        gym.make(
            s3g.ENV_ID,
            root=dataset,
            map_session="MAP",
            test_session="TEST",
            model_dir=dataset / "absent",
            progress=False,
        )


def test_embedded_default_pipeline_small(tmp_path):
    """The no-dataset path end to end on a tiny world: build, cache, reuse."""
    import time

    from experiments.run.default_env import DefaultSpec

    spec = DefaultSpec(world_preset="tiny", route_length=100.0, sessions=("EX", "WI"), val_session="WI", epochs=2)
    kw = dict(spec=spec, map_session="EX", test_session="WI", cache_dir=tmp_path, progress=False)
    env = gym.make(s3g.ENV_ID, **kw)
    check_env(env.unwrapped, skip_render_check=True)
    assert (tmp_path / "data" / ".complete").is_file() and (tmp_path / "model" / ".complete").is_file()
    t0 = time.perf_counter()
    again = gym.make(s3g.ENV_ID, **kw).unwrapped
    assert time.perf_counter() - t0 < 5.0  # warm: tables read from the cache
    np.testing.assert_array_equal(again.table.scores, env.unwrapped.table.scores)
    with pytest.raises(ValueError, match="SU"):
        gym.make(s3g.ENV_ID, spec=spec, test_session="SU", cache_dir=tmp_path)


@pytest.mark.skipif(
    not __import__("os").environ.get("S3G_SLOW"), reason="renders a campus (~1 min cold); set S3G_SLOW=1"
)
def test_embedded_default_no_arguments():
    env = gym.make(s3g.ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (100,)


def test_import_s3g_registers_without_importing_the_simulator():
    import subprocess
    import sys

    code = (
        "import sys, gymnasium, s3g\n"
        "assert s3g.ENV_ID in gymnasium.registry\n"
        "assert gymnasium.registry[s3g.ENV_ID].entry_point == 'experiments.run.default_env:make_env'\n"
        "bad = {'experiments', 'worlds', 'render', 'pybullet'} & set(sys.modules)\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_env_config_equals_keywords_and_keywords_override_it():
    from s3g.env import EnvConfig

    table, route = _tables()
    fc = FilterConfig(num_particles=200)
    by_cfg = ActiveLocalizationEnv(
        table, route, filter_config=fc, config=EnvConfig(horizon=3, num_actions=4, step_m=2.0)
    )
    by_kw = ActiveLocalizationEnv(table, route, filter_config=fc, horizon=3, num_actions=4, step_m=2.0)
    assert by_cfg.config == by_kw.config == EnvConfig(3, 4, 2.0) and by_cfg.action_space.n == 4
    a = evaluate(by_cfg, FixedStep(2, 4), 5, seed=1)
    b = evaluate(by_kw, FixedStep(2, 4), 5, seed=1)
    assert a.correct.shape == (5, 4) and np.array_equal(a.correct, b.correct)
    assert ActiveLocalizationEnv(table, route).config == EnvConfig()  # the defaults of the old signature
    mixed = ActiveLocalizationEnv(table, route, config=EnvConfig(horizon=3), horizon=6)
    assert mixed.config == EnvConfig(horizon=6) and mixed.horizon == 6
    with pytest.raises(ValueError, match=r"EnvConfig\.step_m"):
        EnvConfig(step_m=0.0)


def test_step_before_reset_is_a_clear_error():
    table, route = _tables()
    env = ActiveLocalizationEnv(table, route)
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        env.step(0)
    env.reset(seed=0)
    env.step(0)  # fine once an episode exists


@pytest.mark.parametrize("action", [10, -1, 2.0, "3", None])
def test_step_refuses_actions_outside_the_space(env, action):
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not in Discrete"):
        env.step(action)
    assert env._t == 0  # nothing moved
