"""A session's look (RGB only; labels never depend on it): colours, textures, sky, sun and exposure.

Every draw here comes from the session's ``appearance_seed`` (:mod:`common.seeds`, keyed by
factor), never from a geometry seed, so appearance can change while every label stays
byte-identical. A session's :class:`Look` is its season's nominal look with a little
per-session variation (cloud cover, exposure, white balance, a palette jitter per material,
wet roads, patchy snow), pushed by ``appearance_shift`` in [0, 1] towards a strong, seeded
target: dusk, a weather change or harsh sun, a white-balance cast, an exposure change, a
palette hue and saturation change. ``appearance_shift = 0`` is the nominal look.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from common.seeds import derive_seed, factor_rng
from worlds.scene import Lighting
from worlds.sessions import SessionSpec
from worlds.textures import material_texture, periodic_noise, split_albedo

__all__ = [
    "Look",
    "session_look",
    "session_lighting",
    "material_rgba",
    "material_look",
    "ground_palette",
    "sky_rgb",
    "sky_panorama",
    "light_dir",
    "GROUND_MATERIALS",
    "TEXTURED_MATERIALS",
]

_BASE = {
    "wall0": (150, 90, 70),
    "wall1": (175, 172, 165),
    "wall2": (120, 135, 150),
    "wall3": (200, 185, 150),
    "roof": (85, 80, 78),
    "trunk": (90, 70, 50),
    "crown": (70, 120, 45),
    "conifer": (35, 75, 40),
    "metal": (120, 122, 125),
    "wood": (110, 85, 60),
    "lamp": (220, 220, 200),
    "tl_head": (40, 40, 35),
    "sign_red": (200, 30, 30),
    "sign_white": (235, 235, 230),
    "sign_blue": (30, 70, 160),
    "wall": (160, 150, 140),
    "fence": (95, 100, 95),
    "bench": (140, 100, 60),
    "bench_leg": (60, 60, 60),
    "snow": (240, 244, 250),
    "leaves": (170, 100, 40),
    "construction": (240, 120, 20),
    "car0": (180, 30, 30),
    "car1": (40, 60, 140),
    "car2": (200, 200, 205),
    "car3": (30, 30, 32),
    "tyre": (25, 25, 25),
    "person0": (60, 60, 110),
    "person1": (150, 50, 50),
    "person2": (70, 110, 70),
    "skin": (215, 175, 145),
    "bicycle": (30, 100, 160),
}
_CROWN = {"winter": (70, 120, 45), "spring": (125, 175, 70), "summer": (60, 115, 40), "autumn": (190, 110, 35)}

#: Ground material index -> name (index is what the material raster stores).
GROUND_MATERIALS = ("asphalt", "concrete", "grass", "dirt", "gravel", "flowerbed", "marking")
_GROUND = {
    "asphalt": {"winter": (75, 75, 80), "spring": (95, 95, 98), "summer": (105, 103, 100), "autumn": (90, 90, 92)},
    "concrete": {
        "winter": (205, 208, 212),
        "spring": (175, 172, 165),
        "summer": (185, 182, 172),
        "autumn": (170, 166, 158),
    },
    "grass": {"winter": (235, 238, 242), "spring": (120, 150, 70), "summer": (85, 135, 50), "autumn": (140, 130, 65)},
    "dirt": {"winter": (225, 225, 228), "spring": (120, 95, 70), "summer": (130, 105, 75), "autumn": (110, 85, 60)},
    "gravel": {
        "winter": (220, 222, 226),
        "spring": (160, 150, 135),
        "summer": (170, 160, 140),
        "autumn": (150, 140, 128),
    },
    "marking": {
        "winter": (200, 195, 150),
        "spring": (230, 215, 120),
        "summer": (235, 215, 110),
        "autumn": (225, 205, 115),
    },
    "flowerbed": {
        "winter": (228, 228, 232),
        "spring": (170, 90, 140),
        "summer": (200, 60, 70),
        "autumn": (120, 80, 50),
    },
}
_SKY = {"winter": (200, 205, 212), "spring": (150, 185, 225), "summer": (110, 160, 228), "autumn": (165, 180, 200)}


#: Material -> texture kind (:mod:`worlds.textures`); other materials are flat colours.
TEXTURED_MATERIALS = {
    "wall0": "brick",
    "wall1": "panel",
    "wall2": "glass",
    "wall3": "plaster",
    "roof": "roof",
    "trunk": "bark",
    "crown": "foliage",
    "crown_b": "foliage",
    "conifer": "conifer",
    "leaves": "foliage",
    "wood": "grain",
    "bench": "grain",
    "wall": "plain",
    "fence": "plain",
    "metal": "plain",
    "snow": "plain",
}
_FIXED = frozenset({"sign_red", "sign_white", "sign_blue", "lamp"})  # signal colours keep their hue
_P_OVERCAST = {"winter": 0.6, "spring": 0.4, "summer": 0.2, "autumn": 0.5}
_P_WET = {"winter": 0.3, "spring": 0.4, "summer": 0.15, "autumn": 0.5}
_OVERCAST_SKY = (188, 191, 196)
_DUSK_SKY = (230, 160, 120)


@dataclass(frozen=True)
class Look:
    """The appearance factors of one session (see the module docstring).

    Attributes:
        overcast: cloud cover in [0, 1] (flat light, grey sky).
        dusk: in [0, 1] (low, warm, dim light).
        exposure: overall gain, > 0.
        white_balance: (3,) per-channel gains.
        gamma: tone-curve exponent.
        hue: palette hue rotation, radians.
        saturation: palette saturation factor.
        wet: in [0, 1], wet (dark, glossy) asphalt.
        snow_patchiness: in [0, 1], the share of roofs and lawns that stays bare under full snow.
    """

    overcast: float
    dusk: float
    exposure: float
    white_balance: tuple[float, float, float]
    gamma: float
    hue: float
    saturation: float
    wet: float
    snow_patchiness: float


def _mix(a, b, w: float):
    return (1 - w) * np.asarray(a, dtype=float) + w * np.asarray(b, dtype=float)


@lru_cache(maxsize=64)
def session_look(spec: SessionSpec) -> Look:
    """The :class:`Look` of session ``spec``: nominal draws, then ``appearance_shift`` towards a target."""
    rng = factor_rng(spec.appearance_seed, "look")
    cloudy = rng.random() < _P_OVERCAST[spec.season]
    overcast = rng.uniform(0.55, 1.0) if cloudy else rng.uniform(0.0, 0.25)
    dusk = float(np.clip((0.35 - light_dir(spec)[2]) / 0.3, 0.0, 1.0))
    log_exp = rng.normal(0.0, 0.1) * np.log(2)
    log_wb = rng.normal(0.0, 0.03, 3)
    wet = rng.uniform(0.5, 1.0) if rng.random() < _P_WET[spec.season] else 0.0
    patchy = rng.uniform(0.1, 0.35)
    s = float(spec.appearance_shift)
    if s > 0:
        t = factor_rng(spec.appearance_seed, "shift")
        mode = int(t.integers(3))  # 0 dusk, 1 weather change, 2 harsh sun
        sign = -1.0 if mode == 0 else 1.0 if mode == 2 else (1.0 if t.random() < 0.5 else -1.0)
        warm = np.array([0.25, 0.02, -0.3]) if (mode == 0 or t.random() < 0.5) else np.array([-0.22, -0.03, 0.25])
        target_overcast = {0: overcast, 1: 0.9 if overcast < 0.5 else 0.05, 2: 0.0}[mode]
        target_dusk = max(dusk, t.uniform(0.75, 1.0)) if mode == 0 else dusk
        target_hue = t.choice([-1.0, 1.0]) * t.uniform(0.2, 0.4)
        target_sat = t.uniform(0.55, 0.7) if t.random() < 0.5 else t.uniform(1.3, 1.5)
        overcast = float(_mix(overcast, target_overcast, s))
        dusk = float(_mix(dusk, target_dusk, s))
        log_exp += s * sign * t.uniform(0.4, 0.7) * np.log(2)
        log_wb = log_wb + s * warm * t.uniform(0.7, 1.0)
        gamma = float(np.exp(s * t.uniform(-0.2, 0.2)))
        hue, sat = s * target_hue, float(np.exp(s * np.log(target_sat)))
        wet = float(_mix(wet, 0.9 if wet < 0.25 else 0.0, s))
    else:
        gamma, hue, sat = 1.0, 0.0, 1.0
    wb = np.exp(log_wb - log_wb.mean())
    return Look(
        overcast=float(overcast),
        dusk=dusk,
        exposure=float(np.exp(log_exp)),
        white_balance=tuple(float(v) for v in wb),
        gamma=gamma,
        hue=float(hue),
        saturation=sat,
        wet=float(wet),
        snow_patchiness=float(patchy),
    )


def session_lighting(spec: SessionSpec) -> Lighting:
    """The scene :class:`~worlds.scene.Lighting` of session ``spec`` (sun, cloud, dusk, exposure, white balance)."""
    k = session_look(spec)
    ambient = float(_mix(0.55, 0.82, k.overcast)) * (1 - 0.35 * k.dusk)
    diffuse = float(_mix(0.5, 0.1, k.overcast)) * (1 - 0.4 * k.dusk)
    warm = np.array([1.0 + 0.2 * k.dusk, 1.0, 1.0 - 0.25 * k.dusk])
    wb = np.asarray(k.white_balance) * warm / warm.mean()
    return Lighting(
        ambient=float(np.clip(ambient, 0, 1)),
        diffuse=float(np.clip(diffuse, 0, 1)),
        exposure=k.exposure * (1 - 0.25 * k.dusk),
        white_balance=tuple(float(v) for v in wb),
        gamma=k.gamma,
    )


def _grade(rgb, look: Look, gain: np.ndarray) -> np.ndarray:
    """Per-material gain, then the look's palette hue rotation (about the grey axis) and saturation."""
    c = np.asarray(rgb, dtype=float) * gain
    if look.hue:
        axis = np.ones(3) / np.sqrt(3)
        cos, sin = np.cos(look.hue), np.sin(look.hue)
        c = c * cos + np.cross(axis, c) * sin + axis * (axis @ c) * (1 - cos)
    grey = c.mean()
    return np.clip(grey + look.saturation * (c - grey), 0, 255)


def _gain(spec: SessionSpec, material: str, std: float = 0.05) -> np.ndarray:
    """(3,) per-session colour gains of ``material``: brightness and a smaller tint."""
    if material in _FIXED:
        return np.ones(3)
    rng = factor_rng(spec.appearance_seed, "palette", material)
    return np.exp(rng.normal(0.0, 1.5 * std) + rng.normal(0.0, std / 2, 3))


def _base_rgb(material: str, spec: SessionSpec) -> np.ndarray:
    if material in ("crown", "crown_b"):
        rgb = _CROWN[spec.season]
        if material == "crown_b":
            rgb = _mix(rgb, (200, 60, 25) if spec.season == "autumn" else (40, 90, 30), 0.5)
    elif material.startswith("roof"):
        rgb = _BASE["roof"]
    else:
        rgb = _BASE[material]
    return _grade(rgb, session_look(spec), _gain(spec, material))


def _snow_on(material: str, spec: SessionSpec) -> float:
    """Snow cover of a textured material: most of a roof, some of a crown, a little bark."""
    return spec.snow * (1 - session_look(spec).snow_patchiness) if material.startswith("roof") else spec.snow


@lru_cache(maxsize=1024)
def material_look(material: str, spec: SessionSpec) -> tuple[np.ndarray, np.ndarray | None]:
    """(rgba (4,) float32 in 0..1, texture (h, w, 3) uint8 or None) of ``material`` in session ``spec``.

    Textured materials (:data:`TEXTURED_MATERIALS`) get a seeded tile and the rgba that,
    multiplied with it, gives the tile's colours (:func:`~worlds.textures.split_albedo`).
    The arrays are shared (read-only).
    """
    rgb = _base_rgb(material, spec)
    kind = TEXTURED_MATERIALS.get("roof" if material.startswith("roof") else material)
    if kind is None:
        rgba, tex = np.append(np.round(rgb) / 255.0, 1.0).astype(np.float32), None
    else:
        seed = derive_seed(spec.appearance_seed, "texture", material)
        rgba, tex = split_albedo(material_texture(kind, rgb, seed, _snow_on(material, spec), sky_rgb(spec)))
        tex.setflags(write=False)
    rgba.setflags(write=False)
    return rgba, tex


def material_rgba(material: str, spec: SessionSpec) -> np.ndarray:
    """(4,) float32 rgba in 0..1 of ``material`` in session ``spec`` (its texture's peak when textured)."""
    return material_look(material, spec)[0].copy()


def ground_palette(spec: SessionSpec) -> np.ndarray:
    """(len(GROUND_MATERIALS), 3) uint8 nominal ground colours in session ``spec`` (before per-cell detail)."""
    look = session_look(spec)
    rows = []
    for m in GROUND_MATERIALS:
        base = _GROUND[m]["summer" if spec.season == "winter" else spec.season]
        # Ploughed roads and their markings stay mostly clear of snow.
        w = spec.snow * (0.35 if m in ("asphalt", "marking") else 1.0)
        rows.append(_grade(_mix(base, _GROUND[m]["winter"], w), look, _gain(spec, "ground_" + m)))
    return np.clip(np.round(rows), 0, 255).astype(np.uint8)


@lru_cache(maxsize=64)
def sky_panorama(spec: SessionSpec, rows: int = 128, cols: int = 1024) -> np.ndarray:
    """(rows, cols, 3) uint8 sky of session ``spec``, laid out as :attr:`worlds.scene.Scene.sky_texture`.

    A haze gradient from the horizon up to :func:`sky_rgb`, and clouds: few and white in
    clear weather, a grey deck when overcast; cloud noise lies on a plane, so it grows
    finer towards the horizon. Read-only (cached).
    """
    look = session_look(spec)
    rng = factor_rng(spec.appearance_seed, "sky")
    el = (np.arange(rows) + 0.5) / rows * (np.pi / 2)
    top = np.asarray(sky_rgb(spec), dtype=float)
    haze = _mix(top, (228, 230, 234), 0.5)
    grad = np.sqrt(el / (np.pi / 2))[:, None, None]
    img = np.broadcast_to(haze + (top - haze) * grad, (rows, cols, 3)).copy()
    # Cloud noise tiles a horizontal plane above the camera: look it up where each sky ray meets it.
    plane = 256
    noise = periodic_noise(rng, (plane, plane), (9.0, 9.0)) + 0.4 * periodic_noise(rng, (plane, plane), (2.0, 2.0))
    dist = 30.0 / np.tan(np.maximum(el, 0.01))[:, None]
    az = (np.arange(cols) + 0.5) / cols * (2 * np.pi)
    n = noise[(dist * np.cos(az)).astype(int) % plane, (dist * np.sin(az)).astype(int) % plane]
    cover = 0.15 + 0.8 * look.overcast
    thr = np.quantile(n, 1.0 - cover)
    fade = np.clip(el / np.radians(6.0), 0.0, 1.0)[:, None]  # far clouds melt into the haze
    mask = (np.clip((n - thr) * 1.5, 0.0, 1.0) * fade)[..., None]
    bright = _mix((245, 245, 247), (165, 168, 175), look.overcast)
    cloud = bright * (0.85 + 0.15 * np.tanh(n - thr))[..., None]
    img = img * (1 - mask) + cloud * mask
    out = np.clip(np.round(img), 0, 255).astype(np.uint8)
    out.setflags(write=False)
    return out


def sky_rgb(spec: SessionSpec) -> np.ndarray:
    """(3,) uint8 sky colour: the season's, greyer when overcast, warmer at dusk."""
    look = session_look(spec)
    rgb = _mix(_SKY[spec.season], _OVERCAST_SKY, look.overcast)
    rgb = _mix(rgb, _DUSK_SKY, 0.6 * look.dusk) * _gain(spec, "sky", 0.03)
    return np.clip(np.round(rgb), 0, 255).astype(np.uint8)


def light_dir(spec: SessionSpec, latitude_deg: float = 42.29) -> np.ndarray:
    """(3,) unit vector towards the sun at the session's date and hour (Ann Arbor latitude).

    World frame: x north, y west, z up.
    """
    decl = np.radians(23.44) * np.sin(2 * np.pi * (284 + spec.day_of_year) / 365.0)
    lat = np.radians(latitude_deg)
    h = np.radians(15.0 * (spec.hour - 12.0))
    sin_el = np.sin(lat) * np.sin(decl) + np.cos(lat) * np.cos(decl) * np.cos(h)
    el = np.arcsin(np.clip(sin_el, 0.05, 1.0))
    # Azimuth measured from north towards east.
    az = np.arctan2(-np.sin(h) * np.cos(decl), np.cos(lat) * np.sin(decl) - np.sin(lat) * np.cos(decl) * np.cos(h))
    v = np.array([np.cos(el) * np.cos(az), -np.cos(el) * np.sin(az), np.sin(el)])
    return v / np.linalg.norm(v)
