"""The Example sections of the common modules run."""

import doctest
import importlib

import pytest

MODULES = ["common.files", "common.png", "common.seeds", "common.source_hash", "common.trainids"]


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    res = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert res.failed == 0 and res.attempted > 0
