"""Layers of the :class:`~s3g.segmenter.SegNet` with their own gradients.

:class:`_DilatedDepthwise` is the decoder's dilated depthwise 3x3 convolution
(:attr:`~s3g.segmenter.SegmenterConfig.dilation`): torch's forward pass, a faster backward.
"""

from __future__ import annotations

import threading

import numpy as np
import torch
from numba import njit
from torch import nn
from torch.nn import functional as F

__all__ = ["_DilatedDepthwise", "_DilatedDepthwiseFn", "kernel_gradient"]


class _DilatedDepthwiseFn(torch.autograd.Function):
    """A depthwise 3x3 convolution of stride 1, padding and dilation ``d``, with a faster backward pass.

    The forward pass is torch's (oneDNN's dilated depthwise kernel is fast); its backward is not (with it a
    training step of the dilated net took 1.1-1.3 times the undilated one's; with this, within the 2-core
    host's noise of it). The
    input's gradient is the same convolution of the output's gradient with the kernel turned by 180
    degrees (stride 1 and symmetric padding keep the sizes); the kernel's, :func:`kernel_gradient`.
    """

    @staticmethod
    def forward(ctx, x, weight, bias, d):
        ctx.save_for_backward(x, weight)
        ctx.d, ctx.has_bias = d, bias is not None
        return F.conv2d(x, weight, bias, 1, d, d, x.shape[1])

    @staticmethod
    def backward(ctx, g):
        x, weight = ctx.saved_tensors
        d = ctx.d
        g = g.contiguous(memory_format=torch.channels_last)
        gx = F.conv2d(g, weight.flip(-1, -2), None, 1, d, d, x.shape[1])
        gw = kernel_gradient(x, g, d).to(weight.dtype).reshape(weight.shape)
        return gx, gw, (g.sum((0, 2, 3)) if ctx.has_bias else None), None


class _DilatedDepthwise(nn.Conv2d):
    """``nn.Conv2d(c, c, 3, 1, d, dilation=d, groups=c)`` (the same parameters, so BatchNorm folds into it
    alike), its gradients from :class:`_DilatedDepthwiseFn`."""

    def __init__(self, channels: int, dilation: int) -> None:
        super().__init__(channels, channels, 3, 1, dilation, dilation=dilation, groups=channels, bias=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return _DilatedDepthwiseFn.apply(x, self.weight, self.bias, self.dilation[0])


@njit(cache=True, nogil=True)
def _tap_sums(x, g, d, out, first, last):  # pragma: no cover - compiled; kernel_gradient is its tested form
    """``out[b, 3 i + j, c] = sum over (y, x) of x[b, y + d (i - 1), x + d (j - 1), c] g[b, y, x, c]``, ``b`` in
    ``first..last - 1``: channels-last ``(B, H, W, C)`` arrays, zero outside the image, float64 sums."""
    _, h, w, c = g.shape
    for b in range(first, last):
        acc = np.zeros((9, c))
        for y in range(h):
            for x0 in range(w):
                gr = g[b, y, x0]
                for i in range(3):
                    yy = y + d * (i - 1)
                    if yy < 0 or yy >= h:
                        continue
                    for j in range(3):
                        xx = x0 + d * (j - 1)
                        if xx < 0 or xx >= w:
                            continue
                        xr, a = x[b, yy, xx], acc[3 * i + j]
                        for k in range(c):
                            a[k] += xr[k] * gr[k]
        out[b] = acc


def kernel_gradient(x: torch.Tensor, g: torch.Tensor, d: int) -> torch.Tensor:
    """The kernel's gradient ``(C, 3, 3)`` of a depthwise 3x3 convolution of dilation and padding ``d``, stride 1.

    ``x``: its ``(B, C, H, W)`` input, ``g``: the gradient of its output (the same shape). Tap ``(i, j)`` of
    channel ``c`` is the sum over the batch and the image of ``x`` shifted by ``d (i - 1), d (j - 1)`` times
    ``g`` (zero padding). One compiled pass over the channels-last arrays (torch's nine products and sums took
    3 times as long at the fuse level of ``s3g segment train``'s net), the batch split over
    ``torch.get_num_threads()`` threads; each image's sums are float64 and added up in batch order, so the
    result does not depend on the number of threads.
    """
    xs = x.detach().permute(0, 2, 3, 1).contiguous().numpy()
    gs = g.detach().permute(0, 2, 3, 1).contiguous().numpy()
    n = xs.shape[0]
    out = np.empty((n, 9, xs.shape[3]), np.float64)
    parts = min(n, max(1, torch.get_num_threads()), 4)
    cuts = [n * k // parts for k in range(parts + 1)]
    # the first part on this thread, the others on threads of their own (started per call: no pool outlives a
    # step, so nothing is left running when the experiments fork their workers)
    errors: list[BaseException] = []

    def part(a: int, b: int) -> None:
        try:
            _tap_sums(xs, gs, int(d), out, a, b)
        except BaseException as e:  # noqa: BLE001 - re-raised on the calling thread below
            errors.append(e)

    others = [threading.Thread(target=part, args=ab) for ab in zip(cuts[1:-1], cuts[2:], strict=True)]
    for t in others:
        t.start()
    part(cuts[0], cuts[1])
    for t in others:
        t.join()
    if errors:
        raise errors[0]
    return torch.from_numpy(out.sum(0).T.reshape(-1, 3, 3).copy())
