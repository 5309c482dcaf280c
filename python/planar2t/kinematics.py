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
from ._arrays import MODES, as_pairs, real, reason_code, text
from ._core import Design, FKSolution, IKSolution
from .results import Renamed, Result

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
    """:func:`ik_batch` of N points: a struct of arrays, each (N,); NaN where ``reason != 0``.

    Attributes
    ----------
    x_A5, x_B5 : ndarray, shape (N,)
        The sliders (mm).
    theta1, theta2 : ndarray, shape (N,)
        The rod angles (rad).
    reason : ndarray of uint32, shape (N,)
        0 where feasible, else the bits of :data:`REASON_BITS` that fail.

    Examples
    --------
    >>> b = ik_batch(Design.paper(), [[110.0, 90.0]])
    >>> b.x_B5.round(3).tolist(), b.ok.tolist()
    ([153.589], [True])
    """

    x_A5: FloatArray
    x_B5: FloatArray
    theta1: FloatArray
    theta2: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class FKBatch(_Batch):
    """:func:`fk_batch` of N slider pairs: a struct of arrays, each (N,); NaN where ``reason != 0``.

    Attributes
    ----------
    x_P, y_P : ndarray, shape (N,)
        The platform point (mm).
    theta1, theta2 : ndarray, shape (N,)
        The rod angles (rad).
    reason : ndarray of uint32, shape (N,)
        0 where feasible, else the bits of :data:`REASON_BITS` that fail.

    Examples
    --------
    >>> s = ik(Design.paper(), 110.0, 90.0)
    >>> fk_batch(Design.paper(), [[s.x_A5, s.x_B5]]).x_P.round(6).tolist()
    [110.0]
    """

    x_P: FloatArray
    y_P: FloatArray
    theta1: FloatArray
    theta2: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class Jacobians(Result):
    """The Jacobians of eqs. 19–20 at a pose.

    Attributes
    ----------
    J_Q : ndarray, shape (2, 2)
        diag(−η₁, −η₂) as printed in eq. 19 (mm).
    J_X : ndarray, shape (2, 2)
        [[η₁, y_P], [η₂, y_P]] as printed in eq. 19 (mm).
    J : ndarray, shape (2, 2)
        −J_Q⁻¹ J_X, with [ẋ_A5, ẋ_B5] = J [ẋ_P, ẏ_P] (mm/mm).

    Examples
    --------
    >>> jacobians(Design.paper(), 97.5, 80.0).J_Q.tolist()
    [[-60.0, 0.0], [0.0, 60.0]]
    """

    J_Q: FloatArray
    J_X: FloatArray
    J: FloatArray


class _Determinants:
    """0.1's names of the normalised determinants, kept for one release."""

    __slots__ = ()
    det_JQ_normalised: Any
    det_JX_normalised: Any

    det_JQ = Renamed("det_JQ_normalised", "it is not det J_Q of :func:`jacobians`")
    det_JX = Renamed("det_JX_normalised")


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

    Examples
    --------
    >>> s = singularity(Design.paper(), 97.5, 80.0)
    >>> s.kind, s.det_JQ_normalised, s.det_JX_normalised
    ('none', 0.36, 0.48)
    """

    kind: str
    cases: str
    det_JQ_normalised: float
    det_JX_normalised: float
    margin: float


def ik(design: Design, x_P: float, y_P: float, *, check_limits: bool = True) -> IKSolution:
    """Inverse kinematics of the platform point (eqs. 10, 13; θ2 obtuse: ERRATA 1).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).
    check_limits : bool, default True
        Refuse a pose outside the strokes, the angle limits or with interfering rods; False gives
        the bare geometry (only a limb too short is refused).

    Returns
    -------
    IKSolution
        The sliders ``x_A5``, ``x_B5`` (mm) and the rod angles ``theta1``, ``theta2`` (rad).

    Raises
    ------
    UnreachableError
        Naming the violated constraints (a ``ValueError``).

    Examples
    --------
    >>> s = ik(Design.paper(), 110.0, 90.0)
    >>> round(s.x_A5 + 17.5, 3), round(s.x_B5 + 17.5, 2)
    (83.911, 171.09)
    """
    return _core.ik(design, real("x_P", x_P), real("y_P", y_P), check_limits=check_limits)


def fk(
    design: Design, x_A5: float, x_B5: float, *, mode: Mode = "up", check_limits: bool = True
) -> FKSolution:
    """Forward kinematics of the sliders (eqs. 17–18).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_A5, x_B5 : float
        The sliders' positions on the rail (mm).
    mode : {"up", "down"}, default "up"
        The assembly mode: the platform above the rail (y_P > 0) or below it.
    check_limits : bool, default True
        As for :func:`ik`; "down" always breaks the angle limits, so it needs False.

    Returns
    -------
    FKSolution
        The platform point ``x_P``, ``y_P`` (mm) and ``theta1``, ``theta2`` (rad).

    Raises
    ------
    UnreachableError
        When the rods cannot meet the platform, or a limit is broken.

    Examples
    --------
    >>> d = Design.paper()
    >>> s = ik(d, 110.0, 90.0)
    >>> p = fk(d, s.x_A5, s.x_B5)
    >>> round(p.x_P, 9), round(p.y_P, 9)
    (110.0, 90.0)
    """
    return _core.fk(design, real("x_A5", x_A5), real("x_B5", x_B5), mode=text("mode", mode, MODES),
                    check_limits=check_limits)


def ik_batch(
    design: Design, points: Any, *, check_limits: bool = True, out: IKBatch | None = None
) -> IKBatch:
    """Inverse kinematics of many points at once; parallel and without the GIL when large.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm. Any real array is taken; only one that is not C-contiguous
        float64 is copied.
    check_limits : bool, default True
        As for :func:`ik`.
    out : IKBatch, optional
        A result of an earlier call with the same N, filled in place and returned (no new
        memory: the fast way to repeat calls).

    Returns
    -------
    IKBatch
        ``x_A5``, ``x_B5`` (mm), ``theta1``, ``theta2`` (rad), each (N,), NaN where ``reason``
        (N,) is not 0; ``reason`` holds bits of :data:`REASON_BITS`.

    Raises
    ------
    ValueError
        When ``points`` is not (N, 2), holds a NaN or lies beyond ±1e12 mm.

    Examples
    --------
    >>> b = ik_batch(Design.paper(), [[110.0, 90.0], [110.0, 500.0]])
    >>> b.x_A5.round(3).tolist()[0], reason_names(b.reason[1])
    (66.411, ['reach_A', 'reach_B'])
    """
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
    """Forward kinematics of many slider pairs at once (eqs. 17–18).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    joints : array_like, shape (N, 2)
        Rows of (x_A5, x_B5), mm.
    mode : {"up", "down"}, default "up"
        The assembly mode, as for :func:`fk`.
    check_limits : bool, default True
        As for :func:`fk`.
    out : FKBatch, optional
        As for :func:`ik_batch`.

    Returns
    -------
    FKBatch
        ``x_P``, ``y_P`` (mm), ``theta1``, ``theta2`` (rad), each (N,), NaN where ``reason`` is
        not 0.

    Raises
    ------
    ValueError
        When ``joints`` is not (N, 2) or not finite, or ``mode`` is unknown.

    Examples
    --------
    >>> d = Design.paper()
    >>> s = ik(d, 110.0, 90.0)
    >>> fk_batch(d, [[s.x_A5, s.x_B5]]).y_P.round(9).tolist()
    [90.0]
    """
    arrays = _core.fk_batch(design, as_pairs("joints", joints), text("mode", mode, MODES), check_limits,
                            _columns(out, FKBatch))
    return out if out is not None else FKBatch(*arrays)


def _columns(out: _Batch | None, kind: type[_Batch]) -> tuple[Any, ...] | None:
    """The arrays of an earlier batch result, in the core's order, for ``out=``."""
    if out is None:
        return None
    if not isinstance(out, kind):
        raise TypeError(f"out must be an {kind.__name__} of an earlier call, got {type(out).__name__}")
    return tuple(getattr(out, f.name) for f in fields(cast(Any, out)))


def jacobians(design: Design, x_P: float, y_P: float) -> Jacobians:
    """The Jacobians of eqs. 19–20 at a point (joint limits not applied).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    Jacobians
        J_Q, J_X (2, 2) as printed in eq. 19 (mm) and J = −J_Q⁻¹ J_X (mm/mm).

    Raises
    ------
    UnreachableError
        When a limb cannot reach the point.
    ValueError
        At a type-I singularity (J_Q singular: J undefined).

    Examples
    --------
    >>> jacobians(Design.paper(), 97.5, 80.0).J.round(4).tolist()
    [[1.0, 1.3333], [1.0, -1.3333]]
    """
    return Jacobians(*_core.jacobians(design, real("x_P", x_P), real("y_P", y_P)))


def singularity(design: Design, x_P: float, y_P: float, *, tol: float = 1e-9) -> Singularity:
    """Classifies the pose at a point by Sec. IV-A and Fig. 9 (joint limits not applied).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).
    tol : float, default 1e-9
        The absolute tolerance on the normalised conditions.

    Returns
    -------
    Singularity
        The kind, the cases of Fig. 9, the normalised determinants and the margin.

    Raises
    ------
    UnreachableError
        When a limb cannot reach the point.
    ValueError
        When ``tol`` is negative or not finite.
    TypeError
        When a coordinate is not a real number.

    Examples
    --------
    >>> d = Design.paper()
    >>> singularity(d, 97.5, 80.0).kind, singularity(d, 97.5, 0.0).kind
    ('none', 'type II')
    """
    return Singularity(*_core.singularity(design, real("x_P", x_P), real("y_P", y_P), real("tol", tol)))


def classify_singularity(
    L2: float, L4: float, theta1: float, theta2: float, *, tol: float = 1e-9
) -> Singularity:
    """Classifies a configuration given by its rod lengths and angles (Sec. IV-A, Fig. 9).

    Parameters
    ----------
    L2, L4 : float
        The rod lengths (mm); 0 is allowed (Fig. 9(f–h)).
    theta1, theta2 : float
        The rod angles from the rail (rad).
    tol : float, default 1e-9
        The absolute tolerance on the normalised conditions.

    Returns
    -------
    Singularity
        As :func:`singularity` gives it.

    Raises
    ------
    ValueError
        When a length is negative or a value is not finite.

    Examples
    --------
    >>> import math
    >>> s = classify_singularity(80.0, 80.0, math.pi / 2, math.pi / 2)
    >>> s.kind, s.cases
    ('combined', 'abi')
    """
    return Singularity(*_core.classify_singularity(real("L2", L2), real("L4", L4), real("theta1", theta1),
                                                   real("theta2", theta2), real("tol", tol)))


@dataclass(frozen=True)
class RodClearance(Result):
    """Rod interference at a pose (Sec. IV-B, eqs. 21–22).

    Attributes
    ----------
    distance : float
        The smallest axis distance (mm) between a rod of limb A and one of limb B in the same
        plane (capsules of the rod diameter touch below it; inf when the limbs lie in different
        planes).
    eq22 : float
        The paper's |A4B2| (mm).
    rods : ndarray, shape (2, 3, 2, 2)
        (limb, rod, end, xy), mm: the sloped rods A1A2, A3A4 and the top bar A2A4, then B1B2,
        B3B4, B2B4.
    rod_diameter : float
        The design's rod diameter (mm).

    Examples
    --------
    >>> rod_clearance(Design.paper(), 97.5, 80.0).rods.shape
    (2, 3, 2, 2)
    """

    distance: float
    eq22: float
    rods: FloatArray
    rod_diameter: float

    @property
    def interferes(self) -> bool:
        """Whether two rods in one plane come closer than the rod diameter (eq. 21 fails)."""
        return bool(self.distance < self.rod_diameter)


def rod_clearance(design: Design, x_P: float, y_P: float) -> RodClearance:
    """The rod interference measures of the pose at a point (eqs. 21–22; limits not applied).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    RodClearance
        The closest rod distance, eq. 22's |A4B2| and the rods (mm).

    Raises
    ------
    UnreachableError
        When a limb cannot reach the point.

    Examples
    --------
    >>> r = rod_clearance(Design.paper(), 97.5, 80.0)  # the limbs lie in two planes
    >>> r.distance, r.eq22, r.interferes
    (inf, 45.0, False)
    """
    distance, eq22 = _core.interference(design, real("x_P", x_P), real("y_P", y_P))
    return RodClearance(distance, eq22, _core.rod_segments(design, real("x_P", x_P), real("y_P", y_P)),
                        design.rod_diameter)


@dataclass(frozen=True)
class JacobiansBatch(_Batch):
    """:func:`jacobians` of N points.

    Attributes
    ----------
    J_Q, J_X, J : ndarray, shape (N, 2, 2)
        As in :class:`Jacobians`; NaN where ``reason != 0``.
    reason : ndarray of uint32, shape (N,)
        The reach bits where a limb cannot reach, or :data:`REASON_SINGULAR` at a type-I
        singularity (J undefined).

    Examples
    --------
    >>> jacobians_batch(Design.paper(), [[97.5, 80.0]]).J_X.shape
    (1, 2, 2)
    """

    J_Q: FloatArray
    J_X: FloatArray
    J: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class SingularityBatch(_Determinants, _Batch):
    """:func:`singularity` of N points; a singular pose is a value here, not a failure.

    Attributes
    ----------
    kind, cases : ndarray of str, shape (N,)
        As in :class:`Singularity`; "" where ``reason != 0``.
    det_JQ_normalised, det_JX_normalised, margin : ndarray, shape (N,)
        As in :class:`Singularity`; NaN where ``reason != 0``.
    reason : ndarray of uint32, shape (N,)
        The reach bits only.

    Examples
    --------
    >>> singularity_batch(Design.paper(), [[97.5, 0.0]]).cases.tolist()
    ['d']
    """

    kind: npt.NDArray[np.str_]
    cases: npt.NDArray[np.str_]
    det_JQ_normalised: FloatArray
    det_JX_normalised: FloatArray
    margin: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class RodClearanceBatch(_Batch):
    """:func:`rod_clearance` of N points.

    Attributes
    ----------
    distance, eq22 : ndarray, shape (N,)
        As in :class:`RodClearance` (mm); NaN where ``reason != 0``.
    rods : ndarray, shape (N, 2, 3, 2, 2)
        As in :class:`RodClearance` (mm).
    rod_diameter : float
        The design's rod diameter (mm).
    reason : ndarray of uint32, shape (N,)
        The reach bits where a limb cannot reach.

    Examples
    --------
    >>> rod_clearance_batch(Design.paper(), [[97.5, 80.0]]).eq22.tolist()
    [45.0]
    """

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
    """:func:`jacobians` at each of N points; equal to the scalar call to the bit where that
    returns. Parallel and without the GIL when large; joint limits not applied.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm.

    Returns
    -------
    JacobiansBatch
        J_Q, J_X, J (N, 2, 2) and the reason (N,).

    Raises
    ------
    ValueError
        When ``points`` is not (N, 2), holds a NaN or lies beyond ±1e12 mm.

    Examples
    --------
    >>> b = jacobians_batch(Design.paper(), [[97.5, 80.0], [97.5, 100.0]])  # y_P = L2: type I
    >>> b.J.shape, b.reason.tolist() == [0, REASON_SINGULAR]
    ((2, 2, 2), True)
    """
    return JacobiansBatch(*_core.jacobians_batch(design, as_pairs("points", points)))


def singularity_batch(design: Design, points: Any, *, tol: float = 1e-9) -> SingularityBatch:
    """:func:`singularity` at each of N points.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm.
    tol : float, default 1e-9
        As for :func:`singularity`.

    Returns
    -------
    SingularityBatch
        The kinds, cases, normalised determinants and margins (N,), and the reason (N,).

    Raises
    ------
    ValueError
        As for :func:`jacobians_batch`.

    Examples
    --------
    >>> singularity_batch(Design.paper(), [[97.5, 80.0], [97.5, 0.0]]).kind.tolist()
    ['none', 'type II']
    """
    kind, cases, det_q, det_x, margin, reason = _core.singularity_batch(
        design, as_pairs("points", points), real("tol", tol)
    )
    ok = reason == 0
    # The core codes kind and cases as small integers (exact in float64); "" where unreachable.
    names = np.array([*_core.SINGULARITY_KINDS, ""])
    kinds = names[np.where(ok, kind, len(names) - 1).astype(np.intp)]
    masks, rows = np.unique(np.where(ok, cases, 0).astype(np.intp), return_inverse=True)
    letters = np.array(["".join(c for k, c in enumerate(_CASES) if m >> k & 1) for m in masks])
    return SingularityBatch(kinds, letters[rows.reshape(-1)], det_q, det_x, margin, reason)


def rod_clearance_batch(design: Design, points: Any) -> RodClearanceBatch:
    """:func:`rod_clearance` at each of N points.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm.

    Returns
    -------
    RodClearanceBatch
        The distances and eq. 22 values (N,), the rods (N, 2, 3, 2, 2), and the reason (N,).

    Raises
    ------
    ValueError
        As for :func:`jacobians_batch`.

    Examples
    --------
    >>> b = rod_clearance_batch(Design.paper(), [[97.5, 80.0]])
    >>> b.rods.shape, bool(b.interferes[0])
    ((1, 2, 3, 2, 2), False)
    """
    distance, eq22, rods, reason = _core.rod_clearance_batch(design, as_pairs("points", points))
    return RodClearanceBatch(distance, eq22, rods, design.rod_diameter, reason)


#: The letters of Fig. 9's cases; bit k of the core's cases mask is letter k.
_CASES = "abcdefghi"


def reason_names(code: int) -> list[str]:
    """The constraint names of the bits set in a reason code.

    Parameters
    ----------
    code : int
        A reason code (bits of :data:`REASON_BITS`, and :data:`REASON_SINGULAR`).

    Returns
    -------
    list of str
        The names, in bit order.

    Raises
    ------
    ValueError
        When ``code`` is not an integer in [0, 2³²).

    Examples
    --------
    >>> reason_names(REASON_BITS["reach_A"] | REASON_BITS["theta2"])
    ['reach_A', 'theta2']
    """
    return _core.reason_names(reason_code(code))



REASON_BITS: dict[str, int] = dict(_core.REASON_BITS)

#: The reason bit of the batch forms of the per-pose functions where the pose is reachable but
#: the quantity is singular there (not a constraint, so not in :data:`REASON_BITS`).
REASON_SINGULAR: int = int(_core.SINGULAR_BIT)
