"""NNQL learns a known optimal policy; save/load; passive baselines."""

import gymnasium as gym
import numpy as np
import pytest

from s3g.errors import ModelError
from s3g.planner import NNQL, FixedStep, NNQLConfig, RandomStep


class _TwoStepMDP(gym.Env):
    """Two decisions, reward only at the end; the optimal plan is action 7 then action 2.

    From the start state s0, action 7 leads to s1 and any other action to s2.
    From s1 the final action 2 pays 1.0 and others 0; from s2 every action pays 0.5.
    So Q*(s0, 7) = 0.9 * 1.0 beats Q*(s0, a != 7) = 0.9 * 0.5: the first choice is
    only learnable by bootstrapping through the discounted value of s1.
    States are noisy one-hot vectors, so the memory holds many distinct states.
    """

    observation_space = gym.spaces.Box(-1.0, 2.0, shape=(3,), dtype=np.float32)
    action_space = gym.spaces.Discrete(10)

    def _obs(self, k):
        return (np.eye(3)[k] + self.np_random.normal(0, 0.02, 3)).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.state, self.t = 0, 0
        return self._obs(0), {}

    def step(self, action):
        self.t += 1
        if self.t == 1:
            self.state = 1 if action == 7 else 2
            return self._obs(self.state), 0.0, False, False, {}
        reward = (1.0 if action == 2 else 0.0) if self.state == 1 else 0.5
        return self._obs(self.state), reward, True, False, {}


@pytest.fixture(scope="module")
def trained():
    # A small novelty radius: these states are 0.02-noisy one-hots, not RR vectors, and
    # the default 0.5 would keep one entry per state and action, so k = 4 would mix states.
    env = _TwoStepMDP()
    agent = NNQL(3, 10, NNQLConfig(epsilon=0.3, alpha=0.3, capacity=20_000, novelty_radius=1e-3))
    returns = agent.learn(env, 1500, np.random.default_rng(0), progress=False)
    return agent, returns


def test_nnql_learns_the_optimal_plan(trained):
    agent, returns = trained
    rng = np.random.default_rng(1)
    for k, best in ((0, 7), (1, 2)):
        for _ in range(20):
            obs = (np.eye(3)[k] + rng.normal(0, 0.02, 3)).astype(np.float32)
            assert agent.predict(obs) == best
    q0 = agent.q_values(np.eye(3, dtype=np.float32)[0])
    # Q(s0, 7) -> 0.9 * 1.0; the others -> 0.9 * 0.5 (mean of neighbours, roughly).
    assert abs(q0[7] - 0.9) < 0.1
    assert np.all(np.delete(q0, 7) < 0.6)
    assert returns[-300:].mean() > returns[:100].mean()


def test_predict_is_deterministic(trained):
    agent, _ = trained
    obs = np.array([0.9, 0.1, 0.0], dtype=np.float32)
    assert len({agent.predict(obs) for _ in range(5)}) == 1


def test_knn_mean_matches_brute_force():
    rng = np.random.default_rng(2)
    agent = NNQL(5, 3, NNQLConfig(k=4))
    for _ in range(200):
        agent.memory.add(rng.random(5).astype(np.float32), 1, float(rng.random()))
    s = rng.random(5).astype(np.float32)
    m = agent.memory
    d = np.linalg.norm(m.x[: m.n].astype(np.float64) - s, axis=1)
    expected = m.q[: m.n][np.argsort(d)[:4]].mean()
    assert agent.q_values(s)[1] == pytest.approx(expected)
    assert agent.q_values(s)[0] == 0.0  # empty memory -> q_init


def _two_state_agent(**cfg):
    agent = NNQL(2, 2, NNQLConfig(k=2, novelty_radius=1e-3, **cfg))
    agent.memory.add(np.array([0.0, 0.0], np.float32), 0, 0.2)
    agent.memory.add(np.array([1.0, 0.0], np.float32), 0, 0.6)
    agent.memory.add(np.array([0.5, 0.5], np.float32), 1, 5.0)  # another action: untouched
    return agent


def test_update_rule_hand_computed_constant_rate():
    agent = _two_state_agent(alpha=0.5, alpha_schedule="constant")
    delta = agent.update(np.array([0.5, 0.5], np.float32), 0, target=1.0)
    # Q = (0.2 + 0.6) / 2 = 0.4, delta = 0.6, neighbours += 0.3, new state stored at 0.4 + 0.3.
    assert delta == pytest.approx(0.6)
    np.testing.assert_allclose(agent.memory.q[:4], [0.5, 0.9, 5.0, 0.7])
    agent.update(np.array([0.5, 0.5], np.float32), 0, target=1.0)  # a duplicate is not stored
    assert len(agent) == 4


def test_update_rule_hand_computed_visit_rate():
    agent = _two_state_agent(alpha=0.1)  # schedule "visits": rate max(0.1, 1 / visits)
    agent.update(np.array([0.5, 0.5], np.float32), 0, target=1.0)
    # Q = 0.4, delta = 0.6; the neighbours' 2nd visit -> rate 1/2; the new entry = its target.
    np.testing.assert_allclose(agent.memory.q[:4], [0.5, 0.9, 5.0, 1.0])
    np.testing.assert_array_equal(agent.memory.visits[:4], [2, 2, 1, 1])
    agent.update(np.array([0.9, 0.0], np.float32), 0, target=0.0)
    # Neighbours of (0.9, 0): (1, 0) at q 0.9 and (0.5, 0.5) at q 1.0 -> Q = 0.95, delta = -0.95;
    # rates 1/3 and 1/2.
    np.testing.assert_allclose(agent.memory.q[[1, 3]], [0.9 - 0.95 / 3, 1.0 - 0.95 / 2])
    assert agent.memory.q[4] == 0.0 and len(agent) == 5


def test_capacity_bounds_memory():
    agent = NNQL(2, 1, NNQLConfig(capacity=5, novelty_radius=1e-3))
    rng = np.random.default_rng(3)
    for _ in range(50):
        agent.update(rng.random(2).astype(np.float32), 0, 1.0)
    assert len(agent) == 5


def test_save_load_round_trip(trained, tmp_path):
    agent, _ = trained
    path = agent.save(tmp_path / "nnql.npz")
    back = NNQL.load(path)
    assert back.config == agent.config and len(back) == len(agent)
    for obs in np.random.default_rng(4).random((10, 3)).astype(np.float32):
        np.testing.assert_allclose(back.q_values(obs), agent.q_values(obs))
    assert not list(tmp_path.glob(".*tmp*"))


def test_corrupt_or_missing_file_is_a_clear_error(trained, tmp_path):
    agent, _ = trained
    path = agent.save(tmp_path / "nnql.npz")
    data = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelError, match="cut.npz"):
        NNQL.load(tmp_path / "cut.npz")
    with pytest.raises(ModelError, match="not found"):
        NNQL.load(tmp_path / "absent.npz")
    np.savez(tmp_path / "other.npz", meta=np.array('{"format": "x"}'))
    with pytest.raises(ModelError, match="format"):
        NNQL.load(tmp_path / "other.npz")


def test_passive_baselines():
    assert FixedStep(3).predict(np.zeros(4)) == 2
    with pytest.raises(ValueError):
        FixedStep(11)
    a = [RandomStep(np.random.default_rng(5)).predict(None) for _ in range(3)]
    r = RandomStep(np.random.default_rng(5))
    draws = [r.predict(None) for _ in range(2000)]
    assert set(draws) == set(range(10)) and a[0] == draws[0]


@pytest.mark.parametrize("classes", [1, 2, 12, 40])
def test_grouped_knn_is_exact(classes):
    """The bounded group search returns the brute-force neighbours, RR states or not."""
    from s3g.ranking import reciprocal_rank
    from s3g.state_memory import StateMemory

    rng = np.random.default_rng(classes)
    n = 3000
    logits = rng.normal(0, 1, (n, classes)) + 3 * np.eye(classes)[rng.integers(classes, size=n)]
    for x in (reciprocal_rank(logits), rng.random((n, classes)).astype(np.float32)):
        mem = StateMemory(classes, 4)
        act = rng.integers(0, 3, size=n)  # action 3 stays empty
        mem.set_all(x[:-100], act[:-100], rng.random(n - 100))
        for row, a in zip(x[-100:], act[-100:], strict=True):
            mem.add(row, int(a), 0.0)
        mem.add(x[0], 3, 0.0)  # one state for action 3: fewer than k
        queries = np.concatenate([reciprocal_rank(rng.normal(0, 1, (20, classes))), x[:20] + 1e-3])
        for s in queries.astype(np.float32):
            rows, d2 = mem.knn(s, 4)
            slow_rows, slow_d2 = mem.knn(s, 4, shortcut=False)  # the group loop read to its end
            np.testing.assert_array_equal(rows, slow_rows)
            np.testing.assert_array_equal(d2, slow_d2)
            ref_rows, ref_d2 = mem.knn_brute(s, 4)
            np.testing.assert_allclose(np.sort(d2, axis=1), np.sort(ref_d2, axis=1), atol=1e-5)
            ok = rows >= 0
            np.testing.assert_array_equal(ok, ref_rows >= 0)
            exact = ((mem.x[rows[ok]].astype(np.float64) - s) ** 2).sum(axis=1)
            np.testing.assert_allclose(exact, d2[ok], atol=1e-5)
            assert np.all(mem.act[rows[ok]] == np.nonzero(ok)[0])
            all_d = ((mem.x[: mem.n].astype(np.float64) - s) ** 2).sum(axis=1)
            ref0 = np.sort(all_d[mem.act[: mem.n] == 0])[:4]  # independent reference
            np.testing.assert_allclose(np.sort(d2[0]), ref0, atol=1e-5)
        assert (rows[3] >= 0).sum() == 1


def test_knn_shortcut_is_taken_exactly_when_the_group_loop_falls_back(monkeypatch):
    """The shortcut's prediction against what the group loop actually does, query by query."""
    from s3g.ranking import reciprocal_rank
    from s3g.state_memory import StateMemory

    rng = np.random.default_rng(7)
    n, classes, actions = 600, 60, 3
    mem = StateMemory(classes, actions)
    base = rng.normal(0, 1, (classes, classes))  # states cluster around one RR pattern per class
    states = reciprocal_rank(base[rng.integers(classes, size=n)] + 0.3 * rng.normal(0, 1, (n, classes)))
    for row in states:
        mem.add(row, int(rng.integers(0, actions)), 0.0)
    fell_back = []
    brute = mem._brute
    monkeypatch.setattr(mem, "_brute", lambda *a: (fell_back.append(True), brute(*a))[1])
    queries = reciprocal_rank(base[rng.integers(classes, size=100)] + 0.3 * rng.normal(0, 1, (100, classes)))
    taken = {True: 0, False: 0}
    for s in np.concatenate([queries, states[:50]]).astype(np.float32):
        for k in (1, 4):
            fell_back.clear()
            mem.knn(s, k, shortcut=False)
            loop_fell_back = bool(fell_back)
            bound = mem._group_bounds(s)
            need = np.minimum(mem.counts, k)
            pred = mem._must_fall_back(np.argsort(bound, kind="stable"), bound, need, s, float(np.dot(s, s)))
            assert pred == loop_fell_back  # a shortcut exactly where the loop falls back
            taken[pred] += 1
    assert taken[True] > 20 and taken[False] > 20  # both outcomes are exercised


def test_novelty_radius_merges_near_duplicates():
    agent = NNQL(3, 1)  # default radius 0.5
    agent.update(np.array([1.0, 0.5, 0.33], np.float32), 0, 1.0)
    agent.update(np.array([1.0, 0.33, 0.5], np.float32), 0, 0.0)  # ranks 2, 3 swapped: 0.24 away
    assert len(agent) == 1 and agent.memory.visits[0] == 2
    assert agent.memory.q[0] == pytest.approx(0.5)  # running mean of the two targets
    agent.update(np.array([0.5, 1.0, 0.33], np.float32), 0, 1.0)  # another top class: 0.71 away
    assert len(agent) == 2


class _StepPatternMDP(gym.Env):
    """Three decisions from an uninformative observation; the right action is the step index.

    The observation is the same one-hot vector at every step, so only the step index
    tells the steps apart. The final reward is the fraction of steps ``t`` whose action
    was ``t``, plus Gaussian noise (std 0.3, several times the 1/3 gained by one right
    action): the optimal plan 0, 1, 2 earns 1 on average, any constant plan 1/3.
    """

    observation_space = gym.spaces.Box(0.0, 1.0, shape=(3,), dtype=np.float32)
    action_space = gym.spaces.Discrete(4)
    obs = np.array([1.0, 0.5, 1 / 3], np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t, self.hits = 0, 0
        return self.obs.copy(), {"step": 0}

    def step(self, action):
        self.hits += int(action == self.t)
        self.t += 1
        done = self.t == 3
        reward = self.hits / 3 + self.np_random.normal(0.0, 0.3) if done else 0.0
        return self.obs.copy(), float(reward), done, False, {"step": self.t}


def _rollout(agent, env, episodes=50):
    """Mean noise-free score (hits / 3) of the greedy policy, step index counted by the planner."""
    total = 0.0
    for ep in range(episodes):
        obs, _ = env.reset(seed=ep)
        agent.reset_episode()
        for _ in range(3):
            obs, _, _, _, _ = env.step(agent.predict(obs))
        total += env.hits / 3
    return total / episodes


def test_step_index_state_learns_a_step_dependent_plan(tmp_path):
    env = _StepPatternMDP()
    cfg = dict(alpha=0.05, epsilon=0.5, epsilon_final=0.0, horizon=3)
    new = NNQL(3, 4, NNQLConfig(step_state="index", targets="mc", **cfg))
    new.learn(env, 600, np.random.default_rng(0), progress=False)
    assert [new.predict(env.obs, step=t) for t in range(3)] == [0, 1, 2]
    assert _rollout(new, env) == 1.0  # the planner's own step counter, as s3g.episodes.evaluate uses it
    # The paper's state (RR vector only) holds one state here: at best one step in three is right.
    old = NNQL(3, 4, NNQLConfig(**cfg))
    old.learn(env, 600, np.random.default_rng(0), progress=False)
    assert _rollout(old, env) <= 1 / 3 + 1e-9
    back = NNQL.load(new.save(tmp_path / "idx.npz"))
    assert back.config == new.config and len(back) == len(new) and len(back.memories) == 3
    for t in range(3):
        np.testing.assert_allclose(back.q_values(env.obs, t), new.q_values(env.obs, t))


class _NoisyConstant(_StepPatternMDP):
    """Three decisions from one state; the final reward is 0.1 per action 2 taken, plus N(0, 0.5)."""

    def step(self, action):
        self.hits += int(action == 2)
        self.t += 1
        done = self.t == 3
        reward = 0.1 * self.hits + self.np_random.normal(0.0, 0.5) if done else 0.0
        return self.obs.copy(), float(reward), done, False, {"step": self.t}


def test_slow_rate_and_decaying_epsilon_pick_the_best_constant_action_under_noise():
    """Action 2 is best by 0.1 (at the last step) against noise of std 0.5.

    The experiment runner's former settings (rate 0.2, constant ε = 0.2) average
    over the last ~5 targets of an entry, so the noise decides; a running mean with a
    0.002 floor and ε decayed from 1 to 0.2 picks action 2 for every seed tried.
    """
    new = NNQLConfig(alpha=0.002, epsilon=1.0, epsilon_final=0.2, targets="mc", horizon=3)
    for seed in range(3):
        agent = NNQL(3, 4, new)
        agent.learn(_NoisyConstant(), 3000, np.random.default_rng(seed), progress=False)
        assert agent.predict(_NoisyConstant.obs) == 2
    old = NNQL(3, 4, NNQLConfig(alpha=0.2, epsilon=0.2, horizon=3))
    old.learn(_NoisyConstant(), 3000, np.random.default_rng(2), progress=False)
    assert old.predict(_NoisyConstant.obs) != 2


def test_format_1_files_still_load(trained, tmp_path):
    import json

    agent, _ = trained
    n = len(agent)
    cfg = {
        k: v for k, v in agent.config.__dict__.items() if k not in ("step_state", "horizon", "targets", "epsilon_final")
    }
    meta = {"format": "s3g-nnql-1", "state_dim": 3, "num_actions": 10, "config": cfg}
    m = agent.memory
    np.savez(
        tmp_path / "v1.npz",
        meta=np.array(json.dumps(meta)),
        x=m.x[:n],
        action=m.act[:n],
        q=m.q[:n],
        visits=m.visits[:n],
    )
    back = NNQL.load(tmp_path / "v1.npz")
    np.testing.assert_allclose(back.q_values(np.eye(3, dtype=np.float32)[0]), agent.q_values(np.eye(3)[0]))
