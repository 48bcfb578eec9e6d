"""Contains all the data models used in inputs/outputs"""

from __future__ import annotations


from .attractor import Attractor
from .attractor_method import AttractorMethod
from .attractor_options import AttractorOptions
from .attractor_spec import AttractorSpec
from .attractor_stats import AttractorStats
from .attractor_sweep_point import AttractorSweepPoint
from .attractor_sweep_summary import AttractorSweepSummary
from .attractors_result import AttractorsResult
from .bifurcation import Bifurcation
from .bifurcation_values_type_0 import BifurcationValuesType0
from .boundary_refinement import BoundaryRefinement
from .branch_end import BranchEnd
from .branch_point import BranchPoint
from .complex_ import Complex
from .continuation_line_bifurcation import ContinuationLineBifurcation
from .continuation_line_bifurcation_type import ContinuationLineBifurcationType
from .continuation_line_branch_end import ContinuationLineBranchEnd
from .continuation_line_branch_end_type import ContinuationLineBranchEndType
from .continuation_line_curve_point import ContinuationLineCurvePoint
from .continuation_line_curve_point_type import ContinuationLineCurvePointType
from .continuation_line_done import ContinuationLineDone
from .continuation_line_done_type import ContinuationLineDoneType
from .continuation_line_error import ContinuationLineError
from .continuation_line_error_type import ContinuationLineErrorType
from .continuation_line_point import ContinuationLinePoint
from .continuation_line_point_type import ContinuationLinePointType
from .continuation_spec import ContinuationSpec
from .continuation_stats import ContinuationStats
from .continuation_summary import ContinuationSummary
from .create_simulation_spectrum import CreateSimulationSpectrum
from .curve_kind import CurveKind
from .curve_point import CurvePoint
from .curve_point_values import CurvePointValues
from .curve_spec import CurveSpec
from .dimensionless_model import DimensionlessModel
from .end_reason import EndReason
from .excitation_harmonic import ExcitationHarmonic
from .field_problem import FieldProblem
from .fit_result import FitResult
from .found_attractor import FoundAttractor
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
from .iso_6336_echo import Iso6336Echo
from .iso_6336_inputs import Iso6336Inputs
from .iso_dynamic_factor import IsoDynamicFactor
from .job_document import JobDocument
from .job_kind import JobKind
from .job_list import JobList
from .job_progress import JobProgress
from .job_status import JobStatus
from .job_submission import JobSubmission
from .job_submission_spec import JobSubmissionSpec
from .map_axis import MapAxis
from .map_figure import MapFigure
from .mesh_order_line import MeshOrderLine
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
from .motion_counts import MotionCounts
from .motion_periodic import MotionPeriodic
from .motion_periodic_kind import MotionPeriodicKind
from .motion_unbounded import MotionUnbounded
from .motion_unbounded_kind import MotionUnboundedKind
from .openapi_json_response_200 import OpenapiJsonResponse200
from .pair_geometry import PairGeometry
from .parameter_map_line_done import ParameterMapLineDone
from .parameter_map_line_done_type import ParameterMapLineDoneType
from .parameter_map_line_error import ParameterMapLineError
from .parameter_map_line_error_type import ParameterMapLineErrorType
from .parameter_map_line_row import ParameterMapLineRow
from .parameter_map_line_row_type import ParameterMapLineRowType
from .parameter_map_result import ParameterMapResult
from .parameter_map_row import ParameterMapRow
from .parameter_map_spec import ParameterMapSpec
from .parameter_map_stats import ParameterMapStats
from .parameter_map_summary import ParameterMapSummary
from .physical_conversion import PhysicalConversion
from .physical_gear_pair import PhysicalGearPair
from .physical_kind import PhysicalKind
from .physical_outputs import PhysicalOutputs
from .physical_stiffness_fit import PhysicalStiffnessFit
from .physical_time_series import PhysicalTimeSeries
from .problem import Problem
from .regime import Regime
from .service_status import ServiceStatus
from .simulation_result import SimulationResult
from .simulation_spec import SimulationSpec
from .simulation_stats import SimulationStats
from .single_pair_stiffness import SinglePairStiffness
from .solver_method import SolverMethod
from .solver_settings import SolverSettings
from .solver_stats import SolverStats
from .spectrum import Spectrum
from .speed_range import SpeedRange
from .stiffness_fit import StiffnessFit
from .stiffness_harmonic import StiffnessHarmonic
from .stream_error import StreamError
from .sweep_direction import SweepDirection
from .sweep_line_attractors import SweepLineAttractors
from .sweep_line_attractors_type import SweepLineAttractorsType
from .sweep_line_done import SweepLineDone
from .sweep_line_done_type import SweepLineDoneType
from .sweep_line_error import SweepLineError
from .sweep_line_error_type import SweepLineErrorType
from .sweep_line_point import SweepLinePoint
from .sweep_line_point_type import SweepLinePointType
from .sweep_line_summary import SweepLineSummary
from .sweep_line_summary_type import SweepLineSummaryType
from .sweep_parameter import SweepParameter
from .sweep_point import SweepPoint
from .sweep_spec import SweepSpec
from .sweep_summary import SweepSummary
from .time_series import TimeSeries
from .work_totals import WorkTotals

__all__ = (
    "Attractor",
    "AttractorMethod",
    "AttractorOptions",
    "AttractorSpec",
    "AttractorStats",
    "AttractorSweepPoint",
    "AttractorSweepSummary",
    "AttractorsResult",
    "Bifurcation",
    "BifurcationValuesType0",
    "BoundaryRefinement",
    "BranchEnd",
    "BranchPoint",
    "Complex",
    "ContinuationLineBifurcation",
    "ContinuationLineBifurcationType",
    "ContinuationLineBranchEnd",
    "ContinuationLineBranchEndType",
    "ContinuationLineCurvePoint",
    "ContinuationLineCurvePointType",
    "ContinuationLineDone",
    "ContinuationLineDoneType",
    "ContinuationLineError",
    "ContinuationLineErrorType",
    "ContinuationLinePoint",
    "ContinuationLinePointType",
    "ContinuationSpec",
    "ContinuationStats",
    "ContinuationSummary",
    "CreateSimulationSpectrum",
    "CurveKind",
    "CurvePoint",
    "CurvePointValues",
    "CurveSpec",
    "DimensionlessModel",
    "EndReason",
    "ExcitationHarmonic",
    "FieldProblem",
    "FitResult",
    "FoundAttractor",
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
    "Iso6336Echo",
    "Iso6336Inputs",
    "IsoDynamicFactor",
    "JobDocument",
    "JobKind",
    "JobList",
    "JobProgress",
    "JobStatus",
    "JobSubmission",
    "JobSubmissionSpec",
    "MapAxis",
    "MapFigure",
    "MeshOrderLine",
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
    "MotionCounts",
    "MotionPeriodic",
    "MotionPeriodicKind",
    "MotionUnbounded",
    "MotionUnboundedKind",
    "OpenapiJsonResponse200",
    "PairGeometry",
    "ParameterMapLineDone",
    "ParameterMapLineDoneType",
    "ParameterMapLineError",
    "ParameterMapLineErrorType",
    "ParameterMapLineRow",
    "ParameterMapLineRowType",
    "ParameterMapResult",
    "ParameterMapRow",
    "ParameterMapSpec",
    "ParameterMapStats",
    "ParameterMapSummary",
    "PhysicalConversion",
    "PhysicalGearPair",
    "PhysicalKind",
    "PhysicalOutputs",
    "PhysicalStiffnessFit",
    "PhysicalTimeSeries",
    "Problem",
    "Regime",
    "ServiceStatus",
    "SimulationResult",
    "SimulationSpec",
    "SimulationStats",
    "SinglePairStiffness",
    "SolverMethod",
    "SolverSettings",
    "SolverStats",
    "Spectrum",
    "SpeedRange",
    "StiffnessFit",
    "StiffnessHarmonic",
    "StreamError",
    "SweepDirection",
    "SweepLineAttractors",
    "SweepLineAttractorsType",
    "SweepLineDone",
    "SweepLineDoneType",
    "SweepLineError",
    "SweepLineErrorType",
    "SweepLinePoint",
    "SweepLinePointType",
    "SweepLineSummary",
    "SweepLineSummaryType",
    "SweepParameter",
    "SweepPoint",
    "SweepSpec",
    "SweepSummary",
    "TimeSeries",
    "WorkTotals",
)
