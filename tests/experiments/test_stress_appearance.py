"""``s3g stress appearance`` and the level 0 that every stress suite shares."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from experiments.cli import main
from experiments.stress.levels import LEVEL_NAMES, StressConfig, parse_levels
from experiments.stress.sessions import Variant
from s3g.datasets import CAMERA_SUBDIR
from tests.experiments.stress_small import SMALL

_CELL = ("method", "policy", "top1_pct", "ci_lo_pct", "ci_hi_pct", "per_pair_pct")


@pytest.fixture(scope="module")
def small_config(tmp_path_factory):
    p = tmp_path_factory.mktemp("cfg") / "small.json"
    p.write_text(json.dumps({**SMALL, "segment": {"epochs": 3}}))
    return p


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("stress-common-cache")


def _sweep(suite: str, levels: str, out: Path, cache: Path, cfg: Path, *extra: str) -> dict:
    args = ["stress", suite, "--config", str(cfg), "--levels", levels, "--pairs", "SU:AU", "--max-frames", "6"]
    assert main([*args, "--out", str(out), "--cache", str(cache), "--workers", "1", "--quiet", *extra]) == 0
    return json.loads((out / f"stress_{suite}.json").read_text())


def test_appearance_levels_and_variant_keys():
    assert parse_levels("appearance", "none,moderate,strong") == (0.0, 0.5, 1.0)
    assert set(LEVEL_NAMES["appearance"].values()) == {0.0, 0.25, 0.5, 0.75, 1.0}
    StressConfig(suite="appearance")
    # Variants without a shift keep their old cache keys; a shift is part of the key.
    assert "appearance_shift" not in Variant("AU_occ000", "AU").key()
    assert Variant("a", "AU", appearance_shift=0.5).key() != Variant("a", "AU", appearance_shift=1.0).key()


def test_appearance_sweep(tmp_path, small_config, cache):
    res = _sweep("appearance", "0,1", tmp_path / "out", cache, small_config)
    assert res["labels"] == "learned" and res["experiment"]["labels"] == "learned"
    labels = {r["label"] for r in res["rows"]}
    assert labels == {"0", "1", "0 (labels gt)"}
    for r in res["rows"]:
        assert 0.0 <= r["seg_miou"] <= 1.0 and 0.0 <= r["seg_category_miou"] <= 1.0
        assert r["ci_lo_pct"] <= r["top1_pct"] <= r["ci_hi_pct"]
    gt_rows = [r for r in res["rows"] if r["label"] == "0 (labels gt)"]
    assert all(r["seg_miou"] == 1.0 and r["level"] is None for r in gt_rows)
    learned0 = [r for r in res["rows"] if r["label"] == "0"]
    assert all(r["seg_miou"] < 1.0 for r in learned0)  # a learned segmenter is not the ground truth
    # Geometry fixed: the shifted query's ground-truth labels are the clean query's, byte for byte.
    data = Path(json.loads((tmp_path / "out" / "stress_appearance_run.json").read_text())["data_root"])
    shifted = sorted((data / "labels" / "AU_app100" / CAMERA_SUBDIR).glob("*.png"))
    assert len(shifted) == 6
    for png in shifted:
        assert png.read_bytes() == (data / "labels" / "AU" / CAMERA_SUBDIR / png.name).read_bytes()
    with open(tmp_path / "out" / "stress_appearance.csv", newline="") as fh:  # one field per column
        rows = list(csv.DictReader(fh))
    assert {r["label"] for r in rows} == labels and all(None not in r for r in rows)
    assert {float(r["seg_miou"]) for r in rows if r["label"] == "0 (labels gt)"} == {1.0}
    md = (tmp_path / "out" / "stress.md").read_text()
    assert "## appearance" in md and "Labels: `learned`" in md and "mIoU" in md
    assert (tmp_path / "out" / "stress_appearance.png").read_bytes()[:4] == b"\x89PNG"


def test_every_suite_shares_level_0(tmp_path, small_config, cache):
    """Level 0 of occlusion, drift and segnoise is one run: the same rows; each suite's own origin is a labelled row."""
    runs = {s: _sweep(s, "0", tmp_path / s, cache, small_config) for s in ("occlusion", "drift", "segnoise")}
    level0 = {}
    for suite, res in runs.items():
        rows = [r for r in res["rows"] if r["level"] == 0.0]
        assert len(rows) == 3 * 4  # methods x policies
        level0[suite] = [{k: r[k] for k in _CELL} for r in rows]
        assert "common clean run" in res["common_level0"]
    assert level0["occlusion"] == level0["drift"] == level0["segnoise"]
    origins = {s: {r["label"] for r in res["rows"] if r["level"] is None} for s, res in runs.items()}
    assert origins == {
        "occlusion": {"occluders 0 (own objects removed)"},
        "drift": {"drift 0 (on the map's path)"},
        "segnoise": set(),
    }
    drift_origin = [r for r in runs["drift"]["rows"] if r["level"] is None]
    assert all(r["lateral_m"] == 0.0 for r in drift_origin)  # the map's own path, unshifted
    assert "drift 0 (on the map's path)" in (tmp_path / "drift" / "stress.md").read_text()
