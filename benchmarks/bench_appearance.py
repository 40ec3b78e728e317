"""How far colour alone segments a render: a (quantised colour, image row band) -> trainId lookup table.

Usage::

    .venv/bin/python benchmarks/bench_appearance.py [--preset campus-small] [--size 154x202] [--step 4]
        [--bits 4] [--bands 8] [--sessions EX,WI,SP,SU,AU]

Renders the sessions of a world in memory (no files) at ``--size`` (WxH) every ``--step``
metres along the route. The EX frames are split into blocks of 10 consecutive frames; every
fourth block is held out, the rest fit the table: for each key (R, G, B quantised to
``--bits`` bits per channel, row band of ``--bands`` equal bands) the majority trainId, with
the band's majority for keys never seen. The table then segments the held-out EX frames
and every other session. Scores are :mod:`s3g.segment_eval`'s: pixel accuracy, mIoU over the
7 S2G categories and over the 19 trainIds.

A flat-coloured render segments almost perfectly this way; textures, per-session palettes,
lighting and exposure are what make it fail. Run it on two trees (before/after a change)
to compare; it prints figures and asserts nothing.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import worlds  # noqa: E402
from render import CameraSpec, SceneRenderer  # noqa: E402
from render.chunks import session_frames  # noqa: E402
from s3g.labels import CATEGORIES  # noqa: E402
from s3g.segment_eval import confusion, iou_scores  # noqa: E402

_N = 19
_VOID = 255


def render_session(world, session: str, camera: CameraSpec, step: float) -> tuple[np.ndarray, np.ndarray]:
    """(N, H, W, 3) uint8 RGB and (N, H, W) uint8 trainIds of a session's frames every ``step`` metres."""
    frames = session_frames(world, session, step, camera)
    rgb, tid = [], []
    with SceneRenderer(worlds.build_scene(world, session), camera) as r:
        for pose in frames.poses:
            f = r.render(pose, want_depth=False)
            rgb.append(f.rgb)
            tid.append(f.train_id)
    return np.stack(rgb), np.stack(tid)


def _keys(rgb: np.ndarray, bits: int, bands: int) -> np.ndarray:
    """(N, H, W) int64 lookup keys: quantised colour and row band."""
    q = (rgb >> (8 - bits)).astype(np.int64)
    colour = (q[..., 0] << (2 * bits)) | (q[..., 1] << bits) | q[..., 2]
    band = (np.arange(rgb.shape[1]) * bands // rgb.shape[1]).astype(np.int64)
    return colour * bands + band[None, :, None]


def fit_table(rgb: np.ndarray, tid: np.ndarray, bits: int, bands: int) -> np.ndarray:
    """(2**(3 bits) * bands,) uint8: majority trainId per key (unseen keys: the band's majority)."""
    n_keys = (1 << (3 * bits)) * bands
    keys, t = _keys(rgb, bits, bands).ravel(), tid.ravel().astype(np.int64)
    ok = t < _N
    counts = np.bincount(keys[ok] * _N + t[ok], minlength=n_keys * _N).reshape(n_keys, _N)
    table = counts.argmax(1).astype(np.uint8)
    per_band = counts.reshape(-1, bands, _N).sum(0).argmax(1).astype(np.uint8)
    unseen = counts.sum(1) == 0
    table[unseen] = per_band[np.flatnonzero(unseen) % bands]
    return table


def score(table: np.ndarray, rgb: np.ndarray, tid: np.ndarray, bits: int, bands: int) -> dict:
    """:func:`s3g.segment_eval.iou_scores` of the table's prediction against ``tid``."""
    return iou_scores(confusion(table[_keys(rgb, bits, bands)], tid))


def main() -> None:
    sys.stdout.reconfigure(line_buffering=True)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="campus-small")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--size", default="154x202", help="WxH")
    ap.add_argument("--step", type=float, default=4.0, help="metres between frames")
    ap.add_argument("--bits", type=int, default=4, help="bits per colour channel in the key")
    ap.add_argument("--bands", type=int, default=8, help="image row bands in the key")
    ap.add_argument("--sessions", default="EX,WI,SP,SU,AU")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    w, h = (int(v) for v in args.size.lower().split("x"))
    camera = CameraSpec(w, h, CameraSpec().focal_px * w / CameraSpec().width)
    world = worlds.generate_world(worlds.WorldConfig.preset(args.preset), seed=args.seed)
    t0 = time.perf_counter()
    data = {s: render_session(world, s, camera, args.step) for s in args.sessions.split(",")}
    print(
        f"preset {args.preset}, {w}x{h}, step {args.step} m: "
        + ", ".join(f"{s} {len(v[0])}" for s, v in data.items())
        + f" frames ({time.perf_counter() - t0:.0f} s to render)"
    )
    rgb, tid = data["EX"]
    held = (np.arange(len(rgb)) // 10) % 4 == 3
    table = fit_table(rgb[~held], tid[~held], args.bits, args.bands)
    print(f"lookup table: {args.bits} bits/channel x {args.bands} row bands, fit on {int((~held).sum())} EX frames")
    print(f"{'frames':<12} {'pixel acc':>9} {'7-cat mIoU':>10} {'19-id mIoU':>10}   per category IoU:", end=" ")
    print(", ".join(CATEGORIES))
    rows = [("EX fit", rgb[~held], tid[~held]), ("EX held-out", rgb[held], tid[held])]
    rows += [(s, *data[s]) for s in data if s != "EX"]
    for name, x, y in rows:
        sc = score(table, x, y, args.bits, args.bands)
        cats = " ".join(f"{v:.2f}" if v is not None else "-" for v in sc["per_category"].values())
        print(f"{name:<12} {sc['pixel_acc']:9.3f} {sc['category_miou']:10.3f} {sc['miou']:10.3f}   {cats}")


if __name__ == "__main__":
    main()
