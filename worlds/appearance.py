"""Per-season colours (RGB only; labels never depend on them), sky colour and sun direction."""

from __future__ import annotations

import numpy as np

from worlds.sessions import SessionSpec

__all__ = ["material_rgba", "ground_palette", "sky_rgb", "light_dir", "GROUND_MATERIALS"]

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


def _mix(a, b, w: float) -> np.ndarray:
    return (1 - w) * np.asarray(a, dtype=float) + w * np.asarray(b, dtype=float)


def material_rgba(material: str, spec: SessionSpec) -> np.ndarray:
    """(4,) float32 rgba in 0..1 of ``material`` in session ``spec``."""
    if material in ("crown", "crown_b"):
        rgb = _CROWN[spec.season]
        if material == "crown_b":
            rgb = _mix(rgb, (200, 60, 25) if spec.season == "autumn" else (40, 90, 30), 0.5)
    elif material == "roof" or material.startswith("roof"):
        rgb = _mix(_BASE["roof"], _BASE["snow"], 0.9 * spec.snow)
    elif material == "conifer":
        rgb = _mix(_BASE["conifer"], _BASE["snow"], 0.25 * spec.snow)
    else:
        rgb = _BASE[material]
    return np.append(np.asarray(rgb, dtype=np.float32) / 255.0, np.float32(1.0)).astype(np.float32)


def ground_palette(spec: SessionSpec) -> np.ndarray:
    """(len(GROUND_MATERIALS), 3) uint8 ground colours in session ``spec``."""
    rows = []
    for m in GROUND_MATERIALS:
        base = _GROUND[m]["summer" if spec.season == "winter" else spec.season]
        # Ploughed roads and their markings stay mostly clear of snow.
        w = spec.snow * (0.35 if m in ("asphalt", "marking") else 1.0)
        rows.append(_mix(base, _GROUND[m]["winter"], w))
    return np.clip(np.round(rows), 0, 255).astype(np.uint8)


def sky_rgb(spec: SessionSpec) -> np.ndarray:
    """(3,) uint8 sky colour."""
    return np.array(_SKY[spec.season], dtype=np.uint8)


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
