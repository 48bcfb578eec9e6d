//! The impact-map request and its results (what both methods share).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::analysis::{ImpactState, Motion};
use crate::jobs::run_settings::request_spec;
use crate::jobs::{JobError, Limits};
use crate::model::{DimensionlessModel, GearPair, Problems};
use crate::solve::SolverStats;

/// How the grid is classified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactMapMethod {
    /// Integrate every grid node through the transient and classify its window.
    #[default]
    Direct,
    /// Hsu's simple cell mapping (attractors and basins).
    CellMapping,
}

/// Over which part of each run the impact state is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactWindow {
    /// The recorded window after the transient: the impact state of the attractor reached.
    #[default]
    SteadyState,
    /// The whole run from the initial state, transient included.
    Whole,
}

request_spec! {
    /// `POST /v1/impact-maps`: impact states over a grid of initial states `(x0, v0)`.
    pub struct ImpactMapSpec {
        /// The gear pair: the dimensionless model (defaults to the paper preset) or a physical
        /// pair (`"kind": "physical"`), integrated as its resolved dimensionless model.
        #[schema(value_type = crate::model::physical::AnyModel)]
        pub model: GearPair = GearPair::default(),
        /// Range of x0 `[min, max]`, both ends are grid nodes. Default `[-2, 2]`.
        pub x_range: [f64; 2] = [-2.0, 2.0],
        /// Range of v0 `[min, max]`, both ends are grid nodes. Default `[-2, 1]`.
        pub v_range: [f64; 2] = [-2.0, 1.0],
        /// Grid nodes `[nx, ny]` along x0 and v0, each ≥ 1. Default `[100, 100]`.
        pub grid: [u64; 2] = [100, 100],
        /// `direct` (default) or `cell-mapping`.
        pub method: ImpactMapMethod = ImpactMapMethod::Direct,
        /// `steady-state` (default) or `whole`.
        pub window: ImpactWindow = ImpactWindow::SteadyState,
        /// Cell mapping: how far the cell space extends beyond the grid, as a fraction of each
        /// range on each side (0 = Hsu's plain box). Attractors outside the grid — the paper's
        /// double-sided period-1 orbit crosses the section at v ≈ 1.54, above v_range — are then
        /// still found instead of being lost to the sink. 0 ≤ margin ≤ 2; default 0.5.
        pub margin: f64 = 0.5,
        /// Cell mapping: mesh periods per map step (the cell map is this iterate of the
        /// one-period map). More periods per step mean fewer roundings to cell centres on the
        /// way to an attractor, so sharper basins, at proportional cost. 1 ≤ map_periods ≤ 16;
        /// default 4 (on the paper's case, 1 agrees with the direct map on 94% of the cells, 4 on 95%).
        pub map_periods: u32 = 4,
        /// Cell mapping: dopri5 tolerance (rtol = atol) of the cell images. An image only has to
        /// land in the right cell, so it needs far less accuracy than an attractor; the
        /// attractors themselves are integrated with `solver`. 1e-12 ≤ map_tolerance ≤ 1e-3;
        /// default 1e-6. (With `solver.method = "exact"` the images are exact.)
        pub map_tolerance: f64 = 1e-6,
    }
}

/// One row of the grid: all nodes with the same v0 (one NDJSON line, `"type": "row"`).
/// Read back from a stored line (a resumed job), `solver` is zero.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ImpactMapRow {
    /// Row index j (v0 = v_range[0] + j Δv).
    pub index: u64,
    /// The row's v0.
    pub v0: f64,
    /// Impact state of each node along x0; null for unbounded motion.
    pub impact: Vec<Option<ImpactState>>,
    /// Period of each node's motion in mesh periods; null when not periodic.
    pub period: Vec<Option<u32>>,
    /// Cell mapping: the attractor each cell ends on (its id in `attractors`); null for cells
    /// that leave the box (the sink). Absent for the direct method.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attractor: Option<Vec<Option<u32>>>,
    /// Cell mapping: map steps from each cell to its periodic group (or out of the box).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps: Option<Vec<u32>>,
    /// Direct method: mesh periods integrated before each node's recorded window (above
    /// transient_periods where the run was extended while converging). Absent for cell
    /// mapping (each attractor reports its own).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transient_periods_used: Option<Vec<u64>>,
    /// Direct method: the row's solver work counters (summed into the map's `stats`).
    #[serde(skip)]
    pub solver: SolverStats,
}

/// An attractor found by cell mapping, integrated from one of its cells.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Attractor {
    /// Its id, as used in the rows.
    pub id: u32,
    /// Its motion from an integration through the transient.
    pub motion: Motion,
    /// Its impact state over the recorded window; null for unbounded motion.
    pub impact: Option<ImpactState>,
    /// Its Poincaré points over the recorded window.
    pub poincare: Vec<[f64; 2]>,
    /// Cells in its basin (domain of attraction).
    pub cells: u64,
    /// Fraction of all cells in its basin.
    pub basin_fraction: f64,
    /// Periodic groups of the cell map that turned out to be this attractor.
    pub periodic_groups: u32,
    /// Period of the first periodic group (map steps).
    pub group_period: u32,
    /// Mesh periods integrated before its recorded window (above transient_periods when the
    /// run was extended while converging).
    pub transient_periods_used: u64,
}

/// Rows are equal when their values are: the work counters say how they were computed
/// (two solvers give the same row with different counters), not what they are.
impl PartialEq for ImpactMapRow {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
            && self.v0 == other.v0
            && self.impact == other.impact
            && self.period == other.period
            && self.attractor == other.attractor
            && self.steps == other.steps
            && self.transient_periods_used == other.transient_periods_used
    }
}

impl ImpactMapRow {
    pub(crate) fn empty(index: u64, v0: f64, nx: usize) -> Self {
        ImpactMapRow {
            index,
            v0,
            impact: Vec::with_capacity(nx),
            period: Vec::with_capacity(nx),
            attractor: None,
            steps: None,
            transient_periods_used: None,
            solver: SolverStats::default(),
        }
    }
}

/// Number of grid nodes in each impact state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, ToSchema)]
pub struct ImpactCounts {
    /// Nodes whose motion never separates the teeth (`no-impact`).
    #[serde(rename = "no-impact")]
    pub no_impact: u64,
    /// Nodes with separation and drive-side impacts only (`single-sided`).
    #[serde(rename = "single-sided")]
    pub single_sided: u64,
    /// Nodes with impacts on the drive and the back side (`double-sided`).
    #[serde(rename = "double-sided")]
    pub double_sided: u64,
    /// Nodes without drive-side contact (`no-drive-contact`).
    #[serde(rename = "no-drive-contact")]
    pub no_drive_contact: u64,
    /// Nodes whose motion was unbounded.
    pub unbounded: u64,
}

impl ImpactCounts {
    pub fn add(&mut self, s: Option<ImpactState>) {
        match s {
            Some(ImpactState::NoImpact) => self.no_impact += 1,
            Some(ImpactState::SingleSided) => self.single_sided += 1,
            Some(ImpactState::DoubleSided) => self.double_sided += 1,
            Some(ImpactState::NoDriveContact) => self.no_drive_contact += 1,
            None => self.unbounded += 1,
        }
    }
}

/// Work counters of an impact map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct ImpactMapStats {
    /// Cells: grid nodes (direct), or cells of the cell space including its margin (cell mapping).
    pub cells: u64,
    /// Trajectories integrated through the transient (nodes, or attractors for cell mapping).
    pub trajectories: u64,
    /// One-period map evaluations (cell mapping: one per cell).
    pub map_evaluations: u64,
    #[serde(flatten)]
    pub solver: SolverStats,
    /// Wall time, milliseconds.
    pub elapsed_ms: f64,
}

/// The whole map (the JSON response, or the NDJSON `"type": "summary"` line without `rows`).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ImpactMapResult {
    /// Grid nodes along x0.
    pub x0: Vec<f64>,
    /// Grid nodes along v0.
    pub v0: Vec<f64>,
    /// The rows, one per v0 (omitted from the NDJSON summary line).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub rows: Vec<ImpactMapRow>,
    /// Nodes per impact state.
    pub counts: ImpactCounts,
    /// Cell mapping: the attractors with their basins (absent for the direct method).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attractors: Option<Vec<Attractor>>,
    /// Cell mapping: fraction of cells whose images leave the box (the sink cell's basin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sink_fraction: Option<f64>,
    /// For a physical model: the dimensionless model it was resolved to, with k_m, m_e, ω_n,
    /// the mesh frequency in Hz and every conversion factor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dimensionless_model: Option<DimensionlessModel>,
    /// Work counters and wall time of the map.
    pub stats: ImpactMapStats,
}

/// Evenly spaced nodes over `range`, both ends included.
pub fn grid_nodes(range: [f64; 2], n: u64) -> Vec<f64> {
    (0..n.max(1))
        .map(|i| evenly_spaced(range[0], range[1], i, n))
        .collect()
}

/// Node `i` of `n` evenly spaced values from `start` to `stop` (both included):
/// `start + i·(stop − start)/(n − 1)`, written as the weighted mean
/// `((n − 1 − i)·start + i·stop)/(n − 1)` (the same number in exact arithmetic, but `stop` is
/// hit exactly), then snapped to the shortest decimal of at most 12 significant digits within
/// 4 ulps of the grid's scale, so that round nodes print round (`-0.6`, not
/// `-0.6000000000000001`) while others (`1/3`) keep their nearest double. `n ≤ 1` gives `start`.
pub fn evenly_spaced(start: f64, stop: f64, i: u64, n: u64) -> f64 {
    if n <= 1 || i == 0 {
        return start;
    }
    if i >= n - 1 {
        return stop;
    }
    let last = (n - 1) as f64;
    let (i, rest) = (i as f64, (n - 1 - i) as f64);
    let value = (rest * start + i * stop) / last;
    let scale = start.abs().max(stop.abs());
    let tolerance = 4.0 * f64::EPSILON * scale;
    if !value.is_finite() || !(tolerance > 0.0) {
        return value;
    }
    if value.abs() <= tolerance {
        return 0.0;
    }
    // The fewest significant digits that reproduce the value to within the tolerance.
    (0..12)
        .filter_map(|digits| format!("{value:.digits$e}").parse::<f64>().ok())
        .find(|short| (short - value).abs() <= tolerance)
        .unwrap_or(value)
}

impl ImpactMapSpec {
    /// Cell mapping's cell space along x0 and v0: (cells, offset of the grid's first node).
    pub fn cell_space(&self) -> ((usize, usize), (usize, usize)) {
        let axis = |r: [f64; 2], n: u64| {
            let n = n.max(1) as usize;
            if n == 1 || !self.margin.is_finite() {
                return (n, 0);
            }
            let width = (r[1] - r[0]) / (n - 1) as f64;
            let extra = (self.margin.clamp(0.0, 2.0) * (r[1] - r[0]) / width).ceil() as usize;
            (n + 2 * extra, extra)
        };
        let (ax, ox) = axis(self.x_range, self.grid[0]);
        let (ay, oy) = axis(self.v_range, self.grid[1]);
        ((ax, ox), (ay, oy))
    }

    /// The work known before the run, trajectory-periods: every node's run (direct), or
    /// every cell image (cell mapping, whose attractor runs are counted as they are found).
    pub fn work(&self) -> u64 {
        match self.method {
            ImpactMapMethod::Direct => self.cells().saturating_mul(self.run_settings().periods()),
            ImpactMapMethod::CellMapping => {
                let (cx, cy) = self.cell_space();
                (cx.0 as u64)
                    .saturating_mul(cy.0 as u64)
                    .saturating_mul(u64::from(self.map_periods))
            }
        }
    }

    pub fn cells(&self) -> u64 {
        self.grid[0].saturating_mul(self.grid[1])
    }

    pub fn validate(&self, limits: &Limits) -> Result<(), JobError> {
        let mut problems = Problems::default();
        self.model.validate("model", &mut problems);
        self.run_settings().validate(&self.model, &mut problems);
        for (field, r) in [("x_range", self.x_range), ("v_range", self.v_range)] {
            if !r.iter().all(|v| v.is_finite() && v.abs() <= 1e3) {
                problems.push(
                    field,
                    "both ends must be finite numbers with |value| ≤ 1000",
                );
            } else if r[0] >= r[1] {
                problems.push(
                    field,
                    format!("must be increasing, [min, max], got [{}, {}]", r[0], r[1]),
                );
            }
        }
        for (i, n) in self.grid.iter().enumerate() {
            if *n == 0 {
                problems.push(format!("grid[{i}]"), "must be at least 1");
            }
        }
        if !self.margin.is_finite() || !(0.0..=2.0).contains(&self.margin) {
            problems.push(
                "margin",
                format!("must satisfy 0 ≤ margin ≤ 2, got {}", self.margin),
            );
        }
        if !(1..=16).contains(&self.map_periods) {
            problems.push(
                "map_periods",
                format!(
                    "must satisfy 1 ≤ map_periods ≤ 16, got {}",
                    self.map_periods
                ),
            );
        }
        if !self.map_tolerance.is_finite() || !(1e-12..=1e-3).contains(&self.map_tolerance) {
            problems.push(
                "map_tolerance",
                format!(
                    "must satisfy 1e-12 ≤ map_tolerance ≤ 1e-3, got {}",
                    self.map_tolerance
                ),
            );
        }
        if self.method == ImpactMapMethod::CellMapping && self.window == ImpactWindow::Whole {
            problems.push(
                "window",
                "`whole` needs every initial state integrated through its transient: use method `direct` with it",
            );
        }
        problems.into_result()?;
        let rs = self.run_settings();
        rs.check_limits(limits)?;
        limits.check(
            "grid",
            self.cells(),
            limits.max_grid_cells,
            "the number of grid nodes",
        )?;
        let work = self.work();
        limits.check(
            "grid",
            work,
            limits.max_work,
            "the work (trajectory-periods)",
        )
    }

    /// Validates, then returns the model with a geometry-derived stiffness resolved to its
    /// fit: the one potential-energy computation of the request (validation checks the
    /// geometry's fields without it, so a busy service still answers bad requests cheaply).
    pub fn prepare(&self, limits: &Limits) -> Result<GearPair, JobError> {
        self.prepare_physical(limits).map(|(model, _)| model)
    }

    /// `prepare`, with the resolution of a physical model (its conversion) besides.
    pub fn prepare_physical(
        &self,
        limits: &Limits,
    ) -> Result<(GearPair, Option<DimensionlessModel>), JobError> {
        self.validate(limits)?;
        Ok(self.model.resolved_physical()?)
    }
}
