"""Scoring a segmenter against ground truth, and writing its labels as a folder that mirrors ``images/``.

Scores come from a confusion matrix ``[truth, prediction]`` over the 19 trainIds,
void pixels (255 in either) left out. Per-class IoU is ``TP / (TP + FP + FN)``; the
mean IoU averages the classes present in the ground truth or the prediction (a class
absent from both has no IoU). The category scores regroup the matrix into the 7 S2G
categories (:data:`s3g.labels.CATEGORIES`) first.

Example:
    >>> import numpy as np
    >>> t = np.array([[0, 0], [8, 8]], np.uint8); p = np.array([[0, 8], [8, 8]], np.uint8)
    >>> s = iou_scores(confusion(p, t))
    >>> round(s["miou"], 4), s["per_class"]["road"], round(s["per_class"]["vegetation"], 4)
    (0.5833, 0.5, 0.6667)
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_write_bytes
from common.progress import progress_bar
from common.trainids import TRAIN_ID_NAMES
from s3g.datasets import CAMERA_SUBDIR, load_session
from s3g.errors import DatasetError, ImageError
from s3g.label_io import read_label_png
from s3g.labels import CATEGORIES, TRAIN_ID_TO_CATEGORY, to_categories
from s3g.segmenter import predict_batch

__all__ = [
    "confusion",
    "category_confusion",
    "iou_scores",
    "read_rgb",
    "session_images",
    "PREDICT_BATCH",
    "frames_per_pass",
    "predict_images",
    "evaluate_session",
    "WorstFrames",
    "apply_session",
]

_N = 19
_IMAGE_EXTS = (".png", ".tiff", ".tif")
_TO_CAT = np.array([TRAIN_ID_TO_CATEGORY[i] for i in range(_N)], dtype=np.int64)
#: Images per forward pass of :func:`predict_images` (``s3g segment apply/eval``, the learned label source): two
#: frames, or one frame and its mirror image with the flip average. On 2 cores two frames per pass run the demo's
#: net about 1.1 times faster than one; four or eight run slower than one (``benchmarks/bench_segment.py``).
PREDICT_BATCH = 2


def confusion(pred: np.ndarray, truth: np.ndarray, num_classes: int = _N) -> np.ndarray:
    """(num_classes, num_classes) int64 pixel counts ``[truth, pred]``; void (>= num_classes) in either left out.

    Raises:
        ValueError: the shapes differ.
    """
    p, t = np.asarray(pred), np.asarray(truth)
    if p.shape != t.shape:
        raise ValueError(f"confusion: prediction {p.shape} and truth {t.shape} differ in shape")
    if p.dtype == t.dtype == np.uint8 and num_classes <= 256:
        # uint8 labels (the PNGs, the segmenter's output): one 256 x 256 count of truth * 256 + pred, cut to the
        # classes (void and any value >= num_classes fall outside the cut); ten times faster than the masks below.
        idx = t.astype(np.uint16) << 8
        idx |= p
        return np.bincount(idx.ravel(), minlength=1 << 16).reshape(256, 256)[:num_classes, :num_classes].copy()
    p, t = p.ravel().astype(np.int64), t.ravel().astype(np.int64)
    keep = (p < num_classes) & (t < num_classes) & (p >= 0) & (t >= 0)
    idx = t[keep] * num_classes + p[keep]
    return np.bincount(idx, minlength=num_classes * num_classes).reshape(num_classes, num_classes)


def category_confusion(conf: np.ndarray) -> np.ndarray:
    """(7, 7) int64: a 19 x 19 trainId confusion regrouped into the S2G categories."""
    out = np.zeros((len(CATEGORIES), len(CATEGORIES)), dtype=np.int64)
    np.add.at(out, (_TO_CAT[:, None], _TO_CAT[None, :]), np.asarray(conf, dtype=np.int64))
    return out


def _ious(conf: np.ndarray) -> np.ndarray:
    tp = np.diag(conf).astype(np.float64)
    union = conf.sum(0) + conf.sum(1) - tp
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(union > 0, tp / np.maximum(union, 1), np.nan)


def _mean(v: np.ndarray) -> float | None:
    return float(np.nanmean(v)) if np.isfinite(v).any() else None


def iou_scores(conf: np.ndarray) -> dict:
    """Scores of a 19 x 19 confusion matrix.

    Returns:
        a JSON-ready dict: ``miou`` and ``category_miou`` (None when nothing was scored),
        ``pixel_acc``, ``per_class`` (trainId name -> IoU or None when absent from both),
        ``per_category`` (category -> IoU or None) and ``pixels`` (scored pixels).
    """
    conf = np.asarray(conf, dtype=np.int64)
    cat = category_confusion(conf)
    iou, ciou = _ious(conf), _ious(cat)
    total = int(conf.sum())

    def named(names, values):
        return {n: (None if np.isnan(v) else float(v)) for n, v in zip(names, values, strict=True)}

    return {
        "miou": _mean(iou),
        "category_miou": _mean(ciou),
        "pixel_acc": float(np.trace(conf) / total) if total else None,
        "per_class": named(TRAIN_ID_NAMES[:_N], iou),
        "per_category": named(CATEGORIES, ciou),
        "pixels": total,
    }


def session_images(root, session: str) -> list[Path]:
    """The RGB images of a session, ``root/images/<session>/lb3/Cam5/<utime>.png|.tiff``, in time order.

    Raises:
        DatasetError: the folder is missing or holds no image.
    """
    folder = Path(root) / "images" / session / CAMERA_SUBDIR
    if not folder.is_dir():
        raise DatasetError(f"session {session!r}: image folder {folder} not found")
    found = [p for p in folder.iterdir() if p.suffix.lower() in _IMAGE_EXTS and p.stem.isdigit()]
    paths = sorted(found, key=lambda p: int(p.stem))  # numeric: utimes of different lengths stay in time order
    if not paths:
        raise DatasetError(f"session {session!r}: no images in {folder}")
    return paths


def read_rgb(path) -> np.ndarray:
    """(H, W, 3) uint8 RGB of an image file.

    Raises:
        ImageError: missing or unreadable file, naming it.
    """
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise ImageError(f"{path}: not a readable image")
    return np.ascontiguousarray(img[:, :, ::-1])


def frames_per_pass(model) -> int:
    """Frames per forward pass of :func:`predict_images` by default: :data:`PREDICT_BATCH` images, mirrors included."""
    return max(1, PREDICT_BATCH // (2 if model.config.flip_average else 1))


def predict_images(model, items, *, batch: int | None = None):
    """Segment a stream of frames ``batch`` at a time: for each ``(rgb, out_hw, tag)`` of ``items``, ``(tag, ids)``.

    ``ids`` is :func:`~s3g.segmenter.predict_train_ids` ``(model, rgb, out_hw)`` (up to float rounding; see
    :func:`~s3g.segmenter.predict_batch`), in the order of ``items``, which is read lazily (``batch`` frames
    held at once; default :data:`PREDICT_BATCH` images per forward pass, the mirror images included).
    Consecutive frames of the same image and output size share a forward pass.
    """
    if batch is None:
        batch = frames_per_pass(model)
    if batch < 1:
        raise ValueError(f"predict_images: batch must be >= 1, got {batch}")
    buf: list = []

    def flush():
        i = 0
        while i < len(buf):
            j = i + 1
            key = (np.shape(buf[i][0]), tuple(buf[i][1]))
            while j < len(buf) and (np.shape(buf[j][0]), tuple(buf[j][1])) == key:
                j += 1
            ids = predict_batch(model, [b[0] for b in buf[i:j]], key[1])
            yield from ((b[2], v) for b, v in zip(buf[i:j], ids, strict=True))
            i = j
        buf.clear()

    for item in items:
        buf.append(item)
        if len(buf) == batch:
            yield from flush()
    yield from flush()


class WorstFrames:
    """The worst frame of each of ``k`` equal stretches of a session's ``total`` frames, as they are offered.

    Stretch ``j`` holds the frames ``i`` with ``i * k // total == j`` (time order): one frame a stretch, so the
    kept frames spread along the route instead of being ``k`` neighbours at one bad place. A frame's score is its
    pixels in the wrong one of the 7 categories: truth not void, the prediction's category another (a void
    prediction counts as wrong). Ties go to the earlier frame. :attr:`frames` lists the kept ones, worst first.

    Example:
        >>> w = WorstFrames(1, 2)
        >>> t = np.array([[0, 8]], np.uint8)
        >>> w.offer(0, t, np.array([[1, 8]], np.uint8)); w.offer(1, t, np.array([[8, 8]], np.uint8))
        >>> [(f["index"], f["errors"], f["pixels"]) for f in w.frames]
        [(1, 1, 2)]
    """

    def __init__(self, k: int, total: int) -> None:
        for name, v in (("k", k), ("total", total)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"WorstFrames: {name} must be a non-negative integer, got {v!r}")
        self.k, self.total = min(k, total), total
        self._best: dict[int, dict] = {}  # stretch -> its worst frame so far

    def offer(self, index: int, truth: np.ndarray, pred: np.ndarray) -> None:
        """Score frame ``index`` (``(H, W)`` uint8 trainIds, truth and prediction); keep it if its stretch's worst."""
        if not 0 <= index < self.total:
            raise ValueError(f"WorstFrames: frame index {index} outside 0..{self.total - 1}")
        if self.k == 0:
            return
        known = truth < _N
        errors = int((known & (to_categories(truth, check=False) != to_categories(pred, check=False))).sum())
        j = index * self.k // self.total
        kept = self._best.get(j)
        if kept is None or (errors, -index) > (kept["errors"], -kept["index"]):
            self._best[j] = {"index": int(index), "errors": errors, "pixels": int(known.sum()), "truth": truth}
            self._best[j]["pred"] = pred

    @property
    def frames(self) -> list[dict]:
        """The kept frames, worst first: ``index``, ``errors``, ``pixels`` (non-void), ``truth`` and ``pred``."""
        return sorted(self._best.values(), key=lambda r: (-r["errors"], r["index"]))


def evaluate_session(
    model, root, session: str, *, labels_root=None, progress: bool = True, worst: WorstFrames | None = None
) -> np.ndarray:
    """The 19 x 19 confusion of ``model`` over a session's frames, predicted at the label resolution.

    Args:
        model: a :class:`~s3g.segmenter.SegNet`.
        root: dataset root (NCLT layout).
        session: session name.
        labels_root: ground-truth folder mirroring ``images/`` (default ``root/labels``).
        progress: a bar over frames.
        worst: offered every frame (its index in :func:`~s3g.datasets.load_session`'s frames, truth, prediction);
            its ``total`` the session's frame count.
    """
    data = load_session(root, session, labels_root=labels_root, require_images=True)
    conf = np.zeros((_N, _N), dtype=np.int64)

    def items():
        for i, f in enumerate(data.frames):
            truth = read_label_png(f.label_path)
            yield read_rgb(f.image_path), truth.shape, (i, truth)

    preds = predict_images(model, items())
    for (i, truth), pred in progress_bar(
        preds, total=len(data.frames), desc=f"eval {session}", unit="frame", disable=not progress, leave=False
    ):
        conf += confusion(pred, truth)
        if worst is not None:
            worst.offer(i, truth, pred)
    return conf


def _label_size(root, session: str, image: Path) -> tuple[int, int]:
    """(H, W) of the session's ground-truth label PNGs when there are any, else of its images."""
    folder = Path(root) / "labels" / session / CAMERA_SUBDIR
    first = next((p for p in sorted(folder.glob("*.png")) if p.stem.isdigit()), None) if folder.is_dir() else None
    return read_label_png(first).shape if first is not None else read_rgb(image).shape[:2]


def apply_session(model, root, session: str, out_root, *, progress: bool = True) -> int:
    """Segment every image of a session into ``out_root/<session>/lb3/Cam5/<utime>.png``; returns the count.

    The PNGs are 8-bit greyscale trainIds at the resolution of the dataset's label
    PNGs (the image size when the session has none), with the images' file stems, so
    ``out_root`` serves as ``labels_root`` wherever a label folder is read.
    """
    paths = session_images(root, session)
    hw = _label_size(root, session, paths[0])
    out_dir = Path(out_root) / session / CAMERA_SUBDIR
    preds = predict_images(model, ((read_rgb(p), hw, p) for p in paths))
    for p, ids in progress_bar(preds, total=len(paths), desc=f"segment {session}", unit="frame", disable=not progress):
        ok, buf = cv2.imencode(".png", ids)
        if not ok:
            raise OSError(f"{p}: PNG encoding of the predicted labels failed")
        atomic_write_bytes(out_dir / f"{p.stem}.png", buf.tobytes(), fsync=False)
    return len(paths)
