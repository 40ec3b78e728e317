"""Belief features on hand-made filters: masses, entropy, spread, layout."""

import numpy as np
import pytest

from s3g.belief import (
    MassRule,
    belief_entropy,
    belief_features,
    belief_spread_m,
    num_belief_features,
    predicted_class_mass,
)
from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap

ROUTE = RouteMap(np.arange(20.0), np.array([0] * 10 + [1] * 10), 2)


def _filter(x, w, noise=0.0):
    pf = ParticleFilter(ROUTE, FilterConfig(num_particles=len(x), motion_noise_std=noise, motion_noise_frac=0.0))
    pf.x[:] = x
    pf.w[:] = w
    pf.place[:] = ROUTE.place_at(pf.x)
    return pf


def test_predicted_mass_without_noise_hand_computed():
    pf = _filter([2.0, 8.0, 12.0, 15.0], [0.4, 0.3, 0.2, 0.1])
    # +1 m: classes 0, 0, 1, 1 -> masses 0.7 / 0.3; +3 m: 0, 1, 1, 1 -> 0.4 / 0.6; +8 m: all class 1.
    np.testing.assert_allclose(predicted_class_mass(pf, np.array([1.0, 3.0, 8.0])), [0.7, 0.6, 1.0])
    x_before = pf.x.copy()
    predicted_class_mass(pf, np.array([5.0]))
    np.testing.assert_array_equal(pf.x, x_before)  # read only


def test_predicted_mass_integrates_noise_and_clamps():
    # One particle at 9 m, σ = 1: quadrature nodes 9, 9 ± 1.73 -> classes 0, 0, 1 (weights 2/3, 1/6, 1/6).
    pf = _filter([9.0], [1.0], noise=1.0)
    np.testing.assert_allclose(predicted_class_mass(pf, np.array([0.0])), [5.0 / 6.0])
    # Far past the end: clamped onto the last frame, class 1 for every node.
    np.testing.assert_allclose(predicted_class_mass(pf, np.array([100.0])), [1.0])


def test_entropy_and_spread_hand_computed():
    assert belief_entropy(np.array([0.7, 0.3])) == pytest.approx(-(0.7 * np.log(0.7) + 0.3 * np.log(0.3)))
    assert belief_entropy(np.array([1.0, 0.0])) == 0.0
    pf = _filter([2.0, 8.0, 12.0, 15.0], [0.4, 0.3, 0.2, 0.1])
    # mean 7.1; var = 0.4*5.1^2 + 0.3*0.9^2 + 0.2*4.9^2 + 0.1*7.9^2 = 21.69
    assert belief_spread_m(pf) == pytest.approx(np.sqrt(21.69))


def test_belief_features_layout_and_bounds():
    pf = _filter([2.0, 8.0, 12.0, 15.0], [0.4, 0.3, 0.2, 0.1])
    f = belief_features(pf, step=3, horizon=10, num_actions=3)
    assert f.dtype == np.float32 and f.shape == (num_belief_features(3),) == (8,)
    np.testing.assert_allclose(f[:3], [0.7, 0.6, 0.6], rtol=1e-6)  # +1, +2, +3 m
    spread = np.sqrt(21.69)
    expected = [0.7, 0.4, -(0.7 * np.log(0.7) + 0.3 * np.log(0.3)) / np.log(2), spread / (spread + 10.0), 0.7]
    np.testing.assert_allclose(f[3:], expected, rtol=1e-6)
    assert np.all((f >= 0) & (f <= 1))
    with pytest.raises(ValueError, match="step=11"):
        belief_features(pf, step=11, horizon=10, num_actions=3)


def test_mass_rule():
    rule = MassRule(num_actions=3, horizon=10)
    state = np.array([0.2, 0.9, 0.5, 0, 0, 0, 0, 0.5], dtype=np.float32)
    assert rule.predict(state) == 2  # five steps left: the longest step
    state[-1] = 0.1
    assert rule.predict(state) == 1  # last decision: the largest predicted mass
    with pytest.raises(ValueError, match="length 7"):
        rule.predict(state[:7])


def _mass_by_loops(pf, distances):
    """predicted_class_mass the slow way: every action, quadrature node and particle on its own."""
    cfg, route = pf.config, pf.route
    nodes, weights = (0.0, -np.sqrt(3.0), np.sqrt(3.0)), (2 / 3, 1 / 6, 1 / 6)
    out = []
    for d in distances:
        sigma = cfg.motion_noise_std + cfg.motion_noise_frac * abs(d)
        mass = np.zeros(route.num_classes)
        for node, g in zip(nodes, weights, strict=True):
            for x, w in zip(pf.x, pf.w / pf.w.sum(), strict=True):
                pos = min(max(x + d + sigma * node, route.along_m[0]), route.along_m[-1])
                mass[route.place_at(np.array([pos]))[0]] += g * w
        out.append(mass.max())
    return np.array(out)


def test_predicted_mass_keeps_nothing_between_filters_and_action_counts():
    rng = np.random.default_rng(4)
    filters = []
    for n, c in ((40, 5), (7, 3)):
        route = RouteMap(np.arange(60.0), np.arange(60) // 7 % c, c)
        pf = ParticleFilter(route, FilterConfig(num_particles=n, motion_noise_std=0.4, motion_noise_frac=0.2))
        pf.x[:] = rng.uniform(-3.0, 63.0, n)
        pf.w[:] = rng.random(n)
        filters.append(pf)
    first = {}
    for rnd in range(2):  # interleaved: each call finds the other filter's or size's buffers last used
        for i, pf in enumerate(filters):
            for dist in (np.array([1.0, 4.0, 9.5]), np.arange(1.0, 11.0), np.array([2.0])):
                got = predicted_class_mass(pf, dist)
                np.testing.assert_allclose(got, _mass_by_loops(pf, dist), rtol=1e-12)
                key = (i, dist.size)
                if rnd == 0:
                    first[key] = got.tobytes()
                assert got.tobytes() == first[key]
