"""Particle filter: hand-computed updates, unbiased resampling, convergence on toy routes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from s3g.episodes import ViewTable
from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap, systematic_resample
from s3g.ranking import reciprocal_rank


def _route(length=200, seg=20):
    s = np.arange(float(length))
    place = (s // seg).astype(np.int64)
    return RouteMap(s, place, int(place.max()) + 1)


def _filter_at(route, x, **cfg):
    pf = ParticleFilter(route, FilterConfig(num_particles=len(x), **cfg))
    pf.reset(np.random.default_rng(0))
    pf.x[:] = x
    pf.place[:] = route.place_at(pf.x)
    return pf


def test_additive_update_hand_computed():
    route = RouteMap(np.array([0.0, 1.0, 2.0]), np.array([0, 1, 2]), 3)
    pf = _filter_at(route, np.array([0.0, 1.0, 2.0, 2.0]))
    pf.w[:] = [0.1, 0.2, 0.3, 0.4]
    pf.update(np.array([1.0, 0.5, 1 / 3]))
    # w + rr[c] = [1.1, 0.7, 0.3+1/3, 0.4+1/3], total = 3.1 + 2/3
    raw = np.array([1.1, 0.7, 0.3 + 1 / 3, 0.4 + 1 / 3])
    np.testing.assert_allclose(pf.w, raw / raw.sum())
    np.testing.assert_allclose(pf.belief(), [raw[0], raw[1], raw[2] + raw[3]] / raw.sum())
    assert pf.top1() == 2  # 0.633 + 0.733 > 1.1


def test_bayes_update_hand_computed():
    route = RouteMap(np.array([0.0, 1.0, 2.0]), np.array([0, 1, 2]), 3)
    pf = _filter_at(route, np.array([0.0, 1.0, 2.0, 2.0]), mode="bayes", prob_floor=0.05)
    pf.w[:] = [0.1, 0.2, 0.3, 0.4]
    pf.update(np.array([0.5, 0.49, 0.01]))  # 0.01 is floored to 0.05
    raw = np.array([0.1 * 0.5, 0.2 * 0.49, 0.3 * 0.05, 0.4 * 0.05])
    np.testing.assert_allclose(pf.w, raw / raw.sum())
    assert pf.top1() == 1


def test_motion_without_noise_is_exact_and_clamped():
    route = _route(100)
    pf = _filter_at(route, np.array([0.0, 50.0, 95.0]), motion_noise_std=0.0, motion_noise_frac=0.0)
    pf.move(7.0, np.random.default_rng(1))
    np.testing.assert_allclose(pf.x, [7.0, 57.0, 99.0])
    np.testing.assert_array_equal(pf.place, route.place[[7, 57, 99]])


def test_motion_noise_statistics():
    route = _route(10_000, seg=100)
    pf = _filter_at(route, np.full(20_000, 5000.0), motion_noise_std=0.5, motion_noise_frac=0.1)
    pf.move(10.0, np.random.default_rng(2))
    assert abs(pf.x.mean() - 5010.0) < 0.05
    assert abs(pf.x.std() - 1.5) < 0.03  # 0.5 + 0.1 * 10


@settings(max_examples=50, deadline=None)
@given(
    gaps=st.lists(st.floats(0.3, 5.0), min_size=1, max_size=30),
    xs=st.lists(st.floats(-5.0, 160.0), min_size=1, max_size=20),
)
def test_place_at_is_nearest_frame(gaps, xs):
    s = np.concatenate([[0.0], np.cumsum(gaps)])
    place = np.arange(s.size) % 7
    route = RouteMap(s, place, 7, resolution=0.01)
    x = np.array(xs)
    got = route.place_at(x)
    near = np.abs(s[None, :] - x[:, None])
    expected = place[np.argmin(near, axis=1)]
    # Away from the decision boundaries (within one grid cell), the answer is exact.
    srt = np.sort(near, axis=1)
    clear = (srt[:, 1] - srt[:, 0] > 0.03) if s.size > 1 else np.ones(x.size, bool)
    np.testing.assert_array_equal(got[clear], expected[clear])
    # The no-temporaries variant gives the same classes and leaves its scratch as it says.
    into, cells = np.zeros(x.size, np.int64), np.zeros(x.size, np.int64)
    scratch = x.copy()
    assert route.place_at_into(scratch, cells, into) is into
    np.testing.assert_array_equal(into, got)
    # The lookup table behind both, read as cell_table documents it.
    origin, per_m, classes = route.cell_table()
    cell = np.clip(np.trunc((x - origin) * per_m).astype(np.int64), 0, classes.size - 1)
    np.testing.assert_array_equal(classes[cell], got)


def test_systematic_resampling_is_unbiased():
    rng = np.random.default_rng(3)
    w = np.array([0.05, 0.3, 0.013, 0.4, 0.237])
    n, draws = w.size, 20_000
    counts = np.stack([np.bincount(systematic_resample(w, rng), minlength=n) for _ in range(draws)])
    expected = n * w
    # Mean count -> N w (standard error < 0.5 / sqrt(draws) since counts are floor/ceil).
    np.testing.assert_allclose(counts.mean(axis=0), expected, atol=4 * 0.5 / np.sqrt(draws))
    # Low variance: every count is floor(N w) or ceil(N w).
    assert np.all(counts >= np.floor(expected)) and np.all(counts <= np.ceil(expected))
    assert np.all(counts.sum(axis=1) == n)


def test_resampling_keeps_particles_and_equalises_weights():
    route = _route()
    pf = _filter_at(route, np.array([10.0, 30.0, 50.0, 70.0]))
    pf.w[:] = [0.0, 0.0, 1.0, 0.0]
    assert pf.maybe_resample(np.random.default_rng(4))
    np.testing.assert_array_equal(pf.x, [50.0] * 4)
    np.testing.assert_array_equal(pf.place, [2] * 4)
    np.testing.assert_allclose(pf.w, 0.25)


def test_no_resampling_when_threshold_zero():
    pf = _filter_at(_route(), np.array([10.0, 30.0]), resample_threshold=0.0)
    pf.w[:] = [1.0, 0.0]
    assert not pf.maybe_resample(np.random.default_rng(0))
    np.testing.assert_array_equal(pf.x, [10.0, 30.0])


def _run_filter(route, table, starts, rng, mode="additive", moves=10, step=5.0):
    """Fraction of episodes whose top-1 is right after ``moves`` moves."""
    meas = table.rr if mode == "additive" else table.scores
    pf = ParticleFilter(route, FilterConfig(num_particles=1000, mode=mode))
    hits = []
    for start in starts:
        pf.reset(rng)
        pos = table.along_m[start]
        pf.update(meas[start])
        pf.maybe_resample(rng)
        for _ in range(moves):
            pos += step
            pf.step(step, meas[table.nearest(pos)], rng)
        hits.append(pf.top1() == table.place[table.nearest(pos)])
    return float(np.mean(hits))


def test_converges_with_oracle_classifier():
    route = _route(300)
    table = ViewTable(route.along_m, route.place, np.eye(route.num_classes, dtype=np.float32)[route.place])
    rng = np.random.default_rng(5)
    acc = _run_filter(route, table, rng.integers(0, 240, size=30), rng)
    assert acc >= 0.95


@pytest.mark.parametrize("mode", ["additive", "bayes"])
def test_converges_with_noisy_classifier(mode):
    route = _route(300)
    c = route.num_classes
    rng = np.random.default_rng(6)
    logits = 1.2 * np.eye(c)[route.place] + rng.normal(0.0, 1.0, size=(route.along_m.size, c))
    probs = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
    table = ViewTable(route.along_m, route.place, probs.astype(np.float32))
    single = float(np.mean(np.argmax(probs, axis=1) == route.place))
    assert 0.2 < single < 0.6  # the single view is unreliable
    acc = _run_filter(route, table, rng.integers(0, 240, size=40), rng, mode=mode)
    assert acc >= 0.8 and acc > single + 0.25


def test_belief_is_a_distribution_and_rr_of_it_is_valid():
    route = _route()
    pf = ParticleFilter(route, FilterConfig(num_particles=500))
    rng = np.random.default_rng(7)
    pf.reset(rng)
    pf.step(3.0, reciprocal_rank(rng.random(route.num_classes)), rng)
    b = pf.belief()
    assert b.shape == (route.num_classes,) and abs(b.sum() - 1.0) < 1e-12
    np.testing.assert_allclose(b, np.bincount(pf.place, weights=pf.w, minlength=b.size))


def test_same_rng_same_particles():
    route = _route()
    out = []
    for _ in range(2):
        pf = ParticleFilter(route, FilterConfig(num_particles=300))
        rng = np.random.default_rng(8)
        pf.reset(rng)
        pf.step(4.0, np.linspace(1, 0.1, route.num_classes), rng)
        out.append(pf.x.copy())
    np.testing.assert_array_equal(out[0], out[1])


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="non-decreasing"):
        RouteMap(np.array([0.0, 2.0, 1.0]), np.array([0, 0, 0]), 1)
    with pytest.raises(ValueError, match="place"):
        RouteMap(np.array([0.0, 1.0]), np.array([0, 3]), 2)
    with pytest.raises(ValueError, match="mode"):
        FilterConfig(mode="mult")
    pf = ParticleFilter(_route())
    with pytest.raises(ValueError, match="measurement shape"):
        pf.update(np.ones(3))
