"""planar2t: planar parallel robots with pure translations, after Zou et al.

Type synthesis by screw theory, the 2-PPa robot's kinematics, singularities, workspace and
error indices (a Rust core), and its hardware: a Dynamixel Protocol 2.0 driver and emulator.
Units are millimetres and radians throughout.

>>> import planar2t as p2t
>>> d = p2t.Design.paper()
>>> s = p2t.ik(d, 110.0, 90.0)
>>> round(s.x_A5, 3)
66.411
"""

from __future__ import annotations

import logging

from . import family, mechanism, synthesis
from ._core import Design, Grid
from .control import PAPER_GAINS, JointPID, OpenLoop, PIDGains, Trajectory, paper_circle
from .design import design_from_mapping, design_to_toml, load_design, save_design
from .errors import UnreachableError
from .experiment import RMSE, ExperimentResult, run_trajectory
from .indices import (
    ErrorIndices,
    ErrorIndicesBatch,
    ErrorJacobianBatch,
    ErrorModel,
    LCIBatch,
    error_indices,
    error_indices_batch,
    error_jacobian,
    error_jacobian_batch,
    error_model,
    lci,
    lci_batch,
    lci_closed_form,
)
from .kinematics import (
    REASON_BITS,
    REASON_SINGULAR,
    FKBatch,
    FKSolution,
    IKBatch,
    IKSolution,
    Jacobians,
    JacobiansBatch,
    RodClearance,
    RodClearanceBatch,
    Singularity,
    SingularityBatch,
    classify_singularity,
    fk,
    fk_batch,
    ik,
    ik_batch,
    jacobians,
    jacobians_batch,
    reason_names,
    rod_clearance,
    rod_clearance_batch,
    singularity,
    singularity_batch,
)
from .mechanism import Mechanism, load_mechanism, save_mechanism
from .montecarlo import (
    DofAgreement,
    MonteCarloResult,
    MonteCarloSummary,
    montecarlo,
    montecarlo_figure,
    montecarlo_scan,
    montecarlo_scan_figure,
)
from .pareto import pareto_figure, pareto_front
from .robot import Robot, RobotError, SafetyError, Transmission, emulator_session
from .sweeps import DesignSamples, GridSpec, grid_designs, lhs_designs, sweep
from .synthesis import compare_with_paper, synthesize
from .workspace import (
    ExactWorkspace,
    GlobalIndices,
    Workspace,
    design_grid,
    exact_workspace,
    global_indices,
    workspace,
)

__version__ = "0.2.0"

# A library is silent unless its user asks: records of "planar2t.*" go nowhere by default (not to
# logging's last-resort stderr handler); the CLI's -v, or the application's own configuration,
# shows them.
logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "PAPER_GAINS",
    "REASON_BITS",
    "REASON_SINGULAR",
    "Design",
    "DesignSamples",
    "ErrorIndices",
    "ErrorModel",
    "ErrorIndicesBatch",
    "ErrorJacobianBatch",
    "ExactWorkspace",
    "ExperimentResult",
    "RMSE",
    "FKBatch",
    "FKSolution",
    "GlobalIndices",
    "Grid",
    "GridSpec",
    "IKBatch",
    "IKSolution",
    "Jacobians",
    "JacobiansBatch",
    "JointPID",
    "LCIBatch",
    "Mechanism",
    "MonteCarloResult",
    "MonteCarloSummary",
    "DofAgreement",
    "OpenLoop",
    "PIDGains",
    "Robot",
    "RobotError",
    "RodClearance",
    "RodClearanceBatch",
    "SafetyError",
    "Singularity",
    "SingularityBatch",
    "Trajectory",
    "Transmission",
    "UnreachableError",
    "Workspace",
    "classify_singularity",
    "compare_with_paper",
    "design_from_mapping",
    "design_grid",
    "design_to_toml",
    "emulator_session",
    "error_indices",
    "error_indices_batch",
    "error_jacobian",
    "error_jacobian_batch",
    "error_model",
    "exact_workspace",
    "family",
    "fk",
    "fk_batch",
    "global_indices",
    "grid_designs",
    "ik",
    "ik_batch",
    "jacobians",
    "jacobians_batch",
    "lci",
    "lci_batch",
    "lci_closed_form",
    "lhs_designs",
    "load_design",
    "load_mechanism",
    "mechanism",
    "montecarlo",
    "montecarlo_figure",
    "montecarlo_scan",
    "montecarlo_scan_figure",
    "paper_circle",
    "pareto_figure",
    "pareto_front",
    "reason_names",
    "rod_clearance",
    "rod_clearance_batch",
    "run_trajectory",
    "save_design",
    "save_mechanism",
    "singularity",
    "singularity_batch",
    "sweep",
    "synthesis",
    "synthesize",
    "workspace",
]
