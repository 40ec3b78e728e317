"""``python -m experiments.cli``: the ``s3g`` command."""

import sys

from experiments.cli.app import main

__all__: list[str] = []

if __name__ == "__main__":
    sys.exit(main())
