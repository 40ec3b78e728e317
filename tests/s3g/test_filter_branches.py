"""filter_branches.branch: every candidate move at once, bit for bit what step() leaves."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from s3g.filter_branches import _pointer_counts, branch
from s3g.particle_filter import FilterConfig, ParticleFilter, RouteMap

S = np.arange(0.0, 300.0, 0.7)
ROUTE = RouteMap(S, (S // 9).astype(np.int64) % 13, 13)


def _stepped(pf, d, m, rng):
    """The reference: restore the filter and the stream, step once, read everything step() leaves."""
    saved = pf.x.copy(), pf.w.copy(), pf.place.copy(), rng.bit_generator.state
    pf.step(float(d), m, rng)
    out = pf.x.copy(), pf.w.copy(), pf.place.copy(), pf.belief(), rng.bit_generator.state
    pf.x[:], pf.w[:], pf.place[:] = saved[:3]
    rng.bit_generator.state = saved[3]
    return out


@pytest.mark.parametrize("n", [1, 7, 300])
@pytest.mark.parametrize(
    "config",
    [
        {},
        {"mode": "bayes"},
        {"resample_threshold": 0.5},
        {"resample_threshold": 0.0},
        {"mode": "bayes", "resample_threshold": 0.3, "prob_floor": 1e-9},
        {"motion_noise_std": 0.0},  # a zero move draws no noise: the per-branch path
    ],
)
def test_branches_equal_one_step_each(n, config):
    pf = ParticleFilter(ROUTE, FilterConfig(num_particles=n, **config))
    rng = np.random.default_rng(n)
    pf.reset(rng)
    for it in range(12):
        d = rng.uniform(0.0, 12.0, 10)
        if it % 3 == 0:
            d[-1] = 0.0  # at the route's end a move can be zero
        meas = rng.random((10, 13)) ** 3
        before = pf.x.copy(), pf.w.copy(), pf.place.copy(), rng.bit_generator.state
        br = branch(pf, d, meas, rng)
        for got, want in zip((pf.x, pf.w, pf.place, rng.bit_generator.state), before, strict=True):
            assert np.array_equal(got, want) if isinstance(want, np.ndarray) else got == want
        for a in range(10):
            x, w, place, belief, state = _stepped(pf, d[a], meas[a], rng)
            bx, bw, bplace = br.state(a)
            assert bx.tobytes() == x.tobytes() and bw.tobytes() == w.tobytes() and bplace.tobytes() == place.tobytes()
            assert br.belief(a).tobytes() == belief.tobytes()
            assert br.rng_states[a] == state
        # Carry on from one branch, so that later rounds start from unequal weights and clustered particles.
        pf.x[:], pf.w[:], pf.place[:] = br.state(it % 10)
        rng.bit_generator.state = br.rng_states[it % 10]


def test_branch_checks_the_measurements():
    pf = ParticleFilter(ROUTE, FilterConfig(num_particles=5))
    pf.reset(np.random.default_rng(0))
    with pytest.raises(ValueError, match=r"measurements shape \(2, 12\), expected \(2, 13\)"):
        branch(pf, np.array([1.0, 2.0]), np.ones((2, 12)), np.random.default_rng(0))


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(1, 40),
    u=st.floats(0.0, 1.0, exclude_max=True),
    picks=st.lists(st.integers(0, 39), max_size=30),
    extra=st.lists(st.floats(-0.5, 1.5), max_size=30),
)
def test_pointer_counts_equal_searchsorted(n, u, picks, extra):
    pointers = np.arange(n, dtype=np.float64) / n + u / n
    # Values on the pointers themselves (ties), their float neighbours, and anywhere else.
    on = pointers[np.array(picks, dtype=np.int64) % n] if picks else np.empty(0)
    cum = np.concatenate([on, np.nextafter(on, -np.inf), np.nextafter(on, np.inf), extra, [0.0, 1.0]])
    np.testing.assert_array_equal(_pointer_counts(cum, pointers), np.searchsorted(pointers, cum, side="left"))
    two_d = np.sort(cum)[None, :].repeat(3, axis=0)
    np.testing.assert_array_equal(_pointer_counts(two_d, pointers), np.searchsorted(pointers, two_d, side="left"))
