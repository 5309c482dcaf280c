"""The constraint expressions of a sweep (``{"L4": "L2", "L6": "-L3"}``): parsing and evaluation.

An expression holds parameter names, numbers, + - * / and parentheses, nothing else; it is
parsed with :mod:`ast`, checked node by node, and evaluated on NumPy columns (one value per
design), never with ``eval``.
"""

from __future__ import annotations

import ast
import operator
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from .._files import shown
from .parameters import _check_parameter, _number

FloatArray = npt.NDArray[np.float64]

#: The longest constraint expression (characters); a longer one is a mistake, and a deep one
#: would exhaust the recursion of the parser and of the evaluation.
MAX_EXPRESSION = 500

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_UNARY: dict[type, Callable[[Any], Any]] = {ast.USub: operator.neg, ast.UAdd: operator.pos}


def _parse_constraint(target: str, expr: str | float) -> tuple[ast.expr | float, set[str]]:
    """An expression over parameter names, numbers, + − × / and parentheses, and its names."""
    if not isinstance(expr, str):
        return _number(f"constraints[{target!r}]", expr), set()
    if len(expr) > MAX_EXPRESSION:
        raise ValueError(f"constraints[{target!r}]: an expression of {len(expr)} characters; "
                         f"at most {MAX_EXPRESSION}")
    try:
        tree = ast.parse(expr, mode="eval").body
    except (SyntaxError, RecursionError, MemoryError):  # MemoryError: the parser's nesting limit
        raise ValueError(f"constraints[{target!r}] = {shown(expr)}: not an expression") from None
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            _check_parameter(node.id, f"constraints[{target!r}] = {expr!r}")
            names.add(node.id)
        elif isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise ValueError(f"constraints[{target!r}] = {expr!r}: {node.value!r} is not a number")
        elif not isinstance(node, (ast.BinOp, ast.UnaryOp, ast.Load, *_BINARY, *_UNARY)):
            raise ValueError(
                f"constraints[{target!r}] = {expr!r}: only parameter names, numbers, + - * / and "
                "parentheses are allowed"
            )
    return tree, names


def _evaluate(node: ast.expr | float, cols: Mapping[str, FloatArray]) -> Any:
    # NumPy scalars, so that 1/0 between constants is inf (refused after) as between columns.
    if isinstance(node, float):
        return np.float64(node)
    if isinstance(node, ast.Constant):
        return np.float64(node.value)  # type: ignore[arg-type]  # only numbers pass the parser
    if isinstance(node, ast.Name):
        return cols[node.id]
    if isinstance(node, ast.UnaryOp):
        return _UNARY[type(node.op)](_evaluate(node.operand, cols))
    assert isinstance(node, ast.BinOp)
    return _BINARY[type(node.op)](_evaluate(node.left, cols), _evaluate(node.right, cols))
