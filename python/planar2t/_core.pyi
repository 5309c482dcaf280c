# Type stubs of the Rust extension planar2t._core (checked by mypy.stubtest in the tests).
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
    def paper() -> Design: ...
    @property
    def L1(self) -> float: ...
    @property
    def L2(self) -> float: ...
    @property
    def L3(self) -> float: ...
    @property
    def L4(self) -> float: ...
    @property
    def L5(self) -> float: ...
    @property
    def L6(self) -> float: ...
    @property
    def rod_diameter(self) -> float: ...
    @property
    def x_A5_range(self) -> tuple[float, float]: ...
    @property
    def x_B5_range(self) -> tuple[float, float]: ...
    @property
    def theta1_range(self) -> tuple[float, float]: ...
    @property
    def theta2_range(self) -> tuple[float, float]: ...
    @property
    def limb_planes(self) -> tuple[int, int]: ...
    def is_symmetric(self) -> bool: ...
    def limbs_coplanar(self) -> bool: ...
    def to_dict(self) -> dict[str, Any]: ...
    def replace(self, **changes: Any) -> Design: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Grid:
    def __new__(
        cls,
        x_range: tuple[float, float],
        y_range: tuple[float, float],
        step: float = 1.0,
        x_anchor: float = 0.0,
        y_anchor: float = 0.0,
    ) -> Grid: ...
    @staticmethod
    def paper() -> Grid: ...
    @property
    def step(self) -> float: ...
    @property
    def nx(self) -> int: ...
    @property
    def ny(self) -> int: ...
    @property
    def shape(self) -> tuple[int, int]: ...
    @property
    def x_anchor(self) -> float: ...
    @property
    def y_anchor(self) -> float: ...
    @property
    def x(self) -> _F: ...
    @property
    def y(self) -> _F: ...
    def __len__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...
    def __eq__(self, value: object, /) -> bool: ...

def _design_from_dict(cls: Any, d: dict[str, Any]) -> Any: ...
@final
class IKSolution:
    """Joint values for a platform point: sliders x_A5, x_B5 (mm), passive angles theta1, theta2 (rad)."""

    def __new__(cls, x_A5: float, x_B5: float, theta1: float, theta2: float) -> IKSolution: ...
    @property
    def x_A5(self) -> float: ...
    @property
    def x_B5(self) -> float: ...
    @property
    def theta1(self) -> float: ...
    @property
    def theta2(self) -> float: ...
    def to_dict(self) -> dict[str, float]: ...
    def __reduce__(self) -> tuple[Any, tuple[float, float, float, float]]: ...

@final
class FKSolution:
    """The platform point x_P, y_P (mm) for given sliders, and the passive angles theta1, theta2 (rad)."""

    def __new__(cls, x_P: float, y_P: float, theta1: float, theta2: float) -> FKSolution: ...
    @property
    def x_P(self) -> float: ...
    @property
    def y_P(self) -> float: ...
    @property
    def theta1(self) -> float: ...
    @property
    def theta2(self) -> float: ...
    def to_dict(self) -> dict[str, float]: ...
    def __reduce__(self) -> tuple[Any, tuple[float, float, float, float]]: ...

def ik(design: Design, x_P: float, y_P: float, *, check_limits: bool = True) -> IKSolution: ...
def ik_batch(
    design: Design, points: Any, check_limits: bool = True, out: Any | None = None
) -> _Joints: ...
def fk(
    design: Design, x_A5: float, x_B5: float, *, mode: str = "up", check_limits: bool = True
) -> FKSolution: ...
def fk_batch(
    design: Design, joints: Any, mode: str = "up", check_limits: bool = True, out: Any | None = None
) -> _Joints: ...
def fk_perturbed(
    design: Design, joints: _F, perturbations: _F, mode: str = "up"
) -> tuple[_F, _F, _U]: ...
def jacobians(design: Design, x_P: float, y_P: float) -> tuple[_F, _F, _F]: ...
def singularity(design: Design, x_P: float, y_P: float, tol: float = 1e-9) -> _Singularity: ...
def classify_singularity(
    L2: float, L4: float, theta1: float, theta2: float, tol: float = 1e-9
) -> _Singularity: ...
def local_condition_index(design: Design, x_P: float, y_P: float) -> float: ...
def lci_closed_form(L2: float, L4: float, y_P: float) -> float: ...
def error_jacobian_at(design: Design, x_P: float, y_P: float) -> _F: ...
def error_indices_at(
    design: Design, x_P: float, y_P: float, norm: str = "spectral"
) -> tuple[float, list[float], list[float], list[float]]: ...
def error_model(J_XE: Any, J_LES: Any, J_AES: Any = None, norm: str = "spectral") -> dict[str, Any]: ...
def rod_segments(design: Design, x_P: float, y_P: float) -> _F: ...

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
    """LECI, LEC_Tx, LEC_Ty, LEP_Tx, LEP_Ty, LER_Tx/Ty, LER_Ty/Tx (N,) and the reason (N,)."""
def singularity_batch(
    design: Design, points: Any, tol: float = 1e-9
) -> tuple[_F, _F, _F, _F, _F, _U]:
    """(kind code into SINGULARITY_KINDS, cases mask (bit k: letter 'a' + k), det_JQ, det_JX,
    margin) (N,) and the reason (N,)."""
def rod_clearance_batch(design: Design, points: Any) -> tuple[_F, _F, _F, _U]:
    """distance, eq22 (N,) and rods (N, 2, 3, 2, 2), mm, and the reason (N,)."""
def interference(design: Design, x_P: float, y_P: float) -> tuple[float, float]: ...
def workspace_map(
    design: Design,
    grid: Grid,
    fields: list[str] | None = None,
    norm: str = "spectral",
    path: str = "rows",
) -> tuple[_U, dict[str, _F]]: ...
def global_indices_of(
    design: Design, grid: Grid, norm: str = "spectral", path: str = "rows"
) -> dict[str, Any]: ...
def exact_workspace_of(
    design: Design, y_max: float | None = None
) -> tuple[tuple[float, float], float] | None: ...
def reason_names(code: int) -> list[str]: ...
def reason_text(code: int) -> str: ...

# Screw algebra (rust/src/screw.rs): screws are (N, 6) rows [s; s0]; systems come back as
# orthonormal bases; ranks count singular values above SCREW_TOL times the largest.
SCREW_TOL: float

def screw_reciprocal_products(a: _F, b: _F) -> _F: ...
def screw_span(screws: _F, tol: float = ...) -> _F: ...
def screw_rank(screws: _F, tol: float = ...) -> int: ...
def screw_reciprocal(screws: _F, tol: float = ...) -> _F: ...
def screw_intersection(systems: Sequence[_F], tol: float = ...) -> _F: ...
def screw_union(systems: Sequence[_F], tol: float = ...) -> _F: ...
def screw_describe(screws: _F, kind: Literal["twist", "wrench"], tol: float = ...) -> str: ...
def screw_motion_labels(twists: _F, tol: float = ...) -> list[str]: ...
def screw_loop_mobility(limbs: Sequence[_F], tol: float = ...) -> int: ...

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
    def __new__(
        cls,
        name: str,
        limbs: Sequence[_LimbArgs],
        rod_diameter: float = 4.0,
        error_sources: Sequence[tuple[str, Sequence[tuple[int, float]]]] | None = None,
    ) -> Mechanism: ...
    @staticmethod
    def from_design(design: Design) -> Mechanism: ...
    def to_args(
        self,
    ) -> tuple[str, list[_LimbArgs], float, list[tuple[str, list[tuple[int, float]]]]]: ...
    @property
    def name(self) -> str: ...
    @property
    def error_source_names(self) -> list[str]: ...
    @property
    def uniform_source_names(self) -> list[str]: ...
    @property
    def has_rows(self) -> bool: ...

def mechanism_ik(mech: Mechanism, x_P: float, y_P: float) -> tuple[list[float], list[float], int]: ...
def mechanism_ik_batch(mech: Mechanism, points: Any) -> tuple[_F, _U]: ...
def mechanism_fk(mech: Mechanism, q_A: float, q_B: float) -> list[_State]: ...
def mechanism_jacobians(mech: Mechanism, x_P: float, y_P: float) -> dict[str, Any]: ...
def mechanism_error_jacobian(mech: Mechanism, x_P: float, y_P: float) -> _F: ...
def mechanism_fk_perturbed(
    mech: Mechanism, x_P: float, y_P: float, deltas: _F
) -> tuple[_F, npt.NDArray[np.bool_]]: ...
def mechanism_workspace_map(
    mech: Mechanism, grid: Grid, norm: str = "spectral", path: str = "nodes"
) -> tuple[_U, dict[str, _F]]: ...
def mechanism_global_indices(
    mech: Mechanism, grid: Grid, norm: str = "spectral", path: str = "nodes", min_margin: float = 0.0
) -> dict[str, Any]: ...
def mechanism_reason_text(code: int) -> str: ...
