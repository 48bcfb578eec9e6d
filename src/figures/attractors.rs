//! Attractors across a parameter: basin fractions stacked against the parameter, and the
//! bifurcation diagram coloured by attractor id.

use super::{
    axis_range, draw_legend, parameter_symbol, plottable, render, tick_label, width, FONT, GRID,
    PALETTE,
};
use plotters::prelude::*;

const WIDTH: u32 = 1100;
const HEIGHT: u32 = 900;
const LEGEND_WIDTH: u32 = 220;

/// The attractors at one parameter value: (id, basin fraction, Poincaré x values).
pub struct AttractorColumn<'a> {
    pub value: f64,
    pub attractors: Vec<(u32, f64, &'a [f64])>,
}

fn id_colour(id: u32) -> RGBColor {
    PALETTE[id as usize % PALETTE.len()]
}

/// Two panels: on top, the basin fractions of the attractors at each value stacked (in
/// order of id) as bars one value wide; below, every attractor's Poincaré x values against
/// the parameter, one `<circle>` each, in its id's colour. The legend names each id.
pub fn attractor_sweep_svg(
    parameter: &str,
    columns: &[AttractorColumn],
    names: &[(u32, String)],
) -> String {
    let symbol = parameter_symbol(parameter);
    render((WIDTH, HEIGHT), |root| {
        root.fill(&WHITE)?;
        let body = root.titled(&format!("Attractors against {symbol}"), (FONT, 22))?;
        let (plots, legend_area) = body.split_horizontally(WIDTH - LEGEND_WIDTH);
        let (top, bottom) = plots.split_vertically(HEIGHT / 3);
        let columns: Vec<&AttractorColumn> =
            columns.iter().filter(|c| plottable(c.value)).collect();
        let xr = axis_range(columns.iter().map(|c| c.value), 0.02);
        let half = match columns.as_slice() {
            [a, b, ..] if a.value != b.value => 0.5 * (b.value - a.value).abs(),
            _ => 0.5 * width(xr.clone()) / 50.0,
        };
        let xw = width(xr.clone());
        let xf = move |v: &f64| tick_label(*v, xw);
        let mut bars = ChartBuilder::on(&top)
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(66)
            .build_cartesian_2d(xr.clone(), 0.0..1.0)?;
        let yf1 = |v: &f64| tick_label(*v, 1.0);
        bars.configure_mesh()
            .x_label_formatter(&xf)
            .y_label_formatter(&yf1)
            .max_light_lines(0)
            .bold_line_style(GRID)
            .y_desc("basin fraction")
            .axis_desc_style((FONT, 16))
            .label_style((FONT, 13))
            .draw()?;
        for c in &columns {
            let mut lo = 0.0;
            for &(id, f, _) in &c.attractors {
                let hi = (lo + f).min(1.0);
                if f > 0.0 && f.is_finite() {
                    bars.draw_series(std::iter::once(Rectangle::new(
                        [(c.value - half, lo), (c.value + half, hi)],
                        id_colour(id).filled(),
                    )))?;
                }
                lo = hi;
            }
        }
        let yr = axis_range(
            columns
                .iter()
                .flat_map(|c| c.attractors.iter().flat_map(|a| a.2.iter().copied())),
            0.05,
        );
        let yw = width(yr.clone());
        let yf = move |v: &f64| tick_label(*v, yw);
        let mut chart = ChartBuilder::on(&bottom)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(66)
            .build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .max_light_lines(0)
            .bold_line_style(GRID)
            .x_desc(symbol)
            .y_desc("x(nT)")
            .axis_desc_style((FONT, 18))
            .label_style((FONT, 13))
            .draw()?;
        for c in &columns {
            for &(id, _, xs) in &c.attractors {
                chart.draw_series(
                    xs.iter()
                        .filter(|x| plottable(**x))
                        .map(|&x| Circle::new((c.value, x), 2, id_colour(id).filled())),
                )?;
            }
        }
        let entries: Vec<(String, RGBColor)> = names
            .iter()
            .map(|(id, name)| (format!("{id}: {name}"), id_colour(*id)))
            .collect();
        draw_legend(&legend_area, "attractor", &entries)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_poincare_point_is_one_circle() {
        let a = [0.5, 1.5];
        let b = [2.0];
        let cols = [
            AttractorColumn {
                value: 0.7,
                attractors: vec![(0, 0.75, &a[..]), (1, 0.25, &b[..])],
            },
            AttractorColumn {
                value: 0.8,
                attractors: vec![(0, 1.0, &b[..])],
            },
        ];
        let svg = attractor_sweep_svg(
            "omega",
            &cols,
            &[(0, "period 2".into()), (1, "period 1".into())],
        );
        assert_eq!(svg.matches("<circle").count(), 4);
        assert!(svg.contains("0: period 2") && svg.contains("1: period 1"));
    }
}
