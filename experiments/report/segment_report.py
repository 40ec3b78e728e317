"""Reports of the learned segmenter: the per-session mIoU table and confusion plots.

Example:
    >>> import numpy as np
    >>> from s3g.segment_eval import iou_scores
    >>> md = segmentation_markdown({"EX": iou_scores(np.eye(19, dtype=np.int64))})
    >>> "| EX | 1.000 | 1.000 | 1.000 |" in md
    True
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from common.files import atomic_open
from common.trainids import TRAIN_ID_NAMES

__all__ = ["segmentation_markdown", "plot_confusion"]


def _f(v) -> str:
    return "–" if v is None else f"{v:.3f}"


def segmentation_markdown(scores: dict, *, model: str | None = None, train_session: str | None = None) -> str:
    """Markdown: one row per session (mIoU over trainIds and categories, pixel accuracy), then per-class IoU.

    Args:
        scores: session -> :func:`s3g.segment_eval.iou_scores` dict.
        model: the model folder, named in the heading.
        train_session: the session it was trained on, named in the heading.
    """
    lines = ["# Segmentation", ""]
    if model is not None:
        lines += [f"Model `{model}`" + (f", trained on {train_session}." if train_session else "."), ""]
    lines += ["| session | mIoU (19 trainIds) | mIoU (7 categories) | pixel accuracy |", "|---|---|---|---|"]
    for s, sc in scores.items():
        lines.append(f"| {s} | {_f(sc['miou'])} | {_f(sc['category_miou'])} | {_f(sc['pixel_acc'])} |")
    names = list(next(iter(scores.values()))["per_category"]) if scores else []
    lines += ["", "Per-category IoU:", "", "| session | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for s, sc in scores.items():
        lines.append(f"| {s} | " + " | ".join(_f(sc["per_category"][n]) for n in names) + " |")
    present = [n for n in TRAIN_ID_NAMES[:19] if any(sc["per_class"][n] is not None for sc in scores.values())]
    lines += ["", "Per-class IoU (classes seen):", "", "| session | " + " | ".join(present) + " |"]
    lines.append("|---" * (len(present) + 1) + "|")
    for s, sc in scores.items():
        lines.append(f"| {s} | " + " | ".join(_f(sc["per_class"][n]) for n in present) + " |")
    return "\n".join(lines) + "\n"


def plot_confusion(conf: np.ndarray, path: str | Path, *, title: str = "") -> Path:
    """A row-normalised confusion plot (truth rows, prediction columns) of the classes seen, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conf = np.asarray(conf, dtype=np.float64)
    seen = np.flatnonzero((conf.sum(0) + conf.sum(1)) > 0)
    if seen.size == 0:
        seen = np.arange(conf.shape[0])
    c = conf[np.ix_(seen, seen)]
    norm = c / np.maximum(c.sum(1, keepdims=True), 1)
    names = [TRAIN_ID_NAMES[i] for i in seen]
    fig, ax = plt.subplots(figsize=(1.2 + 0.45 * len(seen), 1.0 + 0.45 * len(seen)), dpi=100)
    im = ax.imshow(norm, vmin=0, vmax=1, cmap="Blues")
    ax.set_xticks(range(len(seen)), names, rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(seen)), names, fontsize=7)
    ax.set_xlabel("prediction")
    ax.set_ylabel("ground truth")
    if title:
        ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.046)
    fig.tight_layout()
    with atomic_open(path) as fh:
        fig.savefig(fh, format="png")
    plt.close(fig)
    return Path(path)
