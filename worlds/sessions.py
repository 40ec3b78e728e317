"""Sessions: one visit to the campus, a season plus a day, with its own seeds and factors.

The five default sessions are the paper's: EX (2012-05-11, trains the
classifier), WI, SP, SU and AU. Seeds are derived from the world's root seed,
keyed by factor, so a session's objects and drift never depend on another
session or on the layout's draws.

Example:
    >>> specs = default_sessions(0)
    >>> [s.name for s in specs], specs[1].season, specs[1].date
    (['EX', 'WI', 'SP', 'SU', 'AU'], 'winter', '2012-01-22')
"""

from __future__ import annotations

import dataclasses
import datetime
import math
from dataclasses import dataclass
from typing import ClassVar

from common.seeds import derive_seed
from worlds.classes import SEASONS
from worlds.errors import WorldError

__all__ = ["SessionSpec", "default_sessions", "make_session", "DEFAULT_SESSIONS", "SEASON_FOLIAGE"]

#: Deciduous crown fraction per season (1 = full summer crown, 0 = bare).
SEASON_FOLIAGE = {"winter": 0.0, "spring": 0.35, "summer": 1.0, "autumn": 0.55}
SEASON_SNOW = {"winter": 1.0, "spring": 0.0, "summer": 0.0, "autumn": 0.0}

#: (name, season, date, foliage) of the paper's sessions.
DEFAULT_SESSIONS: tuple[tuple[str, str, str, float], ...] = (
    ("EX", "spring", "2012-05-11", 0.8),
    ("WI", "winter", "2012-01-22", 0.0),
    ("SP", "spring", "2012-03-31", 0.35),
    ("SU", "summer", "2012-08-04", 1.0),
    ("AU", "autumn", "2012-11-17", 0.55),
)


@dataclass(frozen=True)
class SessionSpec:
    """One visit: season, date, seeds and the factors a stress test may tune.

    Attributes:
        name: short unique name ("WI").
        season: one of "winter", "spring", "summer", "autumn" (appearance and seasonal objects).
        date: ISO date "YYYY-MM-DD" (sun elevation).
        foliage: deciduous crown fraction in [0, 1].
        snow: snow cover in [0, 1] (banks along kerbs, white ground and roofs).
        season_seed / objects_seed / drift_seed: seeds of the seasonal geometry, the
            dynamic objects and the route drift.
        lateral_drift_std: std of the slowly varying lateral offset, metres.
        lateral_drift_max: the offset is clipped to +- this, metres.
        drift_length: correlation length of the lateral offset, metres.
        heading_jitter: std of the camera yaw jitter, radians.
        camera_height / camera_height_jitter: metres above ground, and its std.
        camera_pitch / camera_pitch_jitter: radians (positive looks up), and its std.
        parked_car_density: parked cars per 100 m of kerb.
        pedestrian_density: pedestrians per 100 m of sidewalk.
        bicycle_density: parked bicycles per 100 m of street.
        hour: local solar time of the visit, hours (sun position).
        appearance_seed: seed of the appearance-only draws (textures, lighting, exposure,
            white balance, snow patches); never changes a label.
        appearance_shift: in [0, 1], how far this visit's appearance is pushed from its
            season's nominal look (0 = nominal); RGB only, the labels stay byte-identical.
    """

    name: str
    season: str
    date: str
    foliage: float
    snow: float
    season_seed: int
    objects_seed: int
    drift_seed: int
    lateral_drift_std: float = 0.5
    lateral_drift_max: float = 1.2
    drift_length: float = 25.0
    heading_jitter: float = 0.02
    camera_height: float = 1.5
    camera_height_jitter: float = 0.03
    camera_pitch: float = 0.0
    camera_pitch_jitter: float = 0.01
    parked_car_density: float = 4.0
    pedestrian_density: float = 2.0
    bicycle_density: float = 1.5
    hour: float = 11.0
    appearance_seed: int = 0
    appearance_shift: float = 0.0

    _nonneg: ClassVar = frozenset(
        {
            "foliage",
            "snow",
            "season_seed",
            "objects_seed",
            "drift_seed",
            "lateral_drift_std",
            "lateral_drift_max",
            "drift_length",
            "heading_jitter",
            "camera_height",
            "camera_height_jitter",
            "camera_pitch_jitter",
            "parked_car_density",
            "pedestrian_density",
            "bicycle_density",
            "hour",
            "appearance_seed",
            "appearance_shift",
        }
    )
    _choices: ClassVar = {"season": set(SEASONS)}

    def __post_init__(self) -> None:
        f = f"session {self.name!r}"
        if not isinstance(self.name, str) or not self.name or not self.name.isidentifier():
            raise WorldError(f"session.name: expected a short identifier, got {self.name!r}")
        if self.season not in SEASONS:
            raise WorldError(f"{f}: season: unknown season {self.season!r} (expected one of {list(SEASONS)})")
        try:
            datetime.date.fromisoformat(self.date)
        except (TypeError, ValueError):
            raise WorldError(f"{f}: date: expected YYYY-MM-DD, got {self.date!r}") from None
        for name in self._nonneg:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise WorldError(f"{f}: {name}: must be a finite number >= 0, got {v!r}")
        for name in ("foliage", "snow", "appearance_shift"):
            if getattr(self, name) > 1:
                raise WorldError(f"{f}: {name}: must be in [0, 1], got {getattr(self, name)!r}")
        if not math.isfinite(self.camera_pitch):
            raise WorldError(f"{f}: camera_pitch: must be finite, got {self.camera_pitch!r}")
        if self.drift_length <= 0 or self.camera_height <= 0 or not 0 <= self.hour <= 24:
            raise WorldError(f"{f}: drift_length, camera_height must be > 0 and hour in [0, 24]")

    @property
    def day_of_year(self) -> int:
        return datetime.date.fromisoformat(self.date).timetuple().tm_yday

    def replace(self, **changes) -> SessionSpec:
        """A copy with ``changes`` (e.g. a new name and drift std for a stress session)."""
        return dataclasses.replace(self, **changes)


def make_session(seed: int, name: str, season: str, date: str, foliage: float | None = None, **factors) -> SessionSpec:
    """A session whose seeds are derived from the world's root ``seed`` and ``name``."""
    if season not in SEASONS:
        raise WorldError(f"session {name!r}: season: unknown season {season!r} (expected one of {list(SEASONS)})")
    return SessionSpec(
        name=name,
        season=season,
        date=date,
        foliage=SEASON_FOLIAGE[season] if foliage is None else foliage,
        snow=factors.pop("snow", SEASON_SNOW[season]),
        season_seed=derive_seed(seed, "season", season),
        objects_seed=derive_seed(seed, "session", name, "objects"),
        drift_seed=derive_seed(seed, "session", name, "drift"),
        appearance_seed=derive_seed(seed, "session", name, "appearance"),
        **factors,
    )


def default_sessions(seed: int) -> tuple[SessionSpec, ...]:
    """The paper's five sessions (EX, WI, SP, SU, AU) for a world of root ``seed``."""
    return tuple(make_session(seed, n, s, d, f) for n, s, d, f in DEFAULT_SESSIONS)
