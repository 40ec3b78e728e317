"""Fixed (not learned) input features of the :class:`~s3g.segmenter.SegNet`.

:func:`local_contrast` is :attr:`~s3g.segmenter.SegmenterConfig.local_contrast`'s three channels: a flat face (a
sign's back, a pole) has none, brick and foliage of the same colour much, so the net tells them apart from its first
layer on instead of learning the texture statistic (``benchmarks/bench_segment.py --local-contrast``).

Example:
    >>> import torch
    >>> x = torch.zeros(1, 1, 3, 3); x[0, 0, 1, 1] = 1.0
    >>> round(float(local_contrast(x)[0, 0, 1, 1]), 4)  # 4 * sqrt(1/9 - 1/81 + 1e-4)
    1.2577
"""

from __future__ import annotations

import torch
from torch.nn import functional as F

__all__ = ["local_contrast"]


def local_contrast(x: torch.Tensor) -> torch.Tensor:
    """4 x the standard deviation of each channel of ``(B, C, H, W)`` over each pixel's 3 x 3 neighbourhood.

    At the border, over the neighbours inside the image; ``1e-4`` is added to the variance (a finite gradient on
    flat ground). Symmetric: a mirror image's channels are these mirrored. The window sums are shifted adds,
    three down then three across (2.3 times faster than ``F.avg_pool2d``).
    """

    def box(t: torch.Tensor) -> torch.Tensor:
        t = F.pad(t, (1, 1, 1, 1))
        t = t[..., :-2, :] + t[..., 1:-1, :] + t[..., 2:, :]
        return t[..., :-2] + t[..., 1:-1] + t[..., 2:]

    n = box(torch.ones((1, 1, *x.shape[-2:]), dtype=x.dtype))
    m, m2 = box(x) / n, box(x * x) / n
    return (m2 - m * m).clamp_min(0).add(1e-4).sqrt() * 4
