"""NCLT conventions: NED poses, microsecond times, and the ground-truth CSV.

NCLT's ``groundtruth_<date>.csv`` has no header and the columns
``utime,x,y,z,roll,pitch,yaw``: microseconds since the Unix epoch, metres and
radians in a local NED frame (x north, y east, z down). Our world frame is x
north, y west, z up with headings counter-clockwise about +z, so
``(x, y, z) -> (x, -y, -z)``, ``yaw -> -heading`` and pitch (nose up) keeps its
sign. The pose written is the camera's: z = -(camera height).

Example:
    >>> format_groundtruth_row(1, np.array([1.0, 2.0, -1.5, 0.0, 0.0, -0.5]))
    '1,1.000000,2.000000,-1.500000,0.000000,0.000000,-0.500000'
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Iterable

import numpy as np

__all__ = [
    "ROBOT_SPEED_MPS",
    "SESSION_START_HOUR_UTC",
    "world_to_ned",
    "session_start_utime",
    "frame_utimes",
    "format_groundtruth_row",
    "groundtruth_csv",
]

ROBOT_SPEED_MPS = 1.0  # NCLT's Segway drives ~1 m/s on campus
SESSION_START_HOUR_UTC = 15  # sessions start at 15:00 UTC (morning in Michigan) on their date


def world_to_ned(xy: np.ndarray, height: np.ndarray, heading: np.ndarray, pitch: np.ndarray) -> np.ndarray:
    """Camera poses in the world frame -> NCLT NED rows.

    Args:
        xy: (N, 2) float64 world x (north), y (west), metres.
        height: (N,) float64 camera height above ground, metres.
        heading: (N,) float64 radians, counter-clockwise from north about up.
        pitch: (N,) float64 radians, positive looking up.

    Returns:
        (N, 6) float64 x, y, z, roll, pitch, yaw (NED, yaw wrapped to [-pi, pi)).
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    yaw = -np.asarray(heading, dtype=np.float64)
    yaw = (yaw + math.pi) % (2 * math.pi) - math.pi
    out = np.zeros((len(xy), 6))
    out[:, 0] = xy[:, 0]
    out[:, 1] = -xy[:, 1]
    out[:, 2] = -np.asarray(height, dtype=np.float64)
    out[:, 4] = np.asarray(pitch, dtype=np.float64)
    out[:, 5] = yaw
    return out + 0.0  # no negative zeros in the CSV


def session_start_utime(date: str) -> int:
    """Microseconds since the epoch at :data:`SESSION_START_HOUR_UTC` on ``date`` (YYYY-MM-DD).

    Raises:
        ValueError: ``date`` is not an ISO date, naming it.
    """
    try:
        day = _dt.date.fromisoformat(str(date)[:10])
    except ValueError:
        raise ValueError(f"session date {date!r}: expected YYYY-MM-DD") from None
    start = _dt.datetime(day.year, day.month, day.day, SESSION_START_HOUR_UTC, tzinfo=_dt.timezone.utc)
    return int(start.timestamp()) * 1_000_000


def frame_utimes(start_utime: int, along_m: np.ndarray, speed: float = ROBOT_SPEED_MPS) -> np.ndarray:
    """(N,) int64 frame times: the start plus along-track distance ``along_m`` (metres) at ``speed`` m/s.

    Raises:
        ValueError: times that are not strictly increasing (``along_m`` must increase).
    """
    ut = int(start_utime) + np.round(np.asarray(along_m, dtype=np.float64) / speed * 1e6).astype(np.int64)
    if ut.size > 1 and np.any(np.diff(ut) <= 0):
        raise ValueError("track s: frame distances must be strictly increasing")
    return ut


def format_groundtruth_row(utime: int, pose: np.ndarray) -> str:
    """One CSV line (no newline): ``utime,x,y,z,roll,pitch,yaw`` with 6 decimals."""
    return f"{int(utime)}," + ",".join(f"{float(v):.6f}" for v in pose)


def groundtruth_csv(utimes: Iterable[int], poses: np.ndarray) -> str:
    """The whole CSV text, one row per frame, newline-terminated, no header."""
    return "".join(format_groundtruth_row(t, p) + "\n" for t, p in zip(utimes, poses, strict=True))
