"""The embedded default env: one cold build under a file lock, and the belief id on the default's entry point."""

from __future__ import annotations

import multiprocessing as mp

import default_env_tasks
import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import s3g
from s3g.env import BELIEF_ENV_ID


def test_two_spawned_workers_build_the_default_data_once(tmp_path):
    cache = tmp_path / "default-env" / "key"
    ctx = mp.get_context("spawn")
    barrier = ctx.Barrier(2)
    procs = [
        ctx.Process(target=default_env_tasks.race_default_tables, args=(str(cache), barrier, str(tmp_path / f"r{i}")))
        for i in range(2)
    ]
    for p in procs:
        p.start()
    for p in procs:
        p.join(timeout=120)
    assert [p.exitcode for p in procs] == [0, 0]
    calls = (tmp_path / "default-env" / "calls").read_text().split()
    assert len(calls) == 1  # one builder; the other waited on the lock and read its tables
    assert [(tmp_path / f"r{i}").read_text() for i in range(2)] == ["4 20\n", "4 20\n"]
    assert (tmp_path / "default-env" / "key.lock").is_file()


def test_lock_is_not_taken_when_the_tables_are_cached(tmp_path, monkeypatch):
    from experiments.run import default_env

    cache = tmp_path / "key"
    spec = default_env.DefaultSpec(sessions=("EX", "WI"))
    monkeypatch.setattr(default_env, "_build_tables", default_env_tasks._fake_build)
    default_env.default_tables("EX", "WI", spec=spec, cache_dir=cache, progress=False)
    (tmp_path / "key.lock").unlink()

    def no_build(*a, **k):
        raise AssertionError("rebuilt a cached entry")

    monkeypatch.setattr(default_env, "_build_tables", no_build)
    table, route = default_env.default_tables("EX", "WI", spec=spec, cache_dir=cache, progress=False)
    assert route.num_classes == 4 and not (tmp_path / "key.lock").exists()  # warm path: no lock file touched
    np.testing.assert_array_equal(table.place, np.arange(20) // 5)


def test_belief_id_builds_from_the_default_entry_point_and_passes_check_env(tmp_path, monkeypatch):
    from experiments.run import default_env

    monkeypatch.setattr(default_env, "_build_tables", default_env_tasks._fake_build)
    kw = dict(spec=default_env.DefaultSpec(sessions=("EX", "WI")), map_session="EX", test_session="WI")
    env = gym.make(BELIEF_ENV_ID, cache_dir=tmp_path / "key", progress=False, horizon=4, **kw)
    assert env.unwrapped.obs_mode == "belief"
    assert env.spec.reward_threshold is not None
    check_env(env.unwrapped, skip_render_check=True)
    rr = gym.make(s3g.ENV_ID, cache_dir=tmp_path / "key", progress=False, horizon=4, **kw)
    assert rr.unwrapped.obs_mode == "rr" and rr.observation_space.shape == (4,)
    assert env.observation_space.shape != rr.observation_space.shape
