"""`s3g render` end to end on the tiny world, and its one-line errors (exit 2)."""

from __future__ import annotations

import json

import pytest

import worlds
from experiments.cli import main
from s3g.datasets import load_session


@pytest.fixture(scope="module")
def world_json(tmp_path_factory):
    path = tmp_path_factory.mktemp("w") / "world.json"
    path.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
    return path


def _run(argv, capsys):
    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def test_render_writes_a_loadable_dataset(world_json, tmp_path, capsys):
    out = tmp_path / "DATA"
    argv = [
        "render",
        "--world",
        str(world_json),
        "--sessions",
        "WI,SP",
        "--out",
        str(out),
        "--size",
        "40x52",
        "--step",
        "6",
        "--workers",
        "1",
        "--depth",
        "--no-progress",
    ]
    rc, stdout, err = _run(argv, capsys)
    assert rc == 0, err
    assert "rendered" in stdout
    man = json.loads((out / "manifest.json").read_text())
    assert man["camera"]["width"] == 40 and man["camera"]["height"] == 52
    assert abs(man["camera"]["focal_px"] - 199.7 * 52 / 808) < 1e-9  # NCLT's FOV at any size
    sess = load_session(out, "WI", require_images=True)
    assert len(sess) == man["sessions"]["WI"]["frames"] > 0
    assert (out / "depth" / "SP" / "lb3" / "Cam5").is_dir()
    rc, stdout, _ = _run(argv, capsys)  # resume: nothing left to do
    assert rc == 0 and "rendered 0 now" in stdout


@pytest.mark.parametrize(
    "case, match",
    [
        ("bad-json", "bad.json"),
        ("unknown-session", "'XX'"),
        ("unwritable", "output folder"),
        ("other-world", "different world"),
        ("bad-size", None),
    ],
)
def test_bad_input_is_one_line_exit_2(world_json, tmp_path, capsys, case, match):
    out = tmp_path / "o"
    world, sessions = str(world_json), "WI"
    size = "40x52"
    if case == "bad-json":
        (tmp_path / "bad.json").write_text('{"schema": ')
        world = str(tmp_path / "bad.json")
    elif case == "unknown-session":
        sessions = "WI,XX"
    elif case == "unwritable":
        (tmp_path / "f").write_text("")
        out = tmp_path / "f" / "o"
    elif case == "other-world":
        out.mkdir()
        (out / "world.json").write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=5).to_json())
    elif case == "bad-size":
        size = "40by52"
    argv = [
        "render",
        "--world",
        world,
        "--sessions",
        sessions,
        "--out",
        str(out),
        "--size",
        size,
        "--step",
        "6",
        "--workers",
        "1",
        "--no-progress",
    ]
    if case == "bad-size":
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
        return
    rc, _, err = _run(argv, capsys)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("s3g render: error:") and match in lines[0], err


def test_lod_flag_reaches_the_manifest(world_json, tmp_path, capsys):
    base = ["render", "--world", str(world_json), "--sessions", "WI", "--size", "40x52", "--step", "6"]
    base += ["--workers", "1", "--no-progress"]
    for lod in ("on", "off"):
        rc, _, err = _run(base + ["--out", str(tmp_path / lod), "--lod", lod], capsys)
        assert rc == 0, err
        assert json.loads((tmp_path / lod / "manifest.json").read_text())["render"]["lod"] == lod
    with pytest.raises(SystemExit) as exc:
        main(base + ["--out", str(tmp_path / "x"), "--lod", "maybe"])
    assert exc.value.code == 2
