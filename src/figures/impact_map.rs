//! The impact map (or basin map) over a grid of initial states.

use super::{
    draw_legend, entry_colour, plottable, render, state_colour, tick_label, width, FONT, OTHER,
};
use plotters::prelude::*;

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 720;
const LEGEND_WIDTH: u32 = 260;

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

/// A coloured grid of `nx × ny` initial states `(x0, x0')` with a legend.
///
/// `cells` is row-major: `cells[j * nx + i]` is the node `(x_i, v_j)`, `x_i` running from
/// `x_range[0]` to `x_range[1]` and `v_j` from `v_range[0]` (bottom) to `v_range[1]` (top),
/// both ends included. Each value indexes `legend` (impact-state names get their fixed colours,
/// other names, such as attractor ids, palette colours); an index outside `legend` is drawn grey
/// and listed as `other`; missing cells (fewer than `nx × ny`) are left blank. Runs of equal
/// cells in a row are drawn as one `<rect>`. Legend entries read `name (count)`.
pub fn impact_map_svg(
    x_range: [f64; 2],
    v_range: [f64; 2],
    nx: usize,
    ny: usize,
    cells: &[usize],
    legend: &[&str],
    title: &str,
) -> String {
    let xa = Axis::new(x_range, nx);
    let va = Axis::new(v_range, ny);
    let used = nx
        .checked_mul(ny)
        .map_or(cells.len(), |n| n.min(cells.len()));
    let cells = &cells[..used];
    let colours: Vec<RGBColor> = legend
        .iter()
        .enumerate()
        .map(|(k, s)| entry_colour(s, k))
        .collect();
    let colour = |c: usize| colours.get(c).copied().unwrap_or(OTHER);

    render((WIDTH, HEIGHT), |root| {
        root.fill(&WHITE)?;
        let body = root.titled(title, (FONT, 22))?;
        let (plot, legend_area) = body.split_horizontally(WIDTH - LEGEND_WIDTH);
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(66)
            .build_cartesian_2d(xa.range(), va.range())?;
        let (xw, yw) = (width(chart.x_range()), width(chart.y_range()));
        let xf = move |v: &f64| tick_label(*v, xw);
        let yf = move |v: &f64| tick_label(*v, yw);
        chart
            .configure_mesh()
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .disable_mesh()
            .x_desc("x₀")
            .y_desc("x'₀")
            .axis_desc_style((FONT, 18))
            .label_style((FONT, 13))
            .draw()?;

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
        let heading = if !legend.is_empty() && legend.iter().all(|s| state_colour(s).is_some()) {
            "impact state"
        } else {
            "attractor"
        };
        draw_legend(&legend_area, heading, &entries)?;
        Ok(())
    })
}
