"""The planning summary (results.json["planning"]), the paired bootstrap and planning.md, on hand-made episodes."""

from __future__ import annotations

import numpy as np
import pytest

from experiments.report.planning import gap_closed, planning_markdown, planning_results
from experiments.run.config import ConfigError, ExperimentConfig
from experiments.run.planning import PlanningRun, planning_policies
from experiments.run.stats import paired_bootstrap_ci


def test_paired_bootstrap_hand_computed():
    rng = np.random.default_rng(0)
    assert paired_bootstrap_ci([np.ones(3)], [np.zeros(3)], rng=rng, n_boot=50) == (1.0, 1.0, 1.0)
    # diffs [1, 0]: a replicate's mean is 0, 0.5 or 1 with probability 1/4, 1/2, 1/4, so the
    # 2.5 % and 97.5 % quantiles are 0 and 1; a second pair with zero differences halves it all.
    lo, mu, hi = paired_bootstrap_ci(
        [np.array([1.0, 0.0]), np.zeros(3)], [np.zeros(2), np.zeros(3)], rng=np.random.default_rng(1), n_boot=4000
    )
    assert (lo, mu, hi) == (0.0, 0.25, 0.5)


def test_paired_bootstrap_uses_the_pairing():
    b = np.random.default_rng(2).random(200)  # very variable scores, identical shift
    lo, mu, hi = paired_bootstrap_ci([b + 0.1], [b], rng=np.random.default_rng(3), n_boot=300)
    assert lo == pytest.approx(0.1) and mu == pytest.approx(0.1) and hi == pytest.approx(0.1)
    with pytest.raises(ValueError, match="same pairs and episodes"):
        paired_bootstrap_ci([b[:5]], [b[:4]], rng=np.random.default_rng(0))


def test_gap_closed_formula():
    assert gap_closed(75.0, 50.0, 100.0) == 0.5
    assert gap_closed(40.0, 50.0, 100.0) == -0.2
    assert gap_closed(60.0, 50.0, 50.0) is None


def _ep(final: list[int], seeds: list[list[int]] | None = None) -> np.ndarray:
    """(E, 2) correctness: viewpoint 0 always wrong, viewpoint 1 = ``final``; (S, E, 2) with ``seeds``."""
    if seeds is not None:
        return np.stack([_ep(s) for s in seeds])
    return np.stack([np.zeros(len(final), bool), np.array(final, bool)], axis=1)


def _run() -> PlanningRun:
    pair = {
        "random": _ep([1, 0, 0, 0]),
        "fixed-5": _ep([1, 1, 0, 0]),
        "nnql-paper": _ep(None, [[1, 0, 0, 0], [1, 0, 0, 0]]),
        "fq-final": _ep(None, [[1, 1, 1, 1], [1, 1, 0, 0]]),
        "fq-every": _ep(None, [[1, 1, 0, 0], [1, 1, 0, 0]]),
        "oracle-greedy": _ep([1, 1, 1, 1]),
        "oracle-beam": _ep([1, 1, 1, 0]),
    }
    curves = {
        k: [{"episodes": 20, "top1_all": 0.25, "top1_final": 0.5}] for k in ("nnql-paper", "fq-final", "fq-every")
    }
    return PlanningRun({"WI-SP": pair, "SP-SU": dict(pair)}, curves, "WI-SP", {"fq-final": {"WI": [1, 2]}}, {})


def test_planning_results_schema_and_figures():
    cfg = ExperimentConfig.preset("quick").replace(planning_seeds=(0, 1))
    assert list(planning_policies(cfg.env.num_actions)) == list(_run().correct["WI-SP"])
    pl = planning_results(_run(), cfg)
    assert pl["cell"] == {"method": "gcn", "feature": "brs", "merge": True}
    kinds = {k: v["kind"] for k, v in pl["policies"].items()}
    assert kinds == {
        "random": "passive",
        "fixed-5": "passive",
        "nnql-paper": "learned",
        "fq-final": "learned",
        "fq-every": "learned",
        "oracle-greedy": "oracle",
        "oracle-beam": "oracle",
    }
    assert pl["best_passive"] == "fixed-5" and pl["best_learned"] == "fq-final" and pl["best_oracle"] == "oracle-greedy"
    fq = pl["policies"]["fq-final"]
    assert (fq["final_top1_pct"], fq["all_top1_pct"], fq["episodes"]) == (75.0, 37.5, 8)
    assert fq["per_seed_final_pct"] == [100.0, 50.0] and fq["seed_spread_final_pct"] == 50.0
    assert pl["gap_closed_final"] == 0.5  # (75 - 50) / (100 - 50)
    lo, mu, hi = pl["delta_final_pct"]
    assert mu == 25.0 and 0.0 <= lo <= mu <= hi <= 50.0  # differences are 0 or 0.5 per episode
    assert pl["delta_all_pct"][1] == 12.5
    assert "delta_final_pct" not in pl["policies"]["fixed-5"]  # the reference row itself
    assert pl["policies"]["oracle-greedy"]["gap_closed_final"] == 1.0
    assert pl["learning_curves"]["planners"]["fq-final"][0]["final_top1_pct"] == 50.0
    md = planning_markdown(pl)
    assert "| fq-final | learned | 37.5 | 75.0 | +12.5" in md and "nnql-paper (paper's planner)" in md
    assert "50.0 (100.0, 50.0)" in md


def test_planning_config_fields_are_checked():
    cfg = ExperimentConfig.from_dict({"planning_seeds": [3, 4], "planning_episodes": 7})
    assert cfg.planning_seeds == (3, 4) and cfg.planning_episodes == 7
    with pytest.raises(ConfigError, match="planning_seeds"):
        ExperimentConfig.from_dict({"planning_seeds": []})
    with pytest.raises(ConfigError, match="planning_curve"):
        ExperimentConfig.from_dict({"planning_curve": [0, 10]})
    with pytest.raises(ConfigError, match="planning_episodes"):
        ExperimentConfig.from_dict({"planning_episodes": 0})
