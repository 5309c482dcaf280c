"""Inverse and forward kinematics of the 2-PPa, its Jacobians and singularities (Sec. III, IV-A).

Units: mm and rad. Scalar calls raise :class:`planar2t.UnreachableError` naming the violated
constraint; batch calls return NaN plus a reason code per point (bits of :data:`REASON_BITS`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Literal, cast

import numpy as np
import numpy.typing as npt

from . import _core
from ._arrays import as_pairs
from ._core import Design, FKSolution, IKSolution
from .names import deprecated
from .results import Result

FloatArray = npt.NDArray[np.float64]
Mode = Literal["up", "down"]


class _Batch(Result):
    """What batch results share: a reason code per point (bits of :data:`REASON_BITS`)."""

    __slots__ = ()

    reason: npt.NDArray[np.uint32]

    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """True where the point is feasible."""
        return self.reason == 0


@dataclass(frozen=True)
class IKBatch(_Batch):
    """Batch inverse kinematics, struct of arrays of shape (N,); NaN where ``reason != 0``."""

    x_A5: FloatArray
    x_B5: FloatArray
    theta1: FloatArray
    theta2: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class FKBatch(_Batch):
    """Batch forward kinematics, struct of arrays of shape (N,); NaN where ``reason != 0``."""

    x_P: FloatArray
    y_P: FloatArray
    theta1: FloatArray
    theta2: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class Jacobians(Result):
    """J_Q, J_X as printed in eq. 19, and J with [ẋ_A5, ẋ_B5] = J [ẋ_P, ẏ_P] (= −J_Q⁻¹ J_X)."""

    J_Q: FloatArray
    J_X: FloatArray
    J: FloatArray


class _Determinants:
    """0.1's names of the normalised determinants, kept for one release."""

    __slots__ = ()
    det_JQ_normalised: Any
    det_JX_normalised: Any

    @property
    def det_JQ(self) -> Any:
        """Deprecated: :attr:`det_JQ_normalised` (it is not det J_Q of :func:`jacobians`)."""
        deprecated("det_JQ", "det_JQ_normalised")
        return self.det_JQ_normalised

    @property
    def det_JX(self) -> Any:
        """Deprecated: :attr:`det_JX_normalised`."""
        deprecated("det_JX", "det_JX_normalised")
        return self.det_JX_normalised


@dataclass(frozen=True)
class Singularity(_Determinants, Result):
    """The class of a pose (Sec. IV-A).

    Attributes
    ----------
    kind : str
        "none", "type I", "type II" or "combined".
    cases : str
        The letters of Fig. 9 that hold ("" for none).
    det_JQ_normalised : float
        |det J_Q| / (L2 L4) = |cos θ1 cos θ2|: 0 at a type-I singularity. The raw
        det J_Q = η₁ η₂ (mm²) is ``numpy.linalg.det(jacobians(...).J_Q)``.
    det_JX_normalised : float
        |y_P (η₁ − η₂)| / (max(L2, L4) (L2 + L4)): 0 at a type-II singularity.
    margin : float
        In [0, 1], the smallest of |cos θ1|, |cos θ2|, |sin θ1|, |sin θ2| and
        |η₁ − η₂|/(L2 + L4): 0 at a singularity.
    """

    kind: str
    cases: str
    det_JQ_normalised: float
    det_JX_normalised: float
    margin: float


def ik(design: Design, x_P: float, y_P: float, *, check_limits: bool = True) -> IKSolution:
    """Inverse kinematics (eqs. 10, 13, θ2 obtuse: ERRATA 1) of the platform point (x_P, y_P), mm.

    Raises :class:`UnreachableError` naming the violated constraints; ``check_limits=False``
    gives the bare geometry (only a limb too short is refused).

    >>> s = ik(Design.paper(), 110.0, 90.0)
    >>> round(s.x_A5 + 17.5, 3), round(s.x_B5 + 17.5, 2)
    (83.911, 171.09)
    """
    return _core.ik(design, x_P, y_P, check_limits=check_limits)


def fk(
    design: Design, x_A5: float, x_B5: float, *, mode: Mode = "up", check_limits: bool = True
) -> FKSolution:
    """Forward kinematics (eqs. 17–18) of the sliders (mm) in assembly mode "up" (y_P > 0) or
    "down"."""
    return _core.fk(design, x_A5, x_B5, mode=mode, check_limits=check_limits)


def ik_batch(
    design: Design, points: Any, *, check_limits: bool = True, out: IKBatch | None = None
) -> IKBatch:
    """Inverse kinematics of an (N, 2) array of (x_P, y_P), mm; parallel and GIL-free when large.

    Any real (N, 2) array is taken; only one that is not C-contiguous float64 is copied. ``out``,
    a result of an earlier call with the same N, is filled in place and returned (no new
    memory: the fast way to repeat calls)."""
    arrays = _core.ik_batch(design, as_pairs("points", points), check_limits, _columns(out, IKBatch))
    return out if out is not None else IKBatch(*arrays)


def fk_batch(
    design: Design,
    joints: Any,
    *,
    mode: Mode = "up",
    check_limits: bool = True,
    out: FKBatch | None = None,
) -> FKBatch:
    """Forward kinematics of an (N, 2) array of (x_A5, x_B5), mm; ``out`` as for :func:`ik_batch`."""
    arrays = _core.fk_batch(design, as_pairs("joints", joints), mode, check_limits, _columns(out, FKBatch))
    return out if out is not None else FKBatch(*arrays)


def _columns(out: _Batch | None, kind: type[_Batch]) -> tuple[Any, ...] | None:
    """The arrays of an earlier batch result, in the core's order, for ``out=``."""
    if out is None:
        return None
    if not isinstance(out, kind):
        raise TypeError(f"out must be an {kind.__name__} of an earlier call, got {type(out).__name__}")
    return tuple(getattr(out, f.name) for f in fields(cast(Any, out)))


def jacobians(design: Design, x_P: float, y_P: float) -> Jacobians:
    """The Jacobians of eqs. 19–20 at a point (joint limits not applied)."""
    return Jacobians(*_core.jacobians(design, float(x_P), float(y_P)))


def singularity(design: Design, x_P: float, y_P: float, *, tol: float = 1e-9) -> Singularity:
    """Classifies the pose at (x_P, y_P) by Sec. IV-A and Fig. 9."""
    return Singularity(*_core.singularity(design, float(x_P), float(y_P), tol))


def classify_singularity(
    L2: float, L4: float, theta1: float, theta2: float, *, tol: float = 1e-9
) -> Singularity:
    """Classifies a configuration given by rod lengths (0 allowed: Fig. 9(f–h)) and angles."""
    return Singularity(*_core.classify_singularity(L2, L4, theta1, theta2, tol))


@dataclass(frozen=True)
class RodClearance(Result):
    """Rod interference at a pose (Sec. IV-B, eqs. 21–22), mm.

    ``distance``: the smallest axis distance between a rod of limb A and one of limb B in the same
    plane (capsules of the rod diameter touch below it; inf when the limbs lie in different
    planes); ``eq22``: the paper's |A4B2|; ``rods``: (2 limbs, 3 rods, 2 ends, xy) — the sloped
    rods A1A2, A3A4 and the top bar A2A4, then B1B2, B3B4, B2B4; ``rod_diameter``: the design's."""

    distance: float
    eq22: float
    rods: FloatArray
    rod_diameter: float

    @property
    def interferes(self) -> bool:
        """Whether two rods in one plane come closer than the rod diameter (eq. 21 fails)."""
        return bool(self.distance < self.rod_diameter)


def rod_clearance(design: Design, x_P: float, y_P: float) -> RodClearance:
    """The interference measures of the pose at (x_P, y_P) (joint limits not applied)."""
    distance, eq22 = _core.interference(design, float(x_P), float(y_P))
    return RodClearance(distance, eq22, _core.rod_segments(design, float(x_P), float(y_P)),
                        design.rod_diameter)


@dataclass(frozen=True)
class JacobiansBatch(_Batch):
    """:func:`jacobians` of N points: J_Q, J_X, J of shape (N, 2, 2); NaN where ``reason != 0``
    (a limb cannot reach, or :data:`REASON_SINGULAR` at a type-I singularity, where J is
    undefined)."""

    J_Q: FloatArray
    J_X: FloatArray
    J: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class SingularityBatch(_Determinants, _Batch):
    """:func:`singularity` of N points, arrays of shape (N,). ``kind`` and ``cases`` are strings
    as in :class:`Singularity` ("" where ``reason != 0``); the numbers are NaN there. A singular
    pose is a value here, not a failure: ``reason`` holds only the reach bits."""

    kind: npt.NDArray[np.str_]
    cases: npt.NDArray[np.str_]
    det_JQ_normalised: FloatArray
    det_JX_normalised: FloatArray
    margin: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class RodClearanceBatch(_Batch):
    """:func:`rod_clearance` of N points (mm): ``distance`` and ``eq22`` of shape (N,), ``rods``
    of shape (N, 2, 3, 2, 2); NaN where ``reason != 0`` (a limb cannot reach)."""

    distance: FloatArray
    eq22: FloatArray
    rods: FloatArray
    rod_diameter: float
    reason: npt.NDArray[np.uint32]

    @property
    def interferes(self) -> npt.NDArray[np.bool_]:
        """Per point, whether two rods in one plane come closer than the rod diameter (False
        where ``reason != 0``)."""
        return np.asarray(self.distance < self.rod_diameter)


def jacobians_batch(design: Design, points: Any) -> JacobiansBatch:
    """:func:`jacobians` at each row of an (N, 2) array of (x_P, y_P), mm; equal to the scalar
    call to the bit where that returns. Parallel and GIL-free when large; joint limits not applied.

    >>> b = jacobians_batch(Design.paper(), [[97.5, 80.0], [97.5, 100.0]])  # y_P = L2: type I
    >>> b.J.shape, b.reason.tolist() == [0, REASON_SINGULAR]
    ((2, 2, 2), True)
    """
    return JacobiansBatch(*_core.jacobians_batch(design, as_pairs("points", points)))


def singularity_batch(design: Design, points: Any, *, tol: float = 1e-9) -> SingularityBatch:
    """:func:`singularity` at each row of an (N, 2) array of (x_P, y_P), mm.

    >>> singularity_batch(Design.paper(), [[97.5, 80.0], [97.5, 0.0]]).kind.tolist()
    ['none', 'type II']
    """
    kind, cases, det_q, det_x, margin, reason = _core.singularity_batch(
        design, as_pairs("points", points), tol
    )
    ok = reason == 0
    # The core codes kind and cases as small integers (exact in float64); "" where unreachable.
    names = np.array([*_core.SINGULARITY_KINDS, ""])
    kinds = names[np.where(ok, kind, len(names) - 1).astype(np.intp)]
    masks, rows = np.unique(np.where(ok, cases, 0).astype(np.intp), return_inverse=True)
    letters = np.array(["".join(c for k, c in enumerate(_CASES) if m >> k & 1) for m in masks])
    return SingularityBatch(kinds, letters[rows.reshape(-1)], det_q, det_x, margin, reason)


def rod_clearance_batch(design: Design, points: Any) -> RodClearanceBatch:
    """:func:`rod_clearance` at each row of an (N, 2) array of (x_P, y_P), mm.

    >>> b = rod_clearance_batch(Design.paper(), [[97.5, 80.0]])
    >>> b.rods.shape, bool(b.interferes[0])
    ((1, 2, 3, 2, 2), False)
    """
    distance, eq22, rods, reason = _core.rod_clearance_batch(design, as_pairs("points", points))
    return RodClearanceBatch(distance, eq22, rods, design.rod_diameter, reason)


#: The letters of Fig. 9's cases; bit k of the core's cases mask is letter k.
_CASES = "abcdefghi"


def reason_names(code: int) -> list[str]:
    """The constraint names of the bits set in a reason code."""
    return _core.reason_names(int(code))


REASON_BITS: dict[str, int] = dict(_core.REASON_BITS)

#: The reason bit of the batch forms of the per-pose functions where the pose is reachable but
#: the quantity is singular there (not a constraint, so not in :data:`REASON_BITS`).
REASON_SINGULAR: int = int(_core.SINGULAR_BIT)
