"""``s3g rigs`` and ``s3g render --rig``: the table, a bad name, the default rig byte for byte."""

from __future__ import annotations

import json

from tiny_data import render_tiny

from experiments.cli import main


def test_rigs_table(capsys):
    assert main(["rigs"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split() == [
        "rig",
        "cameras",
        "height_m",
        "pitch_deg",
        "yaw_offsets_deg",
        "size_px",
        "focal_px",
        "vfov_deg",
    ]
    rows = {line.split()[0]: line.split() for line in out[1:] if line and not line.startswith(" ") and ":" not in line}
    assert rows["nclt-cam5"][1:] == ["Cam5", "track", "track", "0", "616x808", "199.7", "127.4"]
    assert rows["nclt-ladybug"][1] == "Cam1,Cam2,Cam3,Cam4,Cam5" and rows["nclt-ladybug"][4] == "72,144,-144,-72,0"
    assert rows["car-forward"][2:6] == ["1.65", "0", "0", "960x540"]
    assert rows["ground-robot"][2] == "0.4" and rows["legged"][2] == "0.7"
    assert main(["rigs", "--json"]) == 0
    assert {r["rig"] for r in json.loads(capsys.readouterr().out)} >= set(rows)


def test_bad_rig_name_is_one_line(tmp_path, capsys):
    world = tmp_path / "w.json"
    world.write_text("{}")
    assert main(["render", "--world", str(world), "--out", str(tmp_path / "D"), "--rig", "nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown name 'nope'" in err[0] and "nclt-ladybug" in err[0]
    assert not (tmp_path / "D").exists()


def _files(root):
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_rig_nclt_cam5_is_the_default(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = render_tiny(tmp_path / "a")
    b = render_tiny(tmp_path / "b", "--rig", "nclt-cam5")
    assert _files(a) == _files(b)
    c = render_tiny(tmp_path / "a", "--rig", "legged", "--size", "32x24")  # a second rig joins the first
    assert sorted(p.name for p in (c / "labels" / "WI").iterdir()) == ["lb3", "legged"]
    assert json.loads((c / "camera" / "legged" / "Cam0.json").read_text())["width"] == 32
