//! The run settings every trajectory-based request shares (transient, window, period
//! detection, solver), declared once: `request_spec!` adds them to a request type with their
//! documentation, defaults and `run_settings()`, so that a new job kind is a small file.
//! (serde's `deny_unknown_fields` does not work with `flatten`, hence a macro.)

use super::{JobError, Limits};
use crate::model::{GearPair, Problems};
use crate::solve::{SolverMethod, SolverSettings};

/// The run settings shared by simulations, sweeps, impact maps and every later kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    pub transient_periods: u64,
    pub record_periods: u64,
    pub max_period: u32,
    pub period_tolerance: f64,
    pub solver: SolverSettings,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            transient_periods: 300,
            record_periods: 64,
            max_period: 32,
            period_tolerance: 1e-6,
            solver: SolverSettings::default(),
        }
    }
}

impl RunSettings {
    /// Checks the settings (fields named at the top level of the request).
    pub fn validate(&self, model: &GearPair, problems: &mut Problems) {
        if self.record_periods == 0 {
            problems.push("record_periods", "must be at least 1");
        }
        if self.max_period == 0 {
            problems.push("max_period", "must be at least 1");
        } else if u64::from(self.max_period) >= self.record_periods.max(1) {
            problems.push(
                "max_period",
                format!(
                    "must be below record_periods ({}) so that a period can be verified, got {}",
                    self.record_periods, self.max_period
                ),
            );
        }
        if !(self.period_tolerance.is_finite()
            && self.period_tolerance > 0.0
            && self.period_tolerance <= 1.0)
        {
            problems.push(
                "period_tolerance",
                format!(
                    "must satisfy 0 < period_tolerance ≤ 1, got {}",
                    self.period_tolerance
                ),
            );
        }
        self.solver.validate("solver", problems);
        if self.solver.method == SolverMethod::Exact && !model.stiffness.is_piecewise_constant() {
            problems.push(
                "solver.method",
                "the exact solver needs a stiffness that is piecewise constant in time \
                 (rectangular or constant): with a Fourier stiffness the equation between \
                 events has time-varying coefficients and no closed-form solution; use dopri5",
            );
        }
    }

    /// Periods in one trajectory.
    pub fn periods(&self) -> u64 {
        self.transient_periods.saturating_add(self.record_periods)
    }

    pub fn check_limits(&self, limits: &Limits) -> Result<(), JobError> {
        limits.check(
            "transient_periods",
            self.periods(),
            limits.max_periods_per_trajectory,
            "transient_periods + record_periods",
        )
    }
}

/// Declares a request type with the shared run settings appended to its own fields.
/// Each own field is written `pub name: Type = default,` with its doc comment; the macro
/// derives serde (defaults filled in, unknown fields rejected) and the OpenAPI schema, and
/// writes `Default` and `run_settings()`.
macro_rules! request_spec {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty = $default:expr, )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
            /// Mesh periods integrated and discarded before the recorded window (of every
            /// trajectory of the request). Default 300.
            pub transient_periods: u64,
            /// Mesh periods recorded and analysed after the transient (one Poincaré point
            /// each). Default 64; ≥ 1.
            pub record_periods: u64,
            /// Largest period (in mesh periods) that period detection looks for; below
            /// record_periods. Default 32.
            pub max_period: u32,
            /// Distance in (x, v) within which a Poincaré point must return for a period to
            /// count. Default 1e-6.
            pub period_tolerance: f64,
            /// The integrator. Default dopri5 at rtol = atol = 1e-9.
            pub solver: $crate::solve::SolverSettings,
        }

        impl Default for $name {
            fn default() -> Self {
                let rs = $crate::jobs::RunSettings::default();
                $name {
                    $( $field: $default, )*
                    transient_periods: rs.transient_periods,
                    record_periods: rs.record_periods,
                    max_period: rs.max_period,
                    period_tolerance: rs.period_tolerance,
                    solver: rs.solver,
                }
            }
        }

        impl $name {
            /// The shared run settings of this request.
            pub fn run_settings(&self) -> $crate::jobs::RunSettings {
                $crate::jobs::RunSettings {
                    transient_periods: self.transient_periods,
                    record_periods: self.record_periods,
                    max_period: self.max_period,
                    period_tolerance: self.period_tolerance,
                    solver: self.solver,
                }
            }
        }
    };
}
pub(crate) use request_spec;
