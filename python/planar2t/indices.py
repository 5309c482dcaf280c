"""Local performance indices (Sec. IV-C, IV-D): LCI, the error Jacobian and the error indices.

LECI uses the spectral norm and the Moore–Penrose inverse (eq. 31, ERRATA 6); LEC, LEP and LER
are taken per DOF row with their squares restored (eqs. 32–34, ERRATA 4–5).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from . import _core
from ._arrays import NORMS, as_pairs, real, text
from ._core import Design
from .kinematics import _Batch
from .results import OldDict, Result

FloatArray = npt.NDArray[np.float64]

Norm = Literal["spectral", "frobenius"]


def lci(design: Design, x_P: float, y_P: float) -> float:
    """The local conditioning index LCI = ‖J‖_F ‖J⁻¹‖_F (eq. 23) at a point; independent of x_P.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    float
        LCI ≥ 2 (dimensionless).

    Raises
    ------
    UnreachableError
        When a limb cannot reach the point.
    ValueError
        At a singularity (LCI infinite).

    Examples
    --------
    >>> round(lci(Design.paper(), 97.5, 80.0), 4)
    2.0833
    """
    return _core.local_condition_index(design, real("x_P", x_P), real("y_P", y_P))


def lci_closed_form(L2: float, L4: float, y_P: float) -> float:
    """LCI from y_P and the rod lengths alone: eq. 24 (eq. 25 when L2 = L4).

    Parameters
    ----------
    L2, L4 : float
        The rod lengths (mm).
    y_P : float
        The platform's height (mm), 0 < |y_P| < min(L2, L4).

    Returns
    -------
    float
        LCI (dimensionless), equal to :func:`lci`.

    Raises
    ------
    ValueError
        When y_P is out of that range or a length is not positive.

    Examples
    --------
    >>> round(lci_closed_form(100.0, 100.0, 80.0), 4)
    2.0833
    """
    return _core.lci_closed_form(real("L2", L2), real("L4", L4), real("y_P", y_P))


def error_jacobian(design: Design, x_P: float, y_P: float) -> npt.NDArray[np.float64]:
    """The error Jacobian J_E of eq. 38 at a point.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    ndarray, shape (2, 7)
        Rows Tx, Ty; columns the error sources of eq. 39 (x_A5, x_B5, L2, L3, L4, L5, L6), mm/mm.

    Raises
    ------
    UnreachableError
        When a limb cannot reach the point.
    ValueError
        At a type-II singularity (J_XE singular).

    Examples
    --------
    >>> error_jacobian(Design.paper(), 97.5, 80.0).round(3)[0].tolist()
    [0.5, 0.5, 0.833, 0.5, -0.833, -0.5, 0.0]
    """
    return _core.error_jacobian_at(design, real("x_P", x_P), real("y_P", y_P))


@dataclass(frozen=True)
class ErrorIndices(Result):
    """The error indices of the 2-PPa at a pose (eqs. 31–34), dimensionless. Its error sources
    are all linear, so J_E = J_LE, LLECI = LECI, and LAECI is absent (None).

    Attributes
    ----------
    LECI, LLECI : float
        The error-coupling index of J_E (eq. 31).
    LAECI : None
        No angular source.
    LEC_Tx, LEC_Ty : float
        The error coefficient of each DOF (eq. 32).
    LEP_Tx, LEP_Ty : float
        The error proportion of each DOF (eq. 33).
    LER_TxTy, LER_TyTx : float
        The error ratios Tx/Ty and Ty/Tx (eq. 34).

    Examples
    --------
    >>> e = error_indices(Design.paper(), 97.5, 80.0)
    >>> round(e.LER_TxTy, 4), e.LLECI == e.LECI, e.LAECI
    (1.1195, True, None)
    """

    LECI: float
    LLECI: float
    LAECI: float | None
    LEC_Tx: float
    LEC_Ty: float
    LEP_Tx: float
    LEP_Ty: float
    LER_TxTy: float
    LER_TyTx: float


def error_indices(
    design: Design, x_P: float, y_P: float, *, norm: Norm = "spectral"
) -> ErrorIndices:
    """LECI, LEC, LEP and LER of the 2-PPa at a point (eqs. 31–34).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    x_P, y_P : float
        The platform point (mm).
    norm : {"spectral", "frobenius"}, default "spectral"
        The norm of LECI (the paper's reading is spectral: ERRATA 6).

    Returns
    -------
    ErrorIndices
        The indices, dimensionless.

    Raises
    ------
    UnreachableError
        When a limb cannot reach the point.
    ValueError
        At a singularity (LECI infinite), or for an unknown ``norm``.

    Examples
    --------
    >>> e = error_indices(Design.paper(), 97.5, 80.0)
    >>> round(e.LECI, 4), round(e.LEC_Tx, 4), round(e.LER_TxTy * e.LER_TyTx, 12)
    (1.1195, 1.5456, 1.0)
    """
    leci, lec, lep, ler = _core.error_indices_at(design, real("x_P", x_P), real("y_P", y_P),
                                                 text("norm", norm, NORMS))
    return ErrorIndices(leci, leci, None, lec[0], lec[1], lep[0], lep[1], ler[0], ler[1])


@dataclass(frozen=True)
class ErrorModel(OldDict):
    """The general error model of eqs. 28–31 (see :func:`error_model`).

    Attributes
    ----------
    J_E : ndarray, shape (λ, n_L + n_A)
        The error Jacobian [J_LE J_AE] (eq. 29).
    J_LE : ndarray, shape (λ, n_L)
        Its linear part J_XE⁻¹ J_LES (mm/mm).
    J_AE : ndarray, shape (λ, n_A), or None
        Its angular part J_XE⁻¹ J_AES (mm/rad); None without angular sources.
    LECI, LLECI : float
        The condition indices of J_E and J_LE (eq. 31).
    LAECI : float or None
        That of J_AE; None without angular sources.
    LEC, LEP : ndarray, shape (λ,)
        The error coefficient and proportion of each DOF row (eqs. 32–33).

    Examples
    --------
    >>> m = error_model([[2.0, 0.0], [0.0, 2.0]], [[1.0, 0.0], [0.0, 1.0]])
    >>> m.LEC.tolist(), m.LECI
    ([0.5, 0.5], 1.0)
    """

    J_E: npt.NDArray[np.float64]
    J_LE: npt.NDArray[np.float64]
    J_AE: npt.NDArray[np.float64] | None
    LECI: float
    LLECI: float
    LAECI: float | None
    LEC: npt.NDArray[np.float64]
    LEP: npt.NDArray[np.float64]

    _OLD_CALL = "error_model(...)"


def error_model(
    J_XE: Any, J_LES: Any, J_AES: Any = None, *, norm: Norm = "spectral"
) -> ErrorModel:
    """The general error model of eqs. 28–31 for any mechanism.

    Parameters
    ----------
    J_XE : array_like, shape (λ, λ)
        The platform's Jacobian of the closure (eq. 26).
    J_LES : array_like, shape (λ, n_L)
        The linear error sources' Jacobian (mm/mm).
    J_AES : array_like, shape (λ, n_A), optional
        The angular error sources' Jacobian (mm/rad).
    norm : {"spectral", "frobenius"}
        The norm of the condition indices (the paper's reading is spectral: ERRATA 6).

    Returns
    -------
    ErrorModel
        J_E, J_LE, J_AE, LECI, LLECI, LAECI, LEC and LEP.

    Raises
    ------
    ValueError
        When a matrix is not 2-D, the shapes disagree, J_XE is singular, or J_E is rank
        deficient (an unbounded index).
    TypeError
        When a matrix does not hold real numbers.

    Examples
    --------
    >>> m = error_model([[1.0, 0.0], [0.0, 2.0]], [[1.0, 0.0], [0.0, 1.0]])
    >>> m.J_E.tolist(), m.LAECI is None
    ([[1.0, 0.0], [0.0, 0.5]], True)
    """
    def mat(name: str, m: Any) -> npt.NDArray[np.float64]:
        a = np.asarray(m)
        if a.dtype.kind not in "iuf":
            raise TypeError(f"{name} must hold real numbers, got dtype {a.dtype}")
        if a.ndim != 2:
            raise ValueError(f"{name} must be a 2-D matrix, got shape {a.shape}")
        return np.ascontiguousarray(a, dtype=np.float64)

    aes = None if J_AES is None else mat("J_AES", J_AES)
    r = _core.error_model(mat("J_XE", J_XE), mat("J_LES", J_LES), aes, text("norm", norm, NORMS))
    return ErrorModel(**r)


@dataclass(frozen=True)
class LCIBatch(_Batch):
    """:func:`lci` of N points.

    Attributes
    ----------
    LCI : ndarray, shape (N,)
        NaN where ``reason != 0``.
    reason : ndarray of uint32, shape (N,)
        The reach bits, or :data:`planar2t.REASON_SINGULAR` where LCI is infinite.

    Examples
    --------
    >>> lci_batch(Design.paper(), [[97.5, 80.0]]).LCI.round(4).tolist()
    [2.0833]
    """

    LCI: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class ErrorJacobianBatch(_Batch):
    """:func:`error_jacobian` of N points.

    Attributes
    ----------
    J_E : ndarray, shape (N, 2, 7)
        Rows Tx, Ty; columns the sources of eq. 39 (mm/mm); NaN where ``reason != 0``.
    reason : ndarray of uint32, shape (N,)
        The reach bits, or :data:`planar2t.REASON_SINGULAR` at a type-II singularity.

    Examples
    --------
    >>> error_jacobian_batch(Design.paper(), [[97.5, 80.0]]).J_E.shape
    (1, 2, 7)
    """

    J_E: FloatArray
    reason: npt.NDArray[np.uint32]


@dataclass(frozen=True)
class ErrorIndicesBatch(_Batch):
    """:func:`error_indices` of N points: the fields of :class:`ErrorIndices`, each (N,).

    Attributes
    ----------
    LECI, LLECI : ndarray, shape (N,)
        Equal (every error source of the 2-PPa is linear); NaN where ``reason != 0``.
    LAECI : None
        No angular source.
    LEC_Tx, LEC_Ty, LEP_Tx, LEP_Ty, LER_TxTy, LER_TyTx : ndarray, shape (N,)
        NaN where ``reason != 0``.
    reason : ndarray of uint32, shape (N,)
        The reach bits, or :data:`planar2t.REASON_SINGULAR` where LECI is infinite.

    Examples
    --------
    >>> error_indices_batch(Design.paper(), [[97.5, 80.0]]).LER_TxTy.round(4).tolist()
    [1.1195]
    """

    LECI: FloatArray
    LLECI: FloatArray
    LAECI: None
    LEC_Tx: FloatArray
    LEC_Ty: FloatArray
    LEP_Tx: FloatArray
    LEP_Ty: FloatArray
    LER_TxTy: FloatArray
    LER_TyTx: FloatArray
    reason: npt.NDArray[np.uint32]


def lci_batch(design: Design, points: Any) -> LCIBatch:
    """:func:`lci` at each of N points; equal to the scalar call to the bit where that returns.
    Parallel and without the GIL when large.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm.

    Returns
    -------
    LCIBatch
        LCI and the reason, each (N,).

    Raises
    ------
    ValueError
        When ``points`` is not (N, 2), holds a NaN or lies beyond ±1e12 mm.

    Examples
    --------
    >>> b = lci_batch(Design.paper(), [[97.5, 80.0], [97.5, 0.0], [97.5, 150.0]])
    >>> b.LCI.round(4).tolist()[0], b.reason.tolist()[1:] == [_core.SINGULAR_BIT, 3]
    (2.0833, True)
    """
    return LCIBatch(*_core.lci_batch(design, as_pairs("points", points)))


def error_jacobian_batch(design: Design, points: Any) -> ErrorJacobianBatch:
    """:func:`error_jacobian` at each of N points.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm.

    Returns
    -------
    ErrorJacobianBatch
        J_E (N, 2, 7) and the reason (N,).

    Raises
    ------
    ValueError
        When ``points`` is not (N, 2), holds a NaN or lies beyond ±1e12 mm.

    Examples
    --------
    >>> error_jacobian_batch(Design.paper(), [[97.5, 80.0]]).J_E.shape
    (1, 2, 7)
    """
    return ErrorJacobianBatch(*_core.error_jacobian_batch(design, as_pairs("points", points)))


def error_indices_batch(design: Design, points: Any, *, norm: Norm = "spectral") -> ErrorIndicesBatch:
    """:func:`error_indices` at each of N points.

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P), mm.
    norm : {"spectral", "frobenius"}, default "spectral"
        As for :func:`error_indices`.

    Returns
    -------
    ErrorIndicesBatch
        The indices and the reason, each (N,).

    Raises
    ------
    ValueError
        When ``points`` is not (N, 2), holds a NaN or lies beyond ±1e12 mm.

    Examples
    --------
    >>> b = error_indices_batch(Design.paper(), [[97.5, 80.0]])
    >>> bool(b.LECI[0] == error_indices(Design.paper(), 97.5, 80.0).LECI)
    True
    """
    leci, *rest = _core.error_indices_batch(design, as_pairs("points", points), text("norm", norm, NORMS))
    return ErrorIndicesBatch(leci, leci, None, *rest)  # type: ignore[arg-type]
