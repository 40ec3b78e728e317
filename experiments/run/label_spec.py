"""The ``labels`` value of an experiment config: ``gt``, ``learned``, ``segnoise:<severity>`` or ``user:<spec>``.

Parsing only (the config validates with it); :mod:`experiments.run.labels` builds the label folders.

Example:
    >>> parse_labels("segnoise:mild")
    LabelSource(kind='segnoise', severity=0.25, spec=None)
    >>> parse_labels("gt").name, parse_labels("user:pkg.mod:seg").spec
    ('gt', 'pkg.mod:seg')
"""

from __future__ import annotations

from dataclasses import dataclass

from experiments.run.config_types import ConfigError

__all__ = ["LABEL_KINDS", "LabelSource", "parse_labels"]

LABEL_KINDS = ("gt", "learned", "segnoise", "user")


@dataclass(frozen=True)
class LabelSource:
    """One parsed ``labels`` value.

    Attributes:
        kind: ``gt``, ``learned``, ``segnoise`` or ``user``.
        severity: the segnoise severity in [0, 1] (``segnoise`` only).
        spec: the user segmenter, a file or ``module:function`` (``user`` only).
    """

    kind: str
    severity: float | None = None
    spec: str | None = None

    @property
    def name(self) -> str:
        """The canonical ``labels`` text (``"segnoise:0.25"`` for ``"segnoise:mild"``)."""
        if self.kind == "segnoise":
            return f"segnoise:{self.severity:g}"
        return f"user:{self.spec}" if self.kind == "user" else self.kind


def parse_labels(text: str) -> LabelSource:
    """Parse ``gt``, ``learned``, ``segnoise:<severity>`` or ``user:<file or module:function>``.

    Raises:
        ConfigError: anything else, naming the field and the value.
    """
    from experiments.stress.segnoise import PRESETS

    def bad(why: str) -> ConfigError:
        return ConfigError(f"labels = {text!r}: {why}")

    if not isinstance(text, str):
        raise bad("expected a string")
    kind, sep, arg = text.partition(":")
    if kind in ("gt", "learned"):
        if sep:
            raise bad(f"{kind!r} takes no argument")
        return LabelSource(kind)
    if kind == "segnoise":
        if arg in PRESETS:
            return LabelSource(kind, severity=PRESETS[arg])
        try:
            sev = float(arg)
        except ValueError:
            raise bad(f"expected segnoise:<severity>, a number in [0, 1] or one of {list(PRESETS)}") from None
        if not 0.0 <= sev <= 1.0:
            raise bad("the segnoise severity must be in [0, 1]")
        return LabelSource(kind, severity=sev)
    if kind == "user":
        if not arg.strip():
            raise bad("expected user:<TorchScript file> or user:<module:function>")
        return LabelSource(kind, spec=arg)
    raise bad("unknown label source; expected one of gt, learned, segnoise:<severity>, user:<segmenter>")
