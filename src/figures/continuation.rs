//! Continuation figures: branches of periodic orbits in the axes of a bifurcation sweep
//! (Poincaré x against the parameter, so the two can be overlaid), stable parts solid and
//! unstable parts dashed, bifurcations marked and labelled; and two-parameter curves.

use super::{
    axis_range, parameter_symbol, plottable, render, tick_label, width, FONT, GRID, PALETTE,
};
use plotters::prelude::*;

/// One branch: per point its parameter value, the x of its p Poincaré points (in a fixed
/// order along the branch) and its stability.
pub struct FigureBranch<'a> {
    pub period: u32,
    pub values: &'a [f64],
    pub x: &'a [Vec<f64>],
    pub stable: &'a [bool],
}

/// A labelled marker at `(a, b)` in the figure's axes.
pub struct FigureMarker<'a> {
    pub at: [f64; 2],
    pub label: &'a str,
}

const WIDTH: u32 = 1100;
const HEIGHT: u32 = 640;

/// Branches in the axes of [`super::bifurcation_svg`]: the parameter (API name) against x(nT).
/// A branch of period p is p lines, one per Poincaré point; a piece between two points is
/// solid when both are stable, dashed otherwise. Colours by period.
pub fn continuation_svg(
    parameter: &str,
    branches: &[FigureBranch],
    markers: &[FigureMarker],
) -> String {
    let symbol = parameter_symbol(parameter);
    let title =
        format!("Continuation: Poincaré x against {symbol} (solid stable, dashed unstable)");
    let xs = branches.iter().flat_map(|b| b.values.iter().copied());
    let ys = branches.iter().flat_map(|b| b.x.iter().flatten().copied());
    let xr = axis_range(xs.chain(markers.iter().map(|m| m.at[0])), 0.02);
    let yr = axis_range(ys.chain(markers.iter().map(|m| m.at[1])), 0.05);
    render((WIDTH, HEIGHT), |root| {
        root.fill(&WHITE)?;
        let body = root.titled(&title, (FONT, 22))?;
        let mut chart = ChartBuilder::on(&body)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(66)
            .build_cartesian_2d(xr, yr)?;
        let (xw, yw) = (width(chart.x_range()), width(chart.y_range()));
        let xf = move |v: &f64| tick_label(*v, xw);
        let yf = move |v: &f64| tick_label(*v, yw);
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
        for b in branches {
            let colour = PALETTE[(b.period.max(1).trailing_zeros() as usize) % PALETTE.len()];
            let n = b.values.len().min(b.x.len()).min(b.stable.len());
            for i in 1..n {
                let stable = b.stable[i - 1] && b.stable[i];
                let k = b.x[i - 1].len().min(b.x[i].len());
                for j in 0..k {
                    let seg = [(b.values[i - 1], b.x[i - 1][j]), (b.values[i], b.x[i][j])];
                    if !seg.iter().all(|(a, c)| plottable(*a) && plottable(*c)) {
                        continue;
                    }
                    if stable {
                        chart.draw_series(LineSeries::new(seg, colour.stroke_width(2)))?;
                    } else {
                        chart.draw_series(DashedLineSeries::new(
                            seg,
                            4,
                            4,
                            colour.stroke_width(1),
                        ))?;
                    }
                }
            }
        }
        draw_markers(&mut chart, markers)
    })
}

/// Two-parameter curves: the second parameter against the first.
pub fn curves_svg(
    first: &str,
    second: &str,
    curves: &[Vec<[f64; 2]>],
    markers: &[FigureMarker],
) -> String {
    let (s1, s2) = (parameter_symbol(first), parameter_symbol(second));
    let title = format!("Two-parameter continuation in ({s1}, {s2})");
    let xr = axis_range(
        curves
            .iter()
            .flatten()
            .map(|p| p[0])
            .chain(markers.iter().map(|m| m.at[0])),
        0.02,
    );
    let yr = axis_range(
        curves
            .iter()
            .flatten()
            .map(|p| p[1])
            .chain(markers.iter().map(|m| m.at[1])),
        0.05,
    );
    render((WIDTH, HEIGHT), |root| {
        root.fill(&WHITE)?;
        let body = root.titled(&title, (FONT, 22))?;
        let mut chart = ChartBuilder::on(&body)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(66)
            .build_cartesian_2d(xr, yr)?;
        let (xw, yw) = (width(chart.x_range()), width(chart.y_range()));
        let xf = move |v: &f64| tick_label(*v, xw);
        let yf = move |v: &f64| tick_label(*v, yw);
        chart
            .configure_mesh()
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .max_light_lines(0)
            .bold_line_style(GRID)
            .x_desc(s1)
            .y_desc(s2)
            .axis_desc_style((FONT, 18))
            .label_style((FONT, 13))
            .draw()?;
        for c in curves {
            let pts: Vec<(f64, f64)> = c
                .iter()
                .filter(|p| plottable(p[0]) && plottable(p[1]))
                .map(|p| (p[0], p[1]))
                .collect();
            chart.draw_series(LineSeries::new(pts, PALETTE[0].stroke_width(2)))?;
        }
        draw_markers(&mut chart, markers)
    })
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_markers(
    chart: &mut Chart<'_, '_>,
    markers: &[FigureMarker],
) -> Result<(), Box<dyn std::error::Error>> {
    let style = TextStyle::from((FONT, 12).into_font()).color(&BLACK);
    for m in markers
        .iter()
        .filter(|m| plottable(m.at[0]) && plottable(m.at[1]))
    {
        let at = (m.at[0], m.at[1]);
        chart.draw_series(std::iter::once(Cross::new(at, 5, BLACK.stroke_width(2))))?;
        chart.draw_series(std::iter::once(Text::new(
            m.label.to_string(),
            at,
            style.clone(),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_dashed_and_solid_pieces_and_labels() {
        let values = [1.0, 1.1, 1.2];
        let x = vec![vec![0.5], vec![0.6], vec![0.7]];
        let stable = [true, true, false];
        let svg = continuation_svg(
            "omega",
            &[FigureBranch {
                period: 1,
                values: &values,
                x: &x,
                stable: &stable,
            }],
            &[FigureMarker {
                at: [1.15, 0.65],
                label: "PD",
            }],
        );
        let doc = roxmltree::Document::parse(&svg).expect("well-formed");
        let texts: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text().map(str::trim))
            .collect();
        assert!(texts.contains(&"PD"), "{texts:?}");
        // The stable piece is one polyline of width 2; the unstable piece is dashed: short
        // pieces of width 1.
        let widths: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .filter_map(|n| n.attribute("stroke-width"))
            .collect();
        assert_eq!(
            widths.iter().filter(|w| **w == "2").count(),
            1,
            "{widths:?}"
        );
        assert!(
            widths.iter().filter(|w| **w == "1").count() >= 3,
            "{widths:?}"
        );
        let empty = curves_svg("omega", "zeta", &[], &[]);
        assert!(roxmltree::Document::parse(&empty).is_ok());
    }
}
