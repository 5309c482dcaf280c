"""Every result a user gets from synthesis, control, experiment, sweeps, optimise, the pose drawing
and the paper's figures is a frozen :class:`planar2t.results.Result`: ``to_dict()`` gives its fields
by name, nested results as dicts, tuples as lists, arrays as they are, and nothing else."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import planar2t as p2t
from planar2t import optimise as op
from planar2t import paper_figures as pf
from planar2t import synthesis
from planar2t.experiment import COLUMNS
from planar2t.pose_drawing import Pose, pose_values
from planar2t.results import Result


def _synthesis() -> Any:
    return synthesis.synthesize()


def _experiment() -> Any:
    return p2t.ExperimentResult({n: np.arange(3.0) for n in COLUMNS}, {"port": "emulator"})


def _front() -> Any:
    return op.Front("PPa-PPa", ("rod_A",), np.array([[90.0]]), np.array([[1e3, 2.1, 1.0]]), 1, (1, -1))


RESULTS: dict[str, Callable[[], Any]] = {
    "Synthesis": _synthesis,
    "Exclusion": lambda: _synthesis().excluded[0],
    "JointQualification": lambda: _synthesis().joints[0],
    "Limb": lambda: _synthesis().limbs[0],
    "Mechanism": lambda: _synthesis().mechanism("PPa-PPa"),
    "Mobility": lambda: _synthesis().mechanism("PPa-PPa").mobility,
    "MotionPattern": lambda: _synthesis().pattern,
    "Difference": lambda: synthesis.compare_with_paper(_synthesis())[0],
    "Trajectory": p2t.paper_circle,
    "ExperimentResult": _experiment,
    "DesignSamples": lambda: p2t.sweeps.grid_designs({"L2": [100, 110]}),
    "Front": _front,
    "Objectives": lambda: op.Objectives(1250.0, 2.6, 3.0, 50),
    "Best": lambda: op.Best("PPa-PPa", 1250.0),
    "JointPath": lambda: p2t.control.joint_path(p2t.Design.paper(), p2t.paper_circle()),
    "Pose": lambda: Pose.at(p2t.Design.paper(), 110.0, 90.0),
    "Pose unreachable": lambda: Pose.at(p2t.Design.paper(), 110.0, 101.0),
    "PoseValues": lambda: pose_values(p2t.Design.paper(), 110.0, 90.0),
    "PoseValues unreachable": lambda: pose_values(p2t.Design.paper(), 110.0, 101.0),
    "Eq22Construction": lambda: pf.eq22_construction(pf.FIG10_DESIGN, 150.0, 80.0),
    "Verdict": lambda: op.verdict({"PPa-PPa": _front()}, op.Objectives(900.0, 2.6, 3.0, 36)),
}


def _is_plain(v: Any, nested: bool = False) -> bool:
    """JSON-like data, arrays of one or more dimensions allowed (a batch's columns). Inside a
    nested dict a tuple is allowed: the core's ``Design.to_dict()`` gives its ranges so."""
    if v is None or isinstance(v, (bool, int, float, str)):
        return True
    if isinstance(v, np.ndarray):
        return v.ndim >= 1
    if isinstance(v, list) or (nested and isinstance(v, tuple)):
        return all(_is_plain(x, nested) for x in v)
    if isinstance(v, dict):
        return all(isinstance(k, str) and _is_plain(x, True) for k, x in v.items())
    return False  # a tuple, a NumPy scalar, a result object, a Design ...


def check_result(r: Any) -> dict[str, Any]:
    """The checks every result passes; returns its to_dict()."""
    assert isinstance(r, Result) and dataclasses.is_dataclass(r), type(r)
    names = [f.name for f in dataclasses.fields(r)]
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(r, names[0], None)
    d = r.to_dict()
    assert list(d) == names
    for k, v in d.items():
        assert _is_plain(v), (type(r).__name__, k, type(v))
    return d


@pytest.mark.parametrize("name", list(RESULTS))
def test_each_result_is_frozen_and_gives_plain_fields_by_name(name: str) -> None:
    check_result(RESULTS[name]())


def test_no_public_function_of_these_modules_returns_a_bare_dict() -> None:
    # mechanism_record is one row of synthesis.csv, a table row by its documented format.
    import inspect

    from planar2t import control, pose_drawing
    from planar2t.sweeps import sampling
    allowed = {"planar2t.synthesis.mechanism_record"}
    offenders = []
    for mod in (synthesis, control, op, pose_drawing, pf, sampling):
        for n, f in vars(mod).items():
            if (inspect.isfunction(f) and f.__module__.startswith("planar2t") and not n.startswith("_")
                    and f"{mod.__name__}.{n}" not in allowed):
                if str(inspect.signature(f).return_annotation).startswith("dict"):
                    offenders.append(f"{mod.__name__}.{n}")
    assert not offenders, offenders
