"""The examples in the synthesis package's docstrings run and give what they show."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "planar2t.synthesis",
    "planar2t.synthesis.screw",
    "planar2t.synthesis.motion",
    "planar2t.synthesis.joints",
    "planar2t.synthesis.limbs",
    "planar2t.synthesis.enumeration",
    "planar2t.synthesis.drawing",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0
