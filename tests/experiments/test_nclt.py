"""`s3g nclt` on a tiny fixture in the real NCLT layout (tiff images, label PNGs, CSV with a NaN row)."""

from __future__ import annotations

import json
import shutil

import pytest

from experiments.cli import main

DATES = ("2012-05-11", "2012-01-22", "2012-03-31", "2012-08-04", "2012-11-17")

SMALL = {
    "preset": "quick",
    "env": {"horizon": 3, "num_actions": 3},
    "fixed_step_m": 2,
    "train": {"epochs": 4},
    "nnql_episodes": 10,
    "episodes_per_pair": 12,
    "bootstrap": 50,
    "filter": {"num_particles": 200},
}


@pytest.fixture(scope="module")
def small_config(tmp_path_factory):
    p = tmp_path_factory.mktemp("cfg") / "small.json"
    p.write_text(json.dumps(SMALL))
    return p


def _run(root, labels, out, cfg, *extra):
    return main(
        [
            "nclt",
            "--root",
            str(root),
            "--labels",
            str(labels),
            "--out",
            str(out),
            "--config",
            str(cfg),
            "--quiet",
            "--cache",
            str(out.parent / (out.name + "-cache")),
            *extra,
        ]
    )


@pytest.fixture(scope="module")
def first_run(nclt_fixture, small_config, tmp_path_factory):
    root, labels = nclt_fixture
    out = tmp_path_factory.mktemp("run") / "out"
    assert _run(root, labels, out, small_config) == 0
    return out


def test_outputs_and_schema(first_run):
    out = first_run
    for name in ("results.json", "timings.json", "table_a.md", "table_b.md", "report.md"):
        assert (out / name).is_file(), name
    for name in ("routes", "top1_vs_viewpoint", "s2g_overlays", "planned_moves", "season_confusion"):
        assert (out / "plots" / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    res = json.loads((out / "results.json").read_text())
    assert res["schema_version"] == 1 and res["data"]["source"] == "nclt"
    assert [res["data"]["sessions"][r]["session"] for r in ("EX", "WI", "SP", "SU", "AU")] == list(DATES)
    # The CSV's NaN row is skipped: every label frame is kept (60 frames per session).
    assert all(v["frames"] == 60 for v in res["data"]["sessions"].values())
    cells = res["table_a"]["cells"]
    # methods x modes x (feature, merge) columns, every cell filled, + the best learned planner's headline cell
    assert len(cells) == 3 * 2 * 4 + 1 and sum(bool(c.get("learned")) for c in cells) == 1
    assert res["planning"]["cell"] == {"method": "gcn", "feature": "brs", "merge": True}
    for c in cells:
        lo, hi = c["ci95_pct"]
        assert 0.0 <= lo <= c["top1_pct"] <= hi <= 100.0
        assert len(c["by_viewpoint_pct"]) == SMALL["env"]["horizon"] + 1
        # the cell mean is the mean of its pair means
        pp = list(c["per_pair_pct"].values())
        assert len(pp) == 4 and abs(sum(pp) / 4 - c["top1_pct"]) < 1e-2
    assert {e["claim"] for e in res["expectations"]} == {
        "GCN beats kNN, which beats NBNN",
        "BRS beats S",
        "VPR+VP beats VPR",
    }
    assert len(res["table_b"]["rows"]) == 4
    assert res["graph_stats"]["merge"]["nodes_mean"] <= res["graph_stats"]["no_merge"]["nodes_mean"]
    text = (out / "report.md").read_text()
    for link in ("table_a.md", "table_b.md", "results.json", "plots/season_confusion.png"):
        assert link in text
    assert "| 18.9 |" in (out / "table_a.md").read_text()  # the paper's GCN VPR BRS merge cell


def test_rerun_uses_cache_and_same_bytes(first_run, nclt_fixture, small_config):
    root, labels = nclt_fixture
    before = (first_run / "results.json").read_bytes()
    assert _run(root, labels, first_run, small_config) == 0
    assert (first_run / "results.json").read_bytes() == before
    timings = json.loads((first_run / "timings.json").read_text())
    stages = {h.split("/")[0] for h in timings["cache_hits"]}
    assert {"models", "scores", "planners", "episodes"} <= stages


def test_fresh_run_elsewhere_gives_same_bytes(first_run, nclt_fixture, small_config, tmp_path):
    root, labels = nclt_fixture
    out = tmp_path / "again"
    assert _run(root, labels, out, small_config, "--fresh") == 0
    assert (out / "results.json").read_bytes() == (first_run / "results.json").read_bytes()
    assert json.loads((out / "timings.json").read_text())["cache_hits"] == []


@pytest.mark.parametrize("what", ["session", "image", "label", "groundtruth"])
def test_missing_piece_is_one_line_error_and_writes_nothing(what, nclt_fixture, small_config, tmp_path, capsys):
    src_root, src_labels = nclt_fixture
    root, labels = tmp_path / "nclt", tmp_path / "labels"
    shutil.copytree(src_root, root)
    shutil.copytree(src_labels, labels)
    date = DATES[2]
    cam = root / "images" / date / "lb3" / "Cam5"
    victim = sorted(cam.iterdir())[5]
    args = []
    if what == "session":
        args = ["--sessions", ",".join([*DATES[:4], "2013-04-05"])]
        expect = "2013-04-05"
    elif what == "image":
        victim.unlink()
        expect = victim.stem
    elif what == "label":
        (labels / date / "lb3" / "Cam5" / f"{victim.stem}.png").unlink()
        expect = f"{victim.stem}.png"
    else:
        (root / "ground_truth" / f"groundtruth_{date}.csv").unlink()
        expect = f"groundtruth_{date}.csv"
    out = tmp_path / "out"
    capsys.readouterr()
    assert _run(root, labels, out, small_config, *args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and expect in err and "Traceback" not in err
    assert not out.exists()
    assert not (tmp_path / "out-cache").exists()
