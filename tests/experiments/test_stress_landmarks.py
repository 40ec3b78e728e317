"""``s3g stress landmarks``: levels, the sparser worlds of a sweep, four policies and their VP gain."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import cv2
import pytest
from stress_small import SMALL

from experiments.cli import main
from experiments.stress.levels import StressConfig, StressError, landmarks_at, parse_levels
from experiments.stress.sweep import POLICIES


def test_landmark_levels_and_config():
    assert parse_levels("landmarks", "none,half,strong") == (0.0, 0.5, 1.0)
    cfg = StressConfig("landmarks", landmark_gap_length=40.0, landmark_clearance=15.0)
    assert landmarks_at(cfg, 0.25) == {"landmark_gaps": 0.25, "landmark_gap_length": 40.0, "landmark_clearance": 15.0}
    with pytest.raises(StressError, match="landmarks"):
        StressConfig("landmarks", landmark_gap_length=5.0)
    with pytest.raises(StressError, match="fq_episodes"):
        StressConfig("landmarks", fq_episodes=0)
    assert [label for _, label in POLICIES] == ["VPR", "VPR+VP", "VPR fixed-10", "VPR+VP belief"]


def test_landmarks_sweep_on_the_quick_preset(tmp_path):
    cfg_path = tmp_path / "small.json"
    cfg_path.write_text(json.dumps(SMALL))
    out = tmp_path / "out"
    args = ["stress", "landmarks", "--config", str(cfg_path), "--levels", "0,1", "--pairs", "SU:AU"]
    args += ["--gap-length", "40", "--fq-episodes", "20", "--out", str(out), "--workers", "1", "--quiet"]
    assert main(args) == 0
    with open(out / "stress_landmarks.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * 3 * 4  # levels x methods x policies
    by_level = {r["level"]: r for r in rows}
    assert float(by_level["0"]["landmark_free"]) < float(by_level["1"]["landmark_free"])
    assert float(by_level["0"]["buildings"]) > float(by_level["1"]["buildings"])
    gains = [r for r in rows if r["policy"] in ("VPR+VP", "VPR+VP belief")]
    assert len(gains) == 12 and all(
        float(r["gain_lo_pct"]) <= float(r["gain_pct"]) <= float(r["gain_hi_pct"]) for r in gains
    )
    assert all(r["gain_pct"] == "" for r in rows if r["policy"] in ("VPR", "VPR fixed-10"))
    res = json.loads((out / "stress_landmarks.json").read_text())
    for r in res["rows"]:  # the gain is the planner's top-1 minus the random step's, same method and level
        if "gain_pct" in r:
            vpr = next(
                x for x in res["rows"] if (x["level"], x["method"], x["policy"]) == (r["level"], r["method"], "VPR")
            )
            assert r["gain_pct"][1] == pytest.approx(r["top1_pct"] - vpr["top1_pct"], abs=0.01)  # top1_pct: 3 decimals
    data = Path(json.loads((out / "stress_landmarks_run.json").read_text())["data_root"])
    for s in ("EX", "SU", "AU"):  # level 1 re-renders every session in the sparser world
        assert any((data / "labels" / f"{s}_lm100").rglob("*.png"))
    assert len(list((data / "stress").glob("world_lm100_*.json"))) == 1
    md = (out / "stress.md").read_text()
    assert "## landmarks" in md and "VP gain" in md and "GCN fq-belief" in md
    first = (out / "stress_landmarks.json").read_bytes()
    done = data / "stress" / "EX_lm100.done"
    stamp = done.stat().st_mtime_ns
    assert main(args) == 0  # cached: nothing re-rendered, identical results
    assert done.stat().st_mtime_ns == stamp and (out / "stress_landmarks.json").read_bytes() == first


def test_landmarks_with_a_car_ahead_measures_its_occlusion(tmp_path):
    cfg_path = tmp_path / "small.json"
    cfg_path.write_text(json.dumps(SMALL))
    out = tmp_path / "out"
    args = ["stress", "landmarks", "--config", str(cfg_path), "--levels", "0,1", "--pairs", "SU:AU", "--lead-vehicle"]
    args += ["--fq-episodes", "10", "--max-frames", "6", "--out", str(out), "--workers", "1", "--quiet"]
    assert main(args) == 0
    res = json.loads((out / "stress_landmarks.json").read_text())
    assert all(0.0 <= r["occlusion_ratio"] <= 1.0 for r in res["rows"])  # measured (32x40: the car hides road)
    data = Path(json.loads((out / "stress_landmarks_run.json").read_text())["data_root"])
    for name in ("AU_lmlead000", "AU_lmlead100"):  # a car (trainId 13) in every query frame, level 0 included
        assert (data / "stress" / f"occlusion_{name}.csv").is_file()
        for png in (data / "labels" / name).rglob("*.png"):
            assert (cv2.imread(str(png), cv2.IMREAD_UNCHANGED) == 13).any(), png
    assert len(list((data / "labels" / "AU_lmlead100").rglob("*.png"))) == 6  # capped query
    assert len(list((data / "labels" / "EX_lm100").rglob("*.png"))) > 6  # training session: whole route
    assert not (data / "labels" / "AU_lm100").exists()  # the lead-vehicle query replaces the plain one
