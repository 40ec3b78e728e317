"""The Example sections of the worlds modules run."""

import doctest
import importlib

import pytest

MODULES = [
    "worlds",
    "worlds.classes",
    "worlds.config",
    "worlds.occluders",
    "worlds.seeding",
    "worlds.sessions",
    "worlds.textures",
    "worlds.world",
]


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    res = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert res.failed == 0 and res.attempted > 0
