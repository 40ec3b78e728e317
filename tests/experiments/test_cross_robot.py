"""The cross-robot protocol: config ``robots``, ``s3g demo --robots``, its results and table."""

from __future__ import annotations

import json
import math

import pytest

from experiments.cli import main
from experiments.run.config import ConfigError, ExperimentConfig, load_config
from experiments.run.cross_robot import CLASSIFIERS
from experiments.run.robot_render import robot_rig
from s3g.encodings import ENCODINGS
from s3g.intrinsics import read_intrinsics

ROBOTS = ("nclt-cam5", "ground-robot")


def test_robots_config_parsing_and_validation(tmp_path):
    cfg = ExperimentConfig.preset("quick")
    assert cfg.robots == () and "robots" not in cfg.to_dict()  # no cross-robot part: the config as before
    assert cfg.replace(robots="nclt-cam5,car-forward").robots == ("nclt-cam5", "car-forward")
    assert cfg.replace(robots=["legged"]).to_dict()["robots"] == ["legged"]
    with pytest.raises(ConfigError, match=r"robots = \('nclt-cam5', 'tank'\): unknown rig 'tank'; known: nclt-cam5"):
        cfg.replace(robots="nclt-cam5,tank")
    with pytest.raises(ConfigError, match="robots = .*repeats a rig"):
        cfg.replace(robots=["legged", "legged"])
    with pytest.raises(ConfigError, match="robots: expects tuple"):
        cfg.replace(robots=3)
    path = tmp_path / "c.toml"
    path.write_text('preset = "quick"\nrobots = ["car-forward", "ground-robot"]\n')
    loaded = load_config(path)
    assert loaded.robots == ("car-forward", "ground-robot") and loaded.world_preset == "tiny"
    assert ExperimentConfig.from_dict(loaded.to_dict()) == loaded
    path.write_text('robots = ["nope"]\n')
    with pytest.raises(ConfigError, match=r"c\.toml: robots = \('nope',\): unknown rig"):
        load_config(path)


def test_demo_unknown_robot_is_one_line_exit_2(tmp_path, capsys):
    assert main(["demo", "--quick", "--robots", "nclt-cam5,hovercraft", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown rig 'hovercraft'" in err[0]


def test_robot_rigs_keep_fov_at_the_render_scale():
    cam5 = robot_rig("nclt-cam5", (308, 404)).cameras[0]
    assert (cam5.name, cam5.spec.width, cam5.spec.height, cam5.spec.focal_px) == ("Cam5", 308, 404, 199.7 / 2)
    for name, fov, size in (
        ("car-forward", 90.0, (480, 270)),
        ("ground-robot", 90.0, (320, 240)),
        ("legged", 70.0, (320, 240)),
    ):
        (cam,) = robot_rig(name, (308, 404)).cameras  # half of each sensor's resolution, as 308x404 is of 616x808
        s = cam.spec
        assert cam.yaw_offset == 0.0 and (s.width, s.height) == size
        assert math.degrees(2 * math.atan(s.width / 2 / s.focal_px)) == pytest.approx(fov, abs=0.5)
    assert robot_rig("nclt-ladybug", (308, 404)).camera_names == ("Cam5",)  # the forward camera only


@pytest.fixture(scope="module")
def robots_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("robots") / "quick"
    assert main(["demo", "--quick", "--robots", ",".join(ROBOTS), "--out", str(out), "--quiet"]) == 0
    return out, json.loads((out / "results.json").read_text())


def test_every_pair_and_both_gcn_rows(robots_run):
    out, res = robots_run
    cr = res["cross_robot"]
    assert cr["robots"] == list(ROBOTS) and res["config"]["robots"] == list(ROBOTS)
    assert cr["encodings"] == list(ENCODINGS) == ["brs", "brs-rig"]
    assert {"gcn-map", "gcn-pooled"} <= set(cr["classifiers"]) and cr["classifiers"] == list(CLASSIFIERS)
    keys = [(c["encoding"], c["classifier"], c["map_robot"], c["query_robot"]) for c in cr["cells"]]
    want = {(e, c, a, b) for e in ENCODINGS for c in CLASSIFIERS for a in ROBOTS for b in ROBOTS}
    assert len(keys) == len(want) == 2 * 4 * 4 and set(keys) == want
    pairs = {f"{m}-{t}" for m, t in res["protocol"]["pairs"]}
    for c in cr["cells"]:
        for mode in ("vpr", "vpr_vp"):
            assert set(c[mode]["per_pair_pct"]) == pairs  # the main protocol's season pairs
            assert 0 <= c[mode]["ci95_pct"][0] <= c[mode]["top1_pct"] <= c[mode]["ci95_pct"][1] <= 100
    # the pooled GCN sees no map-robot images, and the robots share the route: its VPR depends on the query robot only
    pooled = {
        (c["encoding"], c["map_robot"], c["query_robot"]): c["vpr"]
        for c in cr["cells"]
        if c["classifier"] == "gcn-pooled"
    }
    for (enc, _, b), cell in pooled.items():
        assert cell["per_pair_pct"] == pooled[(enc, b, b)]["per_pair_pct"]
    seeds = cr["seeds"]
    assert seeds["root"] == 0 and seeds["gcn|pooled|brs"] != seeds["gcn|pooled|brs-rig"]
    assert cr["rigs"]["ground-robot"]["pitch_deg"] == pytest.approx(8.0)
    assert len(cr["summary"]) == 8
    table = (out / "table_robots.md").read_text()
    for row in ("| BRS (paper) | GCN (map robot's EX) |", "| BRS-rig (rig-aware) | GCN (all robots' EX pooled) |"):
        assert row in table
    assert "nclt-cam5->ground-robot" in table and "Does a rig-aware vocabulary transfer better?" in table


def test_diagonal_equals_the_main_protocol(robots_run):
    """nclt-cam5 renders the main protocol's frames: its BRS diagonal is the main Table A, cell by cell."""
    _, res = robots_run
    main_cells = {
        (c["method"], c["mode"]): c
        for c in res["table_a"]["cells"]
        if c["feature"] == "brs" and c["merge"] and not c.get("learned") and c["policy"] in ("random", "nnql-paper")
    }
    diag = {
        c["classifier"]: c
        for c in res["cross_robot"]["cells"]
        if c["encoding"] == "brs" and c["map_robot"] == c["query_robot"] == "nclt-cam5"
    }
    for clf, meth in (("gcn-map", "gcn"), ("knn", "knn"), ("nbnn", "nbnn")):
        for mode, main_mode in (("vpr", "vpr"), ("vpr_vp", "vpr+vp")):
            ref = main_cells[(meth, main_mode)]
            assert diag[clf][mode]["per_pair_pct"] == ref["per_pair_pct"], (clf, mode)
            assert diag[clf][mode]["top1_pct"] == ref["top1_pct"]
    # and the other robot's diagonal is a different experiment
    other = [c for c in res["cross_robot"]["cells"] if c["map_robot"] == c["query_robot"] == "ground-robot"]
    assert any(c["vpr"]["per_pair_pct"] != diag[c["classifier"]]["vpr"]["per_pair_pct"] for c in other)


def test_multi_rig_dataset_holds_each_robot_with_intrinsics(robots_run):
    out, res = robots_run
    (root,) = (out / "cache" / "robots-render").glob("*/data")
    manifest = json.loads((root / "manifest.json").read_text())
    assert set(manifest["rigs"]) == set(ROBOTS)
    assert sorted(p.name for p in (root / "labels" / "WI").iterdir()) == ["ground-robot", "lb3"]
    k = read_intrinsics(root, "ground-robot", "Cam0")
    assert [k.width, k.height] == res["cross_robot"]["rigs"]["ground-robot"]["size"]
    assert k.fx == pytest.approx(res["cross_robot"]["rigs"]["ground-robot"]["focal_px"], abs=1e-3)
    assert read_intrinsics(root).width == 64  # nclt-cam5 at the quick preset's 64x80
    # nclt-cam5's frames are the main render's own files (hard links), not a second render
    (main_root,) = (out / "cache" / "render").glob("*/data")
    mine = sorted((root / "labels" / "WI" / "lb3" / "Cam5").glob("*.png"))
    assert mine and [p.stat().st_ino for p in mine] == [
        (main_root / "labels" / "WI" / "lb3" / "Cam5" / p.name).stat().st_ino for p in mine
    ]
