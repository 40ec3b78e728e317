"""NED conversion, session times and the CSV format, against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from render.nclt import frame_utimes, groundtruth_csv, session_start_utime, world_to_ned


def test_world_to_ned_hand_computed():
    # 3 m north, 2 m west, camera 1.5 m up, heading 90 deg (facing west), pitch +0.1 (up).
    ned = world_to_ned(np.array([[3.0, 2.0]]), np.array([1.5]), np.array([math.pi / 2]), np.array([0.1]))
    np.testing.assert_allclose(ned[0], [3.0, -2.0, -1.5, 0.0, 0.1, -math.pi / 2])


def test_yaw_wraps_and_has_no_negative_zero():
    ned = world_to_ned(np.zeros((3, 2)), np.ones(3), np.array([0.0, 3 * math.pi / 2, -3.0]), np.zeros(3))
    np.testing.assert_allclose(ned[:, 5], [0.0, math.pi / 2, 3.0])
    zeros = ned[0][ned[0] == 0]
    assert zeros.size == 5 and not np.signbit(zeros).any()


def test_session_start_is_fifteen_utc_on_the_date():
    # 2012-01-22T00:00:00Z = 1327190400 s; + 15 h.
    assert session_start_utime("2012-01-22") == (1327190400 + 15 * 3600) * 1_000_000
    with pytest.raises(ValueError, match="2012-13-01"):
        session_start_utime("2012-13-01")


def test_frame_times_follow_robot_speed():
    ut = frame_utimes(1_000_000, np.array([0.0, 1.0, 2.5]))
    assert ut.tolist() == [1_000_000, 2_000_000, 3_500_000]
    with pytest.raises(ValueError, match="increasing"):
        frame_utimes(0, np.array([0.0, 0.0]))


def test_csv_rows_are_nclt_columns():
    text = groundtruth_csv([5, 6], np.array([[1, 2, 3, 0, 0.5, -1], [0, 0, 0, 0, 0, 0]], float))
    assert (
        text == "5,1.000000,2.000000,3.000000,0.000000,0.500000,-1.000000\n"
        "6,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000\n"
    )


def test_csv_round_trip_through_the_s3g_reader():
    from s3g.datasets import parse_groundtruth_lines

    rng = np.random.default_rng(3)
    n = 50
    xy, h = rng.uniform(-500, 500, (n, 2)), rng.uniform(1.3, 1.7, n)
    heading, pitch = rng.uniform(-10, 10, n), rng.uniform(-0.1, 0.1, n)
    ned = world_to_ned(xy, h, heading, pitch)
    ut = frame_utimes(session_start_utime("2012-08-04"), np.arange(n) * 0.7)
    t, poses, n_nan = parse_groundtruth_lines(groundtruth_csv(ut, ned).splitlines())
    assert n_nan == 0 and np.array_equal(t, ut)
    np.testing.assert_allclose(poses, ned, atol=5e-7)
