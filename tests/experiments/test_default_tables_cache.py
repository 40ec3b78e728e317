"""The default environment's cached tables: a damaged entry (unknown array, NaN score) is dropped for a rebuild."""

import numpy as np
import pytest

from experiments.run.default_env import _read_tables

S = np.arange(6.0)
PLACE = (np.arange(6) // 3).astype(np.int64)
GOOD = {
    "s": S,
    "place": PLACE,
    "scores": np.eye(2, dtype=np.float32)[PLACE],
    "route_s": S,
    "route_place": PLACE,
    "num_classes": np.int64(2),
}


def _write(path, **arrays):
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)
    return path


def test_good_tables_are_read(tmp_path):
    table, route = _read_tables(_write(tmp_path / "t.npz", **GOOD))
    np.testing.assert_array_equal(table.place, PLACE)
    assert route.num_classes == 2 and (tmp_path / "t.npz").is_file()


@pytest.mark.parametrize(
    "change",
    [
        {"colour": np.zeros(1)},
        {"scores": np.where(np.eye(2, dtype=bool)[PLACE], np.nan, 0.0).astype(np.float32)},
        {"s": np.array([0, 1, 2, np.inf, 4, 5.0])},
        {"route_s": np.full(6, np.nan)},
    ],
)
def test_damaged_tables_are_dropped(tmp_path, change):
    path = _write(tmp_path / "t.npz", **{**GOOD, **change})
    assert _read_tables(path) is None
    assert not path.exists()


def test_missing_array_is_damaged(tmp_path):
    path = _write(tmp_path / "t.npz", **{k: v for k, v in GOOD.items() if k != "route_place"})
    assert _read_tables(path) is None and not path.exists()
    assert _read_tables(tmp_path / "none.npz") is None
