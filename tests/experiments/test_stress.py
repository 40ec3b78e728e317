"""Stress sweeps: levels, logged drift vs configured drift, the segmenter hook end to end, CLI errors."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import torch
from stress_small import SMALL

import worlds
from experiments.cli import main
from experiments.stress.levels import (
    StressConfig,
    StressError,
    drift_at,
    occluders_at,
    parse_levels,
)
from experiments.stress.segmenter import SegmenterError, label_agreement, load_segmenter
from experiments.stress.sessions import (
    DriftSpec,
    Variant,
    drift_csv_path,
    read_drift_csv,
    render_variant,
)
from render.camera import CameraSpec
from render.chunks import session_frames
from s3g.datasets import read_groundtruth


# ----------------------------------------------------------------------------- levels
def test_levels_and_config():
    assert parse_levels("occlusion", "0, heavy,0.5,0.5") == (0.0, 0.5, 0.75)
    assert parse_levels("segnoise", "none,severe") == (0.0, 1.0)
    for bad in ("", "1.5", "-0.1", "loud"):
        with pytest.raises(StressError):
            parse_levels("drift", bad)
    with pytest.raises(StressError, match="unknown suite"):
        parse_levels("rain", "0")
    with pytest.raises(StressError, match="each test session once"):
        StressConfig("drift", pairs=(("WI", "SP"), ("SU", "SP")))
    assert StressConfig("drift", levels=(0, 1)).levels == (0.0, 1.0)
    with pytest.raises(StressError, match="levels"):
        StressConfig("drift", levels=(1.0, 0.5))
    cfg = StressConfig("drift")
    d = drift_at(cfg, 0.5)
    assert (d.lateral, math.degrees(d.heading), d.height) == pytest.approx((1.5, 10.0, -0.25))
    only = drift_at(StressConfig("drift", drift_factor="heading"), 1.0)
    assert only.lateral == 0 and only.height == 0 and only.pitch == 0 and math.degrees(only.heading) == 20.0
    occ = [occluders_at(StressConfig("occlusion"), lv) for lv in (0.0, 0.5, 1.0)]
    assert [o.density for o in occ] == [0.0, 30.0, 60.0] and occ[0].gap > occ[1].gap > occ[2].gap
    assert all(o.lead_gap is None for o in occ)
    lead = [occluders_at(StressConfig("occlusion", lead_vehicle=True), lv).lead_gap for lv in (0.0, 0.5, 1.0)]
    assert lead == [None, 12.0, 4.0]


# ------------------------------------------------------------------------------ drift
def test_logged_drift_matches_configured_drift(tmp_path):
    world = worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0)
    wpath = worlds.save_world(world, tmp_path / "world.json")
    cam = CameraSpec(32, 40, 16.0)
    drift = DriftSpec(lateral=1.7, heading=math.radians(12.0), height=-0.3, pitch=math.radians(-4.0))
    v = Variant("SP_drift", "SP", drift=drift, map_session="WI")
    summary = render_variant(tmp_path / "data", wpath, v, cam, step=10.0, max_frames=6)
    assert summary["frames"] == 6
    log = read_drift_csv(drift_csv_path(tmp_path / "data", "SP_drift"))
    np.testing.assert_allclose(log["lateral_m"], 1.7, atol=1e-6)
    np.testing.assert_allclose(log["heading_deg"], 12.0, atol=1e-5)
    np.testing.assert_allclose(log["height_m"], -0.3, atol=1e-6)
    np.testing.assert_allclose(log["pitch_deg"], -4.0, atol=1e-5)
    # Independently, from the NCLT ground truth written for the query (NED) and the map's own poses.
    utimes, ned, _ = read_groundtruth(tmp_path / "data" / "ground_truth" / "groundtruth_SP_drift.csv")
    m = session_frames(world, "WI", 10.0, cam)
    mx = np.array([[p.x, p.y, p.height, p.heading, p.pitch] for p in m.poses[:6]])
    qx, qy, qh, qyaw, qp = ned[:, 0], -ned[:, 1], -ned[:, 2], -ned[:, 5], ned[:, 4]
    lat = -(qx - mx[:, 0]) * np.sin(mx[:, 3]) + (qy - mx[:, 1]) * np.cos(mx[:, 3])
    np.testing.assert_allclose(lat, 1.7, atol=1e-5)
    np.testing.assert_allclose(np.degrees(np.angle(np.exp(1j * (qyaw - mx[:, 3])))), 12.0, atol=1e-4)
    np.testing.assert_allclose(qh - mx[:, 2], -0.3, atol=1e-5)
    np.testing.assert_allclose(np.degrees(qp - mx[:, 4]), -4.0, atol=1e-4)
    assert np.array_equal(utimes, log["utime"]) and len(utimes) == 6
    # The query shows its own season's scene (spring), not the map's.
    assert (tmp_path / "data" / "labels" / "SP_drift" / "lb3" / "Cam5" / f"{utimes[0]}.png").is_file()


# -------------------------------------------------------------------------- segmenter
class _ColourNet(torch.nn.Module):
    """A 1x1 convolution reading colour: blue-ish pixels -> sky, grey-green -> vegetation, else building/road."""

    def __init__(self) -> None:
        super().__init__()
        self.conv = torch.nn.Conv2d(3, 19, 1)
        w = torch.zeros(19, 3)
        b = torch.full((19,), -10.0)
        w[10] = torch.tensor([-4.0, 0.0, 6.0])  # sky: blue over red
        b[10] = -0.5
        w[8] = torch.tensor([-2.0, 5.0, -2.0])  # vegetation: green
        b[8] = -0.3
        w[2], b[2] = torch.tensor([1.0, 1.0, 1.0]), -1.0  # building: bright
        b[0] = 0.0  # road: the default
        with torch.no_grad():
            self.conv.weight.copy_(w[:, :, None, None])
            self.conv.bias.copy_(b)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.conv(x)


def _reference_labels(rgb: np.ndarray, net: _ColourNet) -> np.ndarray:
    w = net.conv.weight.detach().numpy()[:, :, 0, 0].astype(np.float64)
    b = net.conv.bias.detach().numpy().astype(np.float64)
    logits = (rgb.astype(np.float64) / 255.0) @ w.T + b
    return logits.argmax(axis=-1).astype(np.uint8)


class _Wrong(torch.nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.zeros(1, 19, x.shape[2] // 2, x.shape[3], dtype=x.dtype)


def test_segmenter_validation(tmp_path):
    ok = load_segmenter(lambda rgb: np.full(rgb.shape[:2], 10, np.int64))
    assert ok(np.zeros((3, 4, 3), np.uint8)).dtype == np.uint8
    cases = [
        (lambda rgb: np.zeros((2, 2), np.uint8), "shape"),
        (lambda rgb: np.zeros(rgb.shape[:2]), "dtype"),
        (lambda rgb: np.full(rgb.shape[:2], 40, np.uint8), "40"),
    ]
    for fn, msg in cases:
        with pytest.raises(SegmenterError, match=msg):
            load_segmenter(fn)(np.zeros((3, 4, 3), np.uint8))
    with pytest.raises(SegmenterError, match="input"):
        ok(np.zeros((3, 4), np.uint8))
    with pytest.raises(SegmenterError, match="not found"):
        load_segmenter(tmp_path / "missing.pt")
    (tmp_path / "junk.pt").write_bytes(b"not torchscript")
    with pytest.raises(SegmenterError, match="TorchScript"):
        load_segmenter(tmp_path / "junk.pt")
    conf = label_agreement(np.array([[0, 1, 255]], np.uint8), np.array([[0, 2, 0]], np.uint8))
    assert conf.sum() == 2 and conf[0, 0] == 1 and conf[2, 1] == 1


@pytest.fixture(scope="module")
def small_config(tmp_path_factory):
    p = tmp_path_factory.mktemp("cfg") / "small.json"
    p.write_text(json.dumps(SMALL))
    return p


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("stress-cache")


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_segnoise_sweep_with_user_segmenter(tmp_path, small_config, cache):
    net = _ColourNet()
    model = tmp_path / "colour.pt"
    torch.jit.script(net).save(str(model))
    out = tmp_path / "out"
    rc = main(
        [
            "stress",
            "segnoise",
            "--config",
            str(small_config),
            "--levels",
            "severe",
            "--pairs",
            "SU:AU",
            "--out",
            str(out),
            "--cache",
            str(cache),
            "--segmenter",
            str(model),
            "--workers",
            "1",
            "--quiet",
        ]
    )
    assert rc == 0
    rows = _rows(out / "stress_segnoise.csv")
    assert {r["label"] for r in rows} == {"1", "segmenter"}
    assert {(r["method"], r["policy"]) for r in rows} == {
        (m, p) for m in ("gcn", "knn", "nbnn") for p in ("VPR", "VPR+VP", "VPR fixed-10", "VPR+VP belief")
    }
    err = {r["label"]: float(r["pixel_error"]) for r in rows}
    assert 0.0 < err["1"] < 1.0 and 0.0 < err["segmenter"] < 1.0
    for r in rows:
        assert float(r["ci_lo_pct"]) <= float(r["top1_pct"]) <= float(r["ci_hi_pct"])
    # The hook ran the TorchScript model on the rendered RGB: compare with an independent numpy argmax.
    data = Path(json.loads((out / "stress_segnoise_run.json").read_text())["data_root"])
    imgs = sorted((data / "images" / "AU" / "lb3" / "Cam5").glob("*.png"))
    for img in imgs[:5]:
        rgb = cv2.cvtColor(cv2.imread(str(img)), cv2.COLOR_BGR2RGB)
        got = cv2.imread(str(data / "labels" / "AU_seg" / "lb3" / "Cam5" / img.name), cv2.IMREAD_UNCHANGED)
        ref = _reference_labels(rgb, net)
        assert np.mean(got == ref) > 0.999  # float32 vs float64 ties only
    md = (out / "stress.md").read_text()
    assert "## segnoise" in md and "mIoU" in md and "Breaking level" in md
    agree = json.loads((out / "stress_segnoise.json").read_text())["agreement"]
    assert set(agree) == {"EX", "SU", "AU"} and all(0 <= a["miou"] <= 1 for a in agree.values())
    assert (out / "stress_segnoise.png").stat().st_size > 1000


def test_occlusion_sweep_measures_and_reuses(tmp_path, small_config, cache):
    out = tmp_path / "out"
    args = [
        "stress",
        "occlusion",
        "--config",
        str(small_config),
        "--levels",
        "0,1",
        "--pairs",
        "SU:AU",
        "--out",
        str(out),
        "--cache",
        str(cache),
        "--workers",
        "1",
        "--quiet",
    ]
    assert main(args) == 0
    rows = _rows(out / "stress_occlusion.csv")
    occ = {r["level"]: float(r["occlusion_ratio"]) for r in rows}
    assert occ["0"] == 0.0 and occ["1"] > 0.01
    data = Path(json.loads((out / "stress_occlusion_run.json").read_text())["data_root"])
    log = (data / "stress" / "occlusion_AU_occ100.csv").read_text().splitlines()
    frames = list((data / "labels" / "AU_occ100" / "lb3" / "Cam5").glob("*.png"))
    assert log[0] == "utime,ratio,landmark_px,hidden_px" and len(log) == 1 + len(frames) > 10
    done = data / "stress" / "AU_occ100.done"
    stamp, first = done.stat().st_mtime_ns, (out / "stress_occlusion.json").read_bytes()
    assert main(args) == 0  # everything cached: nothing is rendered again
    assert done.stat().st_mtime_ns == stamp
    assert (out / "stress_occlusion.json").read_bytes() == first  # deterministic results


@pytest.mark.parametrize(
    "argv, msg",
    [
        (["stress", "rain", "--out", "X"], "unknown suite"),
        (["stress", "drift", "--levels", "0,2", "--out", "X"], "outside [0, 1]"),
        (["stress", "drift", "--levels", "0,wild", "--out", "X"], "neither a number"),
        (["stress", "segnoise", "--segmenter", "MISSING.pt", "--out", "X"], "not found"),
        (["stress", "drift", "--pairs", "WI-SP", "--out", "X"], "MAP:TEST"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(tmp_path, capsys, argv, msg):
    argv = [a if a != "X" else str(tmp_path / "o") for a in argv]
    argv = [a if a != "MISSING.pt" else str(tmp_path / "none.pt") for a in argv]
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and msg in lines[0], lines
    assert not (tmp_path / "o").exists()


def test_cli_bad_input_in_a_real_process(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "experiments.cli", "stress", "rain", "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and r.stderr.strip().splitlines() == [
        "s3g stress: error: unknown suite 'rain' (expected one of occlusion, drift, segnoise, landmarks, appearance)"
    ]
    assert not (tmp_path / "o").exists()


def test_cli_segmenter_with_wrong_shape(tmp_path, capsys):
    bad = tmp_path / "wrong.pt"
    torch.jit.script(_Wrong()).save(str(bad))
    rc = main(["stress", "segnoise", "--preset", "quick", "--segmenter", str(bad), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "shape" in err[0] and "expected (80, 64)" in err[0]
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- executors
def _sweep(suite: str, out: Path, cache: Path, small_config: Path, *extra: str) -> dict[str, bytes]:
    args = [
        "stress",
        suite,
        "--config",
        str(small_config),
        "--levels",
        "0,1",
        "--pairs",
        "SU:AU",
        "--max-frames",
        "4",
        "--out",
        str(out),
        "--cache",
        str(cache),
        "--quiet",
        *extra,
    ]
    assert main(args) == 0
    return {n: (out / n).read_bytes() for n in (f"stress_{suite}.csv", f"stress_{suite}.json")}


@pytest.fixture(scope="module")
def default_sweep(tmp_path_factory, small_config):
    """``suite -> CSV/JSON bytes`` of a sweep (2 levels, 4 frames per query) on the default path, own cache."""
    done: dict[str, dict[str, bytes]] = {}

    def get(suite: str) -> dict[str, bytes]:
        if suite not in done:
            tmp = tmp_path_factory.mktemp(f"sched-default-{suite}")
            done[suite] = _sweep(suite, tmp / "out", tmp / "cache", small_config)
        return done[suite]

    return get


@pytest.mark.parametrize(
    "suite, scheduler, task",
    [
        ("drift", "inline", "_render_job"),
        ("drift", "local-cluster:2", "_render_job"),
        ("segnoise", "local-cluster:2", "_segnoise_job"),
    ],
)
def test_sweep_is_byte_identical_under_any_scheduler(
    tmp_path, monkeypatch, small_config, default_sweep, suite, scheduler, task
):
    from experiments import executors

    if scheduler.startswith("local-cluster"):
        pytest.importorskip("distributed", reason="the Dask backend needs dask.distributed (pip install -e '.[dask]')")
    cls = executors.InlineExecutor if scheduler == "inline" else executors.DaskExecutor
    ran, original = [], cls.map_unordered

    def spy(self, fn, tasks):
        ran.append(fn.__name__)
        return original(self, fn, tasks)

    monkeypatch.setattr(cls, "map_unordered", spy)
    got = _sweep(suite, tmp_path / "out", tmp_path / "cache", small_config, "--scheduler", scheduler)
    assert "render_chunk" in ran and task in ran, ran  # the clean sessions and the stressed queries ran there
    rows = json.loads(got[f"stress_{suite}.json"])["rows"]
    curve = [r for r in rows if r["level"] is not None]  # drift adds its own origin (the map's path) as a row
    assert {r["level"] for r in curve} == {0.0, 1.0} and len(curve) == 2 * 3 * 4  # levels x methods x policies
    assert len(rows) - len(curve) == (3 * 4 if suite == "drift" else 0)
    assert got == default_sweep(suite)  # byte-identical to the default run, from a fresh cache
    name = "AU_drift100" if suite == "drift" else "AU_sn100"
    data = tmp_path / "cache"
    assert list(data.rglob(f"stress/{name}.done")) and list(data.rglob(f"labels/{name}/lb3/Cam5/*.png"))


def test_cli_bad_scheduler_is_one_line_exit_2(tmp_path, capsys):
    assert main(["stress", "drift", "--preset", "quick", "--scheduler", "cloud:9", "--out", str(tmp_path / "o")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "--scheduler" in lines[0], lines
    assert not (tmp_path / "o").exists()
