"""CLI polish: --version, plain help text with defaults, --quiet, sparse bars off a terminal."""

from __future__ import annotations

import argparse
import io

import pytest

from common.progress import LOG_INTERVAL_S, progress_bar, set_quiet
from experiments.cli import main
from experiments.cli.app import build_parser


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and capsys.readouterr().out.startswith("s3g ")


def _parsers(parser, name="s3g"):
    yield name, parser
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for n, sp in a.choices.items():
                yield from _parsers(sp, f"{name} {n}")


def test_every_option_has_help_with_default_and_no_backticks():
    for name, parser in _parsers(build_parser()):
        text = parser.format_help()
        assert "`" not in text, name
        for a in parser._actions:
            if a.option_strings and a.dest != "help" and not isinstance(a, argparse._VersionAction):
                assert a.help, f"{name} {a.option_strings}: no help text"
    help_train = dict(_parsers(build_parser()))["s3g train"].format_help()
    assert "Adam learning rate (default: 0.005)" in " ".join(help_train.split())


def test_quiet_and_sparse_bars():
    buf = io.StringIO()  # not a terminal
    bar = progress_bar(range(3), file=buf, desc="x")
    assert bar.mininterval == LOG_INTERVAL_S
    list(bar)
    assert "3/3" in buf.getvalue()
    set_quiet(True)
    try:
        buf = io.StringIO()
        list(progress_bar(range(3), file=buf))
        assert buf.getvalue() == ""
    finally:
        set_quiet(False)
