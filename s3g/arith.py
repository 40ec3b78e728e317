"""A small integer arithmetic coder with adaptive frequency models.

32-bit low/high state with underflow (pending-bit) handling, after Witten, Neal
and Cleary (1987). Encoder and decoder share one :class:`Model` interface, so the
code that walks a data structure can be written once and run either way (see
:class:`Coder`). Pure Python: meant for descriptors of a few hundred symbols.
"""

from __future__ import annotations

import math

from s3g.errors import CodecError

__all__ = ["Model", "Encoder", "Decoder"]

_BITS = 32
_FULL = 1 << _BITS
_HALF = _FULL >> 1
_QUARTER = _FULL >> 2
_MASK = _FULL - 1
MAX_TOTAL = 1 << 16  # keeps every symbol's interval non-empty (total < QUARTER)


class Model:
    """Adaptive frequency table over symbols ``0..K-1``.

    Args:
        counts: K positive initial counts (the prior).
        increment: added to a symbol's count after it is coded; 0 gives a static model.
    """

    def __init__(self, counts: list[int], increment: int = 0) -> None:
        if not counts or min(counts) < 1:
            raise ValueError(f"Model: counts must be positive, got {counts}")
        self.counts = [int(c) for c in counts]
        self.increment = int(increment)
        self._rescale()

    def _rescale(self) -> None:
        while sum(self.counts) > MAX_TOTAL:
            self.counts = [max(1, c // 2) for c in self.counts]

    def cost(self, sym: int) -> float:
        """Ideal code length of ``sym`` now, in bits."""
        return -math.log2(self.counts[sym] / sum(self.counts))

    def update(self, sym: int) -> None:
        if self.increment:
            self.counts[sym] += self.increment
            self._rescale()

    def interval(self, sym: int) -> tuple[int, int, int]:
        lo = sum(self.counts[:sym])
        return lo, lo + self.counts[sym], sum(self.counts)


class Encoder:
    """Arithmetic encoder; :meth:`finish` returns the bytes."""

    def __init__(self) -> None:
        self.low, self.high, self.pending = 0, _MASK, 0
        self.bits: list[int] = []

    def _emit(self, bit: int) -> None:
        self.bits.append(bit)
        self.bits.extend([1 - bit] * self.pending)
        self.pending = 0

    def code(self, model: Model, sym: int) -> int:
        """Encode ``sym`` with ``model`` (then adapt it); returns ``sym``."""
        lo, hi, total = model.interval(sym)
        span = self.high - self.low + 1
        self.high = self.low + hi * span // total - 1
        self.low = self.low + lo * span // total
        while True:
            if self.high < _HALF:
                self._emit(0)
            elif self.low >= _HALF:
                self._emit(1)
                self.low -= _HALF
                self.high -= _HALF
            elif self.low >= _QUARTER and self.high < _HALF + _QUARTER:
                self.pending += 1
                self.low -= _QUARTER
                self.high -= _QUARTER
            else:
                break
            self.low <<= 1
            self.high = (self.high << 1) | 1
        model.update(sym)
        return sym

    def finish(self) -> bytes:
        self.pending += 1
        self._emit(0 if self.low < _QUARTER else 1)
        bits = self.bits + [0] * (-len(self.bits) % 8)
        return bytes(int("".join(map(str, bits[k : k + 8])), 2) for k in range(0, len(bits), 8))


class Decoder:
    """Arithmetic decoder over ``data``; bits past the end read as 0."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0
        self.low, self.high, self.value = 0, _MASK, 0
        for _ in range(_BITS):
            self.value = (self.value << 1) | self._bit()

    def _bit(self) -> int:
        k = self.pos
        self.pos += 1
        if k >= 8 * len(self.data):
            # A valid stream is read at most 32 look-ahead bits past its end.
            if k >= 8 * len(self.data) + _BITS + 8:
                raise CodecError("corrupt descriptor: arithmetic-coded stream overrun")
            return 0
        return (self.data[k >> 3] >> (7 - (k & 7))) & 1

    @property
    def bits_read(self) -> int:
        """Bits consumed so far, including the 32 look-ahead bits."""
        return self.pos

    def code(self, model: Model, sym: int | None = None) -> int:
        """Decode one symbol with ``model`` (then adapt it); ``sym`` is ignored."""
        del sym
        span = self.high - self.low + 1
        offset = self.value - self.low
        total = sum(model.counts)
        target = ((offset + 1) * total - 1) // span
        if not 0 <= target < total:
            raise CodecError("corrupt descriptor: arithmetic-coded stream is out of range")
        s, cum = 0, 0
        while cum + model.counts[s] <= target:
            cum += model.counts[s]
            s += 1
        lo, hi = cum, cum + model.counts[s]
        self.high = self.low + hi * span // total - 1
        self.low = self.low + lo * span // total
        while True:
            if self.high < _HALF:
                pass
            elif self.low >= _HALF:
                self.low -= _HALF
                self.high -= _HALF
                self.value -= _HALF
            elif self.low >= _QUARTER and self.high < _HALF + _QUARTER:
                self.low -= _QUARTER
                self.high -= _QUARTER
                self.value -= _QUARTER
            else:
                break
            self.low <<= 1
            self.high = (self.high << 1) | 1
            self.value = (self.value << 1) | self._bit()
        model.update(s)
        return s
