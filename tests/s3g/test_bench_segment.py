"""``benchmarks/bench_segment.py``'s recipe settings: the width overrides reach the net and nothing else moves."""

from __future__ import annotations

import dataclasses

import pytest
from bench_modules import load_benchmark


@pytest.mark.parametrize("recipe", ["demo", "best"])
def test_channel_overrides_change_only_the_widths(recipe):
    bench = load_benchmark("bench_segment")
    cfg = bench.ExperimentConfig()
    mc, tc = bench._model_config(cfg, False, recipe)
    wide, wide_tc = bench._model_config(cfg, False, recipe, channels=(48, 64, 96, 128), detail_channels=24)
    assert (wide.channels, wide.detail_channels) == ((48, 64, 96, 128), 24)
    assert dataclasses.replace(wide, channels=mc.channels, detail_channels=mc.detail_channels) == mc
    assert wide_tc == tc
    assert (mc.space_to_depth, mc.flip_average) == ((2, True) if recipe == "best" else (1, False))
    with pytest.raises(ValueError, match="channels"):
        bench._model_config(cfg, False, recipe, channels=(48, 64, 96))
