//! Impact maps by integrating every grid node through its transient.

use std::ops::ControlFlow;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::spec::{
    evenly_spaced, grid_nodes, ImpactCounts, ImpactMapResult, ImpactMapRow, ImpactMapSpec,
    ImpactMapStats, ImpactWindow,
};
use crate::analysis::{ImpactState, Motion};
use crate::jobs::simulation::{run_trajectory, TrajectoryOptions};
use crate::jobs::{Cancel, JobError, WorkCounters};
use crate::model::GearEquation;
use crate::solve::SolverStats;

/// What the map keeps of one node's run (the per-index value, also sent by workers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DirectNode {
    pub impact: Option<ImpactState>,
    pub period: Option<u32>,
    pub transient_periods_used: u64,
    pub stats: SolverStats,
}

/// Node `k` (row-major: `k = j·nx + i`) integrated through its transient: the per-index
/// work of a direct map, run by the local job and by `geardyn worker` alike. `eq` is the
/// equation of `spec.model` resolved.
pub fn direct_node(
    spec: &ImpactMapSpec,
    eq: &GearEquation,
    k: usize,
    cancel: &Cancel,
    counters: &WorkCounters,
) -> Result<DirectNode, JobError> {
    let rs = spec.run_settings();
    let [nx, ny] = spec.grid;
    let (i, j) = ((k % nx as usize) as u64, (k / nx as usize) as u64);
    let initial = [
        evenly_spaced(spec.x_range[0], spec.x_range[1], i, nx),
        evenly_spaced(spec.v_range[0], spec.v_range[1], j, ny),
    ];
    let opts = TrajectoryOptions {
        extremes_over_whole_run: spec.window == ImpactWindow::Whole,
        ..TrajectoryOptions::default()
    };
    let t = run_trajectory(eq, &rs, initial, opts, cancel)?;
    counters.add(1, t.periods(&rs));
    Ok(DirectNode {
        impact: t.impact,
        period: match t.motion {
            Motion::Periodic { period } => Some(period),
            _ => None,
        },
        transient_periods_used: t.transient_periods_used,
        stats: t.stats,
    })
}

/// Every node integrated through its transient (after `done_rows`, rows computed before).
#[allow(clippy::too_many_arguments)]
pub(super) fn direct(
    spec: &ImpactMapSpec,
    eq: &GearEquation,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
    keep_rows: bool,
    done_rows: Vec<ImpactMapRow>,
    mut on_row: impl FnMut(&ImpactMapRow) -> ControlFlow<()> + Send,
) -> Result<ImpactMapResult, JobError> {
    let started = Instant::now();
    let [nx, ny] = spec.grid;
    let x0 = grid_nodes(spec.x_range, nx);
    let v0 = grid_nodes(spec.v_range, ny);
    // Rows an earlier run computed count as if computed here; the nodes start after them.
    let mut counts = ImpactCounts::default();
    let mut solver = SolverStats::default();
    let first_row = done_rows.len().min(ny as usize);
    for row in &done_rows[..first_row] {
        row.impact.iter().for_each(|&s| counts.add(s));
        solver += row.solver;
    }
    let mut rows = if keep_rows { done_rows } else { Vec::new() };
    rows.truncate(first_row);
    let mut current = ImpactMapRow::empty(
        first_row as u64,
        v0.get(first_row).copied().unwrap_or(0.0),
        nx as usize,
    );
    let first = first_row * nx as usize;
    let nodes = (nx * ny) as usize - first;
    // Distributed over `geardyn worker`s when the service runs with `--nats`.
    crate::distributed::for_each_ordered(
        pool,
        nodes,
        cancel,
        || crate::distributed::wire::impact_map_remote(spec, first as u64).map(Some),
        |k| direct_node(spec, eq, first + k, cancel, counters),
        |k, t: DirectNode| {
            let k = first + k;
            counts.add(t.impact);
            solver += t.stats;
            current.solver += t.stats;
            current.impact.push(t.impact);
            current
                .transient_periods_used
                .get_or_insert_with(Vec::new)
                .push(t.transient_periods_used);
            current.period.push(t.period);
            if current.impact.len() == nx as usize {
                let j = k / nx as usize;
                let next_v = v0.get(j + 1).copied().unwrap_or(0.0);
                let row = std::mem::replace(
                    &mut current,
                    ImpactMapRow::empty(j as u64 + 1, next_v, nx as usize),
                );
                let flow = on_row(&row);
                if keep_rows {
                    rows.push(row);
                }
                return flow;
            }
            ControlFlow::Continue(())
        },
    )?;
    Ok(ImpactMapResult {
        x0,
        v0,
        rows,
        counts,
        attractors: None,
        sink_fraction: None,
        dimensionless_model: None,
        stats: ImpactMapStats {
            cells: spec.cells(),
            trajectories: spec.cells(),
            map_evaluations: 0,
            solver,
            elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
        },
    })
}
