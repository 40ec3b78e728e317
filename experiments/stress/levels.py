"""Stress suites and their levels: settings, named levels and the stressors of a level.

The sweep itself is :mod:`experiments.stress.sweep`.

A suite is a knob with a measured level in [0, 1] (0 = clean, 1 = the suite's heaviest setting):

- ``occlusion``: ``level * occ_density`` occluders per 100 m, their clearance to
  the camera's drift band shrinking from ``occ_gap_far`` to ``occ_gap_near`` metres.
  Measured: the mean per-frame occlusion ratio of the query frames.
- ``drift``: the query follows the map session's path shifted by ``level`` times
  (``drift_lateral`` m, ``drift_heading_deg``, ``drift_height`` m, ``drift_pitch_deg``);
  ``drift_factor`` sweeps one of them alone. Measured: the mean logged drift.
- ``segnoise``: :mod:`experiments.stress.segnoise` at severity ``level`` on the queries'
  cached ground-truth labels (nothing is re-rendered); with a user segmenter
  (:mod:`experiments.stress.segmenter`) one more row runs it on the queries' rendered RGB.
  Measured: the fraction of query pixels whose label differs from the ground truth.
- ``landmarks``: the whole world (every session: training, map and query) regenerated with
  ``WorldConfig.landmark_gaps = level`` (:mod:`worlds.landmarks`): that share of the route in
  gaps of ``landmark_gap_length`` m with no building within ``landmark_clearance`` m.
  Level 0 is the clean sessions themselves (as segnoise's). Measured: the fraction of
  route points with no building within the clearance, and the building count.
- ``appearance``: the query re-rendered with ``SessionSpec.appearance_shift = level``: geometry,
  route and ground-truth labels fixed, only the RGB changes; every session is labelled by the
  learned segmenter trained on the clean training session (:mod:`experiments.run.labels`).
  Measured: the shift and the segmenter's mIoU on the queries.

Level 0 of every suite is one run: the clean test sessions on their own route (the suites that
stress a re-rendered query add their own origin as a labelled extra row; see
:mod:`experiments.stress.sweep`).
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from experiments.stress.segnoise import PRESETS as SEGNOISE_PRESETS

if TYPE_CHECKING:
    from experiments.stress.sessions import DriftSpec, OccluderSpec

__all__ = [
    "SUITES",
    "LEVEL_NAMES",
    "DRIFT_FACTORS",
    "StressConfig",
    "StressError",
    "parse_levels",
    "occluders_at",
    "drift_at",
    "landmarks_at",
    "level_tag",
]

SUITES = ("occlusion", "drift", "segnoise", "landmarks", "appearance")
#: Named levels per suite.
LEVEL_NAMES: dict[str, dict[str, float]] = {
    "occlusion": {"none": 0.0, "light": 0.25, "moderate": 0.5, "heavy": 0.75, "extreme": 1.0},
    "drift": {"none": 0.0, "small": 0.25, "medium": 0.5, "large": 0.75, "extreme": 1.0},
    "segnoise": dict(SEGNOISE_PRESETS),
    "landmarks": {"none": 0.0, "few": 0.25, "half": 0.5, "most": 0.75, "strong": 1.0},
    "appearance": {"none": 0.0, "slight": 0.25, "moderate": 0.5, "large": 0.75, "strong": 1.0},
}
DRIFT_FACTORS = ("all", "lateral", "heading", "height", "pitch")


class StressError(ValueError):
    """A bad stress setting: unknown suite, bad levels, pairs or factor."""


@dataclass(frozen=True)
class StressConfig:
    """One stress sweep.

    Attributes:
        suite: ``occlusion``, ``drift``, ``segnoise``, ``landmarks`` or ``appearance``.
        levels: sorted levels in [0, 1].
        pairs: (map season, test season) pairs; the test sessions are stressed.
        feature, merge: the graph features and region merging of the curves (Table A's column).
        occ_density: occluders per 100 m of route at level 1.
        occ_gap_far, occ_gap_near: clearance to the camera's drift band at levels 0+ and 1, metres.
        lead_vehicle: add a car driving ahead of the camera at every level > 0, its gap shrinking
            from ``lead_gap_far`` to ``lead_gap_near`` metres.
        drift_factor: ``all`` or one of ``lateral``, ``heading``, ``height``, ``pitch``.
        drift_lateral, drift_heading_deg, drift_height, drift_pitch_deg: drift at level 1.
        confusion: optional JSON confusion matrix for the segnoise model.
        segmenter: optional TorchScript file or ``module:function`` run on the queries' RGB.
        landmark_gap_length, landmark_clearance: the landmarks suite's gap length and building
            clearance, metres (:class:`worlds.WorldConfig` fields of the same names).
        fq_episodes: training episodes of the fitted-Q belief planner (every suite).
        workers: render processes (0 = one per CPU core).
        max_frames: cap on the frames of each stressed query (0 = the whole route; for smoke runs).
    """

    suite: str
    levels: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    pairs: tuple[tuple[str, str], ...] = (("SU", "AU"),)
    feature: str = "brs"
    merge: bool = True
    occ_density: float = 60.0
    occ_gap_far: float = 3.0
    occ_gap_near: float = 0.3
    lead_vehicle: bool = False
    lead_gap_far: float = 20.0
    lead_gap_near: float = 4.0
    drift_factor: str = "all"
    drift_lateral: float = 3.0
    drift_heading_deg: float = 20.0
    drift_height: float = -0.5
    drift_pitch_deg: float = -5.0
    confusion: str | None = None
    segmenter: str | None = None
    landmark_gap_length: float = 60.0
    landmark_clearance: float = 20.0
    fq_episodes: int = 400
    workers: int = 0
    max_frames: int = 0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.type == "float" and (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)):
                raise StressError(f"{f.name}: expected a finite number, got {v!r}")
            if f.type == "int" and (isinstance(v, bool) or not isinstance(v, int)):
                raise StressError(f"{f.name}: expected an integer, got {v!r}")
        if self.suite not in SUITES:
            raise StressError(f"suite: unknown suite {self.suite!r} (expected one of {list(SUITES)})")
        lv = self.levels
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in lv):
            lv = tuple(float(v) for v in lv)
            object.__setattr__(self, "levels", lv)
        if not lv or any(not (isinstance(v, float) and 0.0 <= v <= 1.0) for v in lv) or list(lv) != sorted(set(lv)):
            raise StressError(f"levels: expected distinct increasing numbers in [0, 1], got {list(lv)}")
        tests = [t for _, t in self.pairs]
        if not self.pairs or any(m == t for m, t in self.pairs) or len(set(tests)) != len(tests):
            raise StressError(
                f"pairs: expected (map, test) pairs of different sessions, each test session once, "
                f"got {[f'{m}:{t}' for m, t in self.pairs]}"
            )
        if self.drift_factor not in DRIFT_FACTORS:
            raise StressError(f"drift factor: unknown {self.drift_factor!r} (expected one of {list(DRIFT_FACTORS)})")
        if not (self.occ_density >= 0 and 0 <= self.occ_gap_near <= self.occ_gap_far):
            raise StressError("occlusion: expected occ_density >= 0 and 0 <= occ_gap_near <= occ_gap_far")
        if not 1.0 <= self.lead_gap_near <= self.lead_gap_far:
            raise StressError("occlusion: expected 1 <= lead_gap_near <= lead_gap_far metres")
        if not (10.0 <= self.landmark_gap_length <= 1000.0 and self.landmark_clearance >= 0):
            raise StressError("landmarks: expected gap length in [10, 1000] m and clearance >= 0 m")
        if self.fq_episodes < 1:
            raise StressError(f"fq_episodes: expected >= 1, got {self.fq_episodes}")

    def to_dict(self) -> dict:
        return json.loads(json.dumps(dataclasses.asdict(self)))


def parse_levels(suite: str, text: str) -> tuple[float, ...]:
    """Levels from ``"0,0.25,1"`` or names (``"none,heavy"``); sorted and de-duplicated.

    Raises:
        StressError: an unknown suite, a value outside [0, 1], an unknown name or an empty list.
    """
    if suite not in SUITES:
        raise StressError(f"suite: unknown suite {suite!r} (expected one of {list(SUITES)})")
    names = LEVEL_NAMES[suite]
    out = []
    for tok in [t.strip() for t in str(text).split(",") if t.strip()]:
        if tok in names:
            out.append(names[tok])
            continue
        try:
            v = float(tok)
        except ValueError:
            raise StressError(f"--levels: {tok!r} is neither a number in [0, 1] nor one of {list(names)}") from None
        if not 0.0 <= v <= 1.0:
            raise StressError(f"--levels: {tok!r} is outside [0, 1]")
        out.append(v)
    if not out:
        raise StressError(f"--levels: no levels in {text!r}")
    return tuple(sorted(set(out)))


def occluders_at(cfg: StressConfig, level: float) -> OccluderSpec:
    """Occluders of ``level``: density grows and the clearance shrinks linearly."""
    from experiments.stress.sessions import OccluderSpec  # imports pybullet: only when needed

    lead = cfg.lead_gap_far + (cfg.lead_gap_near - cfg.lead_gap_far) * level if cfg.lead_vehicle and level > 0 else None
    return OccluderSpec(
        density=cfg.occ_density * level,
        gap=cfg.occ_gap_far + (cfg.occ_gap_near - cfg.occ_gap_far) * level,
        lead_gap=lead,
    )


def drift_at(cfg: StressConfig, level: float) -> DriftSpec:
    """Drift of ``level`` (only ``cfg.drift_factor``'s component unless it is ``all``)."""
    from experiments.stress.sessions import DriftSpec

    on = {k: cfg.drift_factor in ("all", k) for k in DRIFT_FACTORS[1:]}
    return DriftSpec(
        lateral=level * cfg.drift_lateral * on["lateral"],
        heading=float(np.radians(level * cfg.drift_heading_deg)) * on["heading"],
        height=level * cfg.drift_height * on["height"],
        pitch=float(np.radians(level * cfg.drift_pitch_deg)) * on["pitch"],
    )


def landmarks_at(cfg: StressConfig, level: float) -> dict[str, float]:
    """The :class:`worlds.WorldConfig` fields of ``level``: a share ``level`` of the route in gaps."""
    return {
        "landmark_gaps": float(level),
        "landmark_gap_length": cfg.landmark_gap_length,
        "landmark_clearance": cfg.landmark_clearance,
    }


def level_tag(level: float) -> str:
    """``"050"`` for 0.5: the level in hundredths, three digits."""
    return f"{int(round(level * 100)):03d}"
