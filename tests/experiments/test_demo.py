"""`s3g demo --quick` end to end (render included), then a cached rerun with identical results."""

from __future__ import annotations

import json

import numpy as np
import pytest

from experiments.cli import main
from experiments.run.planning import LEARNED


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo") / "quick"
    assert main(["demo", "--quick", "--out", str(out), "--quiet"]) == 0
    return out


def test_quick_demo_writes_every_output(quick_run):
    out = quick_run
    for name in ("results.json", "timings.json", "table_a.md", "table_b.md", "report.md", "planning.md"):
        assert (out / name).stat().st_size > 0, name
    for name in (
        "map",
        "routes",
        "top1_vs_viewpoint",
        "s2g_overlays",
        "planned_moves",
        "season_confusion",
        "planning_curves",
    ):
        assert (out / "plots" / f"{name}.png").read_bytes()[:4] == b"\x89PNG", name
    res = json.loads((out / "results.json").read_text())
    assert res["data"]["source"] == "synthetic" and res["config"]["name"] == "quick"
    assert set(res["data"]["sessions"]) == {"EX", "WI", "SP", "SU", "AU"}
    assert res["seeds"]["root"] == 0 and res["seeds"]["world"] == 0
    assert res["software"]["numpy"] and res["software"]["torch"]
    assert len(res["table_a"]["cells"]) == 25  # 24 cells + the best learned planner on the headline cell
    assert res["graph_stats"]["merge"]["nodes_mean"] < res["graph_stats"]["no_merge"]["nodes_mean"]
    bits = res["bits_per_s2g"]["merge"]
    assert bits["entropy_total"] < bits["fixed_total"]
    report = (out / "report.md").read_text()
    assert "Which of the paper's findings reproduce" in report and "plots/map.png" in report
    pl = res["planning"]
    assert pl["cell"] == {"method": "gcn", "feature": "brs", "merge": True}
    assert {"random", "fixed-5", "nnql-paper", "fq-final", "fq-every", "oracle-greedy", "oracle-beam"} == set(
        pl["policies"]
    )
    for name, row in pl["policies"].items():
        assert row["kind"] == ("oracle" if name.startswith("oracle") else "learned" if name in LEARNED else "passive")
        assert row["episodes"] == 4 * 20 and 0 <= row["final_top1_pct"] <= 100
    assert all(f"| {name}" in report for name in pl["policies"])  # planning.md's table, side by side in report.md
    assert pl["policies"][pl["best_passive"]]["kind"] == "passive"
    assert pl["policies"][pl["best_learned"]]["kind"] == "learned"
    lo, mu, hi = pl["delta_final_pct"]
    assert lo <= mu <= hi
    bl, bp, bo = (pl["policies"][pl[k]]["final_top1_pct"] for k in ("best_learned", "best_passive", "best_oracle"))
    if bo > bp:
        assert pl["gap_closed_final"] == pytest.approx((bl - bp) / (bo - bp), abs=1e-3)
    assert [p["episodes"] for p in pl["learning_curves"]["planners"]["fq-final"]] == [20, 40]
    table_a = (out / "table_a.md").read_text()
    assert "VPR+VP (nnql-paper, the paper's planner)" in table_a
    assert f"VPR+VP ({pl['best_learned']}, best learned planner)" in table_a
    assert "Viewpoint planning" in report and "VPR 18.9 -> VPR+VP 30.6" in report
    # the expectation lines state the computed outcome, whichever it is
    for e in res["expectations"]:
        assert e["claim"] in report


def test_planning_policies_share_the_episodes(quick_run):
    """Viewpoint 0 comes before any move: the same start frame and particles give the same outcome under every
    policy and training seed, episode by episode."""
    (path,) = (quick_run / "cache" / "planning").glob("*/planning.npz")
    with np.load(path) as z:
        for pair in ("WI-SP", "SP-SU", "SU-AU", "AU-WI"):
            first = [z[k].reshape(-1, *z[k].shape[-2:])[:, :, 0] for k in z.files if k.startswith(pair + "~")]
            assert len(first) == 7
            assert all((f == first[0][0]).all() for f in first)
            assert first[0][0].shape == (20,)


def test_second_run_reuses_every_stage_and_gives_same_bytes(quick_run):
    before = (quick_run / "results.json").read_bytes()
    assert main(["demo", "--quick", "--out", str(quick_run), "--quiet"]) == 0
    assert (quick_run / "results.json").read_bytes() == before
    hits = {h.split("/")[0] for h in json.loads((quick_run / "timings.json").read_text())["cache_hits"]}
    assert {"world", "render", "models", "scores", "planners", "episodes", "planning"} <= hits
    # Stage times add up wall time; none may come out negative, even for stages that ran twice.
    stages = json.loads((quick_run / "timings.json").read_text())["stages_s"]
    assert stages and all(v >= 0 for v in stages.values()), stages


def test_changed_nnql_k_retrains_planners_but_reuses_gcns(quick_run, tmp_path):
    cfg = tmp_path / "k.toml"
    cfg.write_text("[nnql]\nk = 3\n")
    out = tmp_path / "k"
    assert (
        main(
            ["demo", "--quick", "--config", str(cfg), "--cache", str(quick_run / "cache"), "--out", str(out), "--quiet"]
            + ["--compare-labels", "none"]
        )
        == 0
    )
    assert json.loads((out / "results.json").read_text())["config"]["nnql"]["k"] == 3
    hits = [h.split("/")[0] for h in json.loads((out / "timings.json").read_text())["cache_hits"]]
    assert hits.count("models") == 7 and "scores" in hits  # the GCN stage key ignores nnql
    assert "planners" not in hits and "episodes" not in hits  # a stale planner is never reused
    assert "planning" not in hits  # nnql-paper is retrained there too


def test_demo_reports_table_a_under_ground_truth_and_learned_labels(quick_run):
    from experiments.run.config import ExperimentConfig
    from experiments.run.label_sources import run_label_source
    from experiments.run.pipeline import Pipeline
    from experiments.run.source import DataSource, render_world

    res = json.loads((quick_run / "results.json").read_text())
    assert res["labels"] == {"labels": "gt"} and res["config"]["labels"] == "gt"
    src = res["label_sources"]
    assert list(src) == ["gt", "learned"]
    main_cells = [c for c in res["table_a"]["cells"] if not c.get("learned")]
    assert src["gt"]["table_a"] == main_cells and len(main_cells) == 24
    learned = src["learned"]
    assert learned["labels"]["labels"] == "learned" and len(learned["labels"]["segmenter"]) == 16
    key = lambda c: (c["method"], c["mode"], c["feature"], c["merge"])  # noqa: E731
    assert sorted(map(key, learned["table_a"])) == sorted(map(key, main_cells))
    assert learned["table_a"] != main_cells  # other labels, other graphs: other episodes
    seg = learned["segmentation"]
    assert set(seg) == {"EX", "WI", "SP", "SU", "AU"} and learned["segmentation_train_session"] == "EX"
    for sc in seg.values():
        assert 0.0 <= sc["miou"] <= 1.0 and 0.0 <= sc["category_miou"] <= 1.0 and sc["frames"] > 0
    md = (quick_run / "label_sources.md").read_text()
    assert "`gt`" in md and "`learned`" in md and "| GCN | VPR+VP |" in md
    seg_md = (quick_run / "segmentation.md").read_text()
    assert "WI (winter)" in seg_md and "mIoU (7 categories)" in seg_md
    for name in ("table_a.md", "table_b.md", "report.md"):
        assert "`gt`" in (quick_run / name).read_text(), name
    # The Table A runner under ground truth reproduces the main run's cells exactly (an independent rerun).
    cfg = ExperimentConfig.preset("quick")
    pipe = Pipeline(quick_run / "cache", progress=False)
    _, root, _ = render_world(cfg, pipe)
    again = run_label_source(cfg, pipe, DataSource("synthetic", root, None, {s: s for s in cfg.sessions}), "gt")
    assert again["table_a"] == main_cells and "segmentation" not in again


def test_bad_config_is_one_line_error(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("episodes_per_pair = -3\n")
    assert main(["demo", "--quick", "--config", str(cfg), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "episodes_per_pair" in err
    assert not (tmp_path / "o").exists()
