"""Segmenter model folders: ``model.pt`` + ``config.json``, written atomically, refused with one line when bad.

A model folder holds ``model.pt`` (``torch.save`` of the state dict, loaded with
``weights_only=True``, strict keys, NaN refused) and ``config.json`` (architecture,
SHA-256 of ``model.pt``, versions, and the training record). Both are written
atomically; :func:`load_segnet` refuses a corrupt or foreign folder, or one of an
older format (:data:`SEGMENTER_FORMAT`), with one :class:`~s3g.errors.ModelError` line.
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

import numpy as np
import torch

from common.files import atomic_write_bytes, atomic_write_json
from s3g.errors import ModelError
from s3g.file_checks import loads_finite, reject_non_finite, reject_unknown
from s3g.segmenter import SegmenterConfig, SegNet

__all__ = ["SEGMENTER_FORMAT", "EXTRA_KEYS", "save_segnet", "load_segnet"]

#: Format of a model folder: 2 added the full-resolution detail branch; 3 aligned the decoder's upsampling with
#: the strided convolutions' grid (:meth:`s3g.segmenter.SegNet._up`). Older folders are refused.
SEGMENTER_FORMAT = 3
WEIGHTS_NAME, CONFIG_NAME = "model.pt", "config.json"
_CONFIG_KEYS = frozenset({"format", "method", "model", "weights_file", "weights_sha256", "versions"})
#: Keys of the training record that :func:`save_segnet` accepts beside the config.
EXTRA_KEYS = frozenset({"seed", "train", "hyperparameters", "history", "result"})


def save_segnet(out_dir: str | Path, model: SegNet, extra: dict | None = None) -> Path:
    """Write a model folder (``model.pt`` + ``config.json``) into ``out_dir``, atomically; returns it.

    Args:
        out_dir: the folder (created).
        model: the trained net.
        extra: the JSON-ready training record (keys in :data:`EXTRA_KEYS`).
    """
    if model.is_fused:
        raise ValueError("save_segnet: a fused inference copy (SegNet.fused) has no BatchNorm; save the trained net")
    unknown = sorted(set(extra or {}) - EXTRA_KEYS)
    if unknown:
        raise ValueError(f"save_segnet: extra: {unknown[0]}: unknown key (expected one of {sorted(EXTRA_KEYS)})")
    buf = io.BytesIO()
    torch.save(model.state_dict(), buf)
    data = buf.getvalue()
    cfg = {
        "format": SEGMENTER_FORMAT,
        "method": "segnet",
        "model": model.config.to_dict(),
        "weights_file": WEIGHTS_NAME,
        "weights_sha256": hashlib.sha256(data).hexdigest(),
        "versions": {"torch": torch.__version__, "numpy": np.__version__},
        **(extra or {}),
    }
    out = Path(out_dir)
    atomic_write_bytes(out / WEIGHTS_NAME, data)
    atomic_write_json(out / CONFIG_NAME, cfg)
    return out


def load_segnet(model_dir: str | Path, *, fused: bool = True) -> tuple[SegNet, dict]:
    """Load a folder written by :func:`save_segnet`: ``(model in eval mode, config dict)``.

    ``fused``: return the inference copy (:meth:`SegNet.fused`); ``False``: the net as trained, with its
    BatchNorm layers (to train further or save again).

    Raises:
        ModelError: missing files, unreadable JSON or weights, unknown fields, a format
            or checksum mismatch, NaN weights, or weights that do not fit the config.
    """
    d = Path(model_dir)
    cfg_path = d / CONFIG_NAME
    if not cfg_path.is_file():
        raise ModelError(f"{cfg_path}: segmenter model file not found")
    try:
        cfg = loads_finite(cfg_path.read_text())
        if not isinstance(cfg, dict) or not isinstance(cfg.get("model"), dict):
            raise TypeError("expected an object with a 'model' object")
    except (json.JSONDecodeError, UnicodeDecodeError, TypeError, ValueError) as exc:
        raise ModelError(f"{cfg_path}: invalid segmenter config ({type(exc).__name__}: {exc})") from None
    reject_unknown(cfg, _CONFIG_KEYS | EXTRA_KEYS, cfg_path)
    reject_unknown(cfg["model"], SegmenterConfig.__dataclass_fields__, cfg_path, "model.")
    if cfg.get("format") != SEGMENTER_FORMAT or cfg.get("method") != "segnet":
        raise ModelError(
            f"{cfg_path}: format {cfg.get('format')!r} method {cfg.get('method')!r}; "
            f"expected {SEGMENTER_FORMAT}, segnet (an older segmenter format, train it again; "
            "or a place-classifier model?)"
        )
    try:
        mc = SegmenterConfig(**cfg["model"])
    except (TypeError, ValueError) as exc:
        raise ModelError(f"{cfg_path}: invalid segmenter config ({type(exc).__name__}: {exc})") from None
    w_path = d / WEIGHTS_NAME
    if not w_path.is_file():
        raise ModelError(f"{w_path}: segmenter model file not found")
    data = w_path.read_bytes()
    if hashlib.sha256(data).hexdigest() != cfg.get("weights_sha256"):
        raise ModelError(f"{w_path}: checksum does not match {cfg_path} (corrupt or from another model)")
    try:
        state = torch.load(io.BytesIO(data), weights_only=True)
    except Exception as exc:  # torch raises many types for corrupt pickles/zips
        raise ModelError(f"{w_path}: unreadable weights ({type(exc).__name__}: {str(exc)[:120]})") from None
    if not isinstance(state, dict):
        raise ModelError(f"{w_path}: expected a state dict, got {type(state).__name__}")
    reject_non_finite(state, w_path, what="; the model is corrupt, train it again")
    with torch.random.fork_rng():  # the init is overwritten; keep the caller's RNG untouched
        model = SegNet(mc)
    try:
        model.load_state_dict(state, strict=True)
    except (RuntimeError, TypeError, AttributeError) as exc:
        msg = str(exc).replace("\n", " ")[:200]
        raise ModelError(f"{w_path}: weights do not match config {cfg_path} ({msg})") from None
    return (model.fused() if fused else model.eval()), cfg
