"""The ``s3g`` command line: :mod:`experiments.cli.app` holds the program, one module per subcommand.

Importing this package loads only argparse; each subcommand's module (and what it pulls
in, torch for several) is imported when that command runs.
"""

from experiments.cli.app import build_parser, main

__all__ = ["main", "build_parser"]
