"""Procedural, seeded surface textures (RGB only): bark, foliage, facades, roofs and plain materials.

A texture is one tile of ``TEXTURE_PX`` x ``TEXTURE_PX`` texels that the renderer
repeats every ``render.meshes.TEXTURE_TILE_M`` metres (2 m: about 3 cm a texel).
Every pattern is periodic over the tile, so repeats show no seams. A texture is a
pure function of (kind, base colour, seed, snow cover) and is cached, since many
parts of a session share one.

The renderer multiplies a texture by its part's ``rgba``; :func:`split_albedo` turns a
full-colour tile into that pair (``rgba`` = the tile's brightest value per channel,
the texture = the tile relative to it), so the product reproduces the tile exactly.

Example:
    >>> a = material_texture("bark", (90, 70, 50), seed=1)
    >>> a.shape, a.dtype, bool((a == material_texture("bark", (90, 70, 50), seed=1)).all())
    ((64, 64, 3), dtype('uint8'), True)
    >>> bool((a == material_texture("bark", (90, 70, 50), seed=2)).all())
    False
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["TEXTURE_PX", "TEXTURE_KINDS", "periodic_noise", "material_texture", "split_albedo"]

TEXTURE_PX = 64
#: Texture kinds :func:`material_texture` draws.
TEXTURE_KINDS = ("bark", "foliage", "conifer", "brick", "panel", "glass", "plaster", "roof", "grain", "plain")
_SNOW = np.array([240.0, 244.0, 250.0])
_GLASS = np.array([70.0, 88.0, 105.0])


def periodic_noise(rng: np.random.Generator, shape: tuple[int, int], scale_px: tuple[float, float]) -> np.ndarray:
    """Smooth noise that tiles seamlessly: white noise low-passed by a Gaussian in Fourier space.

    Args:
        rng: the generator to draw from.
        shape: (rows, cols) of the output.
        scale_px: (row, col) correlation lengths, texels (anisotropic: streaks, courses).

    Returns:
        (rows, cols) float32, zero mean and unit std.
    """
    white = rng.standard_normal(shape)
    fy = np.fft.fftfreq(shape[0])[:, None] * scale_px[0]
    fx = np.fft.rfftfreq(shape[1])[None, :] * scale_px[1]
    out = np.fft.irfft2(np.fft.rfft2(white) * np.exp(-2 * np.pi**2 * (fy**2 + fx**2)), s=shape)
    out -= out.mean()
    return (out / max(float(out.std()), 1e-9)).astype(np.float32)


def _snow_cover(rng: np.random.Generator, snow: float, tilt: np.ndarray | None = None) -> np.ndarray:
    """(px, px) float in [0, 1]: patchy snow over about ``snow`` of the tile (soft edges)."""
    if snow <= 0:
        return np.zeros((TEXTURE_PX, TEXTURE_PX))
    n = periodic_noise(rng, (TEXTURE_PX, TEXTURE_PX), (6.0, 6.0))
    n = n + (0.0 if tilt is None else tilt)
    # Threshold at the noise quantile so that the covered fraction follows ``snow``.
    thr = np.quantile(n, 1.0 - min(snow, 1.0))
    return np.clip((n - thr) * 2.5 + 0.5, 0.0, 1.0)


def _facade(rng: np.random.Generator, base: np.ndarray, kind: str, reflect: np.ndarray) -> np.ndarray:
    p = TEXTURE_PX
    rows, cols = np.mgrid[0:p, 0:p]
    stain = periodic_noise(rng, (p, p), (10.0, 10.0))[..., None]
    if kind == "brick":
        course = rows // 4
        shift = (course % 2) * 4
        brick_id = course * 16 + (cols + shift) // 8
        tone = rng.normal(1.0, 0.09, size=int(brick_id.max()) + 1)[brick_id][..., None]
        img = base * tone * (1 + 0.05 * stain)
        mortar = (rows % 4 == 0) | ((cols + shift) % 8 == 0)
        img[mortar] = 0.55 * base + 0.45 * np.array([200.0, 195.0, 185.0])
    elif kind == "panel":
        img = base * (1 + 0.04 * stain + 0.03 * rng.standard_normal((p, p, 1)))
        img[(rows % 32 == 0) | (cols % 32 == 0)] *= 0.7
    else:  # plaster
        img = base * (1 + 0.06 * stain + 0.04 * rng.standard_normal((p, p, 1)))
    # One window per 2 m tile (glass walls: most of the tile), framed, reflecting a sky gradient.
    r0, r1, c0, c1 = (6, 58, 4, 60) if kind == "glass" else (14, 50, 16, 48)
    win = (rows >= r0) & (rows < r1) & (cols >= c0) & (cols < c1)
    frame = win & ~((rows >= r0 + 2) & (rows < r1 - 2) & (cols >= c0 + 2) & (cols < c1 - 2))
    sky = (1.0 - (rows - r0) / max(r1 - r0, 1))[..., None]
    # Panes mirror the sky, more towards their top (the sky near the zenith is what they see).
    mirror = float(rng.uniform(0.25, 0.6)) * (0.4 + 0.6 * sky)
    glass = (_GLASS * (1 - mirror) + reflect * mirror) * float(rng.uniform(0.85, 1.15))
    glass = glass + 8 * periodic_noise(rng, (p, p), (4.0, 12.0))[..., None]
    if kind == "glass":
        img = base * (1 + 0.03 * stain)
    img = np.where(win[..., None], glass, img)
    img[frame] = np.array([200.0, 200.0, 195.0]) if kind != "brick" else np.array([225.0, 222.0, 215.0])
    if kind != "glass":
        sill = (rows >= r1) & (rows < r1 + 2) & (cols >= c0 - 2) & (cols < c1 + 2)
        img[sill] = 0.8 * base + 40
    return img


def _texture(kind: str, base: np.ndarray, rng: np.random.Generator, snow: float, reflect: np.ndarray) -> np.ndarray:
    p = TEXTURE_PX
    if kind in ("brick", "panel", "glass", "plaster"):
        return _facade(rng, base, kind, reflect)
    if kind == "bark":
        streak = periodic_noise(rng, (p, p), (16.0, 1.5))  # long along v (up the trunk)
        fine = periodic_noise(rng, (p, p), (1.0, 1.0))
        tone = 1 + 0.22 * streak + 0.08 * fine
        tone = np.where(streak < -1.0, tone * 0.6, tone)  # deep furrows
        img = base * tone[..., None]
        return img * (1 - _snow_cover(rng, 0.15 * snow))[..., None] + _SNOW * _snow_cover(rng, 0.15 * snow)[..., None]
    if kind in ("foliage", "conifer"):
        clumps = periodic_noise(rng, (p, p), (5.0, 5.0) if kind == "foliage" else (2.0, 6.0))
        leaves = periodic_noise(rng, (p, p), (0.8, 0.8))
        hue = periodic_noise(rng, (p, p), (12.0, 12.0))
        tone = 1 + 0.30 * np.tanh(clumps) + 0.12 * leaves
        img = base * tone[..., None]
        # Clump-to-clump colour variation (yellower / bluer leaves), and dark gaps between clumps.
        img = img + hue[..., None] * np.array([10.0, 6.0, -6.0])
        img = np.where((clumps < -1.1)[..., None], img * 0.45, img)
        cover = _snow_cover(rng, snow * (0.6 if kind == "foliage" else 0.45), tilt=0.6 * clumps)
        return img * (1 - cover[..., None]) + (_SNOW * (0.9 + 0.1 * leaves[..., None])) * cover[..., None]
    if kind == "roof":
        rows = np.arange(p)[:, None]
        tile_row = (rows // 6) % 2
        tone = 1 + 0.1 * periodic_noise(rng, (p, p), (3.0, 3.0)) - 0.18 * (rows % 6 == 0) + 0.04 * tile_row
        img = base * (tone + 0.1 * periodic_noise(rng, (p, p), (14.0, 14.0)))[..., None]
        cover = _snow_cover(rng, snow * 0.9)
        return img * (1 - cover[..., None]) + _SNOW * cover[..., None]
    if kind == "grain":  # wood: long grain with knots
        grain = periodic_noise(rng, (p, p), (0.7, 24.0))
        return base * (1 + 0.18 * grain + 0.05 * periodic_noise(rng, (p, p), (1.0, 1.0)))[..., None]
    # plain: concrete, metal, painted surfaces: a little stain and grit.
    stain = periodic_noise(rng, (p, p), (10.0, 10.0))
    grit = rng.standard_normal((p, p))
    return base * (1 + 0.07 * stain + 0.04 * grit)[..., None]


@lru_cache(maxsize=512)
def _cached(kind: str, rgb: tuple[int, int, int], seed: int, snow_q: int, reflect: tuple[int, int, int]) -> np.ndarray:
    rng = np.random.default_rng(np.random.SeedSequence([seed, len(kind), sum(map(ord, kind)), snow_q]))
    img = _texture(kind, np.asarray(rgb, dtype=np.float64), rng, snow_q / 20.0, np.asarray(reflect, np.float64))
    out = np.clip(np.round(img), 0, 255).astype(np.uint8)
    out.setflags(write=False)
    return out


def material_texture(kind: str, rgb, seed: int, snow: float = 0.0, reflect=(150, 180, 215)) -> np.ndarray:
    """One tile of texture ``kind`` around base colour ``rgb``.

    Args:
        kind: one of :data:`TEXTURE_KINDS`.
        rgb: (3,) base colour, 0..255.
        seed: non-negative integer; the pattern is a pure function of the arguments.
        snow: snow cover in [0, 1] (patchy; roofs, crowns and bark take it), quantised to 0.05.
        reflect: (3,) colour that window panes mirror (the session's sky), 0..255.

    Returns:
        (TEXTURE_PX, TEXTURE_PX, 3) uint8, read-only (cached and shared).

    Raises:
        ValueError: an unknown kind.
    """
    if kind not in TEXTURE_KINDS:
        raise ValueError(f"texture kind: unknown {kind!r} (expected one of {list(TEXTURE_KINDS)})")
    c, r = (tuple(int(v) for v in np.clip(np.round(np.asarray(x, dtype=np.float64)), 0, 255)) for x in (rgb, reflect))
    return _cached(kind, c, int(seed), int(round(float(np.clip(snow, 0.0, 1.0)) * 20)), r)


def split_albedo(tile: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rgba (4,) float32 in 0..1, texture (h, w, 3) uint8) whose product is ``tile`` (to rounding).

    ``rgba`` is the tile's brightest value per channel (opaque), so the texture's
    texels stay within 0..255.
    """
    t = np.asarray(tile, dtype=np.float64)
    peak = np.maximum(t.reshape(-1, 3).max(0), 1.0)
    tex = np.clip(np.round(t / peak * 255.0), 0, 255).astype(np.uint8)
    rgba = np.append(peak / 255.0, 1.0).astype(np.float32)
    return rgba, tex
