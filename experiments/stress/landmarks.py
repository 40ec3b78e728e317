"""The landmarks suite's sessions: every session of a level re-rendered in its sparser world.

Part of :class:`experiments.stress.data.StressData` (its ``queries`` for ``landmarks``). A level
above 0 writes ``ROOT/stress/world_lm<level>_<hash>.json`` (the clean world's config and seed
with :func:`experiments.stress.levels.landmarks_at`) and renders ``<session>_lm<level>`` for the
training, map and query sessions from it; level 0 keeps the clean sessions.
"""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from common.files import atomic_write_text
from experiments.stress.levels import landmarks_at, level_tag, occluders_at
from experiments.stress.sessions import Variant
from render.occlusion import occlusion_csv_path, read_occlusion_csv

__all__ = ["landmark_queries"]


def landmark_queries(data, cfg, levels: list[float], out: dict) -> None:
    """Every session of ``base`` re-rendered in each level's sparser world (level 0: the clean ones).

    With ``cfg.lead_vehicle`` every query, level 0 included, also has a car driving ahead
    (``lead_gap_near`` m ahead: the occlusion suite's level-1 gap) and its occlusion ratio is measured.
    """
    from worlds import generate_world
    from worlds.landmarks import landmark_free_fraction

    world = data.world()
    tests = [t for _, t in cfg.pairs]
    sessions = sorted({data.base.train_session, *[s for p in cfg.pairs for s in p]})
    # --lead-vehicle: a car ahead of every query ``lead_gap_near`` m ahead, no other occluder.
    lead = dataclasses.replace(occluders_at(cfg, 1.0), density=0.0) if cfg.lead_vehicle else None
    variants, names = [], {}
    for lv in levels:
        w = world
        if lv > 0:
            w = generate_world(dataclasses.replace(world.config, **landmarks_at(cfg, lv)), world.seed, world.sessions)
            text = w.to_json()
            rel = f"stress/world_lm{level_tag(lv)}_{hashlib.sha256(text.encode()).hexdigest()[:12]}.json"
            if not (data.root / rel).is_file():
                atomic_write_text(data.root / rel, text)
            names[lv] = {s: f"{s}_lm{level_tag(lv)}" for s in sessions}
            variants += [Variant(names[lv][s], s, world=rel) for s in sessions if s not in tests or not lead]
            data.replaced[lv] = dict(names[lv])
        if lead:  # the queries, with a car ahead (and without their own parked cars and pedestrians)
            names.setdefault(lv, {}).update({t: f"{t}_lmlead{level_tag(lv)}" for t in tests})
            variants += [Variant(names[lv][t], t, occluders=lead, world=rel if lv > 0 else None) for t in tests]
        pts = np.asarray(w.route.points)
        measured = {
            "landmark_free": landmark_free_fraction(w.layout.buildings, pts, cfg.landmark_clearance),
            "buildings": float(len(w.layout.buildings)),
        }
        for t in tests:
            out[lv][t] = (names[lv][t] if lv in names else t, measured)
    data.render(variants, capped={n for lv in names for t, n in names[lv].items() if t in tests})
    for lv in levels:
        for t in tests:
            name, measured = out[lv][t]
            ratio = read_occlusion_csv(occlusion_csv_path(data.root, name))["ratio"].mean() if lead else 0.0
            out[lv][t] = (name, {**measured, "occlusion_ratio": float(ratio)})
