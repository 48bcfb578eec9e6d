"""Contains all the data models used in inputs/outputs"""

from __future__ import annotations


from .attractor import Attractor
from .complex_ import Complex
from .excitation_harmonic import ExcitationHarmonic
from .field_problem import FieldProblem
from .fit_result import FitResult
from .gear_geometry import GearGeometry
from .gear_pair import GearPair
from .gear_summary import GearSummary
from .health import Health
from .impact_counts import ImpactCounts
from .impact_map_line_error import ImpactMapLineError
from .impact_map_line_error_type import ImpactMapLineErrorType
from .impact_map_line_row import ImpactMapLineRow
from .impact_map_line_row_type import ImpactMapLineRowType
from .impact_map_line_summary import ImpactMapLineSummary
from .impact_map_line_summary_type import ImpactMapLineSummaryType
from .impact_map_method import ImpactMapMethod
from .impact_map_result import ImpactMapResult
from .impact_map_row import ImpactMapRow
from .impact_map_spec import ImpactMapSpec
from .impact_map_stats import ImpactMapStats
from .impact_state import ImpactState
from .impact_window import ImpactWindow
from .mesh_stiffness_constant import MeshStiffnessConstant
from .mesh_stiffness_constant_kind import MeshStiffnessConstantKind
from .mesh_stiffness_curve import MeshStiffnessCurve
from .mesh_stiffness_fourier import MeshStiffnessFourier
from .mesh_stiffness_fourier_kind import MeshStiffnessFourierKind
from .mesh_stiffness_gear_geometry import MeshStiffnessGearGeometry
from .mesh_stiffness_gear_geometry_kind import MeshStiffnessGearGeometryKind
from .mesh_stiffness_rectangular import MeshStiffnessRectangular
from .mesh_stiffness_rectangular_kind import MeshStiffnessRectangularKind
from .mesh_stiffness_report import MeshStiffnessReport
from .motion_aperiodic import MotionAperiodic
from .motion_aperiodic_kind import MotionAperiodicKind
from .motion_chaotic import MotionChaotic
from .motion_chaotic_kind import MotionChaoticKind
from .motion_periodic import MotionPeriodic
from .motion_periodic_kind import MotionPeriodicKind
from .motion_unbounded import MotionUnbounded
from .motion_unbounded_kind import MotionUnboundedKind
from .openapi_json_response_200 import OpenapiJsonResponse200
from .pair_geometry import PairGeometry
from .problem import Problem
from .service_status import ServiceStatus
from .simulation_result import SimulationResult
from .simulation_spec import SimulationSpec
from .simulation_stats import SimulationStats
from .single_pair_stiffness import SinglePairStiffness
from .solver_method import SolverMethod
from .solver_settings import SolverSettings
from .solver_stats import SolverStats
from .spectrum import Spectrum
from .stiffness_fit import StiffnessFit
from .stiffness_harmonic import StiffnessHarmonic
from .stream_error import StreamError
from .sweep_direction import SweepDirection
from .sweep_line_done import SweepLineDone
from .sweep_line_done_type import SweepLineDoneType
from .sweep_line_error import SweepLineError
from .sweep_line_error_type import SweepLineErrorType
from .sweep_line_point import SweepLinePoint
from .sweep_line_point_type import SweepLinePointType
from .sweep_parameter import SweepParameter
from .sweep_point import SweepPoint
from .sweep_spec import SweepSpec
from .sweep_summary import SweepSummary
from .time_series import TimeSeries
from .work_totals import WorkTotals

__all__ = (
    "Attractor",
    "Complex",
    "ExcitationHarmonic",
    "FieldProblem",
    "FitResult",
    "GearGeometry",
    "GearPair",
    "GearSummary",
    "Health",
    "ImpactCounts",
    "ImpactMapLineError",
    "ImpactMapLineErrorType",
    "ImpactMapLineRow",
    "ImpactMapLineRowType",
    "ImpactMapLineSummary",
    "ImpactMapLineSummaryType",
    "ImpactMapMethod",
    "ImpactMapResult",
    "ImpactMapRow",
    "ImpactMapSpec",
    "ImpactMapStats",
    "ImpactState",
    "ImpactWindow",
    "MeshStiffnessConstant",
    "MeshStiffnessConstantKind",
    "MeshStiffnessCurve",
    "MeshStiffnessFourier",
    "MeshStiffnessFourierKind",
    "MeshStiffnessGearGeometry",
    "MeshStiffnessGearGeometryKind",
    "MeshStiffnessRectangular",
    "MeshStiffnessRectangularKind",
    "MeshStiffnessReport",
    "MotionAperiodic",
    "MotionAperiodicKind",
    "MotionChaotic",
    "MotionChaoticKind",
    "MotionPeriodic",
    "MotionPeriodicKind",
    "MotionUnbounded",
    "MotionUnboundedKind",
    "OpenapiJsonResponse200",
    "PairGeometry",
    "Problem",
    "ServiceStatus",
    "SimulationResult",
    "SimulationSpec",
    "SimulationStats",
    "SinglePairStiffness",
    "SolverMethod",
    "SolverSettings",
    "SolverStats",
    "Spectrum",
    "StiffnessFit",
    "StiffnessHarmonic",
    "StreamError",
    "SweepDirection",
    "SweepLineDone",
    "SweepLineDoneType",
    "SweepLineError",
    "SweepLineErrorType",
    "SweepLinePoint",
    "SweepLinePointType",
    "SweepParameter",
    "SweepPoint",
    "SweepSpec",
    "SweepSummary",
    "TimeSeries",
    "WorkTotals",
)
