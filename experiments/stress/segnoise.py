"""A segmentation-error model: what a real semantic segmenter does to ground-truth trainIds.

Applied to ground-truth Cityscapes trainId images, in this order:

1. **Missed thin objects.** Each connected component of a thin class (pole,
   traffic light, traffic sign) vanishes with probability ``severity * thin_miss``;
   its pixels take the label of the nearest remaining pixel, as a segmenter that
   does not see a pole paints the background through it.
2. **Class confusions** from a per-season matrix ``P[src][dst]``: a pixel of class
   ``src`` is read as ``dst`` with probability ``severity * P[src][dst]``. The
   draws are spatially coherent (one smooth uniform field per source class, cut
   into intervals), because real confusions come in patches, yet each pixel's
   marginal probability is exactly the matrix entry.
3. **Boundary jitter.** The label image is warped by a smooth random displacement
   field of amplitude ``severity * jitter`` (a fraction of the image height), so
   region boundaries wobble by a few pixels while region interiors stay put.
4. **Spurious small blobs.** A Poisson number (mean ``severity * blobs``) of small
   ellipses, each painted with a class that occurs elsewhere in the frame.

Severity 0 is exactly the identity. Presets name severities (:data:`PRESETS`).
Void (255) pixels are never confused.

Example:
    >>> import numpy as np
    >>> ids = np.full((40, 30), 10, np.uint8); ids[20:] = 0
    >>> out = apply_segnoise(ids, SegNoise(severity=0.0), "winter", np.random.default_rng(0))
    >>> bool((out == ids).all())
    True
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
from scipy import ndimage
from scipy.special import ndtr

from s3g.errors import S3GError
from s3g.labels import VOID

__all__ = [
    "SegNoise",
    "SegNoiseError",
    "PRESETS",
    "DEFAULT_CONFUSION",
    "THIN_CLASSES",
    "apply_segnoise",
    "severity_of",
    "load_confusion",
    "confusion_field",
]

SEASONS = ("winter", "spring", "summer", "autumn")
#: trainIds of thin objects a segmenter tends to miss: pole, traffic light, traffic sign.
THIN_CLASSES = (5, 6, 7)
#: Named severity levels.
PRESETS: dict[str, float] = {"none": 0.0, "mild": 0.25, "moderate": 0.5, "strong": 0.75, "severe": 1.0}

ROAD, SIDEWALK, BUILDING, WALL, FENCE, POLE, LIGHT, SIGN, VEG, TERRAIN, SKY = range(11)
_ALL_SEASONS = {SIDEWALK: {ROAD: 0.15}, ROAD: {SIDEWALK: 0.05}, WALL: {BUILDING: 0.3}, FENCE: {VEG: 0.1, WALL: 0.1}}
#: Confusion probabilities at severity 1, per season: {season: {src trainId: {dst trainId: p}}}.
#: Winter: snow-covered ground read as terrain or road, bare trees read as sky or clutter.
#: Autumn: coloured foliage read as terrain. Spring/summer: vegetation/terrain mix-ups.
#: The fraction of pixels that come out wrong is measured, not set: ``s3g stress segnoise``
#: reports it per level (``pixel_error``; see docs/experiments.md).
DEFAULT_CONFUSION: dict[str, dict[int, dict[int, float]]] = {
    "winter": {
        **_ALL_SEASONS,
        SIDEWALK: {TERRAIN: 0.45, ROAD: 0.15},
        TERRAIN: {ROAD: 0.3, SIDEWALK: 0.15},
        ROAD: {TERRAIN: 0.25},
        VEG: {SKY: 0.45, FENCE: 0.15},
    },
    "spring": {**_ALL_SEASONS, VEG: {TERRAIN: 0.2}, TERRAIN: {VEG: 0.2}},
    "summer": {**_ALL_SEASONS, VEG: {TERRAIN: 0.1}, TERRAIN: {VEG: 0.25}},
    "autumn": {**_ALL_SEASONS, VEG: {TERRAIN: 0.45, BUILDING: 0.1}, TERRAIN: {VEG: 0.2}},
}


class SegNoiseError(S3GError):
    """An invalid segmentation-noise setting (severity, preset, confusion matrix)."""


def _check_confusion(conf: Mapping, source: str) -> dict[str, dict[int, dict[int, float]]]:
    out: dict[str, dict[int, dict[int, float]]] = {}
    if not isinstance(conf, Mapping):
        raise SegNoiseError(f"{source}: confusion must map season -> matrix, got {type(conf).__name__}")
    for season, rows in conf.items():
        if season not in SEASONS:
            raise SegNoiseError(f"{source}: confusion: unknown season {season!r} (expected one of {list(SEASONS)})")
        if not isinstance(rows, Mapping):
            raise SegNoiseError(f"{source}: confusion[{season}]: expected a table src -> {{dst: p}}")
        out[season] = {}
        for src, row in rows.items():
            try:
                s = int(src)
                cleaned = {int(d): float(p) for d, p in dict(row).items()}
            except (TypeError, ValueError):
                raise SegNoiseError(f"{source}: confusion[{season}][{src!r}]: expected {{dst trainId: p}}") from None
            for k in (s, *cleaned):
                if not 0 <= k <= 18:
                    raise SegNoiseError(f"{source}: confusion[{season}][{src}]: trainId {k} not in 0..18")
            for d, p in cleaned.items():
                if not (math.isfinite(p) and 0.0 <= p <= 1.0) or d == s:
                    raise SegNoiseError(
                        f"{source}: confusion[{season}][{s}][{d}] = {p!r}: expected a probability "
                        "in [0, 1] for another class"
                    )
            if sum(cleaned.values()) > 1.0 + 1e-9:
                raise SegNoiseError(
                    f"{source}: confusion[{season}][{s}]: probabilities sum to {sum(cleaned.values()):.3f} > 1"
                )
            out[season][s] = cleaned
    return out


@dataclass(frozen=True)
class SegNoise:
    """Settings of the segmentation-error model. Magnitudes are at severity 1 and scale linearly.

    Attributes:
        severity: overall level in [0, 1]; 0 is the identity.
        jitter: boundary displacement amplitude (std), fraction of the image height.
        jitter_scale: correlation length of the displacement field, fraction of the height.
        blobs: mean number of spurious blobs per frame.
        blob_radius: (min, max) blob semi-axis, fraction of the image height.
        thin_miss: probability that one thin-object component is missed.
        confusion_scale: correlation length of the confusion patches, fraction of the height.
        confusion: {season: {src trainId: {dst trainId: p}}}, probabilities at severity 1.
    """

    severity: float = 0.5
    jitter: float = 0.01
    jitter_scale: float = 0.03
    blobs: float = 40.0
    blob_radius: tuple[float, float] = (0.004, 0.02)
    thin_miss: float = 0.8
    confusion_scale: float = 0.05
    confusion: Mapping = field(default_factory=lambda: DEFAULT_CONFUSION)

    def __post_init__(self) -> None:
        s = self.severity
        if isinstance(s, bool) or not isinstance(s, (int, float)) or not 0.0 <= s <= 1.0:
            raise SegNoiseError(f"segnoise severity: expected a number in [0, 1], got {s!r}")
        for name in ("jitter", "jitter_scale", "blobs", "thin_miss", "confusion_scale"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise SegNoiseError(f"segnoise {name}: expected a finite number >= 0, got {v!r}")
        lo, hi = self.blob_radius
        if not 0 < lo <= hi:
            raise SegNoiseError(f"segnoise blob_radius: expected 0 < min <= max, got {self.blob_radius!r}")
        if self.thin_miss > 1:
            raise SegNoiseError(f"segnoise thin_miss: a probability, got {self.thin_miss!r}")
        object.__setattr__(self, "confusion", _check_confusion(self.confusion, "segnoise"))

    @staticmethod
    def preset(name: str, **overrides) -> SegNoise:
        """The model at a named severity (``none``, ``mild``, ``moderate``, ``strong``, ``severe``)."""
        return SegNoise(severity=severity_of(name), **overrides)


def severity_of(level: str | float) -> float:
    """A severity from a preset name or a number in [0, 1]."""
    if isinstance(level, str) and level in PRESETS:
        return PRESETS[level]
    try:
        v = float(level)
    except (TypeError, ValueError):
        raise SegNoiseError(
            f"segnoise level {level!r}: expected a number in [0, 1] or one of {list(PRESETS)}"
        ) from None
    if not 0.0 <= v <= 1.0:
        raise SegNoiseError(f"segnoise level {level!r}: expected a number in [0, 1]")
    return v


def load_confusion(path: str | Path) -> dict[str, dict[int, dict[int, float]]]:
    """Read a confusion matrix from JSON ``{season: {src: {dst: p}}}`` (trainIds as keys)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except ValueError as exc:
        raise SegNoiseError(f"{path}: not valid JSON ({exc})") from None
    return _check_confusion(data, str(path))


def _lerp_std(n: int, f: int, r1: float) -> np.ndarray:
    """(n,) std of a unit-variance field with lag-1 correlation ``r1`` after cv2's linear upsampling by ``f``."""
    t = np.mod((np.arange(n) + 0.5) / f - 0.5, 1.0)
    return np.sqrt((1 - t) ** 2 + t**2 + 2 * t * (1 - t) * r1)


def _smooth_normal(shape: tuple[int, int], sigma: float, rng: np.random.Generator) -> np.ndarray:
    """(H, W) float32 Gaussian field with exactly unit marginal variance, correlated over ``sigma`` px.

    The field is drawn on a grid ``f`` times coarser (speed) and upsampled linearly;
    the variance the interpolation loses is known in closed form and divided out.
    """
    sigma = max(float(sigma), 0.5)
    f = max(1, int(sigma // 4))
    s = sigma / f
    half = int(math.ceil(3 * s))
    k = cv2.getGaussianKernel(2 * half + 1, s).astype(np.float64)
    k /= np.sqrt(np.sum(k**2))  # unit variance of the filtered white noise (per axis)
    r1 = float(np.sum(k[:-1, 0] * k[1:, 0]))
    lh, lw = -(-shape[0] // f) + 2, -(-shape[1] // f) + 2
    white = rng.standard_normal((lh + 2 * half, lw + 2 * half)).astype(np.float32)
    # Filter the padded noise and keep only the interior, where the full kernel applies.
    low = cv2.sepFilter2D(
        white, cv2.CV_32F, k.astype(np.float32), k.astype(np.float32), borderType=cv2.BORDER_CONSTANT
    )[half : half + lh, half : half + lw]
    if f == 1:
        return low[1 : 1 + shape[0], 1 : 1 + shape[1]]
    big = cv2.resize(low, (lw * f, lh * f), interpolation=cv2.INTER_LINEAR)
    big /= (_lerp_std(lh * f, f, r1)[:, None] * _lerp_std(lw * f, f, r1)[None, :]).astype(np.float32)
    # One coarse cell of margin on each side keeps clear of the resize's clamped border.
    return big[f : f + shape[0], f : f + shape[1]]


def confusion_field(shape: tuple[int, int], sigma: float, rng: np.random.Generator) -> np.ndarray:
    """(H, W) float64 spatially smooth field whose every pixel is marginally Uniform(0, 1)."""
    return ndtr(_smooth_normal(shape, sigma, rng).astype(np.float64))


def _miss_thin(ids: np.ndarray, p: float, rng: np.random.Generator) -> np.ndarray:
    thin = np.isin(ids, THIN_CLASSES)
    if p <= 0 or not thin.any():
        return ids
    n, comp = cv2.connectedComponents(thin.astype(np.uint8), connectivity=8)
    gone = np.zeros(n, dtype=bool)
    gone[1:] = rng.random(n - 1) < p
    mask = gone[comp]
    if not mask.any() or mask.all():
        return ids
    # Nearest remaining pixel's label fills the missed object.
    _, (ri, ci) = ndimage.distance_transform_edt(mask, return_indices=True)
    return ids[ri, ci]


def _confuse(ids: np.ndarray, rows: Mapping, sev: float, sigma: float, rng: np.random.Generator) -> np.ndarray:
    out = ids.copy()
    present = np.flatnonzero(np.bincount(ids.ravel(), minlength=256))
    for src in sorted(rows):
        row = rows[src]
        if src not in present or not row:
            continue
        u = confusion_field(ids.shape, sigma, rng)
        where = ids == src
        edge = 0.0
        for dst in sorted(row):
            p = sev * row[dst]
            sel = where & (u >= edge) & (u < edge + p)
            out[sel] = dst
            edge += p
    return out


def _jitter(ids: np.ndarray, amp: float, sigma: float, rng: np.random.Generator) -> np.ndarray:
    h, w = ids.shape
    dx = amp * _smooth_normal((h, w), sigma, rng)
    dy = amp * _smooth_normal((h, w), sigma, rng)
    gx, gy = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    return cv2.remap(ids, gx + dx, gy + dy, interpolation=cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)


def _blobs(ids: np.ndarray, mean: float, radius: tuple[float, float], rng: np.random.Generator) -> np.ndarray:
    h, w = ids.shape
    n = int(rng.poisson(mean))
    classes = np.flatnonzero(np.bincount(ids.ravel(), minlength=256)[:VOID])
    if n == 0 or classes.size < 2:
        return ids
    out = ids.copy()
    for _ in range(n):
        cy, cx = int(rng.integers(h)), int(rng.integers(w))
        a, b = (max(1, int(round(h * rng.uniform(*radius)))) for _ in range(2))
        others = classes[classes != ids[cy, cx]]
        cls = int(others[rng.integers(others.size)])
        cv2.ellipse(out, (cx, cy), (a, b), float(rng.uniform(0, 180)), 0, 360, cls, -1)
    return out


def apply_segnoise(train_ids: np.ndarray, model: SegNoise, season: str, rng: np.random.Generator) -> np.ndarray:
    """The labels a segmenter of ``model.severity`` would output for a ground-truth frame.

    Args:
        train_ids: (H, W) uint8 ground-truth Cityscapes trainIds (255 = void). Not modified.
        model: the error model.
        season: the frame's season (selects the confusion matrix), e.g. ``"winter"``.
        rng: the only source of randomness (derive one per frame for reproducibility).

    Returns:
        (H, W) uint8 noisy trainIds; a copy equal to ``train_ids`` at severity 0.

    Raises:
        SegNoiseError: unknown season or a non-(H, W) uint8 input.
    """
    if season not in SEASONS:
        raise SegNoiseError(f"segnoise season: unknown season {season!r} (expected one of {list(SEASONS)})")
    ids = np.asarray(train_ids)
    if ids.ndim != 2 or ids.dtype != np.uint8 or ids.size == 0:
        raise SegNoiseError(f"segnoise input: expected a non-empty (H, W) uint8 array, got {ids.dtype} {ids.shape}")
    sev = float(model.severity)
    if sev == 0.0:
        return ids.copy()
    h = ids.shape[0]
    out = _miss_thin(ids, sev * model.thin_miss, rng)
    out = _confuse(out, model.confusion.get(season, {}), sev, model.confusion_scale * h, rng)
    if model.jitter > 0:
        out = _jitter(out, sev * model.jitter * h, model.jitter_scale * h, rng)
    if model.blobs > 0:
        out = _blobs(out, sev * model.blobs, model.blob_radius, rng)
    return np.ascontiguousarray(out, dtype=np.uint8)
