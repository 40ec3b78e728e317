"""Fit the codec's prior count tables: version 4's ``s3g/codec_priors_v4.py`` or version 6's street set.

Version 4 (``--version 4``, the default) and version 6's set 0 ("campus"). Fitting data:
merged S2Gs (``build_scene_graph(labels, merge=True)``) of every
rendered frame of ``campus-small`` worlds with seeds ``FIT_SEEDS`` (never used
by the evaluation: ``benchmarks/bench_graph.py`` evaluates on another seed
and on the real Cityscapes frame), all five sessions,
a frame every 10 m, rendered at 404x308 with the default camera. The events are
collected by running the codec's own walk with :class:`s3g.codec_context.Recorder`,
plus merged S2Gs of ``STREET_IMAGES`` procedural street scenes of
``bench_graph.street_labels`` drawn from seed ``STREET_SEED`` (the benchmark
draws its own from seed 0), which look more like Cityscapes than the renders do.
The tables count exactly the (table, context, symbol) triples the coder sees.
Rendering is deterministic, so the tables are reproducible; ``--data`` reuses
datasets already rendered with these settings.

Version 6's sets 1 and 2 (``--version 6``, ``s3g/codec_priors_v6_*.py``), one per entry of
``CAR_SETS``: merged S2Gs of every frame of the same three worlds (``FIT_SEEDS``), all five
sessions, rendered with the ``car-forward`` rig at the Cityscapes aspect and field of view
(``CAR_ARGS``: 256x128, focal 283 px, i.e. Cityscapes' 2262 px at 2048 px width), a frame
every ``CAR_STEP`` m, with the set's camera height and pitch: the rig's (1.65 m, level) and
Cityscapes' published mounting (about 1.22 m, 3 degrees down). No street scenes, no
Cityscapes image. The codec's own walk (version 4's) collects the events.

Usage: ``.venv/bin/python benchmarks/fit_codec_priors.py [--version 4|6] [--data D1 D2 D3] [--work DIR]``
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

FIT_SEEDS = (101, 202, 303)
STREET_SEED = 4242
STREET_IMAGES = 300
SIZE = "404x308"
STEP = "10"
CAR_ARGS = ("--rig", "car-forward", "--size", "256x128", "--focal", "283")
#: Version 6's fitted sets (1, 2): extra render arguments of each (the rig's 1.65 m, level;
#: Cityscapes' 1.22 m, 3 degrees down).
CAR_SETS = {"street": (), "street-low": ("--height", "1.22", "--pitch", "-3")}
CAR_STEP = "5"
OUT = Path(__file__).resolve().parents[1] / "s3g" / "codec_priors_v4.py"
#: Version 6's generated modules, one per ``CAR_SETS`` entry.
OUT_V6 = {name: OUT.with_name(f"codec_priors_v6_{name.replace('-', '_')}.py") for name in CAR_SETS}


def render_world(seed: int, work: Path, car: str | None = None) -> Path:
    """Generate the campus-small world ``seed`` and render all its sessions under ``work``.

    ``car``: a ``CAR_SETS`` name: with the car-forward rig (``CAR_ARGS`` and the set's arguments,
    every ``CAR_STEP`` m), else the default camera.
    """
    import worlds
    from experiments.cli import main

    base = work / f"fit{seed}{car or ''}"
    base.mkdir(parents=True, exist_ok=True)
    (base / "world.json").write_text(
        worlds.generate_world(worlds.WorldConfig.preset("campus-small"), seed=seed).to_json()
    )
    argv = ["render", "--world", str(base / "world.json"), "--out", str(base / "DATA")]
    argv += [*CAR_ARGS, *CAR_SETS[car], "--step", CAR_STEP] if car else ["--size", SIZE, "--step", STEP]
    if main(argv + ["--workers", "1", "--no-progress"]) != 0:
        raise SystemExit(f"rendering world {seed} failed")
    return base / "DATA"


def session_graphs(root: Path, car: object = None) -> list:
    """Merged S2Gs of every frame of every session under ``root`` (sessions sorted; ``car``: the car-forward rig)."""
    from s3g.graph_dataset import build_graph_dataset

    rig = {"rig": "car-forward", "camera": "Cam0"} if car else {}
    sessions = sorted(p.name for p in (root / "images").iterdir() if p.is_dir())
    return [it.graph for s in sessions for it in build_graph_dataset(root, s, use_cache=False, progress=False, **rig)]


def street_graphs(n: int = STREET_IMAGES) -> list:
    """Merged S2Gs of ``n`` procedural street scenes from ``STREET_SEED``."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_graph import street_labels

    from common.seeds import factor_rng
    from s3g.graph import build_scene_graph

    return [build_scene_graph(street_labels(factor_rng(STREET_SEED, i))) for i in range(n)]


def fit(graphs: list) -> dict[str, np.ndarray]:
    """Raw count tables of the codec's events over ``graphs``."""
    from s3g import codec_context_v4 as codec_context
    from s3g.codec import GraphDescriptor, _is_strict

    rec = codec_context.Recorder()
    for g in graphs:
        d = GraphDescriptor.from_graph(g)
        codec_context.walk(rec, rec, _is_strict(d), d, None)
    return rec.counts()


def _sparse_words(values: list[int]) -> list[str]:
    """Counts as words, a run of k zeros written ``+k`` (most contexts are never seen)."""
    words, zeros = [], 0
    for v in values:
        if v == 0:
            zeros += 1
            continue
        if zeros:
            words.append(f"+{zeros}")
            zeros = 0
        words.append(str(v))
    if zeros:
        words.append(f"+{zeros}")
    return words


def _header(version: int, n_graphs: int, car: str = "") -> str:
    """The generated module's docstring: which data fitted it."""
    if version == 6:
        index = list(CAR_SETS).index(car) + 1
        return f"""Fitted count tables of the version-6 codec's prior set {index}, {car!r} (generated: do not edit).

Written by ``benchmarks/fit_codec_priors.py --version 6`` from merged S2Gs of {n_graphs} frames: renders of
campus-small worlds with seeds {", ".join(map(str, FIT_SEEDS))} (all sessions, every {CAR_STEP} m) with the
car-forward rig at the Cityscapes aspect and field of view ({" ".join(CAR_ARGS)}),
camera height and pitch: {" ".join(CAR_SETS[car]) or "the rig's"}.
No street scene and no Cityscapes image is among them.
Set 0 ("campus") is version 4's tables (:mod:`s3g.codec_priors_v4`).
``COUNTS``: table name -> flat counts, C order, shaped
``s3g.codec_context_v4.TABLES[name]`` (context..., symbol), stored as base85 of zlib of LEB128 varints
(zeros before each nonzero count and the count, then the trailing zeros).
Changing any number changes the byte format of codec version 6. The evaluation data of
``benchmarks/bench_graph.py`` (world seed ``HELD_OUT_SEED``, the real Cityscapes frame, street seed 0)
is not among them, nor is the validation data (world seeds 777 and 888)."""
    return f"""Fitted count tables of the version-4 codec (generated: do not edit).

Written by ``benchmarks/fit_codec_priors.py`` from merged S2Gs of {n_graphs} frames: renders of
campus-small worlds with seeds {", ".join(map(str, FIT_SEEDS))} (all sessions, every {STEP} m, {SIZE}) and
{STREET_IMAGES} procedural street scenes (``bench_graph.street_labels``, seed {STREET_SEED}).
Each table is flat, C order, shaped ``s3g.codec_context_v4.TABLES[name]`` (context..., symbol);
a word ``+k`` stands for k zero counts.
Changing any number changes the byte format of codec version 4. The evaluation data of
``benchmarks/bench_graph.py`` (world seed ``HELD_OUT_SEED``, the real Cityscapes frame, street seed 0)
is not among them."""


def write_module(counts: dict[str, np.ndarray], n_graphs: int, path: Path = OUT, version: int = 4) -> None:
    """Write the tables as ``name: v v v ...`` lines of a text block that the module parses."""
    body = []
    for name, table in counts.items():
        words = [f"{name}:"] + _sparse_words(table.reshape(-1).tolist())
        line = ""
        for w in words:
            if len(line) + len(w) > 100:
                body.append(line.rstrip())
                line = "  "
            line += w + " "
        body.append(line.rstrip())
    text = f'''"""{_header(version, n_graphs)}
"""

from s3g.codec_tables import parse_counts

__all__ = ["COUNTS"]

_TABLES = """
{chr(10).join(body)}
"""


COUNTS: dict[str, list[int]] = parse_counts(_TABLES)
'''
    path.write_text(text)


def write_module_v6(car: str, counts: dict[str, np.ndarray], n_graphs: int) -> None:
    """Write version 6's fitted set ``car`` as packed strings (:func:`s3g.codec_tables.pack_counts`)."""
    from s3g.codec_tables import pack_counts

    body = []
    for name, table in counts.items():
        text = pack_counts(table.reshape(-1).tolist())
        if len(name) + len(text) <= 100:  # the layouts ``ruff format`` keeps
            body.append(f'    "{name}": unpack_counts("{text}"),')
            continue
        step = 108 if len(text) > 110 else len(text)
        body.append(f'    "{name}": unpack_counts(')
        body += [f'        "{text[i : i + step]}"' for i in range(0, len(text), step)]
        body.append("    ),")
    text = f'''"""{_header(6, n_graphs, car)}
"""

from s3g.codec_tables import unpack_counts

__all__ = ["COUNTS"]

COUNTS: dict[str, list[int]] = {{
{chr(10).join(body)}
}}
'''
    OUT_V6[car].write_text(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--version", type=int, choices=(4, 6), default=4, help="4: version 4; 6: version 6's street set")
    ap.add_argument("--data", type=Path, nargs="*", help=f"datasets already rendered for seeds {FIT_SEEDS}")
    ap.add_argument("--work", type=Path, default=None, help="folder to render into (default: a temp folder)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if args.version == 6:  # --data: the datasets of set 1 (one per seed), then those of set 2
            roots = args.data or [render_world(s, args.work or Path(tmp), c) for c in CAR_SETS for s in FIT_SEEDS]
            k = len(FIT_SEEDS)
            sets = [[g for r in roots[i : i + k] for g in session_graphs(r, True)] for i in range(0, len(roots), k)]
            for car, gs in zip(CAR_SETS, sets, strict=True):
                write_module_v6(car, fit(gs), len(gs))
                print(f"fitted set {car!r} on {len(gs)} graphs -> {OUT_V6[car]}", file=sys.stderr)
            return
        roots = args.data or [render_world(s, args.work or Path(tmp)) for s in FIT_SEEDS]
        graphs = [g for r in roots for g in session_graphs(r)] + street_graphs()
    write_module(fit(graphs), len(graphs))
    print(f"fitted on {len(graphs)} graphs from {len(roots)} datasets -> {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
