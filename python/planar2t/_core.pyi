# Type stubs of the Rust extension planar2t._core (checked by mypy.stubtest in the tests).
# Their docstrings are the ones the API reference shows: pdoc executes this file, hence the
# postponed annotations (classes name themselves before they are defined).
from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base, final

_F = npt.NDArray[np.float64]
_U = npt.NDArray[np.uint32]
_Joints = tuple[_F, _F, _F, _F, _U]
_Singularity = tuple[str, str, float, float, float]

__all__ = [
    "Design",
    "Grid",
    "IKSolution",
    "FKSolution",
    "_design_from_dict",
    "ik",
    "ik_batch",
    "fk",
    "fk_batch",
    "jacobians",
    "singularity",
    "classify_singularity",
    "local_condition_index",
    "lci_closed_form",
    "error_jacobian_at",
    "error_indices_at",
    "error_model",
    "rod_segments",
    "interference",
    "workspace_map",
    "global_indices_of",
    "exact_workspace_of",
    "reason_names",
    "reason_text",
    "fk_perturbed",
    "REASON_BITS",
    "MAP_FIELDS",
    "ERROR_SOURCES",
    "screw_reciprocal_products",
    "screw_span",
    "screw_rank",
    "screw_reciprocal",
    "screw_intersection",
    "screw_union",
    "screw_describe",
    "screw_motion_labels",
    "screw_loop_mobility",
    "SCREW_TOL",
    "Mechanism",
    "mechanism_ik",
    "mechanism_ik_batch",
    "mechanism_fk",
    "mechanism_jacobians",
    "mechanism_error_jacobian",
    "mechanism_fk_perturbed",
    "mechanism_workspace_map",
    "mechanism_global_indices",
    "mechanism_reason_text",
    "MECHANISM_FIELDS",
    "MECHANISM_SINGULARITY_MARGIN",
    "MECHANISM_REASON_BITS",
    "MECHANISM_LIMIT_TOLERANCE",
    "jacobians_batch",
    "lci_batch",
    "error_jacobian_batch",
    "error_indices_batch",
    "singularity_batch",
    "rod_clearance_batch",
    "SINGULARITY_KINDS",
    "SINGULAR_BIT",
]

REASON_BITS: dict[str, int]
MAP_FIELDS: list[str]
ERROR_SOURCES: list[str]
SINGULARITY_KINDS: list[str]
SINGULAR_BIT: int

@disjoint_base
class Design:
    """A 2-PPa design: link lengths (mm), joint ranges (mm, rad), rod diameter, limb planes.

    Parameters
    ----------
    L1 : float, optional
        Length of the base rail (mm); the default strokes lie on [0, L1].
    L2, L4 : float, optional
        Rod lengths of the parallelograms of limb A (A1A2 = A3A4) and limb B (B1B2 = B3B4)
        (mm); L4 defaults to L2.
    L3, L5 : float, optional
        Half lengths of the bars of limb A (A1A3 = A2A4 = 2·L3) and limb B (B1B3 = B2B4 =
        2·L5) (mm); L5 defaults to L3.
    L6 : float, optional
        X offset from A4 (and B2) to the platform point P (mm); defaults to −L3.
    rod_diameter : float, optional
        Diameter of the rods (mm), for the interference check (eq. 21).
    x_A5_range, x_B5_range : tuple of two float, optional
        Slider strokes (mm); default [L3, L1 − L3 − L5] and [L3 + L5, L1 − L5].
    theta1_range, theta2_range : tuple of two float, optional
        Ranges of the passive angles (rad); default [π/36, 17π/36] and [19π/36, 35π/36].
    limb_planes : tuple of two int, optional
        The plane (layer along Z) of each limb; rods of the two limbs can touch only when equal.

    Raises
    ------
    ValueError
        A parameter that breaks a rule (a length that is not positive and finite, an empty or
        reversed range, an angle range outside [−π, π]); the message names the parameter, its
        value and the rule.

    Examples
    --------
    >>> import planar2t as p2t
    >>> d = p2t.Design.paper()
    >>> d.L1, d.L2, d.x_A5_range
    (195.0, 100.0, (22.5, 150.0))
    >>> p2t.Design(L2=120.0).L4
    120.0
    """

    def __new__(
        cls,
        L1: float = 195.0,
        L2: float = 100.0,
        L3: float = 22.5,
        L4: float | None = None,
        L5: float | None = None,
        L6: float | None = None,
        rod_diameter: float = 4.0,
        x_A5_range: tuple[float, float] | None = None,
        x_B5_range: tuple[float, float] | None = None,
        theta1_range: tuple[float, float] | None = None,
        theta2_range: tuple[float, float] | None = None,
        limb_planes: tuple[int, int] = ...,
    ) -> Design: ...
    @staticmethod
    def paper() -> Design:
        """The prototype of Sec. IV-B: L1 = 195, L2 = L4 = 100, L3 = L5 = 22.5, L6 = −L3 mm, 4 mm rods, limbs
        in different planes.
        """
    @property
    def L1(self) -> float:
        """Length of the base rail (mm)."""
    @property
    def L2(self) -> float:
        """Rod length of limb A's parallelogram, A1A2 = A3A4 (mm)."""
    @property
    def L3(self) -> float:
        """Half length of limb A's bars, A1A3 = A2A4 = 2·L3 (mm)."""
    @property
    def L4(self) -> float:
        """Rod length of limb B's parallelogram, B1B2 = B3B4 (mm)."""
    @property
    def L5(self) -> float:
        """Half length of limb B's bars, B1B3 = B2B4 = 2·L5 (mm)."""
    @property
    def L6(self) -> float:
        """X offset from A4 (and B2) to the platform point P (mm)."""
    @property
    def rod_diameter(self) -> float:
        """Diameter of the rods, for the interference check of eq. 21 (mm)."""
    @property
    def x_A5_range(self) -> tuple[float, float]:
        """Stroke of slider A5, (low, high) mm."""
    @property
    def x_B5_range(self) -> tuple[float, float]:
        """Stroke of slider B5, (low, high) mm."""
    @property
    def theta1_range(self) -> tuple[float, float]:
        """Range of θ1, the slope of A3A4 from +X, (low, high) rad."""
    @property
    def theta2_range(self) -> tuple[float, float]:
        """Range of θ2, the slope of B3B4 from +X, (low, high) rad."""
    @property
    def limb_planes(self) -> tuple[int, int]:
        """The plane (layer along Z) of each limb."""
    def is_symmetric(self) -> bool:
        """Whether L2 = L4 and L3 = L5: the mirror-symmetric case of eq. 25."""
    def limbs_coplanar(self) -> bool:
        """Whether both limbs move in one plane (so that their rods can interfere)."""
    def to_dict(self) -> dict[str, Any]:
        """Every parameter by name (mm, rad), as :class:`Design` takes them."""
    def replace(self, **changes: Any) -> Design:
        """A copy with the given parameters changed and every other one (joint ranges included) kept."""
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Grid:
    """A grid of platform positions (mm): nodes at anchor + k·step inside closed bounds.

    Parameters
    ----------
    x_range, y_range : tuple of two float
        Closed bounds of x_P and y_P (mm), low <= high.
    step : float, optional
        Node spacing (mm), > 0.
    x_anchor, y_anchor : float, optional
        A point the lattice passes through (mm); nodes are anchor + k·step.

    Raises
    ------
    ValueError
        Reversed or non-finite bounds, a step that is not positive, or a grid with no node.

    Examples
    --------
    >>> import planar2t as p2t
    >>> g = p2t.Grid((0.0, 10.0), (0.0, 5.0), step=2.5)
    >>> g.shape, g.x.tolist(), len(g)
    ((3, 5), [0.0, 2.5, 5.0, 7.5, 10.0], 15)
    """

    def __new__(
        cls,
        x_range: tuple[float, float],
        y_range: tuple[float, float],
        step: float = 1.0,
        x_anchor: float = 0.0,
        y_anchor: float = 0.0,
    ) -> Grid: ...
    @staticmethod
    def paper() -> Grid:
        """The grid of the paper's global indices (ERRATA): step 1 mm, x_P in {22.5, …, 172.5}, y_P in {0, …,
        95}.
        """
    @property
    def step(self) -> float:
        """Node spacing (mm)."""
    @property
    def nx(self) -> int:
        """Number of nodes along X."""
    @property
    def ny(self) -> int:
        """Number of nodes along Y."""
    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx), the shape of the maps over the grid."""
    @property
    def x_anchor(self) -> float:
        """X of a point the lattice passes through (mm)."""
    @property
    def y_anchor(self) -> float:
        """Y of a point the lattice passes through (mm)."""
    @property
    def x(self) -> _F:
        """The nodes' x_P values, shape (nx,) mm."""
    @property
    def y(self) -> _F:
        """The nodes' y_P values, shape (ny,) mm."""
    def __len__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...
    def __eq__(self, value: object, /) -> bool: ...

def _design_from_dict(cls: Any, d: dict[str, Any]) -> Any: ...
@final
class IKSolution:
    """Joint values for a platform point: sliders x_A5, x_B5 (mm), passive angles theta1, theta2 (rad).

    Parameters
    ----------
    x_A5, x_B5 : float
        Slider positions (mm, model frame).
    theta1, theta2 : float
        Slopes of the rods A3A4 and B3B4 from +X (rad).

    Examples
    --------
    >>> import planar2t as p2t
    >>> s = p2t.ik(p2t.Design.paper(), 110.0, 90.0)
    >>> round(s.x_A5, 3), round(s.x_B5, 3), round(s.theta1, 4)
    (66.411, 153.589, 1.1198)
    """

    def __new__(cls, x_A5: float, x_B5: float, theta1: float, theta2: float) -> IKSolution: ...
    @property
    def x_A5(self) -> float:
        """Slider A5 (mm)."""
    @property
    def x_B5(self) -> float:
        """Slider B5 (mm)."""
    @property
    def theta1(self) -> float:
        """Slope of A3A4 from +X (rad)."""
    @property
    def theta2(self) -> float:
        """Slope of B3B4 from +X (rad)."""
    def to_dict(self) -> dict[str, float]:
        """The four values by name."""
    def __reduce__(self) -> tuple[Any, tuple[float, float, float, float]]: ...

@final
class FKSolution:
    """The platform point x_P, y_P (mm) for given sliders, and the passive angles theta1, theta2 (rad).

    Parameters
    ----------
    x_P, y_P : float
        The platform point (mm, model frame).
    theta1, theta2 : float
        Slopes of the rods A3A4 and B3B4 from +X (rad).

    Examples
    --------
    >>> import planar2t as p2t
    >>> s = p2t.fk(p2t.Design.paper(), 66.41101056459325, 153.58898943540675)
    >>> round(s.x_P, 9), round(s.y_P, 9)
    (110.0, 90.0)
    """

    def __new__(cls, x_P: float, y_P: float, theta1: float, theta2: float) -> FKSolution: ...
    @property
    def x_P(self) -> float:
        """Platform point, X (mm)."""
    @property
    def y_P(self) -> float:
        """Platform point, Y (mm)."""
    @property
    def theta1(self) -> float:
        """Slope of A3A4 from +X (rad)."""
    @property
    def theta2(self) -> float:
        """Slope of B3B4 from +X (rad)."""
    def to_dict(self) -> dict[str, float]:
        """The four values by name."""
    def __reduce__(self) -> tuple[Any, tuple[float, float, float, float]]: ...

def ik(design: Design, x_P: float, y_P: float, *, check_limits: bool = True) -> IKSolution:
    """Inverse kinematics (eqs. 10, 13; θ2 obtuse, ERRATA 1) of one point (mm); raises UnreachableError
    naming the constraint.
    """
def ik_batch(
    design: Design, points: Any, check_limits: bool = True, out: Any | None = None
) -> _Joints:
    """Inverse kinematics of (N, 2) points (mm): x_A5, x_B5, theta1, theta2 (N,) and the reason (N,), NaN
    where unreachable.
    """
def fk(
    design: Design, x_A5: float, x_B5: float, *, mode: str = "up", check_limits: bool = True
) -> FKSolution:
    """Forward kinematics (eqs. 17–18) of the sliders (mm) in assembly mode "up" or "down"."""
def fk_batch(
    design: Design, joints: Any, mode: str = "up", check_limits: bool = True, out: Any | None = None
) -> _Joints:
    """Forward kinematics of (N, 2) slider pairs (mm): x_P, y_P, theta1, theta2 (N,) and the reason (N,)."""
def fk_perturbed(
    design: Design, joints: _F, perturbations: _F, mode: str = "up"
) -> tuple[_F, _F, _U]:
    """FK of (N, 2) joints with (N, 7) perturbations of the error sources (ERROR_SOURCES, mm): x_P, y_P (N,)
    and the reason (N,).
    """
def jacobians(design: Design, x_P: float, y_P: float) -> tuple[_F, _F, _F]:
    """(J_Q, J_X, J) of eqs. 19–20 at a point, each (2, 2); joint limits not applied."""
def singularity(design: Design, x_P: float, y_P: float, tol: float = 1e-9) -> _Singularity:
    """(kind, cases, det_JQ_normalised, det_JX_normalised, margin) of the pose at a point (Sec. IV-A,
    Fig. 9)."""
def classify_singularity(
    L2: float, L4: float, theta1: float, theta2: float, tol: float = 1e-9
) -> _Singularity:
    """(kind, cases, det_JQ_normalised, det_JX_normalised, margin) of a configuration given by rod
    lengths (mm) and angles (rad)."""
def local_condition_index(design: Design, x_P: float, y_P: float) -> float:
    """LCI = ‖J‖_F ‖J⁻¹‖_F (eq. 23) at a point; independent of x_P."""
def lci_closed_form(L2: float, L4: float, y_P: float) -> float:
    """LCI from y_P and the rod lengths L2, L4 alone (mm): eq. 24 (eq. 25 when L2 = L4)."""
def error_jacobian_at(design: Design, x_P: float, y_P: float) -> _F:
    """J_E of eq. 38, shape (2, 7): rows Tx, Ty; columns the error sources of eq. 39 (ERROR_SOURCES)."""
def error_indices_at(
    design: Design, x_P: float, y_P: float, norm: str = "spectral"
) -> tuple[float, list[float], list[float], list[float]]:
    """(LECI, LEC, LEP, LER) at a point (eqs. 31–34): LEC and LEP as [Tx, Ty], LER as [Tx/Ty, Ty/Tx]."""
def error_model(J_XE: Any, J_LES: Any, J_AES: Any = None, norm: str = "spectral") -> dict[str, Any]:
    """The general error model (eqs. 28–31) from J_XE, J_LES and optionally J_AES, as a dict."""
def rod_segments(design: Design, x_P: float, y_P: float) -> _F:
    """The rods at a pose, (2 limbs, 3 rods, 2 ends, xy) mm."""

# Batch forms of the per-pose functions: (N, 2) points in, the fields then the reason out.
def jacobians_batch(design: Design, points: Any) -> tuple[_F, _F, _F, _U]:
    """(J_Q, J_X, J) of shape (N, 2, 2) and the reason (N,); NaN and SINGULAR_BIT at type I."""
def lci_batch(design: Design, points: Any) -> tuple[_F, _U]:
    """LCI (N,) and the reason (N,); NaN and SINGULAR_BIT where LCI is infinite."""
def error_jacobian_batch(design: Design, points: Any) -> tuple[_F, _U]:
    """J_E (N, 2, 7) and the reason (N,); NaN and SINGULAR_BIT at type II."""
def error_indices_batch(
    design: Design, points: Any, norm: str = "spectral"
) -> tuple[_F, _F, _F, _F, _F, _F, _F, _U]:
    """LECI, LEC_Tx, LEC_Ty, LEP_Tx, LEP_Ty, LER_TxTy, LER_TyTx (N,) and the reason (N,)."""
def singularity_batch(
    design: Design, points: Any, tol: float = 1e-9
) -> tuple[_F, _F, _F, _F, _F, _U]:
    """(kind code into SINGULARITY_KINDS, cases mask (bit k: letter 'a' + k), det_JQ_normalised,
    det_JX_normalised, margin) (N,) and the reason (N,).
    """
def rod_clearance_batch(design: Design, points: Any) -> tuple[_F, _F, _F, _U]:
    """distance, eq22 (N,) and rods (N, 2, 3, 2, 2), mm, and the reason (N,)."""
def interference(design: Design, x_P: float, y_P: float) -> tuple[float, float]:
    """(distance, eq22) at a pose (mm): the closest rods of the two limbs in one plane (inf in different
    planes) and |A4B2| of eq. 22.
    """
def workspace_map(
    design: Design,
    grid: Grid,
    fields: list[str] | None = None,
    norm: str = "spectral",
    path: str = "rows",
) -> tuple[_U, dict[str, _F]]:
    """The reason code (ny, nx) and the requested MAP_FIELDS maps (ny, nx) over a grid; NaN outside the
    workspace.
    """
def global_indices_of(
    design: Design, grid: Grid, norm: str = "spectral", path: str = "rows"
) -> dict[str, Any]:
    """Workspace area (mm²) and the global indices (means and ranges of LCI, LECI; GEC, GEP, GER) over a
    grid, as a dict.
    """
def exact_workspace_of(
    design: Design, y_max: float | None = None
) -> tuple[tuple[float, float], float] | None:
    """((y_low, y_high) mm, area mm²) of the continuous workspace without a grid, or None if empty."""
def reason_names(code: int) -> list[str]:
    """The names of the bits set in a reason code (see REASON_BITS)."""
def reason_text(code: int) -> str:
    """A readable sentence for a reason code, one clause per violated constraint."""

# Screw algebra (rust/src/screw.rs): screws are (N, 6) rows [s; s0]; systems come back as
# orthonormal bases; ranks count singular values above SCREW_TOL times the largest.
SCREW_TOL: float

def screw_reciprocal_products(a: _F, b: _F) -> _F:
    """The matrix a_i ∘ b_j (N, M) of the reciprocal products of two sets of (·, 6) screws (eqs. 5–7)."""
def screw_span(screws: _F, tol: float = ...) -> _F:
    """An orthonormal basis (r, 6) of the span of (N, 6) screws."""
def screw_rank(screws: _F, tol: float = ...) -> int:
    """The dimension of the span of (N, 6) screws."""
def screw_reciprocal(screws: _F, tol: float = ...) -> _F:
    """The reciprocal system (6 − r, 6) of (N, 6) screws."""
def screw_intersection(systems: Sequence[_F], tol: float = ...) -> _F:
    """The intersection of screw systems (eq. 2), an orthonormal basis (r, 6)."""
def screw_union(systems: Sequence[_F], tol: float = ...) -> _F:
    """The union (sum) of screw systems (eq. 1), an orthonormal basis (r, 6)."""
def screw_describe(screws: _F, kind: Literal["twist", "wrench"], tol: float = ...) -> str:
    """A readable description of a twist or wrench system, e.g. "3 couples + 1 force along Z"."""
def screw_motion_labels(twists: _F, tol: float = ...) -> list[str]:
    """The motion type of a twist system, e.g. ["Tx", "Ty", "Rz"]."""
def screw_loop_mobility(limbs: Sequence[_F], tol: float = ...) -> int:
    """g − rank of the closure equations of limbs ((g_i, 6) joint twists each) between one base and one
    platform.
    """

# The general mechanism engine (rust/src/mechanism/): a joint is (type, angle or rod, half_bar,
# offset, range); a limb (base, joints, attach, actuated, locked, branch, plane, carriage).
_JointArgs = tuple[str, float, float, tuple[float, float], tuple[float, float]]
_LimbArgs = tuple[
    tuple[float, float],
    Sequence[_JointArgs],
    tuple[float, float],
    int,
    tuple[int, float] | None,
    int,
    int,
    float,
]
_State = tuple[tuple[float, float], list[float], list[float]]

MECHANISM_FIELDS: list[str]
MECHANISM_SINGULARITY_MARGIN: float
MECHANISM_REASON_BITS: dict[str, int]
MECHANISM_LIMIT_TOLERANCE: float

@final
class Mechanism:
    """A two-limb planar mechanism of P, R and Pa joints for the general engine (build it with
    planar2t.mechanism.Mechanism).
    """

    def __new__(
        cls,
        name: str,
        limbs: Sequence[_LimbArgs],
        rod_diameter: float = 4.0,
        error_sources: Sequence[tuple[str, Sequence[tuple[int, float]]]] | None = None,
    ) -> Mechanism: ...
    @staticmethod
    def from_design(design: Design) -> Mechanism:
        """The 2-PPa of a :class:`Design` as a general mechanism."""
    def to_args(
        self,
    ) -> tuple[str, list[_LimbArgs], float, list[tuple[str, list[tuple[int, float]]]]]:
        """The constructor's arguments, (name, limbs, rod_diameter, error_sources)."""
    @property
    def name(self) -> str:
        """The mechanism's name, e.g. "PPa-PPa"."""
    @property
    def error_source_names(self) -> list[str]:
        """The names of the error sources (the columns of the error Jacobian)."""
    @property
    def uniform_source_names(self) -> list[str]:
        """The names of the uniform error sources, whatever error_sources names."""
    @property
    def has_rows(self) -> bool:
        """True when the row path applies (both limbs actuated by sliders on the rail)."""

def mechanism_ik(mech: Mechanism, x_P: float, y_P: float) -> tuple[list[float], list[float], int]:
    """IK on the working branches: joints of limb A, joints of limb B (mm or rad), reason code."""
def mechanism_ik_batch(mech: Mechanism, points: Any) -> tuple[_F, _U]:
    """IK of (N, 2) points (mm): the actuated joints (N, 2) and the reason (N,), NaN where it fails."""
def mechanism_fk(mech: Mechanism, q_A: float, q_B: float) -> list[_State]:
    """Every assembly for the actuated joints, highest y_P first: ((x_P, y_P), joints A, joints B)."""
def mechanism_jacobians(mech: Mechanism, x_P: float, y_P: float) -> dict[str, Any]:
    """The Jacobians of the general mechanism at a point, as a dict."""
def mechanism_error_jacobian(mech: Mechanism, x_P: float, y_P: float) -> _F:
    """The error Jacobian (2, n_sources) at a point: platform error (mm) per error source."""
def mechanism_fk_perturbed(
    mech: Mechanism, x_P: float, y_P: float, deltas: _F
) -> tuple[_F, npt.NDArray[np.bool_]]:
    """FK at a pose with (N, n_sources) perturbations (mm): points (N, 2) and whether each assembled (N,)."""
def mechanism_workspace_map(
    mech: Mechanism, grid: Grid, norm: str = "spectral", path: str = "nodes"
) -> tuple[_U, dict[str, _F]]:
    """The reason code (ny, nx) and the MECHANISM_FIELDS maps (ny, nx) over a grid."""
def mechanism_global_indices(
    mech: Mechanism, grid: Grid, norm: str = "spectral", path: str = "nodes", min_margin: float = 0.0
) -> dict[str, Any]:
    """Workspace area (mm²) and the global indices of the general mechanism over a grid, as a dict."""
def mechanism_reason_text(code: int) -> str:
    """A readable sentence for a reason code of the general engine (MECHANISM_REASON_BITS)."""
