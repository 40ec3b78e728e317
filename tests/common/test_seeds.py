"""Factor seeds: deterministic, keyed by factor, and equal to the values the old per-package copies gave."""

import numpy as np
import pytest

from common.seeds import derive_seed, factor_key, factor_rng, factor_seed

# Values of worlds.seeding.derive_seed (63-bit) and experiments.protocol.derive_seed (32-bit)
# computed before the two were merged here; stored specs and results hold such values.
OLD_WORLDS = {
    (0, ("season", "winter")): 4962065777439371684,
    (7, ("session", "WI", "drift")): 8697330122448196731,
    (3, ()): 3386346886314495343,
}
OLD_EXPERIMENTS = {
    (0, ("episodes", "WI-SP")): 98786579,
    (42, ("nnql", "gcn", "brs", 1, "WI")): 4041827261,
    (5, ("segnoise", "SP", 1234567)): 3319498787,
}


@pytest.mark.parametrize(("key", "value"), OLD_WORLDS.items())
def test_63_bit_values_unchanged(key, value):
    assert derive_seed(key[0], *key[1]) == value


@pytest.mark.parametrize(("key", "value"), OLD_EXPERIMENTS.items())
def test_32_bit_values_unchanged(key, value):
    assert derive_seed(key[0], *key[1], bits=32) == value


def test_both_widths_are_one_derivation():
    w0, w1 = (int(w) for w in np.random.SeedSequence(9, spawn_key=(2, 3)).generate_state(2))
    assert derive_seed(9, 2, 3, bits=32) == w0
    assert derive_seed(9, 2, 3) == (w0 << 31) ^ w1
    assert factor_rng(1, "layout", "streets").integers(1 << 30) == 61360060  # the old worlds.factor_rng


def test_same_key_same_draws_and_factors_independent():
    a = factor_rng(0, "layout", "trees").random(4)
    assert np.array_equal(a, factor_rng(0, "layout", "trees").random(4))
    assert not np.array_equal(a, factor_rng(0, "layout", "poles").random(4))
    assert not np.array_equal(a, factor_rng(1, "layout", "trees").random(4))
    # A factor's seed does not depend on which other factors exist or how much they drew.
    factor_rng(0, "layout", "poles").random(1000)
    assert np.array_equal(a, factor_rng(0, "layout", "trees").random(4))
    assert derive_seed(0, "a", "b") != derive_seed(0, "b", "a")


def test_keys():
    import zlib

    assert factor_key(("WI", 3, np.int64(4))) == (zlib.crc32(b"WI"), 3, 4)
    assert factor_seed(5, "x").spawn_key == (zlib.crc32(b"x"),)
    with pytest.raises(TypeError, match="1.5"):
        factor_seed(0, 1.5)
    with pytest.raises(ValueError, match="-1"):
        factor_seed(-1, "x")
    with pytest.raises(ValueError, match="bits"):
        derive_seed(0, "x", bits=64)
