//! The two-parameter regime map: a heat map over (x parameter, y parameter) with a legend.

use super::{
    draw_legend, entry_colour, parameter_symbol, plottable, render, tick_label, width, FONT, OTHER,
};
use plotters::prelude::*;

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 720;
const LEGEND_WIDTH: u32 = 260;

/// Half the spacing of `values` (cells are centred on the nodes); 0.5 for one value.
fn half_step(values: &[f64]) -> f64 {
    match values {
        [a, b, ..] if plottable(*a) && plottable(*b) && a != b => 0.5 * (b - a).abs(),
        _ => 0.5,
    }
}

fn cell_range(values: &[f64]) -> std::ops::Range<f64> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| plottable(*v)).collect();
    if finite.is_empty() {
        return -1.0..1.0;
    }
    let h = half_step(values);
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo - h)..(hi + h)
}

/// A regime map: `cells[j * nx + i]` is the category of node `(x_values[i], y_values[j])`, an
/// index into `legend` (impact-state names get their fixed colours, others palette colours;
/// an index past the legend is grey, listed as `other`). Parameters are API names
/// (`omega`, `zeta`, …), shown in the paper's notation. Runs of equal cells in a row are one
/// `<rect>`; legend entries read `name (count)`.
pub fn parameter_map_svg(
    x_parameter: &str,
    y_parameter: &str,
    x_values: &[f64],
    y_values: &[f64],
    cells: &[usize],
    legend: &[&str],
    title: &str,
) -> String {
    let (nx, ny) = (x_values.len(), y_values.len());
    let used = (nx * ny).min(cells.len());
    let cells = &cells[..used];
    let colours: Vec<RGBColor> = legend
        .iter()
        .enumerate()
        .map(|(k, s)| entry_colour(s, k))
        .collect();
    let colour = |c: usize| colours.get(c).copied().unwrap_or(OTHER);
    let (hx, hy) = (half_step(x_values), half_step(y_values));
    let (xs, ys) = (parameter_symbol(x_parameter), parameter_symbol(y_parameter));
    render((WIDTH, HEIGHT), |root| {
        root.fill(&WHITE)?;
        let body = root.titled(title, (FONT, 22))?;
        let (plot, legend_area) = body.split_horizontally(WIDTH - LEGEND_WIDTH);
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(66)
            .build_cartesian_2d(cell_range(x_values), cell_range(y_values))?;
        let (xw, yw) = (width(chart.x_range()), width(chart.y_range()));
        let xf = move |v: &f64| tick_label(*v, xw);
        let yf = move |v: &f64| tick_label(*v, yw);
        chart
            .configure_mesh()
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .disable_mesh()
            .x_desc(xs)
            .y_desc(ys)
            .axis_desc_style((FONT, 18))
            .label_style((FONT, 13))
            .draw()?;
        if nx > 0 {
            for (j, row) in cells.chunks(nx).enumerate() {
                let y = y_values[j];
                if !plottable(y) {
                    continue;
                }
                let mut i = 0;
                while i < row.len() {
                    let mut end = i + 1;
                    while end < row.len() && row[end] == row[i] {
                        end += 1;
                    }
                    let (a, b) = (x_values[i], x_values[end - 1]);
                    if plottable(a) && plottable(b) {
                        chart.draw_series(std::iter::once(Rectangle::new(
                            [(a.min(b) - hx, y - hy), (a.max(b) + hx, y + hy)],
                            colour(row[i]).filled(),
                        )))?;
                    }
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
        draw_legend(&legend_area, title, &entries)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rect_per_run_and_counted_legend() {
        let svg = parameter_map_svg(
            "omega",
            "zeta",
            &[0.7, 0.8, 0.9],
            &[0.0, 0.05],
            &[0, 0, 1, 1, 1, 1],
            &["period 1", "period 2"],
            "period",
        );
        let doc = roxmltree_free_count(&svg, "<rect");
        // Two runs in row 0, one in row 1, two legend squares, the background.
        assert!(doc >= 5, "{doc}");
        assert!(svg.contains("period 1 (2)"));
        assert!(svg.contains("period 2 (4)"));
        assert!(svg.contains("Ω") && svg.contains("ζ"));
    }

    fn roxmltree_free_count(s: &str, what: &str) -> usize {
        s.matches(what).count()
    }
}
