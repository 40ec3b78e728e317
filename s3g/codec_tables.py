"""The text forms of the codecs' fitted count tables, read by the generated ``s3g/codec_priors*.py`` modules.

Two forms, both lossless for non-negative integers:

- :func:`parse_counts`: words ``name:`` then counts, ``+k`` for k zero counts (versions 2 and 4);
- :func:`pack_counts` / :func:`unpack_counts`: base85 of zlib of LEB128 varints: for each
  nonzero count, the zeros before it and the count; then the trailing zeros (version 6's
  street sets, which would not fit the module size limit as words).

``benchmarks/fit_codec_priors.py`` writes them; changing how either reads changes the
byte format of the codec versions whose priors use it.

Example:
    >>> parse_counts("a: 1 +3 2 b: +2")
    {'a': [1, 0, 0, 0, 2], 'b': [0, 0]}
    >>> unpack_counts(pack_counts([0, 0, 300, 1, 0])) == [0, 0, 300, 1, 0]
    True
"""

from __future__ import annotations

import base64
import zlib

__all__ = ["parse_counts", "pack_counts", "unpack_counts"]


def parse_counts(text: str) -> dict[str, list[int]]:
    """Words ``name:`` (a new table), ``+k`` (k zeros) and counts -> table name -> flat counts."""
    out: dict[str, list[int]] = {}
    name = ""
    for word in text.split():
        if word.endswith(":"):
            name = word[:-1]
            out[name] = []
        elif word.startswith("+"):
            out[name].extend([0] * int(word[1:]))
        else:
            out[name].append(int(word))
    return out


def pack_counts(values: list[int]) -> str:
    """Non-negative counts -> the packed text :func:`unpack_counts` reads."""
    words, zeros = [], 0
    for v in values:
        if v:
            words += [zeros, v]
            zeros = 0
        else:
            zeros += 1
    out = bytearray()
    for v in [*words, zeros]:
        while True:
            out.append((v & 0x7F) | (0x80 if v > 0x7F else 0))
            v >>= 7
            if not v:
                break
    return base64.b85encode(zlib.compress(bytes(out), 9)).decode()


def unpack_counts(text: str) -> list[int]:
    """The packed text of :func:`pack_counts` -> the counts."""
    words, x, shift = [], 0, 0
    for byte in zlib.decompress(base64.b85decode(text)):
        x |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            words.append(x)
            x = shift = 0
    out: list[int] = []
    for k in range(0, len(words) - 1, 2):
        out += [0] * words[k] + [words[k + 1]]
    return out + [0] * words[-1]
