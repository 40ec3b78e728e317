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
import sys

__all__ = ["main", "build_parser"]

# Order shown in --help; a module that is not there (yet) is skipped.
_COMMANDS = ("graph", "world", "render", "train", "classify", "demo", "nclt", "stress", "export", "video")


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The ``s3g`` parser. Given ``argv`` naming a command, only that command's module is
    imported: several pull in torch, which costs seconds, and ``s3g graph`` needs none of it."""
    parser = argparse.ArgumentParser(
        prog="s3g",
        description="Self-localization from sequential semantic scene graphs: synthetic testbed.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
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
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("s3g: interrupted", file=sys.stderr)
        return 130
    except (ValueError, OSError) as exc:
        return _error(args.command, exc)
    except RuntimeError as exc:
        # Imported here: both modules cost start-up time, and `s3g graph` needs neither.
        from concurrent.futures.process import BrokenProcessPool

        from experiments.executors import WorkerLostError

        if isinstance(exc, BrokenProcessPool):  # a pool outside the executors
            return _error(args.command, f"a worker process died ({exc})")
        if isinstance(exc, WorkerLostError):
            return _error(args.command, exc)
        raise


def _error(command: str, exc: BaseException | str) -> int:
    """Print the first line of ``exc`` as ``s3g COMMAND: error: ...``; the exit code (2)."""
    msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    print(f"s3g {command}: error: {msg}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
