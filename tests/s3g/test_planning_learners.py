"""Fitted Q on a tiny deterministic MDP, oracles vs random steps, determinism."""

import numpy as np
import pytest

from s3g.env import ActiveLocalizationEnv
from s3g.episodes import ViewTable, evaluate
from s3g.errors import ModelError
from s3g.fitted_q import FittedQ, FittedQConfig, Transitions
from s3g.oracles import BeamOracle, EnvSnapshot, GreedyOracle
from s3g.particle_filter import FilterConfig, RouteMap
from s3g.planner import FixedStep, RandomStep


def _state(masses, steps_left):
    """A belief-feature state of 2 actions: predicted masses, then 4 zeros, then steps left."""
    return np.array(list(masses) + [0.0, 0.0, 0.0, 0.0, steps_left], dtype=np.float32)


def test_fitted_q_recovers_the_optimal_action_on_a_tiny_mdp():
    # Horizon 2, 2 actions. At t=1 the reward is the chosen action's predicted mass.
    # From s0, action 0 leads to masses (0.2, 0.3) (best value 0.3), action 1 to (0.9, 0.1) (0.9).
    rng = np.random.default_rng(0)
    s0, s_a0, s_a1 = _state([0.5, 0.5], 1.0), _state([0.2, 0.3], 0.5), _state([0.9, 0.1], 0.5)
    obs, act, rew, nxt, step = [s0, s0], [0, 1], [0.0, 0.0], [s_a0, s_a1], [0, 0]
    for _ in range(200):
        s = _state(rng.random(2), 0.5)
        a = int(rng.integers(2))
        obs.append(s), act.append(a), rew.append(float(s[a])), nxt.append(_state([0, 0], 0.0)), step.append(1)
    data = Transitions(np.array(obs), np.array(act), np.array(rew), np.array(nxt), np.array(step))
    q = FittedQ(2, FittedQConfig(horizon=2, ridge=1e-8)).fit(data)
    np.testing.assert_allclose(q.q_values(s0), [0.3, 0.9], atol=1e-4)
    assert q.predict(s0) == 1
    assert q.predict(_state([0.1, 0.8], 0.5)) == 1 and q.predict(_state([0.7, 0.2], 0.5)) == 0
    np.testing.assert_array_equal(q.step_of(np.stack([s0, s_a0])), [0, 1])


def _toy(length=400, seg=25, seed=0, **kw):
    s = np.arange(float(length))
    place = (s // seg).astype(np.int64)
    c = int(place.max()) + 1
    rng = np.random.default_rng(seed)
    logits = 1.5 * np.eye(c)[place] + rng.normal(0.0, 1.0, size=(s.size, c))
    probs = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
    table = ViewTable(s[::2] + 0.3, place[::2], probs[::2].astype(np.float32))
    return ActiveLocalizationEnv(table, RouteMap(s, place, c), filter_config=FilterConfig(num_particles=200), **kw)


def test_fitted_q_learn_is_deterministic_and_checks_the_state():
    a = FittedQ(10, FittedQConfig(rounds=2))
    a.learn(_toy(obs="belief", reward="every"), 12, 3)
    b = FittedQ(10, FittedQConfig(rounds=2))
    b.learn(_toy(obs="belief", reward="every"), 12, 3)
    c = FittedQ(10, FittedQConfig(rounds=2))
    c.learn(_toy(obs="belief", reward="every"), 12, 4)
    assert a.weights.tobytes() == b.weights.tobytes() != c.weights.tobytes()
    with pytest.raises(ValueError, match="obs='belief'"):
        FittedQ(10).learn(_toy(), 2, 0)
    back = FittedQ.from_bytes(a.to_bytes())
    assert back.weights.tobytes() == a.weights.tobytes() and back.config == a.config
    with pytest.raises(ModelError, match="plan.npz"):
        FittedQ.from_bytes(a.to_bytes()[:50], name="plan.npz")


def test_snapshot_restore_leaves_the_episode_unchanged():
    class Peeking:
        """Fixed 5 m steps, but runs the greedy oracle's look-ahead before each."""

        def __init__(self, env):
            self.oracle = GreedyOracle(env)

        def predict(self, obs):
            self.oracle.predict(obs)
            return 4

    env = _toy()
    plain = evaluate(env, FixedStep(5), 6, seed=3)
    peeked = evaluate(env, Peeking(env), 6, seed=3)
    np.testing.assert_array_equal(plain.correct, peeked.correct)
    snap = EnvSnapshot(env)
    env.reset(seed=0)
    snap.restore(env)
    assert env._pos == snap.pos and np.array_equal(env.filter.x, snap.x)


def test_oracles_beat_random_steps():
    env = _toy()
    rand = evaluate(env, RandomStep(np.random.default_rng(0)), 20, seed=1)
    greedy = evaluate(env, GreedyOracle(env), 20, seed=1)
    beam = evaluate(env, BeamOracle(env, beam_width=2), 20, seed=1)
    every = evaluate(env, BeamOracle(env, beam_width=2, objective="every"), 20, seed=1)
    # The greedy oracle is right at the next viewpoint whenever any action makes it so.
    assert greedy.correct[:, 1:].mean() >= rand.correct[:, 1:].mean() + 0.05
    assert beam.correct[:, -1].mean() >= rand.correct[:, -1].mean()
    assert beam.correct[:, -1].mean() == 1.0 or beam.correct[:, -1].mean() >= greedy.correct[:, -1].mean() - 0.05
    assert every.top1 >= rand.top1
    with pytest.raises(ValueError, match="objective"):
        BeamOracle(env, objective="mean")


@pytest.mark.parametrize("noise", [0.5, 0.0])
def test_the_oracles_look_ahead_is_what_step_gives(noise):
    """Every action's key and state from the batched look-ahead equal a real step's, up to the route's end."""
    from s3g.oracles import _children

    env = _toy()
    env.filter.config = FilterConfig(num_particles=200, motion_noise_std=noise)
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        _children(env)
    env.reset(seed=2)
    env._pos = float(env.table.along_m[-1]) - 4.5  # the last actions stop at the end: zero or short moves
    for _ in range(6):  # the fourth look-ahead starts at the route's end, where no action moves
        kids = _children(env)
        snap = EnvSnapshot(env)
        for a, ((correct, p_true), child) in enumerate(kids):
            _, _, _, _, info = env.step(a)
            assert correct == (info["top1"] == info["true_place"]) and p_true == info["belief"][info["true_place"]]
            stepped = EnvSnapshot(env)
            child.restore(env)
            for name in ("x", "w", "place"):
                assert getattr(env.filter, name).tobytes() == getattr(stepped, name).tobytes()
            assert env.np_random.bit_generator.state == stepped.rng_state
            assert (env._pos, env._frame, env._t) == (stepped.pos, stepped.frame, stepped.t)
            snap.restore(env)
        kids[1][1].restore(env)
    assert env._pos == float(env.table.along_m[-1])
    env._t = env.horizon
    with pytest.raises(RuntimeError, match="episode is over"):
        _children(env)
