"""Strict model files: unknown keys and NaN or infinite weights are refused at load, naming the file and field."""

import io
import json

import numpy as np
import pytest
import torch
from place_sessions import write_session

from s3g.baselines import KNNClassifier, NBNNClassifier
from s3g.classifier import Observation
from s3g.errors import DatasetError, ModelError
from s3g.gcn import GCN, GCNClassifier, GCNConfig
from s3g.graph import SceneGraph
from s3g.graph_dataset import build_graph_dataset
from s3g.places import PlaceGrid
from s3g.planner import NNQL, NNQLConfig
from s3g.training import load_model, save_model

GRID = PlaceGrid(0.0, 4.0, 0.0, 1.0, 4, 1)


def _gcn(tmp_path, edit=None):
    """A saved (untrained) GCN folder; ``edit(state)`` changes its state dict before it is saved."""
    model = GCN(GCNConfig(num_classes=4, hidden_channels=4, edges=True, num_bases=2), generator=torch.Generator())
    if edit is not None:
        state = model.state_dict()
        edit(state)
        model.load_state_dict(state)
    return save_model(tmp_path / "gcn", GCNClassifier(model), GRID, {"merge": True})


def _graph(codes):
    codes = np.asarray(codes, np.int64)
    n = codes.size
    z = np.zeros(0, np.int64)
    return SceneGraph(
        80,
        64,
        codes // 27,
        np.ones(n, np.int64),
        np.zeros((n, 2)),
        (codes % 27) // 3,
        codes % 3,
        codes,
        np.zeros((2, 0), np.int64),
        z,
    )


def _baseline(tmp_path, method):
    rng = np.random.default_rng(3)
    obs = [Observation(_graph(rng.integers(0, 189, 3)), rng.random((3, 7)).astype(np.float32)) for _ in range(8)]
    labels = np.arange(8) % 4
    clf = KNNClassifier.fit(obs, labels, 4, k=2) if method == "knn" else NBNNClassifier.fit(obs, labels, 4)
    return save_model(tmp_path / method, clf, GRID, {"merge": True})


@pytest.mark.parametrize("which, value", [(0, float("nan")), (-1, float("inf")), (-1, float("-inf"))])
def test_gcn_with_non_finite_weights_is_refused(tmp_path, which, value):
    names = []

    def edit(state):
        names.append([k for k, v in state.items() if v.is_floating_point()][which])
        state[names[0]].view(-1)[-1] = value

    d = _gcn(tmp_path, edit)
    with pytest.raises(ModelError) as exc:
        load_model(d)
    assert (
        str(exc.value) == f"{d / 'model.pt'}: {names[0]}: NaN or infinite values; the model is corrupt, train it again"
    )


def test_clean_gcn_loads(tmp_path):
    clf, grid, _ = load_model(_gcn(tmp_path))
    assert grid == GRID and clf.num_classes == 4


def _resave_npz(path, **changes):
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    arrays.update(changes)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    path.write_bytes(buf.getvalue())
    cfg = json.loads((path.parent / "config.json").read_text())
    cfg.pop("weights_sha256")  # as an edit by hand would leave it: the finite check must still catch it
    (path.parent / "config.json").write_text(json.dumps(cfg))


@pytest.mark.parametrize(
    "method, array, value",
    [
        ("knn", "histograms", np.nan),
        ("knn", "histograms", np.inf),
        ("nbnn", "prior", np.nan),
        ("nbnn", "table", -np.inf),
    ],
)
def test_baseline_map_with_non_finite_values_is_refused(tmp_path, method, array, value):
    d = _baseline(tmp_path, method)
    with np.load(d / "map.npz") as z:
        a = z[array].astype(np.float64)
    a.flat[0] = value
    _resave_npz(d / "map.npz", **{array: a})
    with pytest.raises(ModelError, match=rf"map\.npz: {array}: NaN or infinite"):
        load_model(d)


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda c: c.update(colour="red"), "config.json: colour: unknown field"),
        (lambda c: c["model"].update(dropout=0.1), "config.json: model.dropout: unknown field"),
        (lambda c: c["grid"].update(cell_m=1.0), "config.json: grid.cell_m: unknown field"),
        (lambda c: c["grid"].update(x_max=float("nan")), "config.json: invalid model config"),
        (lambda c: c["grid"].update(x_min=float("-inf")), "config.json: invalid model config"),
        (lambda c: c.update(model=[1, 2]), "config.json: invalid model config"),
    ],
)
def test_model_config_strict(tmp_path, edit, field):
    d = _gcn(tmp_path)
    cfg = json.loads((d / "config.json").read_text())
    edit(cfg)
    (d / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(ModelError) as exc:
        load_model(d)
    assert field in str(exc.value) and "\n" not in str(exc.value)


def test_knn_config_unknown_param(tmp_path):
    d = _baseline(tmp_path, "knn")
    cfg = json.loads((d / "config.json").read_text())
    cfg["model"]["kk"] = 3
    (d / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(ModelError, match=r"config\.json: model\.kk: unknown field"):
        load_model(d)


def test_save_model_refuses_unknown_extra_keys(tmp_path):
    model = GCN(GCNConfig(num_classes=4, hidden_channels=4), generator=torch.Generator())
    with pytest.raises(ValueError, match="extra: colour: unknown key"):
        save_model(tmp_path / "m", GCNClassifier(model), GRID, {"colour": "red"})
    assert not (tmp_path / "m").exists()


def _planner(tmp_path):
    agent = NNQL(2, 2, NNQLConfig(k=2))
    rng = np.random.default_rng(0)
    for _ in range(5):
        agent.memory.add(rng.random(2).astype(np.float32), 1, float(rng.random()))
    return agent.save(tmp_path / "nnql.npz")


def _rewrite(path, **changes):
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    arrays.update(changes)
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


@pytest.mark.parametrize(
    "change, match",
    [
        (lambda a: {"q": np.where(np.arange(a["q"].size) == 0, np.nan, a["q"])}, "q: NaN or infinite"),
        (lambda a: {"x": np.full_like(a["x"], np.inf)}, "x: NaN or infinite"),
        (lambda a: {"extra": np.zeros(2)}, "extra: unknown field"),
        (lambda a: {"meta": np.array(str(a["meta"])[:-1] + ', "colour": 1}')}, "meta.colour: unknown field"),
        (lambda a: {"meta": np.array(str(a["meta"]).replace('"gamma": 0.9', '"gamma": NaN'))}, "non-finite"),
    ],
)
def test_planner_strict(tmp_path, change, match):
    path = _planner(tmp_path)
    assert len(NNQL.load(path)) == 5
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    _rewrite(path, **change(arrays))
    with pytest.raises(ModelError, match=match) as exc:
        NNQL.load(path)
    assert str(path) in str(exc.value)


@pytest.mark.parametrize(
    "change, match",
    [
        (
            lambda a: {"pose": np.where(np.arange(a["pose"].size).reshape(a["pose"].shape) == 1, np.nan, a["pose"])},
            "pose: NaN or infinite",
        ),
        (lambda a: {"centroid": np.full_like(a["centroid"], np.inf)}, "centroid: NaN or infinite"),
        (lambda a: {"colour": np.zeros(1)}, "colour: unknown field"),
    ],
)
def test_graph_cache_strict(tmp_path, change, match):
    write_session(tmp_path, "EX", 2)
    ds = build_graph_dataset(tmp_path, "EX", progress=False)
    assert ds.cache_path is not None and len(ds) == 6
    _rewrite(ds.cache_path, **change({k: v for k, v in np.load(ds.cache_path).items()}))
    with pytest.raises(DatasetError, match=rf"{ds.cache_path.name}: {match}"):
        build_graph_dataset(tmp_path, "EX", progress=False)
