"""The docstrings' examples run: every module's doctests pass, so an example cannot go stale."""

import doctest
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("worlds", "render", "s3g", "experiments", "common")


def _modules(package: str) -> list[str]:
    return [
        ".".join(f.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        for f in sorted((ROOT / package).rglob("*.py"))
    ]


@pytest.mark.parametrize("package", PACKAGES)
def test_docstring_examples_pass(package):
    if not (ROOT / package).is_dir():
        pytest.skip(f"no {package}/ in this tree")
    failed, tried = {}, 0
    for name in _modules(package):
        result = doctest.testmod(
            importlib.import_module(name), optionflags=doctest.ELLIPSIS, verbose=False, report=False
        )
        tried += result.attempted
        if result.failed:
            failed[name] = result.failed
    assert not failed, f"failing doctest examples (run pytest --doctest-modules on them): {failed}"
    assert tried > 0, f"no examples found in {package}: the module collection broke"
