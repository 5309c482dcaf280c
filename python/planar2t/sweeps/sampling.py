"""The designs of a sweep: a full grid or a Latin hypercube of parameter values, completed by
the constraints and the base design into one (n,) column per parameter (mm).
"""

from __future__ import annotations

import ast
import itertools
import math
from collections.abc import Mapping, Sequence, Sized
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from .._core import Design
from .._files import shown
from ..results import Result
from .expressions import _evaluate, _parse_constraint
from .parameters import (
    PARAMETERS,
    _check_parameter,
    check_bounds,
    check_count,
    check_design_count,
    check_values,
)

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class DesignSamples(Result):
    """Sampled design parameters: one (n,) column per name of :data:`PARAMETERS` (mm). The
    other parameters (angle ranges, limb planes) come from ``base``; the slider strokes follow
    the lengths by the paper's rule (``Design(L1=…, …)``).

    Attributes
    ----------
    columns : dict of str to ndarray, shape (n,)
        The parameters of each design (mm).
    base : Design
        Where the angle ranges and limb planes come from.

    Examples
    --------
    >>> s = grid_designs({"L2": [100, 110]}, constraints={"L4": "L2"})
    >>> len(s), s.design(1).L4
    (2, 110.0)
    """

    columns: dict[str, FloatArray]
    base: Design = field(default_factory=Design.paper)

    def __len__(self) -> int:
        return len(self.columns["L1"])

    def row(self, k: int) -> dict[str, Any]:
        """The parameters of design ``k``: one row of the sweep's table, by parameter name.

        A mapping and not the :class:`Design` on purpose: a parameter set that breaks a rule of
        :class:`Design` has no Design (:meth:`design` gives None) but still has its row in the
        sweep's table, and the sweep keys its results and its resume file by these values.

        Parameters
        ----------
        k : int
            The design's index, 0 <= k < len(self).

        Returns
        -------
        dict of str to float
            ``{name: value}`` for every name of :data:`PARAMETERS` (mm): the keyword arguments
            of ``Design(...)``.

        Examples
        --------
        >>> grid_designs({"L2": [100, 110]}).row(1)["L2"]
        110.0
        """
        return {p: float(self.columns[p][k]) for p in PARAMETERS}

    def design(self, k: int) -> Design | None:
        """Design ``k``, or None when its parameters break a rule of :class:`Design`."""
        try:
            return Design(
                **self.row(k),
                theta1_range=self.base.theta1_range,
                theta2_range=self.base.theta2_range,
                limb_planes=self.base.limb_planes,
            )
        except ValueError:
            return None

    def designs(self) -> list[Design | None]:
        """Every design in order (None for an invalid parameter set)."""
        return [self.design(k) for k in range(len(self))]


def _complete(
    sampled: dict[str, FloatArray], base: Design | None, constraints: Mapping[str, str | float] | None
) -> DesignSamples:
    """Adds the constrained and the fixed parameters to the sampled columns."""
    b = base if base is not None else Design.paper()
    n = len(next(iter(sampled.values())))
    rules: dict[str, tuple[ast.expr | float, set[str]]] = {}
    exprs = {} if constraints is None else constraints
    if not isinstance(exprs, Mapping):
        raise ValueError(f"constraints = {shown(exprs)}: must be a mapping of parameter names")
    for target, expr in exprs.items():
        _check_parameter(target, "constraints")
        if target in sampled:
            raise ValueError(f"constraints: {target} is both sampled and constrained; give it one of the two")
        rules[target] = _parse_constraint(target, expr)
    cols = dict(sampled)
    for p in PARAMETERS:
        if p not in cols and p not in rules:
            cols[p] = np.full(n, float(getattr(b, p)))
    # Constraints may refer to one another: evaluate them in dependency order.
    todo = dict(rules)
    while todo:
        ready = [t for t, (_, names) in todo.items() if names <= cols.keys()]
        if not ready:
            raise ValueError(f"constraints: circular definition among {', '.join(sorted(todo))}")
        for t in ready:
            with np.errstate(all="ignore"):
                value = _evaluate(todo.pop(t)[0], cols)
            cols[t] = np.broadcast_to(np.asarray(value, dtype=np.float64), (n,)).copy()
            bad = np.flatnonzero(~np.isfinite(cols[t]))
            if bad.size:
                raise ValueError(
                    f"constraints[{t!r}] = {shown(exprs[t])} is {cols[t][bad[0]]} for design {bad[0]} "
                    "(a division by zero or an overflow)"
                )
    return DesignSamples({p: np.ascontiguousarray(cols[p], dtype=np.float64) for p in PARAMETERS}, b)


def grid_designs(
    values: Mapping[str, Sequence[float]],
    *,
    base: Design | None = None,
    constraints: Mapping[str, str | float] | None = None,
) -> DesignSamples:
    """Every combination of the given parameter values (mm), the last parameter varying fastest.

    Parameters
    ----------
    values : mapping of str to sequence of float
        The values of each swept parameter of :data:`PARAMETERS` (mm).
    base : Design, optional
        Where the parameters neither swept nor constrained come from; default the prototype.
    constraints : mapping of str to str or float, optional
        Parameters computed from others, as expressions over parameter names (+, −, ×, /,
        numbers), e.g. ``{"L4": "L2", "L5": "L3", "L6": "-L3"}``.

    Returns
    -------
    DesignSamples
        The designs, one row each (an invalid parameter set is a row that sweeps as NaN).

    Raises
    ------
    ValueError
        For an unknown parameter, a bad value or expression, or more than :data:`MAX_DESIGNS`.

    Examples
    --------
    >>> s = grid_designs({"L2": [100, 110], "L3": [20, 22.5]}, constraints={"L4": "L2"})
    >>> len(s), s.columns["L4"].tolist()
    (4, [100.0, 100.0, 110.0, 110.0])
    """
    if not values:
        raise ValueError("values is empty: name at least one parameter to sweep")
    if all(isinstance(vs, Sized) and not isinstance(vs, (str, bytes)) for vs in values.values()):
        # Counted before the values are converted, as the product is before it is made.
        check_design_count(math.prod(len(vs) for vs in values.values()), "values")
    axes = {name: check_values(name, vs, f"values[{shown(name)}]") for name, vs in values.items()}
    check_design_count(math.prod(len(vs) for vs in axes.values()), "values")
    rows = np.array(list(itertools.product(*axes.values())), dtype=np.float64)
    sampled = {name: rows[:, i].copy() for i, name in enumerate(axes)}
    return _complete(sampled, base, constraints)


def lhs_designs(
    bounds: Mapping[str, tuple[float, float]],
    n: int,
    *,
    seed: int = 0,
    base: Design | None = None,
    constraints: Mapping[str, str | float] | None = None,
) -> DesignSamples:
    """``n`` designs from a Latin hypercube over the given bounds: each parameter's range is cut
    into n equal strata and each stratum holds one design.

    Parameters
    ----------
    bounds : mapping of str to (float, float)
        The (low, high) of each swept parameter (mm).
    n : int
        The number of designs, at most :data:`MAX_DESIGNS`.
    seed : int, default 0
        The seed of ``np.random.default_rng``: the same seed gives the same designs.
    base, constraints
        As for :func:`grid_designs`.

    Returns
    -------
    DesignSamples
        The designs, one row each.

    Raises
    ------
    ValueError
        For an unknown parameter, bounds that are not low < high, or a bad ``n`` or ``seed``.

    Examples
    --------
    >>> s = lhs_designs({"L2": (90.0, 110.0)}, 4, seed=1)
    >>> len(s), s.columns["L2"].round(2).tolist()
    (4, [90.72, 99.74, 101.56, 107.12])
    """
    n = check_count("n", n, 1)
    check_design_count(n, "n")
    seed = check_count("seed", seed, 0)
    if not bounds:
        raise ValueError("bounds is empty: name at least one parameter to sweep")
    checked = {name: check_bounds(name, b, f"bounds[{shown(name)}]") for name, b in bounds.items()}
    rng = np.random.default_rng(seed)
    sampled: dict[str, FloatArray] = {}
    for name, (lo, hi) in checked.items():
        u = (rng.permutation(int(n)) + rng.random(int(n))) / int(n)
        sampled[name] = lo + u * (hi - lo)
    return _complete(sampled, base, constraints)
