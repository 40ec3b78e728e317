"""Strict files at the command line: each bad file is one stderr line naming the problem and exit code 2."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from place_sessions import write_session

from s3g.gcn import GCN, GCNClassifier, GCNConfig
from s3g.places import PlaceGrid
from s3g.training import save_model

ROOT = Path(__file__).resolve().parents[2]


def _s3g(*args, cwd):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run(
        [sys.executable, "-m", "experiments.cli", *map(str, args)], cwd=cwd, env=env, capture_output=True, text=True
    )
    lines = [ln for ln in r.stderr.splitlines() if not ln.startswith("pybullet build time")]
    return r.returncode, lines


def _world(tmp_path, edit):
    from worlds import WorldConfig, generate_world

    doc = json.loads(generate_world(WorldConfig.preset("tiny"), 0).to_json())
    edit(doc)
    p = tmp_path / "world.json"
    p.write_text(json.dumps(doc))
    return p


def _nan_model(tmp_path):
    model = GCN(GCNConfig(num_classes=3, hidden_channels=4), generator=torch.Generator())
    state = model.state_dict()
    next(v for v in state.values() if v.is_floating_point()).view(-1)[0] = float("nan")
    model.load_state_dict(state)
    return save_model(tmp_path / "model", GCNClassifier(model), PlaceGrid(0.0, 20.0, 0.0, 1.0, 3, 1), {"merge": True})


def _data(tmp_path, bad_row=None):
    root = tmp_path / "data"
    write_session(root, "EX", 2)
    if bad_row is not None:
        gt = root / "ground_truth" / "groundtruth_EX.csv"
        gt.write_text(gt.read_text() + bad_row + "\n")
    return root


CASES = {
    "world.json unknown top-level key": (
        lambda t: ["render", "--world", _world(t, lambda d: d.update(comment=1)), "--out", t / "out"],
        "comment: unknown field",
    ),
    "world.json NaN building coordinate": (
        lambda t: [
            "render",
            "--world",
            _world(t, lambda d: d["layout"]["buildings"][0]["rects"][0].__setitem__(1, float("nan"))),
            "--out",
            t / "out",
        ],
        "layout.buildings[0].rects[0][1]: expected a finite number",
    ),
    "world config unknown key": (
        lambda t: ["world", "--config", _write(t / "w.toml", "[world]\ncolour = 1\n"), "--out", t / "out"],
        "config.colour: unknown field",
    ),
    "experiment config unknown [nnql] key": (
        lambda t: ["demo", "--config", _write(t / "c.toml", "[nnql]\nkay = 3\n"), "--out", t / "out"],
        "nnql.kay: unknown field",
    ),
    "experiment config inf": (
        lambda t: ["demo", "--config", _write(t / "c.toml", "[filter]\nmotion_noise_std = inf\n"), "--out", t / "out"],
        "filter.motion_noise_std: expects float, got inf",
    ),
    "stress setting inf": (
        lambda t: ["stress", "drift", "--preset", "quick", "--occ-density", "inf", "--out", t / "out"],
        "occ_density: expected a finite number",
    ),
    "model with NaN weights": (
        lambda t: ["classify", "--model", _nan_model(t), "--data", _data(t), "--session", "EX", "--out", t / "out"],
        "model.pt: ",
    ),
    "ground-truth CSV NaN pose": (
        lambda t: [
            "train",
            "--data",
            _data(t, "9000000,nan,2.0,0,0,0,0"),
            "--session",
            "EX",
            "--out",
            t / "out",
            "--no-progress",
        ],
        "groundtruth_EX.csv: row 7, column x: expected a finite number",
    ),
}


def _write(p, text):
    p.write_text(text)
    return p


@pytest.mark.parametrize("case", list(CASES))
def test_bad_file_is_one_line_and_exit_2(tmp_path, case):
    make, expected = CASES[case]
    rc, lines = _s3g(*make(tmp_path), cwd=tmp_path)
    assert rc == 2 and len(lines) == 1, lines
    assert expected in lines[0] and "error:" in lines[0]
    assert not (tmp_path / "out").exists()
