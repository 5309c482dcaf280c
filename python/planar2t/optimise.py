"""Dimensional optimisation per topology: NSGA-II (pymoo) over each mechanism's dimensions within
the prototype's footprint (the rail length is fixed), the paper's "optimal design is future
work" answered with Pareto fronts.

**Variables** (:func:`variables`): limb A's and limb B's rod lengths in [60, 140] mm, the bars'
half length in [10, 35] mm and, for a topology with slider guides, their inclination in
[30°, 80°]. Each candidate is the default dimensioning of :mod:`planar2t.family` with these
values and the topology's working branches (those of its default dimensioning).

**Objectives** (:data:`OBJECTIVES`): the singularity-free workspace area (mm², maximised; the
nodes of a 5 mm grid with singularity margin ≥ 0.1), its mean LCI and its worst GEC,
max(GEC Tx, GEC Ty) (both minimised). A candidate with fewer than :data:`MIN_POSES` such nodes
violates the constraint and ranks behind every feasible one.

**Evaluation** goes through any ``concurrent.futures.Executor`` (in-process by default; a
``ProcessPoolExecutor`` with the spawn start method, or a Dask ``Client(...).get_executor()`` as
``planar2t sweep`` uses). With ``cache_file`` every evaluation is appended to a JSON-lines file
and read back on the next run: NSGA-II with the same seed proposes the same candidates, so an
interrupted optimisation resumes where it stopped.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from .family import DEG, Footprint, dimension, limb_joints
from .mechanism import SINGULARITY_MARGIN, global_indices
from .names import deprecated
from .results import OldDict, Result

FloatArray = npt.NDArray[np.float64]

#: The objectives, with their senses.
OBJECTIVES: dict[str, str] = {"area_mm2": "max", "mean_LCI": "min", "GEC_max": "min"}
#: A candidate needs this many singularity-free workspace nodes to be feasible.
MIN_POSES = 10
#: The evaluation grid's step (mm).
STEP = 5.0


def variables(name: str) -> list[tuple[str, float, float]]:
    """The design variables of a topology: (name, low, high), mm or rad.

    Parameters
    ----------
    name : str
        A two-limb topology, e.g. ``"PPa-PPa"``.

    Returns
    -------
    list of tuple of (str, float, float)
        ``rod_A``, ``rod_B``, ``half_bar`` (mm) and, with passive slider guides,
        ``guide_angle`` (rad).

    Raises
    ------
    ValueError
        A limb not written in P, R and Pa.

    Examples
    --------
    >>> from planar2t.optimise import variables
    >>> variables("PPa-PPa")
    [('rod_A', 60.0, 140.0), ('rod_B', 60.0, 140.0), ('half_bar', 10.0, 35.0)]
    >>> variables("PaPP-PPa")[-1][0]
    'guide_angle'
    """
    out = [("rod_A", 60.0, 140.0), ("rod_B", 60.0, 140.0), ("half_bar", 10.0, 35.0)]
    limbs = name.split("-")
    if any(limb_joints(lb)[1:].count("P") for lb in limbs):
        out.append(("guide_angle", 30.0 * DEG, 80.0 * DEG))
    return out


def footprint_of(values: Mapping[str, float], base: Footprint | None = None) -> Footprint:
    """The footprint of a candidate: ``base`` (the prototype's) with its variables' values.

    Parameters
    ----------
    values : mapping of str to float
        Values of :func:`variables` (mm, rad); the ones left out keep ``base``'s.
    base : Footprint, optional
        The footprint to start from; its rail is always kept.

    Returns
    -------
    Footprint
        The candidate's footprint.

    Raises
    ------
    ValueError
        Values the :class:`~planar2t.family.Footprint` refuses.

    Examples
    --------
    >>> from planar2t.optimise import footprint_of
    >>> fp = footprint_of({"rod_A": 120.0})
    >>> fp.rail, fp.rod, fp.half_bar
    (195.0, 120.0, 22.5)
    """
    b = base or Footprint()
    return Footprint(
        rail=b.rail,
        rod=values.get("rod_A", b.rod),
        rod_B=values.get("rod_B", b.rod_B),
        half_bar=values.get("half_bar", b.half_bar),
        rod_diameter=b.rod_diameter,
        guide_angle=values.get("guide_angle", b.guide_angle),
    )


def _objectives_row(
    task: tuple[str, Mapping[str, float], tuple[int, int], float, Footprint],
) -> dict[str, float]:
    """The objectives of one candidate, as a row of the cache file (``{"area_mm2": …, "mean_LCI":
    …, "GEC_max": …, "conditioned": …}``; inf when infeasible). Module-level so that executors
    pickle it; :func:`prototype_point` gives the same as :class:`Objectives`.

    ``task`` is ``(name, values, branches, step, base)``: the topology, its variables' values
    (mm, rad), the working branches, the grid step (mm) and the base footprint.
    """
    name, values, branches, step, base = task
    fp = footprint_of(values, base)
    m = dimension(name, fp, branches=branches)
    gi = global_indices(m, fp.grid(step), min_margin=SINGULARITY_MARGIN)
    ok = gi.conditioned >= MIN_POSES
    return {
        "area_mm2": gi.conditioned * step * step,
        "mean_LCI": gi.mean_LCI if ok else math.inf,
        "GEC_max": max(gi.GEC_Tx, gi.GEC_Ty) if ok else math.inf,
        "conditioned": float(gi.conditioned),
    }


def _branches(name: str, footprint: Footprint) -> tuple[int, int]:
    """The working branches of a topology's default dimensioning, kept for all its candidates."""
    a, b = dimension(name, footprint).limbs
    return (a.branch, b.branch)


def _key(name: str, values: Mapping[str, float], footprint: Footprint, step: float) -> str:
    fp = [footprint.rail, footprint.rod, footprint.rod_B, footprint.half_bar, footprint.rod_diameter]
    return json.dumps(
        [name, {k: round(v, 12) for k, v in sorted(values.items())}, fp + [footprint.guide_angle], step]
    )


class _Cache:
    """Evaluations by candidate, kept in a JSON-lines file when one is given."""

    def __init__(self, path: str | Path | None) -> None:
        self.path = Path(path) if path is not None else None
        self.rows: dict[str, dict[str, float]] = {}
        #: The file ends inside a record (an interrupted write): the next one starts a new line.
        self._cut = False
        if self.path is not None and self.path.exists():
            text = self.path.read_text(encoding="utf-8", errors="replace")
            self._cut = bool(text) and not text.endswith("\n")
            for line in text.splitlines():
                # A record that does not parse is only a lost cache entry: it is evaluated again.
                try:
                    rec = json.loads(line)
                except json.JSONDecodeError:
                    continue
                if isinstance(rec, dict) and isinstance(rec.get("key"), str) and isinstance(
                        rec.get("objectives"), dict):
                    self.rows[rec["key"]] = rec["objectives"]

    def add(self, key: str, objectives: dict[str, float]) -> None:
        self.rows[key] = objectives
        if self.path is not None:
            with self.path.open("a", encoding="utf-8") as f:
                record = json.dumps({"key": key, "objectives": objectives})
                f.write(("\n" if self._cut else "") + record + "\n")
            self._cut = False


@dataclass(frozen=True)
class Objectives(OldDict):
    """One candidate on the optimiser's objectives (:data:`OBJECTIVES`), e.g. the prototype's
    (:func:`prototype_point`).

    Parameters
    ----------
    area_mm2 : float
        Singularity-free workspace area (mm²): the conditioned nodes × step².
    mean_LCI : float
        Mean LCI over those nodes (eq. 35); inf when the candidate is infeasible.
    GEC_max : float
        Its worst GEC, max(GEC Tx, GEC Ty) (eq. 35); inf when infeasible.
    conditioned : int
        The singularity-free nodes (margin ≥ 0.1); fewer than :data:`MIN_POSES` is infeasible.

    Examples
    --------
    >>> o = Objectives(1250.0, 2.6636, 3.0043, 50)
    >>> o.area_mm2, o.to_dict()["conditioned"]
    (1250.0, 50)
    """

    area_mm2: float
    mean_LCI: float
    GEC_max: float
    conditioned: int

    _OLD_CALL = "prototype_point()"


@dataclass(frozen=True)
class Best(OldDict):
    """The topology whose front reaches the best value of one objective (:class:`Verdict`).

    Examples
    --------
    >>> Best("PPa-PPa", 1250.0).to_dict()
    {'topology': 'PPa-PPa', 'value': 1250.0}
    """

    topology: str
    value: float

    _OLD_CALL = "verdict()['best_per_objective'][objective]"


@dataclass(frozen=True)
class Front(Result):
    """The non-dominated candidates of one topology's optimisation (:func:`optimise`).

    ``X`` (n, d) holds the candidates' variables (mm, rad) in the order of ``variables``,
    ``F`` (n, 3) their objectives in :data:`OBJECTIVES` order (area in mm², as maximised);
    ``evaluations`` counts the candidates evaluated, ``branches`` the working branches.

    Examples
    --------
    >>> from planar2t.optimise import optimise
    >>> front = optimise("PPa-PPa", population=4, generations=1)
    >>> front.variables, front.F.shape[1], front.evaluations, front.branches
    (('rod_A', 'rod_B', 'half_bar'), 3, 4, (1, -1))
    """

    name: str
    variables: tuple[str, ...]
    #: The candidates' variables (n, d) and objectives (n, 3) in :data:`OBJECTIVES` order.
    X: FloatArray
    F: FloatArray
    evaluations: int
    branches: tuple[int, int]

    def rows(self) -> list[dict[str, float]]:
        """The front as a table: one row of ``fronts.json`` per member, its variables (mm, rad)
        then its objectives, by name (a table row, like a sweep's; the front itself is the
        result).

        Returns
        -------
        list of dict of str to float
            ``{variable: value, …, "area_mm2": …, "mean_LCI": …, "GEC_max": …}`` per member.

        Examples
        --------
        >>> import numpy as np
        >>> Front("PP-PP", ("rod_A",), np.array([[90.0]]), np.array([[2e3, 2.1, 1.0]]), 1, (1, -1)).rows()
        [{'rod_A': 90.0, 'area_mm2': 2000.0, 'mean_LCI': 2.1, 'GEC_max': 1.0}]
        """
        return [
            {**dict(zip(self.variables, x)), **dict(zip(OBJECTIVES, f))}
            for x, f in zip(self.X.tolist(), self.F.tolist())
        ]


def _minimised(objectives: Mapping[str, float]) -> list[float]:
    return [-objectives[k] if s == "max" else objectives[k] for k, s in OBJECTIVES.items()]


def dominates(a: Sequence[float], b: Sequence[float]) -> bool:
    """True when objective vector ``a`` (in :data:`OBJECTIVES` order and senses) dominates ``b``.

    Parameters
    ----------
    a, b : sequence of float
        Objective vectors (area mm², mean LCI, worst GEC).

    Returns
    -------
    bool
        ``a`` is at least as good on every objective and better on one.

    Examples
    --------
    >>> from planar2t.optimise import dominates
    >>> dominates([2000.0, 2.0, 3.0], [1500.0, 2.5, 3.0]), dominates([2000.0, 2.0, 3.0], [2500.0, 1.0, 1.0])
    (True, False)
    """
    ma = _minimised(dict(zip(OBJECTIVES, a)))
    mb = _minimised(dict(zip(OBJECTIVES, b)))
    return all(x <= y for x, y in zip(ma, mb)) and any(x < y for x, y in zip(ma, mb))


def nsga2(
    evaluate_many: Callable[[FloatArray], tuple[FloatArray, FloatArray]],
    bounds: Sequence[tuple[float, float]],
    n_obj: int,
    *,
    population: int = 20,
    generations: int = 10,
    seed: int = 0,
) -> tuple[FloatArray, FloatArray]:
    """pymoo's NSGA-II on a problem given as ``evaluate_many(X) -> (F, G)`` (minimised
    objectives and constraints, G ≤ 0 feasible), within ``bounds``.

    Parameters
    ----------
    evaluate_many : callable
        ``evaluate_many(X)`` for X (n, d) returns F (n, n_obj) and G (n, 1).
    bounds : sequence of (float, float)
        Low and high of each variable.
    n_obj : int
        Number of objectives.
    population : int, optional
        Population size.
    generations : int, optional
        Generations run.
    seed : int, optional
        pymoo's seed: the same seed proposes the same candidates.

    Returns
    -------
    X : ndarray, shape (m, d)
        The final non-dominated variables.
    F : ndarray, shape (m, n_obj)
        Their objectives.

    Raises
    ------
    ValueError
        pymoo is not installed.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.optimise import nsga2
    >>> def two(X):  # minimise x and (x - 1)²; always feasible
    ...     return np.column_stack([X[:, 0], (X[:, 0] - 1) ** 2]), np.full((len(X), 1), -1.0)
    >>> X, F = nsga2(two, [(0.0, 2.0)], 2, population=8, generations=3)
    >>> F.shape[1], bool(np.allclose(F[:, 0], X[:, 0]))  # the front's objectives, as evaluated
    (2, True)
    """
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize
    except ImportError:
        raise ValueError("the optimiser needs pymoo: pip install 'planar2t[design]'") from None

    lo = np.array([b[0] for b in bounds], dtype=float)
    hi = np.array([b[1] for b in bounds], dtype=float)

    class _Problem(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=len(bounds), n_obj=n_obj, n_ieq_constr=1, xl=lo, xu=hi)

        def _evaluate(self, X: FloatArray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
            out["F"], out["G"] = evaluate_many(X)

    res = minimize(_Problem(), NSGA2(pop_size=population), ("n_gen", generations), seed=seed, verbose=False)
    if res.X is None:
        return np.empty((0, len(bounds))), np.empty((0, n_obj))
    return np.atleast_2d(res.X), np.atleast_2d(res.F)


def optimise(
    name: str,
    *,
    population: int = 20,
    generations: int = 10,
    seed: int = 0,
    step: float = STEP,
    executor: cf.Executor | None = None,
    cache_file: str | Path | None = None,
    footprint: Footprint | None = None,
) -> Front:
    """The Pareto front of a topology (a synthesized mechanism's name, e.g. ``"PPa-PPa"``)
    within a footprint (default: the prototype's; its rail is kept, the variables replace the
    rest).

    Parameters
    ----------
    name : str
        The topology.
    population : int, optional
        NSGA-II population, >= 4.
    generations : int, optional
        Generations, >= 1.
    seed : int, optional
        Seed of the optimiser.
    step : float, optional
        Grid step of each evaluation (mm).
    executor : concurrent.futures.Executor, optional
        Runs the evaluations (in process by default).
    cache_file : str or Path, optional
        A JSON-lines file of evaluations, read back to resume.
    footprint : Footprint, optional
        The base footprint.

    Returns
    -------
    Front
        The final non-dominated candidates.

    Raises
    ------
    ValueError
        A bad ``population`` or ``generations``, an unknown topology, or pymoo missing.

    Examples
    --------
    >>> from planar2t.optimise import optimise
    >>> front = optimise("PPa-PPa", population=4, generations=1)
    >>> sorted(front.rows()[0])
    ['GEC_max', 'area_mm2', 'half_bar', 'mean_LCI', 'rod_A', 'rod_B']
    """
    base = footprint or Footprint()
    for label, v, low in (("population", population, 4), ("generations", generations, 1)):
        if isinstance(v, bool) or not isinstance(v, int) or v < low:
            raise ValueError(f"{label} = {v!r}: must be an integer >= {low}")
    names = [v[0] for v in variables(name)]
    branches = _branches(name, base)
    cache = _Cache(cache_file)
    count = 0

    def evaluate_many(X: FloatArray) -> tuple[FloatArray, FloatArray]:
        nonlocal count
        cands = [dict(zip(names, map(float, x))) for x in X]
        keys = [_key(name, c, base, step) for c in cands]
        todo = [(k, c) for k, c in zip(keys, cands) if k not in cache.rows]
        tasks = [(name, c, branches, step, base) for _, c in todo]
        results = list((executor.map if executor is not None else map)(_objectives_row, tasks))
        for (k, _), r in zip(todo, results):
            cache.add(k, r)
        count += len(cands)
        objs = [cache.rows[k] for k in keys]
        F = np.array([[1e9 if not math.isfinite(v) else v for v in _minimised(o)] for o in objs])
        G = np.array([[MIN_POSES - o["conditioned"]] for o in objs])
        return F, G

    X, F = nsga2(
        evaluate_many,
        [(lo, hi) for _, lo, hi in variables(name)],
        len(OBJECTIVES),
        population=population,
        generations=generations,
        seed=seed,
    )
    senses = np.array([-1.0 if s == "max" else 1.0 for s in OBJECTIVES.values()])
    return Front(name, tuple(names), X, F * senses, count, branches)


def prototype_point(step: float = STEP, footprint: Footprint | None = None) -> Objectives:
    """The prototype (the PPa-PPa of the footprint's default dimensioning; for the default
    footprint, rods 100 and bars 2 × 22.5 mm: Sec. IV-B's) on the optimiser's objectives.

    Parameters
    ----------
    step : float, optional
        Grid step (mm).
    footprint : Footprint, optional
        The footprint; the prototype's by default.

    Returns
    -------
    Objectives
        Its area (mm²), mean LCI, worst GEC and singularity-free nodes.

    Examples
    --------
    >>> from planar2t.optimise import prototype_point
    >>> p = prototype_point()
    >>> p.area_mm2, round(p.mean_LCI, 4), round(p.GEC_max, 4), p.conditioned
    (1250.0, 2.6636, 3.0043, 50)
    """
    fp = footprint or Footprint()
    values = {"rod_A": fp.rod, "rod_B": fp.rod_B or fp.rod, "half_bar": fp.half_bar}
    row = _objectives_row(("PPa-PPa", values, _branches("PPa-PPa", fp), step, fp))
    return Objectives(row["area_mm2"], row["mean_LCI"], row["GEC_max"], int(row["conditioned"]))


@dataclass(frozen=True)
class Verdict(OldDict):
    """Where the prototype sits relative to its own (PPa-PPa) front, and which topology's front
    reaches the best value of each objective (:func:`verdict`).

    Parameters
    ----------
    prototype : Objectives
        The prototype's objectives.
    dominated_by : int or None
        How many members of the PPa-PPa front dominate the prototype; None without that front.
    front_size : int or None
        The PPa-PPa front's size; None without that front.
    best_dominating : dict of str to float or None
        The largest-area member that dominates the prototype, one row of :meth:`Front.rows`
        (variables in mm, rad, then the objectives); None when none does.
    best_per_objective : dict of str to Best
        For each objective of :data:`OBJECTIVES` the topology with the best value on its front.

    Examples
    --------
    >>> v = Verdict(Objectives(1250.0, 2.66, 3.0, 50), best_per_objective={"area_mm2": Best("PP-PP", 2e3)})
    >>> v.dominated_by, v.to_dict()["best_per_objective"]
    (None, {'area_mm2': {'topology': 'PP-PP', 'value': 2000.0}})
    """

    prototype: Objectives
    dominated_by: int | None = None
    front_size: int | None = None
    best_dominating: dict[str, float] | None = None
    best_per_objective: dict[str, Best] = field(default_factory=dict)

    _OLD_CALL = "verdict()"

    def _old_value(self, name: str) -> Any:
        if getattr(self, name, None) is None:
            raise KeyError(name)  # 0.1's dict left the key out
        return super()._old_value(name)

    def __contains__(self, key: str) -> bool:
        """Deprecated: 0.1 returned a dict; test the attribute against None."""
        deprecated(f"{key!r} in verdict", f"verdict.{key} is not None")
        return getattr(self, key, None) is not None


def verdict(fronts: Mapping[str, Front], prototype: Objectives) -> Verdict:
    """Where the prototype sits relative to its own (PPa-PPa) front, and which topology's front
    reaches the best value of each objective.

    Parameters
    ----------
    fronts : mapping of str to Front
        Fronts by topology name.
    prototype : Objectives
        The prototype's objectives (:func:`prototype_point`).

    Returns
    -------
    Verdict
        The prototype against its own front and the best topology per objective.

    Examples
    --------
    >>> from planar2t.optimise import optimise, prototype_point, verdict
    >>> v = verdict({"PPa-PPa": optimise("PPa-PPa", population=4, generations=1)},
    ...             prototype_point())
    >>> v.front_size is not None, v.best_per_objective["area_mm2"].topology
    (True, 'PPa-PPa')
    """
    p = [getattr(prototype, k) for k in OBJECTIVES]
    dominated_by = front_size = best_dominating = None
    own = fronts.get("PPa-PPa")
    if own is not None and len(own.F):
        better = [r for r, f in zip(own.rows(), own.F.tolist()) if dominates(f, p)]
        dominated_by, front_size = len(better), len(own.F)
        if better:
            best_dominating = max(better, key=lambda r: r["area_mm2"])
    best = {}
    for i, (k, s) in enumerate(OBJECTIVES.items()):
        cands = [(f[i], n) for n, fr in fronts.items() for f in fr.F.tolist()]
        if cands:
            v, n = max(cands) if s == "max" else min(cands)
            best[k] = Best(n, v)
    return Verdict(prototype, dominated_by, front_size, best_dominating, best)
