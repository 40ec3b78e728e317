"""Camera tracks: the nominal route with a session's drift and jitter.

All noise is drawn on a fixed 1 m grid along the route from the session's
``drift_seed`` and then interpolated, so the track at ``step`` = 0.5 and at
``step`` = 1 agree wherever their samples coincide, and the same ``along_m`` is the same
place in every session.
"""

from __future__ import annotations

import numpy as np

from worlds.errors import WorldError
from worlds.route import resample
from worlds.scene import Track

__all__ = ["session_track", "nominal_poses", "smooth_noise"]


def smooth_noise(n: int, corr: float, rng: np.random.Generator) -> np.ndarray:
    """(n,) float64 zero-mean, unit-std Gaussian noise smoothed over ``corr`` samples."""
    sigma = max(corr / 2.0, 1e-6)
    half = int(np.ceil(3 * sigma))
    white = rng.standard_normal(n + 2 * half)
    k = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma) ** 2)
    k /= np.sqrt(np.sum(k**2))
    return np.convolve(white, k, mode="valid")[:n]


def nominal_poses(world, step: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(along_m (N,), xy (N, 2), heading (N,)) along the nominal route every ``step`` metres."""
    if not (isinstance(step, (int, float)) and np.isfinite(step) and step > 0):
        raise WorldError(f"step: must be a positive number of metres, got {step!r}")
    pts = np.asarray(world.route.points, dtype=np.float64)
    total = float(np.hypot(*np.diff(pts, axis=0).T).sum())
    along_m = np.arange(0.0, total + 1e-9, float(step))
    xy, t = resample(pts, along_m)
    return along_m, xy, np.arctan2(t[:, 1], t[:, 0])


def session_track(world, session_name: str, step: float = 1.0) -> Track:
    """Camera poses of session ``session_name`` every ``step`` metres along the route.

    Args:
        world: the world.
        session_name: e.g. "WI".
        step: spacing of the frames along the nominal route, metres.

    Returns:
        A :class:`worlds.scene.Track`: ``along_m`` nominal along-track distance, metres; ``xy`` the
        nominal position shifted sideways by the session's slowly varying offset
        (std ``lateral_drift_std``, clipped to ``lateral_drift_max``); heading along the
        drifted path plus jitter; camera height and pitch with jitter.
    """
    spec = world.session(session_name)
    along_m, xy, heading = nominal_poses(world, step)
    pts = np.asarray(world.route.points, dtype=np.float64)
    n1 = len(pts) + 2
    rng = np.random.default_rng(spec.drift_seed)
    grid = np.arange(n1, dtype=np.float64)
    lat = np.clip(
        spec.lateral_drift_std * smooth_noise(n1, spec.drift_length, rng),
        -spec.lateral_drift_max,
        spec.lateral_drift_max,
    )
    yaw_j = spec.heading_jitter * smooth_noise(n1, 3.0, rng)
    h_j = spec.camera_height_jitter * smooth_noise(n1, 5.0, rng)
    p_j = spec.camera_pitch_jitter * smooth_noise(n1, 3.0, rng)
    lat_s = np.interp(along_m, grid, lat)
    normal = np.stack([-np.sin(heading), np.cos(heading)], axis=1)
    pos = xy + lat_s[:, None] * normal
    # The drifted path's own direction: d/d(along_m) of (nominal + lateral * normal) ~ heading + d(lat)/d(along_m).
    dlat = np.interp(along_m, grid, np.gradient(lat))
    yaw = heading + np.arctan(dlat) + np.interp(along_m, grid, yaw_j)
    return Track(
        along_m=along_m,
        xy=pos,
        heading=np.arctan2(np.sin(yaw), np.cos(yaw)),
        height=spec.camera_height + np.interp(along_m, grid, h_j),
        pitch=spec.camera_pitch + np.interp(along_m, grid, p_j),
    )
