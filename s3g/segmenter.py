"""A small learned semantic segmenter: RGB frames to Cityscapes trainIds, in plain torch.

:class:`SegNet` is a compact encoder-decoder for the CPU: a strided 3x3 stem, three
stages of depthwise-separable convolutions (each halves the resolution), and a
decoder that upsamples bilinearly and fuses the encoder's skip connections (its depthwise
convolutions dilated by :attr:`SegmenterConfig.dilation`, so that each level sees past a thin
object's edges into its inside). A
full-resolution detail branch (a stride-1 3x3 convolution of the input, fused with
the upsampled decoder output) gives the logits the input's resolution, so that thin
classes (poles, signs a few pixels wide) survive. Its input is RGB in [0, 1]; it
normalises internally. It is fully convolutional but is trained and run at one
input size (:attr:`SegmenterConfig.width` x :attr:`SegmenterConfig.height`, by
default the demo's label size): a frame is resized to it, and the logits are
resized bilinearly to the label resolution (when that differs) before the argmax
(:func:`predict_train_ids`). With :attr:`SegmenterConfig.space_to_depth` 2 (``s3g segment
train``'s default) the input is taken at the label size and each 2 x 2 block of pixels folded
into 12 channels: the net runs at half resolution, at the half-size net's cost, but sees every
pixel, and its head writes 4 x 19 logits per position that unfold to the input's resolution, so
no resize is needed and a pole 1 px wide is representable. With
:attr:`SegmenterConfig.flip_average` the prediction is the mean of the frame's logits and its
mirror image's. Training lives in :mod:`s3g.segment_train`; speed and held-out accuracy are
measured by ``benchmarks/bench_segment.py``.

Model folders (save, load) are :mod:`s3g.segmenter_files`.

Example:
    >>> import numpy as np, torch
    >>> cfg = SegmenterConfig(width=20, height=16)
    >>> with torch.random.fork_rng():
    ...     _ = torch.manual_seed(0)
    ...     net = SegNet(cfg).eval()
    >>> predict_train_ids(net, np.zeros((8, 10, 3), np.uint8), (4, 5)).shape
    (4, 5)
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass

import cv2
import numpy as np
import torch
from torch import nn
from torch.nn import functional as F
from torch.nn.utils.fusion import fuse_conv_bn_eval

from s3g.segment_features import local_contrast
from s3g.segment_ops import _DilatedDepthwise

__all__ = [
    "SegmenterConfig",
    "SegNet",
    "NUM_TRAIN_IDS",
    "CONTEXT_DILATION",
    "local_contrast",
    "to_input",
    "predict_train_ids",
    "predict_batch",
]

NUM_TRAIN_IDS = 19
#: :attr:`SegmenterConfig.dilation` of ``s3g segment train``'s net and the experiments' learned source: the
#: decoder blocks at 1/16, 1/8, 1/4 and 1/2 of the net's resolution see 2, 2, 2 and 4 pixels out at each tap
#: (``benchmarks/bench_segment.py --dilation``).
CONTEXT_DILATION = (2, 2, 2, 4)
#: ImageNet statistics: a conventional normalisation, no pretrained weights behind it.
_MEAN, _STD = (0.485, 0.456, 0.406), (0.229, 0.224, 0.225)
_MAX_SIDE, _MAX_CHANNELS = 4096, 512


@dataclass(frozen=True)
class SegmenterConfig:
    """Architecture and input size of a :class:`SegNet`.

    Attributes:
        width, height: model input size, pixels; frames are resized to it.
        channels: channels of the stem and the three encoder stages (each stage halves the resolution).
        detail_channels: channels of the full-resolution branch (the stride-1 convolution of the input
            and the fused features the head reads).
        num_classes: output logits (the 19 Cityscapes trainIds).
        space_to_depth: ``s`` > 1 folds each ``s`` x ``s`` block of input pixels into channels
            before the stem (:func:`_space_to_depth`), and unfolds ``s * s`` logits per position back
            after the head (:func:`_depth_to_space`): the net runs at ``1 / s`` of the input's resolution,
            but sees every input pixel and writes logits at the input's resolution.
        flip_average: :func:`predict_train_ids` takes the mean of the logits of the frame and of
            its mirror image, mirrored back (test-time flip: twice the inference cost).
        dilation: dilation of the depthwise 3x3 convolution in the decoder blocks ``dec2``, ``dec1``,
            ``dec0`` and ``fuse`` (at 1/16, 1/8, 1/4 and 1/2 of the net's resolution). Dilated, each block
            sees a wider neighbourhood at its own resolution for the same weights: the inside of a pole
            10 px wide is told from a flat wall or the sky by the pole's edges, which an undilated
            block at 1/2 or 1/4 does not reach (:data:`CONTEXT_DILATION`; ``(1, 1, 1, 1)``: none, the
            net of the model folders written before the field).
        local_contrast: three more input channels, :func:`local_contrast` of the normalised RGB: a flat
            face (a sign, a pole) reads apart from brick or foliage from the first layer on (``False``:
            RGB alone, the net of the model folders written before the field).
    """

    width: int = 308
    height: int = 404
    channels: tuple[int, ...] = (32, 48, 64, 96)
    detail_channels: int = 16
    num_classes: int = NUM_TRAIN_IDS
    space_to_depth: int = 1
    flip_average: bool = False
    dilation: tuple[int, ...] = (1, 1, 1, 1)
    local_contrast: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "channels", tuple(int(c) for c in self.channels))
        d = self.dilation
        ints = isinstance(d, (list, tuple)) and all(isinstance(v, int) and not isinstance(v, bool) for v in d)
        if not (ints and len(d) == 4 and all(1 <= v <= 16 for v in d)):
            raise ValueError(f"SegmenterConfig.dilation: expected 4 integers in 1..16, got {d!r}")
        object.__setattr__(self, "dilation", tuple(d))
        for name in ("flip_average", "local_contrast"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"SegmenterConfig.{name}: expected true or false, got {getattr(self, name)!r}")
        if not (8 <= int(self.width) <= _MAX_SIDE and 8 <= int(self.height) <= _MAX_SIDE):
            raise ValueError(
                f"SegmenterConfig: width and height must be in 8..{_MAX_SIDE}, got {self.width}x{self.height}"
            )
        if len(self.channels) != 4 or not all(1 <= c <= _MAX_CHANNELS for c in self.channels):
            raise ValueError(f"SegmenterConfig.channels: expected 4 values in 1..{_MAX_CHANNELS}, got {self.channels}")
        if not 1 <= int(self.detail_channels) <= _MAX_CHANNELS:
            raise ValueError(
                f"SegmenterConfig.detail_channels: expected 1..{_MAX_CHANNELS}, got {self.detail_channels}"
            )
        s2d = self.space_to_depth
        if isinstance(s2d, bool) or not isinstance(s2d, int) or not 1 <= s2d <= 4:
            raise ValueError(f"SegmenterConfig.space_to_depth: expected an integer in 1..4, got {s2d!r}")
        if int(self.num_classes) != NUM_TRAIN_IDS:
            raise ValueError(f"SegmenterConfig.num_classes: must be {NUM_TRAIN_IDS}, got {self.num_classes}")

    def to_dict(self) -> dict:
        """JSON-ready fields (channels as a list)."""
        d = asdict(self)
        d["channels"] = list(self.channels)
        d["dilation"] = list(self.dilation)
        return d


def _space_to_depth(x: torch.Tensor, s: int) -> torch.Tensor:
    """``(B, C, s h, s w)`` -> channels-last ``(B, s s C, h, w)``: channel ``(i s + j) C + c`` is ``(s y + i, s x + j)``

    One copy, written straight into the channels-last layout (``F.pixel_unshuffle`` orders the
    channels ``c s s + i s + j`` and writes NCHW, which the channels-last convolutions then reorder).
    """
    b, c, hh, ww = x.shape
    y = x.reshape(b, c, hh // s, s, ww // s, s).permute(0, 2, 4, 3, 5, 1).reshape(b, hh // s, ww // s, s * s * c)
    return y.permute(0, 3, 1, 2)


def _depth_to_space(y: torch.Tensor, s: int) -> torch.Tensor:
    """The inverse of :func:`_space_to_depth`: ``(B, s s K, h, w)`` -> channels-last ``(B, K, s h, s w)``."""
    b, sk, h, w = y.shape
    k = sk // (s * s)
    z = y.permute(0, 2, 3, 1).reshape(b, h, w, s, s, k).permute(0, 1, 3, 2, 4, 5).reshape(b, h * s, w * s, k)
    return z.permute(0, 3, 1, 2)


def _conv_bn(cin: int, cout: int, k: int, stride: int = 1, groups: int = 1, dilation: int = 1) -> list[nn.Module]:
    if dilation > 1 and k == 3 and stride == 1 and groups == cin == cout:
        conv: nn.Conv2d = _DilatedDepthwise(cin, dilation)
    else:
        conv = nn.Conv2d(cin, cout, k, stride, dilation * (k // 2), dilation=dilation, groups=groups, bias=False)
    return [conv, nn.BatchNorm2d(cout), nn.ReLU()]


def _sep(cin: int, cout: int, stride: int = 1, dilation: int = 1) -> nn.Sequential:
    """A depthwise 3x3 (strided or not, dilated or not) then a pointwise 1x1, each with BatchNorm and ReLU."""
    return nn.Sequential(*_conv_bn(cin, cin, 3, stride, groups=cin, dilation=dilation), *_conv_bn(cin, cout, 1))


class SegNet(nn.Module):
    """The encoder-decoder. Call with ``(B, 3, H, W)`` float32 RGB in [0, 1]; returns ``(B, 19, H, W)`` logits.

    The encoder runs at 1/2 .. 1/16 of the input; the detail branch and the head at the input's resolution.

    The weights are drawn from the global torch RNG: seed it (or fork it) first.
    """

    def __init__(self, config: SegmenterConfig) -> None:
        super().__init__()
        self.config = config
        c0, c1, c2, c3 = config.channels
        fold = config.space_to_depth
        cin = (6 if config.local_contrast else 3) * fold * fold
        self.stem = nn.Sequential(*_conv_bn(cin, c0, 3, 2))  # 1/2
        self.enc1 = nn.Sequential(_sep(c0, c1, 2), _sep(c1, c1))  # 1/4
        self.enc2 = nn.Sequential(_sep(c1, c2, 2), _sep(c2, c2))  # 1/8
        self.enc3 = nn.Sequential(_sep(c2, c3, 2), _sep(c3, c3))  # 1/16
        d2, d1, d0, df = config.dilation
        self.dec2 = nn.Sequential(*_conv_bn(c3 + c2, c2, 1), _sep(c2, c2, dilation=d2))
        self.dec1 = nn.Sequential(*_conv_bn(c2 + c1, c1, 1), _sep(c1, c1, dilation=d1))
        self.dec0 = nn.Sequential(*_conv_bn(c1 + c0, c1, 1), _sep(c1, c1, dilation=d0))
        cd = config.detail_channels
        self.detail = nn.Sequential(*_conv_bn(cin, cd, 3))  # full resolution, stride 1
        self.fuse = nn.Sequential(*_conv_bn(c1 + cd, 2 * cd, 1), _sep(2 * cd, 2 * cd, dilation=df))
        self.head = nn.Conv2d(2 * cd, config.num_classes * fold * fold, 1)
        self.register_buffer("mean", torch.tensor(_MEAN).view(1, 3, 1, 1), persistent=False)
        self.register_buffer("std", torch.tensor(_STD).view(1, 3, 1, 1), persistent=False)
        # Channels-last (NHWC) weights and activations: oneDNN's convolutions run without reorders, and a
        # 1x1 convolution is one GEMM (a training step 1.2 times faster than NCHW on 2 cores; 1.6 times with the
        # merges of :meth:`_merge`).
        self.to(memory_format=torch.channels_last)

    @staticmethod
    def _up(x: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
        """Bilinear upsampling from a stride-2 level to ``like``'s size, on the grid the strided convolutions use.

        A 3x3 convolution of stride 2 and padding 1 centres its output pixel ``j`` on input pixel
        ``2 j`` (its output has ``ceil(n / 2)`` pixels), so the upsampled value at ``i`` interpolates
        at ``i / 2``: ``align_corners=True`` onto ``2 h - 1`` pixels, the last row and column (an even
        size) repeated. ``align_corners=False`` would place ``j`` at ``2 j + 0.5``: half a pixel off per
        level, 7.5 input pixels at 1/16, which thin poles do not survive.
        """
        (h, w), (hh, ww) = x.shape[-2:], like.shape[-2:]
        y = F.interpolate(x, size=(2 * h - 1, 2 * w - 1), mode="bilinear", align_corners=True)
        return F.pad(y, (0, ww - (2 * w - 1), 0, hh - (2 * h - 1)), mode="replicate")

    def _merge(self, block: nn.Sequential, low: torch.Tensor, skip: torch.Tensor) -> torch.Tensor:
        """``block(cat([up(low), skip]))``, its leading 1x1 convolution applied to ``low`` before the upsampling.

        A 1x1 convolution and a bilinear upsampling are both linear maps and commute, so
        ``W @ cat([up(low), skip]) = up(W_low @ low) + W_skip @ skip``: the same function (to
        float rounding), with the upsampled tensor and the convolution at the high resolution
        cut to the block's output channels (a training step 1.16 times faster on its own).
        """
        w = block[0].weight
        c = low.shape[1]
        y = self._up(F.conv2d(low, w[:, :c]), skip) + F.conv2d(skip, w[:, c:], block[0].bias)
        return block[1:](y)

    #: True for the inference copy of :meth:`fused` (no BatchNorm layers left; not to be trained or saved).
    is_fused: bool = False

    def fused(self) -> SegNet:
        """An inference copy in eval mode: each BatchNorm folded into the convolution before it.

        A BatchNorm with its running statistics is an affine map per channel, so it folds into the
        preceding convolution's weights and a bias (``torch.nn.utils.fusion.fuse_conv_bn_eval``): the
        same function to float rounding, one pass over each activation fewer. :func:`~s3g.segmenter_files.load_segnet`
        returns this; :func:`~s3g.segmenter_files.save_segnet` refuses it (its state dict has no BatchNorm entries).
        """
        net = copy.deepcopy(self).eval()
        for seq in net.modules():
            if isinstance(seq, nn.Sequential):
                for i in range(len(seq) - 1):
                    if isinstance(seq[i], nn.Conv2d) and isinstance(seq[i + 1], nn.BatchNorm2d):
                        seq[i], seq[i + 1] = fuse_conv_bn_eval(seq[i], seq[i + 1]), nn.Identity()
        net.is_fused = True
        return net.to(memory_format=torch.channels_last)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h, w = x.shape[-2:]
        y = self.folded_logits(x)
        fold = self.config.space_to_depth
        if fold > 1:
            y = _depth_to_space(y, fold)[..., :h, :w]
        return y

    def folded_logits(self, x: torch.Tensor) -> torch.Tensor:
        """The head's output before the unfold: ``(B, s s 19, ceil(H / s), ceil(W / s))``, ``s`` the fold.

        Channel ``(i s + j) 19 + k`` is logit ``k`` of input pixel ``(s y + i, s x + j)`` (:func:`_space_to_depth`'s
        order); the input is padded by replication to multiples of ``s``. With fold 1 this is :meth:`forward`.
        """
        return self.head(self.features(x))

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """What the 1x1 :attr:`head` reads: channels-last ``(B, 2 detail_channels, ceil(H / s), ceil(W / s))``.

        :meth:`trunk`, then the fuse block's per-position tail (BatchNorm, ReLU, 1x1 convolution, BatchNorm, ReLU).
        """
        return self.fuse[3][1:](self.trunk(x))

    def trunk(self, x: torch.Tensor) -> torch.Tensor:
        """:meth:`features` up to its last spatial layer, the fuse block's depthwise convolution (same shape).

        What follows it, and the head, act on each position alone: training runs them on the rows of the positions
        that its losses read (:meth:`tail_rows`, :func:`s3g.segment_sample.sampled_rows`).
        """
        x = (x - self.mean) / self.std
        if self.config.local_contrast:
            x = torch.cat([x, local_contrast(x)], 1)
        fold = self.config.space_to_depth
        h, w = x.shape[-2:]
        if fold > 1:
            x = _space_to_depth(F.pad(x, (0, -w % fold, 0, -h % fold), mode="replicate"), fold)
        x = x.contiguous(memory_format=torch.channels_last)
        s0 = self.stem(x)
        s1 = self.enc1(s0)
        s2 = self.enc2(s1)
        y = self.enc3(s2)
        y = self._merge(self.dec2, y, s2)
        y = self._merge(self.dec1, y, s1)
        y = self._merge(self.dec0, y, s0)
        return self.fuse[3][0](self._merge(self.fuse[:3], y, self.detail(x)))

    def tail_rows(self, rows: torch.Tensor) -> torch.Tensor:
        """``(P, 2 detail_channels)`` rows of :meth:`trunk`'s output -> ``(P, s s 19)`` :meth:`folded_logits` rows.

        The layers after :meth:`trunk` and the head, each on the rows alone: in eval mode the rows of the
        positions' folded logits (to float rounding). In training mode the BatchNorm layers take their batch
        statistics over the rows, and update their running statistics from them, as they would over a map of them.
        """
        for layer in (*self.fuse[3][1:], self.head):
            if isinstance(layer, nn.BatchNorm2d):
                if layer.training:
                    layer.num_batches_tracked.add_(1)
                rows = F.batch_norm(
                    rows, layer.running_mean, layer.running_var, layer.weight, layer.bias,
                    layer.training, layer.momentum, layer.eps,
                )  # fmt: skip
            elif isinstance(layer, nn.Conv2d):  # the 1x1 convolutions
                rows = F.linear(rows, layer.weight.flatten(1), layer.bias)
            else:  # ReLU, or a fused net's Identity
                rows = layer(rows)
        return rows


def to_input(rgb: np.ndarray, config: SegmenterConfig) -> np.ndarray:
    """(H, W, 3) uint8 RGB -> (3, height, width) float32 in [0, 1] at the model's input size."""
    if rgb.shape[:2] != (config.height, config.width):
        rgb = cv2.resize(rgb, (config.width, config.height), interpolation=cv2.INTER_AREA)
    return np.ascontiguousarray(rgb.transpose(2, 0, 1), dtype=np.float32) / np.float32(255.0)


def predict_train_ids(model: SegNet, rgb: np.ndarray, out_hw: tuple[int, int] | None = None) -> np.ndarray:
    """Segment one frame: ``(H, W, 3)`` uint8 RGB -> ``out_hw`` (default ``(H, W)``) uint8 trainIds 0..18.

    The logits (at the model's input size; with :attr:`SegmenterConfig.flip_average`, the mean of the
    frame's and its mirror image's, in one batch of two) are resized bilinearly to ``out_hw``, when that
    differs, before the argmax. Fastest with the fused net that :func:`~s3g.segmenter_files.load_segnet` returns
    (:meth:`SegNet.fused`); :func:`predict_batch` runs several frames as one batch.

    When the logits need no resize, the mirror image's logits are mirrored back and averaged at the
    fold's resolution (the block column reversed with the pixel column inside each block, exact when
    the input's width is a multiple of the fold) and the argmax taken per pixel there; the trainIds,
    not the logits, are unfolded.
    """
    return predict_batch(model, [rgb], out_hw)[0]


def predict_batch(model: SegNet, rgbs, out_hw: tuple[int, int] | None = None) -> np.ndarray:
    """:func:`predict_train_ids` of each of ``rgbs`` (same-size ``(H, W, 3)`` uint8 RGB), run as one batch.

    Returns ``(N, *out_hw)`` uint8. Each frame's trainIds are those of :func:`predict_train_ids` up to float
    rounding (on this project's 2-core hosts they were the same bytes); batch sizes worth running are
    :data:`~s3g.segment_eval.PREDICT_BATCH`'s.

    Raises:
        ValueError: no frames, a frame that is not uint8 RGB, or frames of different sizes.
    """
    rgbs = [np.asarray(r) for r in rgbs]
    if not rgbs:
        raise ValueError("predict_batch: no frames")
    for r in rgbs:
        if r.ndim != 3 or r.shape[2] != 3 or r.dtype != np.uint8:
            raise ValueError(f"predict_train_ids: expected (H, W, 3) uint8 RGB, got {r.dtype} {r.shape}")
        if r.shape != rgbs[0].shape:
            raise ValueError(f"predict_batch: frames of different sizes, {rgbs[0].shape} and {r.shape}")
    out_hw = tuple(rgbs[0].shape[:2]) if out_hw is None else tuple(int(v) for v in out_hw)
    cfg = model.config
    s, (h, w), n = cfg.space_to_depth, (cfg.height, cfg.width), len(rgbs)
    x = torch.from_numpy(np.stack([to_input(r, cfg) for r in rgbs]))
    flip = cfg.flip_average
    with torch.inference_mode():
        y = model.folded_logits(torch.cat([x, x.flip(-1)]) if flip else x)
        b, _, fh, fw = y.shape
        z = y.permute(0, 2, 3, 1).reshape(b, fh, fw, s, s, -1)  # (B, y, x, i, j, k): a view of channels-last
        if out_hw == (h, w) and w % s == 0:
            z = (z[:n] + z[n:].flip(2, 4)) * 0.5 if flip else z
            ids = z.argmax(-1).to(torch.uint8)  # (N, y, x, i, j)
            return ids.permute(0, 1, 3, 2, 4).reshape(n, fh * s, fw * s)[:, :h, :w].contiguous().numpy()
        full = z.permute(0, 1, 3, 2, 4, 5).reshape(b, fh * s, fw * s, -1)[:, :h, :w]
        logits = ((full[:n] + full[n:].flip(2)) * 0.5 if flip else full).contiguous().numpy()
    # cv2's bilinear resize of channels-last logits is torch's (align_corners=False), several times faster; torch's
    # argmax over the contiguous last axis runs on the torch threads (numpy's on one).
    if logits.shape[1:3] != out_hw:
        logits = np.stack([cv2.resize(v, (out_hw[1], out_hw[0]), interpolation=cv2.INTER_LINEAR) for v in logits])
    return torch.from_numpy(logits.reshape(n, *out_hw, -1)).argmax(-1).to(torch.uint8).numpy()
