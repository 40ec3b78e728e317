"""The report's figure data: bits per S2G coded on worker processes are the in-process figures."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import experiments.report.figures as figures
from s3g.codec import bit_costs
from s3g.graph import build_scene_graph


def _exp(workers: int):
    """A stand-in for a finished Experiment: two test seasons of random-block label images, both merge settings."""
    rng = np.random.default_rng(0)
    datasets = {}
    for season in ("SP", "AU"):
        blocks = [rng.integers(0, 19, size=(6, 8)).astype(np.uint8) for _ in range(7)]
        images = [np.kron(b, np.ones((8, 8), np.uint8)) for b in blocks]
        for merge in (True, False):
            items = [SimpleNamespace(graph=build_scene_graph(im, merge=merge)) for im in images]
            datasets[(season, merge)] = SimpleNamespace(items=items)
    cfg = SimpleNamespace(pairs=[("WI", "SP"), ("SU", "AU"), ("AU", "SP")], workers=workers)
    return SimpleNamespace(cfg=cfg, datasets=datasets)


def test_bit_stats_on_workers_are_the_in_process_bytes_and_the_plain_means(monkeypatch):
    serial = figures.bit_stats(_exp(1), per_session=5)
    monkeypatch.setattr(figures, "BITS_PARALLEL_GRAPHS", 1)
    assert figures.bit_stats(_exp(2), per_session=5) == serial  # the same floats, sum by sum
    exp = _exp(1)
    for merge, key in ((True, "merge"), (False, "no_merge")):
        costs = [
            bit_costs(exp.datasets[(s, merge)].items[int(i)].graph).as_dict()
            for s in ("AU", "SP")
            for i in figures.sample_indices(7, 5)
        ]
        assert serial[key]["graphs"] == len(costs) == 10
        bits = np.mean([8 * c["container_bytes"] for c in costs])
        assert serial[key]["container_bits"] == pytest.approx(bits, abs=0.005)
        assert serial[key]["fixed_nodes"] == pytest.approx(np.mean([c["fixed"]["nodes"] for c in costs]), abs=0.005)
