"""``s3g graph``: build the semantic scene graph of one label PNG and print it as JSON."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from s3g.codec import bit_costs
from s3g.graph import SceneGraph, build_scene_graph
from s3g.label_io import read_label_png
from s3g.labels import CATEGORIES

__all__ = ["add_parser", "graph_to_json"]


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "graph",
        help="image -> semantic scene graph (S2G) of one label PNG, printed as JSON",
        description="Build the semantic scene graph of a Cityscapes label PNG and print one JSON "
        "object: width, height, nodes, edges and descriptor bits.",
    )
    p.add_argument("labels", type=Path, metavar="LABELS.png", help="8-bit label PNG (trainIds, 255 = void)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--no-merge", action="store_true", help="only noise removal (< t(100) px), no region merging")
    mode.add_argument(
        "--absorb",
        action="store_true",
        help="merge small regions into their longest-boundary neighbour instead of eliminating them",
    )
    p.add_argument("--labelids", action="store_true", help="the PNG holds Cityscapes labelIds, not trainIds")
    p.add_argument("--overlay", type=Path, metavar="OUT.png", help="also draw the graph over the colourised labels")
    p.set_defaults(func=run)


def graph_to_json(graph: SceneGraph) -> dict:
    """The JSON form printed by ``s3g graph`` (bits included)."""
    nodes = [
        {
            "code": int(graph.code[k]),
            "category": CATEGORIES[int(graph.category[k])],
            "bearing": int(graph.bearing[k]),
            "range": int(graph.range[k]),
            "area": int(graph.area[k]),
            "centroid": [round(float(graph.centroid[k, 0]), 2), round(float(graph.centroid[k, 1]), 2)],
        }
        for k in range(graph.num_nodes)
    ]
    edges = [[int(i), int(j), int(a)] for (i, j), a in zip(graph.edge_index.T, graph.edge_attr, strict=True)]
    return {
        "width": graph.width,
        "height": graph.height,
        "nodes": nodes,
        "edges": edges,
        "bits": bit_costs(graph).as_dict(),
    }


def run(args: argparse.Namespace) -> int:
    if args.overlay is not None and not args.overlay.parent.is_dir():
        raise OSError(f"--overlay {args.overlay}: folder {args.overlay.parent} does not exist")
    train_ids = read_label_png(args.labels, label_ids=args.labelids)
    merge = False if args.no_merge else ("absorb" if args.absorb else True)
    graph = build_scene_graph(train_ids, merge=merge)
    text = json.dumps(graph_to_json(graph))
    if args.overlay is not None:
        from experiments.report.overlay import draw_overlay, write_png

        write_png(args.overlay, draw_overlay(train_ids, graph))
    sys.stdout.write(text + "\n")
    return 0
