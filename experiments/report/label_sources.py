"""Table A under each label source side by side (``label_sources.md``) and the segmenter's ``segmentation.md``.

Both are rendered from ``results["label_sources"]`` alone (source name -> ``{"labels",
"table_a", "segmentation"?}``, see :func:`experiments.run.label_sources.run_label_source`).

Example:
    >>> cell = {"method": "gcn", "mode": "vpr", "feature": "brs", "merge": True, "top1_pct": 50.0,
    ...         "ci95_pct": [40.0, 60.0]}
    >>> md = label_sources_markdown({"gt": {"table_a": [cell]}, "learned": {"table_a": [dict(cell, top1_pct=30.0)]}})
    >>> "| GCN | VPR | 50.0 [40.0, 60.0] | 30.0 [40.0, 60.0] | -20.0 |" in md
    True
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from experiments.report.segment_report import segmentation_markdown
from experiments.report.tables import COLUMNS, FEATURE_NAMES, METHOD_NAMES, METHODS, MODE_NAMES, MODES, format_cell

__all__ = ["label_sources_markdown", "label_segmentation_markdown", "main_source", "write_label_sources"]

_SEASONS = {"EX": "spring", "WI": "winter", "SP": "spring", "SU": "summer", "AU": "autumn"}


def _find(cells: list[dict], **kw: Any) -> dict | None:
    return next((c for c in cells if all(c.get(k) == v for k, v in kw.items())), None)


def label_sources_markdown(sources: dict[str, dict]) -> str:
    """One table per Table A column: a row per (method, mode), a column per label source, then the change."""
    names = list(sources)
    first = names[0]
    lines = [
        "# Table A under each label source: top-1 accuracy (%) averaged over the season pairs",
        "",
        f"Label sources: {', '.join(f'`{n}`' for n in names)}. Same protocol, seeds and episodes as `table_a.md`; "
        f"brackets: 95 % bootstrap CI over episodes; the last column is the change from `{first}`, in points.",
    ]
    for merge, feat in COLUMNS:
        cells = {n: sources[n]["table_a"] for n in names}
        if not any(_find(c, feature=feat, merge=merge) for c in cells.values()):
            continue
        head = ["Method", "Mode", *[f"`{n}`" for n in names], *[f"`{n}` - `{first}`" for n in names[1:]]]
        lines += [
            "",
            f"## {FEATURE_NAMES[feat]}, {'merge' if merge else 'no merge'}",
            "",
            "| " + " | ".join(head) + " |",
            "|" + "---|" * len(head),
        ]
        for meth in METHODS:
            for mode in MODES:
                found = {n: _find(cells[n], method=meth, mode=mode, feature=feat, merge=merge) for n in names}
                if not any(found.values()):
                    continue
                row = [METHOD_NAMES[meth], MODE_NAMES[mode], *[format_cell(found[n]) for n in names]]
                for n in names[1:]:
                    a, b = found[n], found[first]
                    row.append(f"{a['top1_pct'] - b['top1_pct']:+.1f}" if a and b else "–")
                lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def label_segmentation_markdown(sources: dict[str, dict]) -> str:
    """``segmentation.md``: every segmenter source's per-session mIoU (19 trainIds, 7 categories) and IoUs."""
    parts = []
    for name, s in sources.items():
        seg = s.get("segmentation")
        if not seg:
            continue
        train = s.get("segmentation_train_session")
        scores = {f"{code} ({_SEASONS.get(code[:2], '?')})": sc for code, sc in seg.items()}
        md = segmentation_markdown(scores, model=f"labels = {name}", train_session=train)
        frames = ", ".join(f"{c} {sc['frames']}" for c, sc in seg.items())
        md = md.replace(
            "# Segmentation\n",
            f"# Segmentation: `{name}` against the ground truth\n\nEvery frame of each session ({frames} frames); "
            + (f"{train} is the training session (its scores are in-sample).\n" if train else "\n"),
            1,
        )
        parts.append(md)
    return "\n".join(parts)


def main_source(res: dict) -> dict:
    """The ``label_sources`` entry of the main run: its label record and Table A cells (learned planner aside)."""
    return {"labels": res["labels"], "table_a": [c for c in res["table_a"]["cells"] if not c.get("learned")]}


def write_label_sources(res: dict, sources: dict[str, dict], out: str | Path, pipe=None) -> dict:
    """Add ``sources`` to ``res`` as ``label_sources``; rewrite ``results.json``, write the two Markdown files.

    With ``pipe`` (the run's :class:`~experiments.run.pipeline.Pipeline`), ``timings.json`` gains
    ``label_sources``: the compared sources and the seconds spent on them after the main run's report;
    ``total_s`` is updated.
    """
    import json

    from common.files import atomic_write_json, atomic_write_text

    out = Path(out)
    res["label_sources"] = sources
    atomic_write_json(out / "results.json", res)
    tpath = out / "timings.json"
    if pipe is not None and tpath.is_file():
        t = json.loads(tpath.read_text())
        t["label_sources"] = {"sources": [n for n in sources if n != res["labels"]["labels"]]}
        t["label_sources"]["seconds"] = round(pipe.elapsed() - t["total_s"], 3)
        t["total_s"] = round(pipe.elapsed(), 3)
        atomic_write_json(tpath, t)
    atomic_write_text(out / "label_sources.md", label_sources_markdown(sources))
    seg = label_segmentation_markdown(sources)
    if seg:
        atomic_write_text(out / "segmentation.md", seg)
    return res
