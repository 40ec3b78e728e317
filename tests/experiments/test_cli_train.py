import csv
import json

import pytest
import torch
from place_sessions import write_session

from experiments.cli import main


@pytest.fixture(autouse=True, scope="module")
def one_torch_thread():
    """Tiny models: a second intra-op thread only adds sync stalls on a loaded machine."""
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    root = tmp_path_factory.mktemp("nclt")
    write_session(root, "EX", 10, offset=0)
    write_session(root, "WI", 4, offset=1)
    return root


@pytest.fixture(scope="module")
def model_dir(data, tmp_path_factory):
    out = tmp_path_factory.mktemp("models") / "ex"
    rc = main(
        [
            "train",
            "--data",
            str(data),
            "--session",
            "EX",
            "--out",
            str(out),
            "--grid",
            "3",
            "1",
            "--epochs",
            "40",
            "--lr",
            "0.02",
            "--hidden",
            "16",
            "--patience",
            "40",
            "--seed",
            "1",
            "--edges",
            "--no-progress",
        ]
    )
    assert rc == 0
    return out


def test_train_then_classify(model_dir, data, tmp_path, capsys):
    assert (model_dir / "model.pt").is_file() and (model_dir / "config.json").is_file()
    csv_path = tmp_path / "wi.csv"
    rc = main(
        [
            "classify",
            "--model",
            str(model_dir),
            "--data",
            str(data),
            "--session",
            "WI",
            "--out",
            str(csv_path),
            "--no-progress",
        ]
    )
    assert rc == 0
    out = capsys.readouterr().out
    assert "WI: 12 frames, top-1 1.000, top-5 1.000" in out
    with csv_path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 12 and [r["true_class"] for r in rows] == ["0"] * 4 + ["1"] * 4 + ["2"] * 4
    assert all(r["pred_class"] == r["true_class"] and r["true_rank"] == "1" for r in rows)


def test_bad_input_is_one_line_exit_2(model_dir, data, tmp_path, capsys):
    assert main(["classify", "--model", str(model_dir), "--data", str(data), "--session", "NOPE"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "NOPE" in err[0]
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "config.json").write_text("{}")
    (bad / "model.pt").write_bytes(b"\x00" * 10)
    assert main(["classify", "--model", str(bad), "--data", str(data), "--session", "WI"]) == 2
    assert "invalid model config" in capsys.readouterr().err
    assert (
        main(
            [
                "train",
                "--data",
                str(data),
                "--session",
                "EX",
                "--out",
                str(tmp_path / "m"),
                "--features",
                "grid",
                "--edges",
                "--no-progress",
            ]
        )
        == 2
    )
    assert "edge codes" in capsys.readouterr().err


@pytest.mark.parametrize("method", ["knn", "nbnn"])
def test_baseline_methods(method, data, tmp_path, capsys):
    out = tmp_path / method
    assert (
        main(
            [
                "train",
                "--data",
                str(data),
                "--session",
                "EX",
                "--out",
                str(out),
                "--grid",
                "3",
                "1",
                "--method",
                method,
                "--features",
                "3hot",
                "--k",
                "3",
                "--no-progress",
            ]
        )
        == 0
    )
    assert (out / "map.npz").is_file()
    assert (
        main(
            [
                "classify",
                "--model",
                str(out),
                "--data",
                str(data),
                "--session",
                "WI",
                "--session",
                "EX",
                "--out",
                str(tmp_path / "preds"),
                "--no-progress",
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "WI: 12 frames, top-1 1.000" in text and "EX: 30 frames, top-1 1.000" in text
    assert (tmp_path / "preds" / "predictions_WI.csv").is_file()


def test_grid_features_end_to_end(data, tmp_path, capsys):
    out = tmp_path / "grid"
    assert (
        main(
            [
                "train",
                "--data",
                str(data),
                "--session",
                "EX",
                "--out",
                str(out),
                "--grid",
                "3",
                "1",
                "--features",
                "grid",
                "--epochs",
                "3",
                "--no-merge",
                "--no-progress",
            ]
        )
        == 0
    )
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["merge"] is False and cfg["model"]["features"] == "grid" and cfg["grid"]["nx"] == 3
    assert cfg["seed"] == 0 and cfg["hyperparameters"]["epochs"] == 3 and cfg["versions"]["torch"]
    assert main(["classify", "--model", str(out), "--data", str(data), "--session", "WI", "--no-progress"]) == 0
    assert "WI: 12 frames" in capsys.readouterr().out
