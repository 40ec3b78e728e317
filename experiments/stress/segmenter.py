"""The user-segmenter hook: run a real segmenter on rendered RGB and check what it returns.

A segmenter maps an RGB frame to Cityscapes trainIds:

- a Python callable ``f(rgb) -> train_ids`` with ``rgb`` (H, W, 3) uint8 and the
  result (H, W) of an integer dtype holding trainIds (0..18, 255 = void); or
- a TorchScript file (``torch.jit.save``). Its module is called with a
  (1, 3, H, W) float32 tensor in [0, 1] (RGB order) and returns either
  (1, C, H, W) / (C, H, W) class scores, whose argmax over C is the trainId
  (C <= 19: the Cityscapes trainIds 0..C-1), or an integer (1, H, W) / (H, W)
  tensor of trainIds; or
- ``"module:function"``, an importable callable.

Every output is validated (shape, dtype, values) with an error that names the
segmenter and the offending frame, and :func:`label_agreement` scores it against
the ground truth (pixel accuracy and mean IoU), which measures a segmenter's
domain gap across the synthetic seasons.

Example:
    >>> import numpy as np
    >>> seg = load_segmenter(lambda rgb: np.full(rgb.shape[:2], 10, np.uint8))
    >>> seg(np.zeros((4, 5, 3), np.uint8)).shape
    (4, 5)
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from s3g.errors import S3GError
from s3g.labels import VOID
from s3g.segment_eval import confusion

__all__ = ["Segmenter", "SegmenterError", "load_segmenter", "label_agreement"]

_VALID = np.zeros(256, dtype=bool)
_VALID[:19] = True
_VALID[VOID] = True


class SegmenterError(S3GError):
    """A segmenter cannot be loaded, or returned something that is not a trainId image."""


def _torchscript(path: Path) -> Callable[[np.ndarray], np.ndarray]:
    import torch

    try:
        module = torch.jit.load(str(path), map_location="cpu")
    except (RuntimeError, ValueError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise SegmenterError(f"segmenter {path}: not a loadable TorchScript file ({msg})") from None
    module.eval()

    def run(rgb: np.ndarray) -> np.ndarray:
        x = torch.from_numpy(np.ascontiguousarray(rgb.transpose(2, 0, 1))).to(torch.float32).div_(255.0)[None]
        with torch.inference_mode():
            y = module(x)
        if not isinstance(y, torch.Tensor):
            raise SegmenterError(f"segmenter {path}: returned {type(y).__name__}, expected a tensor")
        if y.is_floating_point():
            if y.ndim == 4 and y.shape[0] == 1:
                y = y[0]
            if y.ndim != 3:
                raise SegmenterError(f"segmenter {path}: scores of shape {tuple(y.shape)}, expected (1, C, H, W)")
            if y.shape[0] > 19:
                raise SegmenterError(f"segmenter {path}: {y.shape[0]} score channels, expected <= 19 trainIds")
            y = y.argmax(dim=0)
        elif y.ndim == 3 and y.shape[0] == 1:
            y = y[0]
        return y.cpu().numpy()

    return run


@dataclass(frozen=True, eq=False)
class Segmenter:
    """A validated segmenter: call it with (H, W, 3) uint8 RGB, get (H, W) uint8 trainIds.

    Attributes:
        fn: the raw callable.
        name: what the user gave (file path or callable name), for messages and reports.
    """

    fn: Callable[[np.ndarray], np.ndarray]
    name: str

    def __call__(self, rgb: np.ndarray, where: str = "frame") -> np.ndarray:
        """Segment one frame; ``where`` names it in errors (e.g. a file path).

        Raises:
            SegmenterError: the input is not RGB uint8, or the output is not a valid trainId image.
        """
        rgb = np.asarray(rgb)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise SegmenterError(
                f"segmenter {self.name}: {where}: input must be (H, W, 3) uint8, got {rgb.dtype} {rgb.shape}"
            )
        out = self.fn(rgb.copy())
        if hasattr(out, "detach"):  # a torch tensor from a Python callable
            out = out.detach().cpu().numpy()
        out = np.asarray(out)
        h, w = rgb.shape[:2]
        if out.shape != (h, w):
            raise SegmenterError(f"segmenter {self.name}: {where}: returned shape {out.shape}, expected ({h}, {w})")
        if out.dtype == bool or not np.issubdtype(out.dtype, np.integer):
            raise SegmenterError(
                f"segmenter {self.name}: {where}: returned dtype {out.dtype}, expected integer trainIds (uint8)"
            )
        lo, hi = int(out.min()), int(out.max())
        if lo < 0 or hi > 255 or not _VALID[out.astype(np.uint8)].all():
            bad = sorted({int(v) for v in np.unique(out) if not (0 <= v <= 18 or v == VOID)})[:5]
            raise SegmenterError(
                f"segmenter {self.name}: {where}: returned values {bad} that are not Cityscapes trainIds (0..18, 255)"
            )
        return np.ascontiguousarray(out, dtype=np.uint8)


def load_segmenter(spec: str | Path | Callable[[np.ndarray], np.ndarray]) -> Segmenter:
    """A :class:`Segmenter` from a callable, a TorchScript file path, or ``"module:function"``.

    Raises:
        SegmenterError: the file is missing or not TorchScript, the import fails, or the
            object is not callable.
    """
    if callable(spec) and not isinstance(spec, (str, Path)):
        return Segmenter(spec, getattr(spec, "__name__", type(spec).__name__))
    text = str(spec)
    path = Path(text)
    if path.is_file():
        return Segmenter(_torchscript(path), text)
    if ":" in text and not path.suffix and "/" not in text:
        mod, _, attr = text.partition(":")
        try:
            fn = getattr(importlib.import_module(mod), attr)
        except (ImportError, AttributeError) as exc:
            raise SegmenterError(f"segmenter {text!r}: cannot import ({exc})") from None
        if not callable(fn):
            raise SegmenterError(f"segmenter {text!r}: {attr} is not callable")
        return Segmenter(fn, text)
    raise SegmenterError(f"segmenter {text}: file not found")


def label_agreement(pred: np.ndarray, truth: np.ndarray, num_classes: int = 19) -> np.ndarray:
    """(num_classes, num_classes) int64 confusion counts ``[truth, pred]``, void pixels of either left out.

    Pixel accuracy is ``trace / sum``; per-class IoU is ``diag / (row + col - diag)``.
    """
    return confusion(pred, truth, num_classes)
