"""The examples in the package's docstrings (and in the extension's stub) run and give what they show."""

from __future__ import annotations

import ast
import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest

import planar2t

MODULES = sorted(m.name for m in pkgutil.walk_packages(planar2t.__path__, "planar2t."))
STUB = Path(planar2t.__file__).parent / "_core.pyi"


@pytest.mark.parametrize("name", ["planar2t", *MODULES])
def test_docstring_examples(name: str) -> None:
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0


def test_stub_examples() -> None:
    # The stub is never imported; its docstrings are what pdoc shows for the extension's names.
    tree = ast.parse(STUB.read_text(encoding="utf-8"))
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner()
    ran = 0
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef | ast.FunctionDef) and (doc := ast.get_docstring(node)):
            test = parser.get_doctest(doc, {"planar2t": planar2t}, node.name, str(STUB),
                                      node.lineno)
            runner.run(test)
            ran += len(test.examples)
    assert runner.failures == 0
    assert ran > 0
