"""Speed of ``build_scene_graph`` on 616×808 label images, and bits per S2G.

Prints, single-threaded (``cv2.setNumThreads(1)``):

- ms per image with merge (``merge=True``), without (``merge=False``) and absorb;
- the same-run floor: one ``cv2.connectedComponents`` pass (4-connectivity, no
  stats) over a binary mask of the image (its "building" category);
- the ratio of each to the floor (target <= 5x, stretch 3x);
- bits per S2G of the codec (fixed-width and entropy-coded, by part);
- all-in bits per node (nodes + topology + edge codes, ideal code length) of merged
  S2Gs, codec versions 1 -> 2 -> 4 -> 6 and versions 2, 4 and 6's bits by part, on the
  synthetic images, the real frame and a rendered campus-small world of seed
  ``HELD_OUT_SEED`` (sessions WI and SU, a frame every 10 m, 404x308), a seed the
  fitted priors never saw (``benchmarks/fit_codec_priors.py`` fits on world seeds
  101, 202, 303 and street seed 4242; neither the real frame nor street seed 0 is
  fitting data), then one line ``RESULT heldout_bits_per_node=<f> real_bits_per_node=<f>``
  (the last version, 6).

Images: ``--images`` synthetic street scenes (sky, skyline of buildings, trees,
poles with signs and lights, road and sidewalks, cars, people, terrain, a void
ego-vehicle strip and speckle noise), drawn deterministically from ``--seed``,
plus the bundled real Cityscapes frame upscaled to 616×808 with nearest
neighbour. Timings are medians over ``--repeats`` per image; the machine is
shared, so expect noise.

Usage: ``.venv/bin/python benchmarks/bench_graph.py [--images 20] [--repeats 15] [--world-data DIR]``
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import cv2
import numpy as np

from common.seeds import factor_rng
from s3g.codec import bit_costs, part_bits
from s3g.graph import build_scene_graph
from s3g.label_io import read_label_png
from s3g.labels import to_categories

H, W = 616, 808
HELD_OUT_SEED = 0
BENCH_VERSIONS = ("1", "2", "4", "6")
PRIOR_DATA = (
    "campus-small seeds 101, 202, 303 (all sessions) and street scenes of seed 4242; version 6 adds "
    "car-forward renders (256x128) of the same worlds"
)
FRAME = Path(__file__).resolve().parents[1] / "tests/data/frankfurt_000000_000294_gtFine_labelTrainIds.png"
SKY, BUILDING, ROAD, SIDEWALK, VEG, POLE, LIGHT, SIGN, CAR, PERSON, TERRAIN, FENCE = (
    10,
    2,
    0,
    1,
    8,
    5,
    6,
    7,
    13,
    11,
    9,
    4,
)


def street_labels(rng: np.random.Generator, height: int = H, width: int = W) -> np.ndarray:
    """A street-like (height, width) uint8 trainId image drawn from ``rng``."""
    img = np.full((height, width), SKY, dtype=np.uint8)
    horizon = int(height * rng.uniform(0.45, 0.6))
    x = 0
    while x < width:  # skyline
        bw = int(rng.uniform(0.08, 0.3) * width)
        top = int(horizon * rng.uniform(0.05, 0.7))
        img[top:horizon, x : x + bw] = BUILDING
        x += bw + int(rng.integers(0, width // 25))
    for _ in range(int(rng.integers(1, 4))):  # trees: canopy on a trunk
        cx, r = int(rng.uniform(0, width)), int(rng.uniform(0.05, 0.14) * width)
        cy = int(horizon - r * rng.uniform(0.6, 1.4))
        cv2.ellipse(img, (cx, cy), (r, int(r * 0.8)), 0, 0, 360, VEG, -1)
        cv2.rectangle(img, (cx - 3, cy), (cx + 3, horizon + 10), VEG, -1)
    vp = int(width * rng.uniform(0.4, 0.6))
    road = np.array([[vp - 10, horizon], [vp + 10, horizon], [width, height], [0, height]])
    img[horizon:] = SIDEWALK
    cv2.fillPoly(img, [road.astype(np.int32)], ROAD)
    if rng.random() < 0.5:
        cv2.rectangle(img, (0, horizon), (int(0.15 * width), horizon + height // 12), TERRAIN, -1)
    if rng.random() < 0.5:
        cv2.rectangle(img, (int(0.7 * width), horizon - height // 20), (width, horizon + 4), FENCE, -1)
    for _ in range(int(rng.integers(1, 5))):  # poles with a sign or a light
        px = int(rng.uniform(0, width))
        top = int(horizon * rng.uniform(0.2, 0.7))
        pw = int(rng.integers(2, 7))
        cv2.rectangle(img, (px, top), (px + pw, horizon + int(rng.integers(10, 60))), POLE, -1)
        s = int(rng.integers(8, 25))
        cv2.rectangle(img, (px - s // 2, top - s), (px + s // 2, top), SIGN if rng.random() < 0.6 else LIGHT, -1)
    for _ in range(int(rng.integers(1, 5))):  # cars and people on the road
        cx = int(rng.uniform(0.1, 0.9) * width)
        cy = int(rng.uniform(horizon + 20, height - 20))
        s = (cy - horizon) / (height - horizon)
        if rng.random() < 0.7:
            cv2.rectangle(img, (cx, cy - int(60 * s)), (cx + int(150 * s), cy), CAR, -1)
        else:
            cv2.rectangle(img, (cx, cy - int(90 * s)), (cx + int(25 * s), cy), PERSON, -1)
    if rng.random() < 0.5:  # ego vehicle hood: void
        img[height - height // 14 :] = 255
    ids = np.array([SKY, BUILDING, ROAD, SIDEWALK, VEG, POLE, SIGN, CAR, TERRAIN], dtype=np.uint8)
    for _ in range(int(rng.integers(10, 40))):  # segmentation speckle
        cx, cy = int(rng.uniform(0, width)), int(rng.uniform(0, height))
        r = int(rng.integers(1, 12))
        cv2.circle(img, (cx, cy), r, int(rng.choice(ids)), -1)
    return img


def _median_ms(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def held_out_graphs(data: Path | None) -> list:
    """Merged S2Gs of the held-out world (rendered into a temp folder unless ``data`` holds it)."""
    import tempfile

    import worlds
    from experiments.cli import main as cli
    from s3g.graph_dataset import build_graph_dataset

    with tempfile.TemporaryDirectory() as tmp:
        if data is None:
            world = Path(tmp) / "world.json"
            world.write_text(
                worlds.generate_world(worlds.WorldConfig.preset("campus-small"), seed=HELD_OUT_SEED).to_json()
            )
            data = Path(tmp) / "DATA"
            argv = ["render", "--world", str(world), "--sessions", "WI,SU", "--out", str(data), "--size", "404x308"]
            if cli(argv + ["--step", "10", "--workers", "1", "--no-progress"]) != 0:
                raise SystemExit("rendering the held-out world failed")
        return [it.graph for s in ("WI", "SU") for it in build_graph_dataset(data, s, use_cache=False, progress=False)]


def bits_per_node(graphs: list, version: int) -> float:
    """All-in ideal bits per node of ``graphs`` under codec ``version``."""
    return sum(bit_costs(g, codec_version=version).entropy_total for g in graphs) / max(
        1, sum(g.num_nodes for g in graphs)
    )


def part_bits_per_node(graphs: list, version: int) -> dict[str, float]:
    """Ideal bits per node of ``graphs`` under codec ``version``, by part (:func:`s3g.codec.part_bits`)."""
    total: dict[str, float] = {}
    for g in graphs:
        for part, bits in part_bits(g, codec_version=version).items():
            total[part] = total.get(part, 0.0) + bits
    n = max(1, sum(g.num_nodes for g in graphs))
    return {part: bits / n for part, bits in total.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--images", type=int, default=20, help="synthetic images")
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--world-data", type=Path, default=None, help="held-out world already rendered (WI, SU)")
    ap.add_argument("--codec-only", action="store_true", help="skip the timings")
    args = ap.parse_args()
    cv2.setNumThreads(1)

    synth = [street_labels(factor_rng(args.seed, i)) for i in range(args.images)]  # = SeedSequence(seed).spawn
    real = cv2.resize(read_label_png(FRAME), (W, H), interpolation=cv2.INTER_NEAREST)
    held = held_out_graphs(args.world_data)
    frame = build_scene_graph(read_label_png(FRAME))
    versions = " -> ".join(BENCH_VERSIONS)
    print(f"== codec all-in bits per node (nodes + topology + edge codes), merged S2Gs, version {versions}")
    print(f"   (version 2, 4 and 6 priors: {PRIOR_DATA}; none of the sets below)")
    result = {}
    for key, name, graphs in (
        ("heldout", f"held-out world campus-small seed {HELD_OUT_SEED}", held),
        ("real", "real Cityscapes frame (256x128)", [frame]),
        ("synthetic", f"synthetic street scenes seed {args.seed}", [build_scene_graph(img) for img in synth]),
    ):
        n = sum(g.num_nodes for g in graphs) / max(1, len(graphs))
        bpn = [bits_per_node(graphs, int(v)) for v in BENCH_VERSIONS]
        result[key] = bpn[-1]
        print(f"{name}: {len(graphs)} graphs, {n:.2f} nodes: {' -> '.join(f'{b:.2f}' for b in bpn)}")
        for v in BENCH_VERSIONS[1:]:
            parts = ", ".join(f"{p} {b:.2f}" for p, b in part_bits_per_node(graphs, int(v)).items())
            print(f"    version {v} by part: {parts}")
    print(f"RESULT heldout_bits_per_node={result['heldout']:.3f} real_bits_per_node={result['real']:.3f}")
    if args.codec_only:
        return
    for name, images in (("synthetic", synth), ("real frame x nearest", [real])):
        t = {"merge": [], "no-merge": [], "absorb": [], "floor": []}
        nodes = {"merge": [], "no-merge": []}
        bits = {"merge": [], "no-merge": []}
        for img in images:
            mask = (to_categories(img) == 2).view(np.uint8)
            t["floor"].append(
                _median_ms(lambda m=mask: cv2.connectedComponents(m, connectivity=4, ltype=cv2.CV_32S), args.repeats)
            )
            for key, merge in (("merge", True), ("no-merge", False), ("absorb", "absorb")):
                t[key].append(_median_ms(lambda i=img, m=merge: build_scene_graph(i, merge=m), args.repeats))
            for key, merge in (("merge", True), ("no-merge", False)):
                g = build_scene_graph(img, merge=merge)
                nodes[key].append((g.num_nodes, g.num_edges))
                bits[key].append(bit_costs(g))
        floor = float(np.mean(t["floor"]))
        print(f"== {name}: {len(images)} image(s) of {H}x{W}, single-threaded, median of {args.repeats} runs each")
        print(f"floor (cv2.connectedComponents, 4-conn, no stats, one binary mask): {floor:.3f} ms")
        for key in ("merge", "no-merge", "absorb"):
            ms = float(np.mean(t[key]))
            print(f"build_scene_graph {key:8s}: {ms:.3f} ms/image  = {ms / floor:.2f}x floor")
        for key in ("merge", "no-merge"):
            n = np.mean(nodes[key], axis=0)
            b = bits[key]
            fixed = np.mean([[c.fixed_nodes, c.fixed_topology, c.fixed_edges] for c in b], axis=0)
            ent = np.mean([[c.entropy_nodes, c.entropy_topology, c.entropy_edges] for c in b], axis=0)
            pay = np.mean([c.payload_bits for c in b])
            cont = np.mean([c.container_bytes for c in b])
            print(
                f"bits/S2G {key:8s} ({n[0]:.1f} nodes, {n[1]:.1f} edges): "
                f"fixed nodes {fixed[0]:.1f} + topology {fixed[1]:.1f} + edges {fixed[2]:.1f}; "
                f"entropy nodes {ent[0]:.1f} + topology {ent[1]:.1f} + edges {ent[2]:.1f} = {ent.sum():.1f}; "
                f"payload {pay:.1f} bits, container {cont:.1f} bytes"
            )


if __name__ == "__main__":
    main()
