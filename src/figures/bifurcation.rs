//! The bifurcation diagram of a sweep.

use super::{
    axes, axis_range, chart_on, framed_figure, parameter_symbol, plottable, state_colour,
    IMPACT_STATES, OTHER,
};
use plotters::prelude::*;

/// One sweep point: the parameter value, its impact state and the Poincaré `x` values there.
pub struct BifurcationColumn<'a> {
    pub value: f64,
    /// One of [`IMPACT_STATES`] or `unbounded`; any other string is drawn grey and listed in
    /// the legend as is.
    pub impact: &'a str,
    pub x: &'a [f64],
}

const PLOT_HEIGHT: u32 = 560;

/// Poincaré `x` against the swept parameter (API name, e.g. `"omega"`, shown in the paper's
/// notation, e.g. `Ω`), one `<circle>` per finite value, coloured by the column's impact state.
/// The legend ("impact state") lists the four impact states always, then `unbounded` and any
/// other impact string that occurs. `caption` (the model's parameters) goes below.
pub fn bifurcation_svg(parameter: &str, columns: &[BifurcationColumn], caption: &str) -> String {
    let symbol = parameter_symbol(parameter);
    let title = format!("Bifurcation diagram: Poincaré x against {symbol}");
    let columns: Vec<&BifurcationColumn> = columns.iter().filter(|c| plottable(c.value)).collect();
    let mut entries: Vec<(String, RGBColor)> = IMPACT_STATES
        .iter()
        .map(|s| (s.to_string(), state_colour(s).unwrap_or(OTHER)))
        .collect();
    for c in &columns {
        let name = if c.impact.is_empty() {
            "(none)"
        } else {
            c.impact
        };
        if !entries.iter().any(|(n, _)| n == name) {
            entries.push((name.to_string(), state_colour(c.impact).unwrap_or(OTHER)));
        }
    }
    framed_figure(
        PLOT_HEIGHT,
        &title,
        Some(("impact state", &entries)),
        caption,
        |plot, fonts| {
            let xr = axis_range(columns.iter().map(|c| c.value), 0.02);
            let yr = axis_range(columns.iter().flat_map(|c| c.x.iter().copied()), 0.05);
            let mut chart = chart_on(plot, fonts, None, xr, yr)?;
            axes(&mut chart, fonts, symbol, "x(nT)", true, None)?;
            for c in &columns {
                let colour = state_colour(c.impact).unwrap_or(OTHER);
                chart.draw_series(
                    c.x.iter()
                        .filter(|x| plottable(**x))
                        .map(|&x| Circle::new((c.value, x), 2, colour.filled())),
                )?;
            }
            Ok(())
        },
    )
}
