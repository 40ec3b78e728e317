import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from s3g.errors import ModelError
from s3g.places import PlaceGrid


def test_hand_computed_cells():
    g = PlaceGrid.from_poses(np.array([[0.0, 0.0, 5.0], [10.0, 20.0, 5.0]]))
    assert (g.x_min, g.x_max, g.y_min, g.y_max, g.num_classes) == (0.0, 10.0, 0.0, 20.0, 100)
    xy = np.array([[0.0, 0.0], [0.99, 1.99], [1.0, 2.0], [10.0, 20.0], [9.99, 0.0]])
    assert g.classify(xy).tolist() == [0, 0, 11, 99, 90]


def test_outside_clips_to_border():
    g = PlaceGrid(0.0, 10.0, 0.0, 10.0, 5, 2)
    assert g.classify(np.array([[-100.0, -1.0], [100.0, 100.0], [5.0, 50.0]])).tolist() == [0, 9, 5]


def test_degenerate_extent_single_row():
    g = PlaceGrid.from_poses(np.array([[0.0, 3.0], [40.0, 3.0]]), nx=4, ny=1)
    assert g.classify(np.array([[0.0, 3.0], [15.0, 3.0], [40.0, 9.0]])).tolist() == [0, 1, 3]


def test_centers_classify_to_their_class():
    g = PlaceGrid(-5.0, 7.0, 2.0, 3.0, 6, 4)
    assert g.classify(g.centers()).tolist() == list(range(24))


def test_roundtrip_and_bad_dict():
    g = PlaceGrid(-1.5, 2.5, 3.0, 4.0, 7, 3)
    assert PlaceGrid.from_dict(g.to_dict()) == g
    with pytest.raises(ModelError, match="nx"):
        PlaceGrid.from_dict({"x_min": 0, "x_max": 1, "y_min": 0, "y_max": 1, "ny": 2})


def test_bad_input():
    with pytest.raises(ValueError):
        PlaceGrid(1.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError):
        PlaceGrid.from_poses(np.zeros((0, 2)))
    with pytest.raises(ValueError, match="NaN"):
        PlaceGrid(0.0, 1.0, 0.0, 1.0).classify(np.array([[np.nan, 0.0]]))


@settings(max_examples=50, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)), min_size=1, max_size=30),
    st.integers(1, 12),
    st.integers(1, 12),
)
def test_classes_in_range_and_monotone(points, nx, ny):
    xy = np.array(points)
    g = PlaceGrid.from_poses(xy, nx, ny)
    c = g.classify(xy)
    assert c.min() >= 0 and c.max() < nx * ny
    ix, iy = np.divmod(c, ny)
    order = np.argsort(xy[:, 0], kind="stable")
    assert np.all(np.diff(ix[order]) >= 0)  # cells never decrease along x
