"""Session tracks: spacing, drift statistics, same s = same place."""

import numpy as np
import pytest

from worlds import WorldError, session_track
from worlds.track import nominal_poses


def test_track_spacing_and_shapes(tiny):
    tr = session_track(tiny, "WI", step=0.5)
    n = len(tr.along_m)
    assert np.allclose(np.diff(tr.along_m), 0.5) and tr.along_m[0] == 0.0
    assert tr.xy.shape == (n, 2) and tr.heading.shape == tr.height.shape == tr.pitch.shape == (n,)
    coarse = session_track(tiny, "WI", step=1.0)
    # Noise lives on a fixed grid along the route: the two steps agree where samples coincide.
    assert np.allclose(tr.xy[::2], coarse.xy[: len(tr.xy[::2])], atol=1e-9)


def test_drift_statistics_and_same_place(campus):
    s0, xy0, hd0 = nominal_poses(campus)
    lat = {}
    for name in campus.session_names:
        tr = session_track(campus, name)
        assert np.array_equal(tr.along_m, s0)
        normal = np.stack([-np.sin(hd0), np.cos(hd0)], axis=1)
        off = tr.xy - xy0
        lat[name] = np.sum(off * normal, axis=1)
        assert np.allclose(np.sum(off * np.stack([np.cos(hd0), np.sin(hd0)], 1), axis=1), 0, atol=1e-6)
        spec = campus.session(name)
        assert 0.3 < np.std(lat[name]) < 0.7
        assert np.abs(lat[name]).max() <= spec.lateral_drift_max + 1e-9
        # slowly varying: 1 m steps change the offset by centimetres
        assert np.abs(np.diff(lat[name])).max() < 0.2
        dyaw = np.angle(np.exp(1j * (tr.heading - hd0)))
        assert 0.005 < np.std(dyaw) < 0.1
        assert abs(np.mean(tr.height) - 1.5) < 0.02 and 0.01 < np.std(tr.height) < 0.06
        assert np.std(tr.pitch) > 0.003
    assert not np.allclose(lat["WI"], lat["SU"])  # days differ


def test_bad_step_and_unknown_session(tiny):
    with pytest.raises(WorldError, match="step"):
        session_track(tiny, "WI", step=0.0)
    with pytest.raises(WorldError, match="XX"):
        session_track(tiny, "XX")
