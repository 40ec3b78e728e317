"""The ``s3g`` command line: one argparse program with a subcommand per job.

Each subcommand lives in its own module ``experiments/cli/<name>.py`` exposing
``add_parser(subparsers)``; the parser it adds sets ``func(args) -> int``.
Bad input (any ``ValueError`` or ``OSError`` raised by the packages) and lost
worker processes (:class:`experiments.executors.WorkerLostError`, or a pool's
``BrokenProcessPool``) become one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import shutil
import sys
from pathlib import Path

from common.malloc import keep_freed_memory

__all__ = ["main", "build_parser", "HelpFormatter"]

# Order shown in --help; a module that is not there (yet) is skipped.
_COMMANDS = (
    "graph",
    "world",
    "render",
    "rigs",
    "train",
    "classify",
    "demo",
    "nclt",
    "stress",
    "export",
    "video",
    "map",
    "segment",
)


class HelpFormatter(argparse.HelpFormatter):
    """Plain-text help: RST literals (double or single backticks) lose their backticks, and every
    option that has a default and does not state one gets ``(default: X)``."""

    def _plain(self, text: str) -> str:
        return re.sub(r"``?([^`]+)``?", r"\1", text)

    def _format_text(self, text: str) -> str:
        return super()._format_text(self._plain(text))

    def _expand_help(self, action: argparse.Action) -> str:
        return self._plain(super()._expand_help(action))

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        flag = isinstance(action, (argparse._StoreConstAction, argparse._StoreTrueAction, argparse._StoreFalseAction))
        if "default" in text or flag or action.default in (None, argparse.SUPPRESS) or not action.option_strings:
            return text
        return text + " (default: %(default)s)"


class _RawHelpFormatter(HelpFormatter, argparse.RawDescriptionHelpFormatter):
    """:class:`HelpFormatter` keeping the description's line breaks (a module docstring)."""


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("s3g-testbed")
    except PackageNotFoundError:
        return "unknown (not installed)"


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The ``s3g`` parser. Given ``argv`` naming a command, only that command's module is
    imported: several pull in torch, which costs seconds, and ``s3g graph`` needs none of it."""
    parser = argparse.ArgumentParser(
        prog="s3g",
        description="Self-localization from sequential semantic scene graphs: synthetic testbed.",
        formatter_class=HelpFormatter,
    )
    parser.add_argument(
        "--verbose",
        action="store_true",
        help="let third-party start-up output through (pybullet's banner); same as S3G_VERBOSE=1",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    parser.add_argument("--quiet", dest="quiet_all", action="store_true", help="no progress bars in any command")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_SubParser)
    sub.required = True
    first = next((a for a in (argv or []) if not a.startswith("-")), None)
    names = (first,) if first in _COMMANDS else _COMMANDS
    for name in names:
        try:
            mod = importlib.import_module(f"experiments.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"experiments.cli.{name}":
                raise
            continue
        mod.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    if argv is None:
        argv = sys.argv[1:]
    keep_freed_memory()  # before the first large allocation and before any worker starts
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    if args.verbose:
        os.environ["S3G_VERBOSE"] = "1"  # read by render.bullet, here and in spawned workers
    if args.quiet_all:
        from common.progress import set_quiet

        set_quiet(True)
    created = _Outputs(getattr(args, "out", None))
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("s3g: interrupted", file=sys.stderr)
        return 130
    except (ValueError, OSError) as exc:
        created.remove()
        return _error(args.command, exc)
    except RuntimeError as exc:
        # Imported here: both modules cost start-up time, and `s3g graph` needs neither.
        from concurrent.futures.process import BrokenProcessPool

        from experiments.executors import WorkerLostError

        created.remove()
        if isinstance(exc, BrokenProcessPool):  # a pool outside the executors
            return _error(args.command, f"a worker process died ({exc})")
        if isinstance(exc, WorkerLostError):
            return _error(args.command, exc)
        raise


class _Outputs:
    """What ``--out`` held before the command ran, so that a failed command removes only what it made.

    A folder that did not exist is removed whole; in one that did, only the top-level entries the
    command added go (an earlier dataset, being resumed, keeps its frames).
    """

    def __init__(self, out) -> None:
        self.out = Path(out) if out is not None else None
        self.existed = self.out is not None and (self.out.exists() or self.out.is_symlink())
        self.before = set(os.listdir(self.out)) if self.existed and self.out.is_dir() else set()

    def remove(self) -> None:
        if self.out is None:
            return
        if not self.existed:
            paths = [self.out] if self.out.exists() else []
        elif self.out.is_dir() and not self.out.is_symlink():
            paths = [self.out / n for n in set(os.listdir(self.out)) - self.before]
        else:
            paths = []
        for p in paths:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
            else:
                p.unlink(missing_ok=True)


class _SubParser(argparse.ArgumentParser):
    """Subcommand parsers (and theirs) share the plain-text formatter."""

    def __init__(self, *args, **kwargs):
        fmt = kwargs.get("formatter_class", HelpFormatter)
        kwargs["formatter_class"] = _RawHelpFormatter if issubclass(fmt, argparse.RawDescriptionHelpFormatter) else fmt
        if fmt is argparse.HelpFormatter:
            kwargs["formatter_class"] = HelpFormatter
        super().__init__(*args, **kwargs)

    def add_subparsers(self, **kwargs):
        kwargs.setdefault("parser_class", _SubParser)
        return super().add_subparsers(**kwargs)


def _error(command: str, exc: BaseException | str) -> int:
    """Print the first line of ``exc`` as ``s3g COMMAND: error: ...``; the exit code (2)."""
    msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    print(f"s3g {command}: error: {msg}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
