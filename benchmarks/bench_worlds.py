"""Speed of world generation (target: `campus` with its 5 sessions in <= 5 s) and scene building.

Run: .venv/bin/python benchmarks/bench_worlds.py [--repeat N]
Prints the best-of-N wall time per stage. Timings are noisy on shared machines.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from worlds import WorldConfig, build_scene, export_glb, generate_world, session_track


def _best(fn, repeat: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--presets", nargs="*", default=["tiny", "campus-small", "campus"])
    args = ap.parse_args()
    for name in args.presets:
        cfg = WorldConfig.preset(name)
        t_gen, world = _best(lambda cfg=cfg: generate_world(cfg, 0), args.repeat)
        t_json, text = _best(world.to_json, args.repeat)
        t_track, _ = _best(lambda w=world: [session_track(w, s) for s in w.session_names], args.repeat)
        t_scene, scenes = _best(lambda w=world: [build_scene(w, s) for s in w.session_names], max(1, args.repeat - 1))
        parts = [len(s.parts) for s in scenes]
        tris = [sum(len(p.faces) for p in s.parts) for s in scenes]
        with tempfile.TemporaryDirectory() as d:
            t_glb, _ = _best(lambda w=world, d=d: export_glb(w, "SU", Path(d) / "w.glb"), 1)
        n_sess = len(world.session_names)
        print(
            f"{name:13s} generate_world (layout + route + {n_sess} sessions): {t_gen:6.3f} s"
            f"   [target <= 5 s for campus]"
        )
        print(
            f"{'':13s} to_json {t_json * 1e3:7.1f} ms ({len(text) / 1e3:.0f} kB), "
            f"session_track x{n_sess} {t_track * 1e3:7.1f} ms, build_scene x{n_sess} {t_scene:6.3f} s, "
            f"export_glb {t_glb:6.3f} s"
        )
        print(
            f"{'':13s} route {world.route.length:.0f} m; parts per scene {min(parts)}-{max(parts)}, "
            f"triangles {min(tris) / 1e3:.0f}k-{max(tris) / 1e3:.0f}k"
        )
        print(f"{'':13s} generate_world + {n_sess} x (build_scene + session_track): {t_gen + t_scene + t_track:6.3f} s")


if __name__ == "__main__":
    main()
