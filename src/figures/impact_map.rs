//! The impact map (or basin map) over a grid of initial states.

use super::{axes, chart_on, entry_colours, framed_figure, plottable, OTHER};
use plotters::prelude::*;

const PLOT_HEIGHT: u32 = 620;
/// Node geometry along one axis: first centre, step between centres, half the cell width.
struct Axis {
    first: f64,
    step: f64,
    half: f64,
    n: usize,
}

impl Axis {
    /// `n` grid nodes over `range`, both ends included (docs/model.md §3); cells are centred on the
    /// nodes. A non-finite range is drawn as `[-1, 1]`, a zero-width one with unit cells.
    fn new(range: [f64; 2], n: usize) -> Axis {
        let [mut a, mut b] = range;
        if !(plottable(a) && plottable(b)) {
            (a, b) = (-1.0, 1.0);
        }
        let step = if n > 1 { (b - a) / (n - 1) as f64 } else { 0.0 };
        let mut half = if n > 1 {
            0.5 * step.abs()
        } else {
            0.5 * (b - a).abs()
        };
        if !(half > 0.0 && half.is_finite()) {
            half = 0.5;
        }
        Axis {
            first: a,
            step,
            half,
            n,
        }
    }

    fn centre(&self, i: usize) -> f64 {
        self.first + self.step * i as f64
    }

    fn range(&self) -> std::ops::Range<f64> {
        let last = self.centre(self.n.saturating_sub(1));
        (self.first.min(last) - self.half)..(self.first.max(last) + self.half)
    }
}

/// What [`impact_map_svg`] draws.
pub struct ImpactMapFigure<'a> {
    /// `[first, last]` node of `x₀` (both included).
    pub x_range: [f64; 2],
    /// `[first, last]` node of `x'₀` (both included).
    pub v_range: [f64; 2],
    pub nx: usize,
    pub ny: usize,
    /// Row-major: `cells[j * nx + i]` is the node `(x_i, v_j)`, `v_j` from `v_range[0]`
    /// (bottom) to `v_range[1]` (top); each value indexes `legend`.
    pub cells: &'a [usize],
    /// The entries' names: impact-state names get their fixed colours, others (attractors)
    /// palette colours in order.
    pub legend: &'a [&'a str],
    /// What the legend lists ("impact state", "attractor").
    pub heading: &'a str,
    pub title: &'a str,
    /// The model's parameters, below the legend.
    pub caption: &'a str,
}

/// A coloured grid of `nx × ny` initial states `(x0, x0')` with a legend.
///
/// An index outside `legend` is drawn grey and listed as `other`; missing cells (fewer than
/// `nx × ny`) are left blank. Runs of equal cells in a row are drawn as one `<rect>`. Legend
/// entries read `name (count)`.
pub fn impact_map_svg(f: &ImpactMapFigure) -> String {
    let (nx, ny, legend) = (f.nx, f.ny, f.legend);
    let xa = Axis::new(f.x_range, nx);
    let va = Axis::new(f.v_range, ny);
    let used = nx
        .checked_mul(ny)
        .map_or(f.cells.len(), |n| n.min(f.cells.len()));
    let cells = &f.cells[..used];
    let colours = entry_colours(legend);
    let colour = |c: usize| colours.get(c).copied().unwrap_or(OTHER);
    let mut counts = vec![0usize; legend.len() + 1];
    for &c in cells {
        counts[c.min(legend.len())] += 1;
    }
    let mut entries: Vec<(String, RGBColor)> = legend
        .iter()
        .enumerate()
        .map(|(k, name)| (format!("{name} ({})", counts[k]), colours[k]))
        .collect();
    if counts[legend.len()] > 0 {
        entries.push((format!("other ({})", counts[legend.len()]), OTHER));
    }

    framed_figure(
        PLOT_HEIGHT,
        f.title,
        Some((f.heading, &entries)),
        f.caption,
        |plot, fonts| {
            let mut chart = chart_on(plot, fonts, None, xa.range(), va.range())?;
            axes(&mut chart, fonts, "x₀", "x'₀", false, None)?;
            if nx > 0 {
                for (j, row) in cells.chunks(nx).enumerate() {
                    let (v_lo, v_hi) = (va.centre(j) - va.half, va.centre(j) + va.half);
                    let mut i = 0;
                    while i < row.len() {
                        let mut end = i + 1;
                        while end < row.len() && row[end] == row[i] {
                            end += 1;
                        }
                        let (x_a, x_b) = (xa.centre(i), xa.centre(end - 1));
                        let (x_lo, x_hi) = (x_a.min(x_b) - xa.half, x_a.max(x_b) + xa.half);
                        chart.draw_series(std::iter::once(Rectangle::new(
                            [(x_lo, v_lo), (x_hi, v_hi)],
                            colour(row[i]).filled(),
                        )))?;
                        i = end;
                    }
                }
            }
            Ok(())
        },
    )
}
