"""Reports of the learned segmenter: the per-session mIoU table, confusion plots and error overlays.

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

from common.files import atomic_open, atomic_write_bytes
from common.trainids import TRAIN_ID_NAMES
from s3g.labels import colorize_train_ids, to_categories

__all__ = ["segmentation_markdown", "plot_confusion", "error_overlays", "ERROR_RGB"]

#: Colour of a pixel whose predicted category is wrong in :func:`error_overlays`' last panel.
ERROR_RGB = (255, 0, 255)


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


def error_overlays(rows: list[dict], path: str | Path) -> Path:
    """One PNG, a row per frame: its RGB, truth and prediction (the Cityscapes palette) and its category errors.

    Args:
        rows: dicts with ``title`` (the caption above the row), ``rgb`` (``(H, W, 3)`` uint8), ``truth`` and ``pred``
            (``(h, w)`` uint8 trainIds, 255 void, of one size); the RGB is resized to the labels' size.
        path: the PNG to write (atomically).

    The last panel is the RGB at 40 % brightness with each pixel of non-void truth whose predicted category (of the 7)
    differs from the truth's in :data:`ERROR_RGB` (a void prediction counts as wrong).

    Raises:
        ValueError: no rows, or a row whose arrays do not fit.
    """
    import cv2

    if not rows:
        raise ValueError("error_overlays: no frames")
    h, w = np.shape(rows[0]["truth"])
    bar, font = 18, cv2.FONT_HERSHEY_SIMPLEX
    blocks = [np.full((bar, 4 * w, 3), 255, np.uint8)]
    for j, name in enumerate(("RGB", "truth", "prediction", "wrong category")):
        cv2.putText(blocks[0], name, (j * w + 4, bar - 5), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    for r in rows:
        rgb, truth, pred = np.asarray(r["rgb"]), np.asarray(r["truth"]), np.asarray(r["pred"])
        if truth.shape != (h, w) or pred.shape != (h, w) or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError(
                f"error_overlays: {r.get('title', '?')}: RGB {rgb.shape}, truth {truth.shape} and prediction "
                f"{pred.shape} do not fit labels of {h}x{w}"
            )
        if rgb.shape[:2] != (h, w):
            rgb = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA)
        wrong = (truth < 19) & (to_categories(truth, check=False) != to_categories(pred, check=False))
        err = (rgb.astype(np.float32) * 0.4).astype(np.uint8)
        err[wrong] = ERROR_RGB
        caption = np.full((bar, 4 * w, 3), 255, np.uint8)
        cv2.putText(caption, str(r.get("title", "")), (4, bar - 5), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
        panels = [rgb.astype(np.uint8), colorize_train_ids(truth), colorize_train_ids(pred), err]
        blocks += [caption, np.concatenate(panels, 1)]
    ok, png = cv2.imencode(".png", np.ascontiguousarray(np.concatenate(blocks, 0)[:, :, ::-1]))
    if not ok:
        raise ValueError(f"error_overlays: could not encode {path}")
    atomic_write_bytes(path, png.tobytes())
    return Path(path)
