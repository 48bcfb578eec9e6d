//! Jobs: a request spec in, results out, with cancellation and progress. Parallel over
//! points on a rayon pool the caller owns; results are emitted in index order and do not
//! depend on the number of threads. Knows nothing of HTTP.

pub mod attractors;
pub mod impact_map;
mod parallel;
pub mod parameter_map;
mod run_settings;
pub mod simulation;
pub mod sweep;

pub use attractors::{
    attractor_sweep, attractors, AttractorMethod, AttractorOptions, AttractorSpec,
    AttractorSweepPoint, AttractorSweepSummary, AttractorsResult, FoundAttractor,
};
pub use impact_map::{
    impact_map, Attractor, ImpactCounts, ImpactMapMethod, ImpactMapResult, ImpactMapRow,
    ImpactMapSpec, ImpactMapStats, ImpactWindow,
};
pub use parallel::{for_each_ordered, run_task};
pub use parameter_map::{
    parameter_map, MapAxis, MapFigure, ParameterMapResult, ParameterMapRow, ParameterMapSpec,
    ParameterMapSummary,
};
pub use run_settings::RunSettings;
pub use simulation::{
    run_trajectory, simulate, SimulationResult, SimulationSpec, SimulationStats, Trajectory,
    TrajectoryOptions,
};
pub use sweep::{sweep, SweepDirection, SweepParameter, SweepPoint, SweepSpec, SweepSummary};

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::model::Problems;

/// Why a job did not produce its result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JobError {
    /// The request is invalid; every problem names its field.
    #[error("invalid request: {0}")]
    Invalid(Problems),
    /// The request is valid but over one of the service's limits.
    #[error("{field}: {detail}")]
    OverLimit { field: String, detail: String },
    /// The client went away or the service is shutting down.
    #[error("cancelled")]
    Cancelled,
    /// The job ran past its time limit.
    #[error("the job ran past its time limit of {limit_ms} ms")]
    TimedOut { limit_ms: u64 },
    /// The integrator could not continue (step limit or step-size underflow).
    #[error("integration failed at τ = {t}: {reason}")]
    Integration { t: f64, reason: String },
}

impl From<Problems> for JobError {
    fn from(p: Problems) -> Self {
        JobError::Invalid(p)
    }
}

/// Cancellation of one job: a flag set by the front end (client gone, shutdown) and an
/// optional deadline. Workers poll it between periods and between points.
#[derive(Debug, Clone)]
pub struct Cancel {
    flag: Arc<AtomicBool>,
    deadline: Option<(Instant, u64)>,
}

impl Default for Cancel {
    fn default() -> Self {
        Cancel::new()
    }
}

impl Cancel {
    /// Never cancelled until `cancel` is called.
    pub fn new() -> Self {
        Cancel {
            flag: Arc::new(AtomicBool::new(false)),
            deadline: None,
        }
    }
    /// Also cancelled once `limit_ms` milliseconds have passed from now.
    pub fn with_time_limit(mut self, limit_ms: u64) -> Self {
        self.deadline = Some((
            Instant::now() + std::time::Duration::from_millis(limit_ms),
            limit_ms,
        ));
        self
    }
    pub fn cancel(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }
    pub fn is_cancelled(&self) -> bool {
        self.flag.load(Ordering::Relaxed) || self.deadline.is_some_and(|(d, _)| Instant::now() >= d)
    }
    /// The error to report for a cancelled job.
    pub fn error(&self) -> JobError {
        match self.deadline {
            Some((d, limit_ms)) if !self.flag.load(Ordering::Relaxed) && Instant::now() >= d => {
                JobError::TimedOut { limit_ms }
            }
            _ => JobError::Cancelled,
        }
    }
}

/// Counters of work done, shared by all jobs of a service (for monitoring and tests).
#[derive(Debug, Default)]
pub struct WorkCounters {
    /// Trajectories completed (simulations, sweep points, impact-map cells, map images).
    pub trajectories: AtomicU64,
    /// Mesh periods integrated.
    pub periods: AtomicU64,
}

impl WorkCounters {
    pub fn add(&self, trajectories: u64, periods: u64) {
        self.trajectories.fetch_add(trajectories, Ordering::Relaxed);
        self.periods.fetch_add(periods, Ordering::Relaxed);
    }
}

/// The service's limits on one request. Defaults are documented in the README.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest transient + recorded periods of one trajectory.
    pub max_periods_per_trajectory: u64,
    /// Largest total work of one request, in trajectory-periods.
    pub max_work: u64,
    /// Largest number of points in a sweep.
    pub max_sweep_points: u64,
    /// Largest number of grid nodes in an impact map.
    pub max_grid_cells: u64,
    /// Largest number of time-series samples in a response.
    pub max_samples: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_periods_per_trajectory: 200_000,
            max_work: 50_000_000,
            max_sweep_points: 20_000,
            max_grid_cells: 250_000,
            max_samples: 2_000_000,
        }
    }
}

impl Limits {
    pub(crate) fn check(
        &self,
        field: &str,
        value: u64,
        limit: u64,
        what: &str,
    ) -> Result<(), JobError> {
        if value > limit {
            Err(JobError::OverLimit {
                field: field.to_string(),
                detail: format!("{what} is {value}, over this service's limit of {limit}"),
            })
        } else {
            Ok(())
        }
    }
}
