"""Context models of the version-6 scene-graph codec (see :mod:`s3g.codec`).

Version 6 codes a descriptor exactly as version 4 does (:func:`s3g.codec_context_v4.walk`:
the same symbols, contexts and table shapes), but with one of several *prior sets*,
fitted on different kinds of imagery, and the index of the set first in the payload:

- set 0 ``"campus"``: version 4's tables (:mod:`s3g.codec_priors_v4`: default-camera
  renders of campus worlds and procedural street scenes);
- set 1 ``"street"`` (:mod:`s3g.codec_priors_v6_street`) and set 2 ``"street-low"``
  (:mod:`s3g.codec_priors_v6_street_low`): tables fitted on renders of the car-forward
  rig at the Cityscapes aspect and field of view, at the rig's height (level) and at
  Cityscapes' lower, slightly pitched-down mounting (the horizon, hence the bearings,
  moves with the camera). Both are written by ``benchmarks/fit_codec_priors.py
  --version 6``, which names the data.

The encoder codes the descriptor with every set and keeps the cheapest (ties go to the
lower index); the index is coded with the fixed probabilities ``SET_WEIGHTS`` (1 bit for
set 0, the default camera's, 2 bits for either street set), counted in the ``count`` part.
"""

from __future__ import annotations

import numpy as np

from s3g import codec_context_v4 as _v4
from s3g import codec_priors_v4, codec_priors_v6_street, codec_priors_v6_street_low
from s3g.arith import Model
from s3g.codec_context import ContextModels as _Models
from s3g.codec_context import smoothed_counts

__all__ = ["TABLES", "SETS", "SET_WEIGHTS", "ContextModels", "prior_counts", "walk"]

#: Same tables as version 4.
TABLES = _v4.TABLES
#: Prior set names, by index.
SETS: tuple[str, ...] = ("campus", "street", "street-low")
#: Fixed weights of the set index: set 0 half the mass, the street sets a quarter each.
SET_WEIGHTS = (2, 1, 1)
_COUNTS = (codec_priors_v4.COUNTS, codec_priors_v6_street.COUNTS, codec_priors_v6_street_low.COUNTS)


def prior_counts(prior_set: int, name: str) -> np.ndarray:
    """(*context, K) int initial counts of table ``name`` in set ``prior_set`` (version-2 smoothing)."""
    shape, k, backoff = TABLES[name]
    counts = _COUNTS[prior_set].get(name, np.zeros(int(np.prod(shape)) * k, dtype=np.int64))
    return smoothed_counts(counts, shape, k, backoff)


class _LazyPriors(dict):
    """Table name -> :func:`prior_counts` of one set, computed on first use."""

    def __init__(self, prior_set: int) -> None:
        super().__init__()
        self.prior_set = prior_set

    def __missing__(self, name: str) -> np.ndarray:
        self[name] = prior_counts(self.prior_set, name)
        return self[name]


_PRIORS = tuple(_LazyPriors(s) for s in range(len(SETS)))


class ContextModels(_Models):
    """Fresh adaptive models for one descriptor with the priors of set ``prior_set``."""

    def __init__(self, prior_set: int) -> None:
        super().__init__(_PRIORS[prior_set])


def walk(coder, strict: bool, d, tally: dict | None, prior_set: int | None = None) -> tuple[list, list, list]:
    """Code the prior set index, then descriptor ``d`` with that set (decode when ``d`` is None).

    ``prior_set`` is the set to encode with (ignored when decoding). Returns (codes, edges, attrs).

    Raises:
        CodecError, NotStrict: see :func:`s3g.codec_context_v4.walk`.
    """
    model = Model(list(SET_WEIGHTS))
    sym = None if d is None else int(prior_set or 0)
    if tally is not None:
        tally["count"] += model.cost(sym)
    s = coder.code(model, sym)  # a model over the sets: any stream decodes to a valid index
    return _v4.walk(coder, ContextModels(s), strict, d, tally)
